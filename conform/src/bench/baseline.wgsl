// A measuring stick, not library code: a minimal Phong kernel written directly, the way a
// renderer author would write one by hand, with no library function, no safe
// normalisation and no branch on a uniform. `phongkit bench specialisation` times every
// scene shader against it. It reads the compute scene shader's bindings (the generic
// shader's array sizes: every light in one uniform block), the scene block as a uniform
// too (as an exact-count scene shader does; the counts are constants), and prepends the
// constants
//   DIRECTIONAL_COUNT, POINT_COUNT, SPOT_COUNT: u32    the scene's light counts
//   SPECULAR: bool                                      whether the material is specular
// Spot cones are smooth (the benchmark scenes have no hard edge).

struct Scene {
    ambient_light: vec3f,
    directional_count: u32,
    camera: vec3f,
    point_count: u32,
    spot_count: u32,
}

struct Material {
    ambient: vec3f,
    diffuse: vec3f,
    specular: vec3f,
    shininess: f32,
}

struct Directional {
    direction: vec3f,
    color: vec3f,
    specular: vec3f,
}

struct Point {
    position: vec3f,
    color: vec3f,
    specular: vec3f,
    attenuation: vec3f,
}

struct Spot {
    position: vec3f,
    direction: vec3f,
    color: vec3f,
    specular: vec3f,
    attenuation: vec3f,
    cos_inner: f32,
    cos_outer: f32,
}

struct Fragment {
    position: vec3f,
    normal: vec3f,
}

@group(0) @binding(0) var<uniform> scene: Scene;
@group(0) @binding(1) var<uniform> material: Material;
struct Lights {
    directional: array<Directional, 16>,
    point: array<Point, 256>,
    spot: array<Spot, 64>,
}

@group(0) @binding(2) var<uniform> lights: Lights;
@group(0) @binding(5) var<storage, read> fragments: array<Fragment>;
@group(0) @binding(6) var<storage, read_write> colors: array<vec4f>;

// Diffuse + specular of one light in unit direction l.
fn light(n: vec3f, v: vec3f, l: vec3f, color: vec3f, specular: vec3f) -> vec3f {
    let n_dot_l = dot(n, l);
    var c = material.diffuse * color * max(n_dot_l, 0.0);
    if (SPECULAR) {
        let r = 2.0 * n_dot_l * n - l;
        let r_dot_v = dot(r, v);
        let s = material.specular * specular * pow(max(r_dot_v, 0.0), material.shininess);
        c += select(vec3f(0.0), s, n_dot_l > 0.0 && r_dot_v > 0.0);
    }
    return c;
}

@compute @workgroup_size(64)
fn baseline_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if (i >= arrayLength(&fragments)) {
        return;
    }
    let p = fragments[i].position;
    let n = normalize(fragments[i].normal);
    let v = normalize(scene.camera - p);
    var c = scene.ambient_light * material.ambient;
    for (var k = 0u; k < DIRECTIONAL_COUNT; k++) {
        let d = lights.directional[k];
        c += light(n, v, normalize(-d.direction), d.color, d.specular);
    }
    for (var k = 0u; k < POINT_COUNT; k++) {
        let q = lights.point[k];
        let to_light = q.position - p;
        let dist = length(to_light);
        let a = q.attenuation;
        c += light(n, v, to_light / dist, q.color, q.specular) / (a.x + a.y * dist + a.z * dist * dist);
    }
    for (var k = 0u; k < SPOT_COUNT; k++) {
        let s = lights.spot[k];
        let to_light = s.position - p;
        let dist = length(to_light);
        let l = to_light / dist;
        let cone = clamp((dot(-l, normalize(s.direction)) - s.cos_outer) / (s.cos_inner - s.cos_outer), 0.0, 1.0);
        let a = s.attenuation;
        c += cone * light(n, v, l, s.color, s.specular) / (a.x + a.y * dist + a.z * dist * dist);
    }
    colors[i] = vec4f(clamp(c, vec3f(0.0), vec3f(1.0)), 1.0);
}
