
// ---- phongkit render stage (wgsl/render.wgsl) ----
// A full-screen triangle whose fragment shader ray-casts the scene's spheres and planes
// analytically and shades the nearest hit with the scene shader's `phong_shade_scene`
// (specialised on the scene's lights, like every scene shader) and the object's material.
//
// src/render/raycast.rs mirrors render_ray, render_hit_sphere, render_hit_plane and the
// object loop of render_fragment_main operation by operation, so the CPU reference shades
// the same points; the shading itself equals the reference's `shade` (the scene shader
// equals the generic one). The camera basis is computed once on the host.

struct RenderParams {
    eye: vec3f,
    object_count: u32,
    // Unit view direction.
    forward: vec3f,
    width: f32,
    // Unit right vector times tan(fov / 2) * width / height.
    right: vec3f,
    height: f32,
    // Unit up vector times tan(fov / 2).
    up: vec3f,
    background: vec3f,
}

struct RenderObject {
    material: PhongMaterial,
    // Sphere: the centre. Plane: a point on it.
    a: vec3f,
    // 0: sphere, 1: plane.
    kind: u32,
    // Plane: its normal. Sphere: unused.
    b: vec3f,
    radius: f32,
}

@group(0) @binding(9) var<uniform> render_params: RenderParams;
@group(0) @binding(10) var<storage, read> render_objects: array<RenderObject>;

// No hit: larger than any distance in the scene domain.
const RENDER_MISS: f32 = 3.0e38;
// Hits closer than this to the eye are ignored (scene units).
const RENDER_NEAR: f32 = 1.0e-4;

// The unit ray through the pixel centre `pixel` (framebuffer coordinates, y down).
fn render_ray(pixel: vec2f) -> vec3f {
    let x = 2.0 * pixel.x / render_params.width - 1.0;
    let y = 1.0 - 2.0 * pixel.y / render_params.height;
    // Plain division, not the variant's normalisation: every variant casts the same rays.
    let r = render_params.forward + x * render_params.right + y * render_params.up;
    return r / length(r);
}

// Distance along the unit ray `d` from `o` to the sphere, or RENDER_MISS.
fn render_hit_sphere(o: vec3f, d: vec3f, center: vec3f, radius: f32) -> f32 {
    let oc = o - center;
    let b = dot(oc, d);
    let c = dot(oc, oc) - radius * radius;
    let disc = b * b - c;
    if (disc < 0.0) {
        return RENDER_MISS;
    }
    let s = sqrt(disc);
    let near = -b - s;
    if (near > RENDER_NEAR) {
        return near;
    }
    let far = -b + s;
    if (far > RENDER_NEAR) {
        return far;
    }
    return RENDER_MISS;
}

// Distance along the unit ray `d` from `o` to the plane, or RENDER_MISS.
fn render_hit_plane(o: vec3f, d: vec3f, point: vec3f, normal: vec3f) -> f32 {
    let denom = dot(normal, d);
    if (denom == 0.0) {
        return RENDER_MISS;
    }
    let t = dot(point - o, normal) / denom;
    if (t > RENDER_NEAR) {
        return t;
    }
    return RENDER_MISS;
}

@vertex
fn render_vertex_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    // (-1, -1), (3, -1), (-1, 3): one triangle that covers the viewport.
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4f(x, y, 0.0, 1.0);
}

@fragment
fn render_fragment_main(@builtin(position) pixel: vec4f) -> @location(0) vec4f {
    let eye = render_params.eye;
    let d = render_ray(pixel.xy);
    var best = RENDER_MISS;
    var hit = 0u;
    for (var i = 0u; i < render_params.object_count; i++) {
        let ob = render_objects[i];
        var t = RENDER_MISS;
        if (ob.kind == 0u) {
            t = render_hit_sphere(eye, d, ob.a, ob.radius);
        } else {
            t = render_hit_plane(eye, d, ob.a, ob.b);
        }
        if (t < best) {
            best = t;
            hit = i + 1u;
        }
    }
    if (hit == 0u) {
        return vec4f(render_params.background, 1.0);
    }
    let ob = render_objects[hit - 1u];
    let position = eye + best * d;
    var normal = ob.b;
    if (ob.kind == 0u) {
        normal = position - ob.a;
    }
    return vec4f(phong_shade_scene(position, normal, eye, ob.material), 1.0);
}
