// phongkit conformance kernel, GLSL 450 twin of wgsl/conformance.wgsl. It uses the
// exported include glsl/phong-450.glsl exactly as a Vulkan renderer would, and is
// compiled by glslangValidator (an independent compiler) with `-I glsl`.
#version 450 core
#extension GL_GOOGLE_include_directive : require
#include "phong-450.glsl"

layout(local_size_x = 64) in;

struct ConformanceCase {
    PhongMaterial material;
    vec3 position;
    uint directional_offset;
    vec3 normal;
    uint directional_count;
    vec3 camera;
    uint point_offset;
    vec3 ambient_light;
    uint point_count;
    uint spot_offset;
    uint spot_count;
};

struct ConformanceResult {
    vec4 unclamped;
    vec4 clamped;
};

layout(std140, set = 0, binding = 0) uniform Params { uvec4 params; };
layout(std430, set = 0, binding = 1) readonly buffer Cases { ConformanceCase cases[]; };
layout(std430, set = 0, binding = 2) readonly buffer Directional { PhongDirectionalLight directional_lights[]; };
layout(std430, set = 0, binding = 3) readonly buffer Point { PhongPointLight point_lights[]; };
layout(std430, set = 0, binding = 4) readonly buffer Spot { PhongSpotLight spot_lights[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Results { ConformanceResult results[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.x) {
        return;
    }
    ConformanceCase c = cases[i];
    vec3 view_dir = c.camera - c.position;
    vec3 color = phong_ambient(c.ambient_light, c.material);
    for (uint k = 0u; k < c.directional_count; k++) {
        color += phong_directional(directional_lights[c.directional_offset + k], c.material, c.normal, view_dir);
    }
    for (uint k = 0u; k < c.point_count; k++) {
        color += phong_point(point_lights[c.point_offset + k], c.material, c.position, c.normal, view_dir);
    }
    for (uint k = 0u; k < c.spot_count; k++) {
        color += phong_spot(spot_lights[c.spot_offset + k], c.material, c.position, c.normal, view_dir);
    }
    results[i] = ConformanceResult(vec4(color, 0.0), vec4(phong_saturate(color), 0.0));
}
