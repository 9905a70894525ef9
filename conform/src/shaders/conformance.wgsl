// phongkit conformance kernel: shades one case per invocation with the library's public
// functions and writes the colour before and after the clamp.
//
// Appended to wgsl/phong.wgsl (the library is not repeated here). The light loop order,
// ambient then directional, point and spot lights, is the one src/reference mirrors
// (`shade_unclamped`). The GLSL twin of this kernel is src/gpu/conformance.comp.

struct ConformanceCase {
    material: PhongMaterial,
    position: vec3f,
    directional_offset: u32,
    normal: vec3f,
    directional_count: u32,
    camera: vec3f,
    point_offset: u32,
    ambient_light: vec3f,
    point_count: u32,
    spot_offset: u32,
    spot_count: u32,
}

struct ConformanceResult {
    unclamped: vec4f,
    clamped: vec4f,
}

// x: the number of cases in this dispatch.
@group(0) @binding(0) var<uniform> params: vec4u;
@group(0) @binding(1) var<storage, read> cases: array<ConformanceCase>;
@group(0) @binding(2) var<storage, read> directional_lights: array<PhongDirectionalLight>;
@group(0) @binding(3) var<storage, read> point_lights: array<PhongPointLight>;
@group(0) @binding(4) var<storage, read> spot_lights: array<PhongSpotLight>;
@group(0) @binding(5) var<storage, read_write> results: array<ConformanceResult>;

@compute @workgroup_size(64)
fn conformance_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if (i >= params.x) {
        return;
    }
    let c = cases[i];
    let view_dir = c.camera - c.position;
    var color = phong_ambient(c.ambient_light, c.material);
    for (var k = 0u; k < c.directional_count; k++) {
        color += phong_directional(directional_lights[c.directional_offset + k], c.material, c.normal, view_dir);
    }
    for (var k = 0u; k < c.point_count; k++) {
        color += phong_point(point_lights[c.point_offset + k], c.material, c.position, c.normal, view_dir);
    }
    for (var k = 0u; k < c.spot_count; k++) {
        color += phong_spot(spot_lights[c.spot_offset + k], c.material, c.position, c.normal, view_dir);
    }
    results[i] = ConformanceResult(vec4f(color, 0.0), vec4f(phong_saturate(color), 0.0));
}
