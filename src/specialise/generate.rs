//! Scene shaders as WGSL: the library (`wgsl/phong.wgsl`) followed by bindings, a
//! `phong_shade_scene` composed of the library's functions for exactly what the scene
//! has, and entry points. `naga::compact` (in [`crate::export::scene_shader`]) then drops
//! every library function and struct the scene does not reach.
//!
//! Bindings (group 0), the documented layout:
//!
//! | binding | resource | WGSL type | present |
//! |---|---|---|---|
//! | 0 | uniform (storage, read in the render stage) | `PhongSceneUniform` (ambient light, camera, runtime counts; 48 bytes) | always |
//! | 1 | uniform | `PhongMaterial` (48 bytes) | always |
//! | 2 | uniform | `array<PhongDirectionalLight, N>` (48 bytes each) | directional lights; not the compute stage |
//! | 3 | uniform | `array<PhongPointLight, N>` (64 bytes each) | point lights; not the compute stage |
//! | 4 | uniform (storage, read in the render stage) | `array<PhongSpotLight, N>` (96 bytes each) | spot lights; not the compute stage |
//! | 2 | uniform | `PhongLights` (members `directional`, `point`, `spot`: the arrays above that the scene has, in that order) | compute stage, any light ([`lights_in_one_block`]) |
//! | 5 | storage, read | `array<PhongFragment>` (position, normal; 32 bytes each) | compute stage |
//! | 6 | storage, read_write | `array<vec4f>` (colours, alpha 1) | compute stage |
//! | 7 | storage, read | `array<vec4f, N>` (x: range of each point light) | point lights, range culling |
//! | 8 | storage, read | `array<vec4f, N>` (x: range of each spot light) | spot lights, range culling |
//! | 9 | uniform | `RenderParams` (camera basis, image size, object count, background) | render stage |
//! | 10 | storage, read | `array<RenderObject>` (spheres and planes with materials) | render stage |
//! | 12 | storage, read | `PhongSceneUniform` (binding 0's bytes again: its runtime counts) | compute stage, an "up to" count ([`counts_in_storage`]) |
//!
//! `N` is the exact count, or the maximum of an "up to" count. The uniform always holds
//! the runtime counts; with an exact count it must equal `N` (precondition: the shader
//! loops to the constant `N`). Each "up to" count is also an `override` constant
//! ([`COUNT_OVERRIDES`]): a pipeline that sets it loops to it as to a constant, and one
//! that leaves it at [`RUNTIME_COUNT`] reads the runtime count (binding 12 in the compute
//! stage, binding 0 elsewhere). Nothing a compute or render scene shader branches or loops
//! on is a uniform value: exact counts are constants, "up to" counts are overrides or come
//! from a read-only storage buffer (12 in the compute stage, 0 in the render stage), and
//! material and light switches are `select`s (docs/specialisation.md explains the driver
//! trap this avoids; in the fragment stage, which keeps uniforms, "up to" counts are
//! uniform values). Every binding is a uniform in the fragment stage, so that GLSL 330 and
//! ES 300, which have no storage buffers, take the same shader. The compute stage keeps
//! every light in one uniform block and the render stage its spot array in storage,
//! because with four or more uniform buffers some unrolled shaders crash lavapipe 22.3
//! ([`lights_in_one_block`], [`is_storage`]). The ranges are
//! storage buffers: as a fourth uniform array they crashed lavapipe too, so range culling
//! needs a target with storage buffers (not GLSL 330 or ES 300). The fragment stage reads
//! `@location(0)` world position and `@location(1)` normal and writes `@location(0)`.
//! Rust mirrors: [`crate::layout::GpuSceneUniform`], [`crate::layout::GpuFragment`].

use std::fmt::Write as _;

use super::features::{LightCount, SceneFeatures, SpotEdge};

/// Which entry point a scene shader has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// `phong_fragment_main`, for renderers.
    Fragment,
    /// `phong_vertex_main`, the vertex shader that feeds [`Stage::Fragment`]: world-space
    /// position and normal in (locations 0 and 1), out to the fragment stage with the
    /// clip position `phong_transform.view_projection * position` (binding 11).
    Vertex,
    /// `phong_compute_main`, one invocation per fragment of binding 5 (conformance and
    /// benchmarks).
    Compute,
    /// `phongkit render`'s vertex and fragment entry points (`wgsl/render.wgsl`): each
    /// pixel ray-casts the objects of bindings 9 and 10 and shades the nearest hit with
    /// its own material.
    Render,
}

impl Stage {
    /// The entry point's name.
    pub fn entry_point(self) -> &'static str {
        match self {
            Stage::Fragment => "phong_fragment_main",
            Stage::Vertex => "phong_vertex_main",
            Stage::Compute => "phong_compute_main",
            Stage::Render => "render_fragment_main",
        }
    }

    /// naga's stage.
    pub fn naga(self) -> naga::ShaderStage {
        match self {
            Stage::Fragment | Stage::Render => naga::ShaderStage::Fragment,
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Compute => naga::ShaderStage::Compute,
        }
    }
}

/// The render stage (`wgsl/render.wgsl`): `phongkit render`'s ray-cast and entry points,
/// appended after `phong_shade_scene` for [`Stage::Render`].
const RENDER_WGSL: &str = include_str!("../../wgsl/render.wgsl");

/// The names of the pipeline-overridable constants (WGSL `override`) that fix the count
/// of an "up to" light type when a pipeline is created: directional, point, spot.
pub const COUNT_OVERRIDES: [&str; 3] = [
    "phong_directional_light_count",
    "phong_point_light_count",
    "phong_spot_light_count",
];

/// The default value of each [`COUNT_OVERRIDES`] constant: the shader reads the runtime
/// count from binding 0.
pub const RUNTIME_COUNT: u32 = u32::MAX;

/// Workgroup size of the compute entry point.
pub const WORKGROUP_SIZE: u32 = 64;

/// The scene uniform's struct and the bindings 0 (see [`is_storage`]) and 1 (a uniform),
/// and in the compute stage with "up to" counts [`COUNTS_BINDING`] (the same bytes in
/// storage, so the runtime counts are no uniform values that lavapipe would inline and
/// recompile for).
fn uniforms(features: &SceneFeatures, stage: Stage) -> String {
    let space = space(0, stage);
    let counts = if counts_in_storage(features, stage) {
        format!(
            "@group(0) @binding({COUNTS_BINDING}) var<storage, read> phong_scene_counts: PhongSceneUniform;\n"
        )
    } else {
        String::new()
    };
    format!(
        "
struct PhongSceneUniform {{
    ambient_light: vec3f,
    directional_count: u32,
    camera: vec3f,
    point_count: u32,
    spot_count: u32,
}}

@group(0) @binding(0) var<{space}> phong_scene: PhongSceneUniform;
@group(0) @binding(1) var<uniform> phong_material: PhongMaterial;
{counts}"
    )
}

/// The loop over the lights of one type: the opening and the closing around its body,
/// which reads light `i`.
///
/// An exact count loops to the constant `N` (the driver unrolls it; the uniform holds
/// exactly `N`). An "up to" count loops to its override constant `override_name` when a
/// pipeline sets it ([`super::PipelineCounts`]; a constant again, so the driver unrolls),
/// otherwise to the runtime count `<counts>.<runtime>` (`phong_scene`, or
/// `phong_scene_counts` where [`counts_in_storage`]), each capped at the maximum. That
/// loop tests its bound at the bottom, behind an `if` for a count of 0: llvmpipe shades 8
/// lanes in lock-step and branches only at the end of a loop, so a loop tested at the top
/// runs its body once more, with every lane masked off, after the last light. It runs an
/// `if` masked too, skipping nothing, so on lavapipe a light type left to run time costs
/// one body per fragment even with no lights ([`super::PipelineCounts::light_types_of`]
/// fixes the absent types at 0).
fn light_loop(
    count: LightCount,
    counts: &str,
    runtime: &str,
    override_name: &str,
) -> (String, String) {
    match count {
        LightCount::Exactly(n) => (
            format!("    for (var i = 0u; i < {n}u; i++) {{\n"),
            "    }\n".to_string(),
        ),
        LightCount::UpTo(n) => (
            format!(
                "    let {runtime} = select(min({counts}.{runtime}, {n}u), min({override_name}, {n}u), {override_name} != {RUNTIME_COUNT}u);
    if ({runtime} > 0u) {{
    var i = 0u;
    loop {{
"
            ),
            format!("        i++;\n        if (i >= {runtime}) {{ break; }}\n    }}\n    }}\n"),
        ),
    }
}

/// `c = diffuse [+ specular]` of the light `light` for unit `n`, `l`, `v`.
fn terms(f: &SceneFeatures) -> String {
    let mut s = String::from("        var c = phong_diffuse(n, l, m.diffuse, light.color);\n");
    if f.specular {
        s.push_str(
            "        c += select(vec3f(0.0), phong_specular(n, l, v, m.specular, m.shininess, light.specular), shiny);\n",
        );
    }
    s
}

fn cone(f: &SceneFeatures) -> &'static str {
    match f.spot_edge {
        SpotEdge::Hard => "phong_spot_cone_hard(phong_spot_theta(light, l), light.cos_outer)",
        SpotEdge::Smooth => {
            "phong_spot_cone_smooth(phong_spot_theta(light, l), light.cos_inner, light.cos_outer)"
        }
        SpotEdge::Either => "phong_spot_factor(light, l)",
    }
}

/// Per-fragment culling of a light beyond its range, before any other work: the opening
/// and closing of an `if` around the rest of the loop body.
fn range_guard(f: &SceneFeatures, ranges: &str) -> (String, &'static str) {
    if f.light_range {
        (
            format!("        if (phong_length(to_light) <= {ranges}[i].x) {{\n"),
            "        }\n",
        )
    } else {
        (String::new(), "")
    }
}

/// The body of `phong_shade_scene` and the bindings it reads. The render stage passes
/// each object's material; the others read the material uniform.
fn shade_function(f: &SceneFeatures, stage: Stage) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "// The colour of one fragment lit by the scene's lights."
    );
    if stage == Stage::Render {
        let _ = writeln!(
            s,
            "fn phong_shade_scene(position: vec3f, normal: vec3f, camera: vec3f, m: PhongMaterial) -> vec3f {{"
        );
    } else {
        let _ = writeln!(
            s,
            "fn phong_shade_scene(position: vec3f, normal: vec3f, camera: vec3f) -> vec3f {{"
        );
        let _ = writeln!(s, "    let m = phong_material;");
    }
    let counts = if counts_in_storage(f, stage) {
        "phong_scene_counts"
    } else {
        "phong_scene"
    };
    let _ = writeln!(s, "    let n = phong_safe_normalize(normal);");
    let _ = writeln!(s, "    let v = phong_safe_normalize(camera - position);");
    let _ = writeln!(
        s,
        "    var color = phong_ambient(phong_scene.ambient_light, m);"
    );
    if f.specular {
        // A material without specular adds exactly 0. A `select`, not a branch: the
        // material is a uniform, and a branch on it is what lavapipe recompiles for.
        let _ = writeln!(s, "    let shiny = any(m.specular != vec3f(0.0));");
    }
    if f.directional.present() {
        let (open, end) = light_loop(
            f.directional,
            counts,
            "directional_count",
            COUNT_OVERRIDES[0],
        );
        s.push_str(&open);
        let _ = writeln!(
            s,
            "        let light = {}[i];",
            light_array(stage, "directional")
        );
        s.push_str("        let l = phong_safe_normalize(-light.direction);\n");
        s.push_str(&terms(f));
        s.push_str("        color += c;\n");
        s.push_str(&end);
    }
    if f.point.present() {
        let (open, end) = light_loop(f.point, counts, "point_count", COUNT_OVERRIDES[1]);
        s.push_str(&open);
        let _ = writeln!(s, "        let light = {}[i];", light_array(stage, "point"));
        s.push_str("        let to_light = light.position - position;\n");
        let (guard, unguard) = range_guard(f, "phong_point_ranges");
        s.push_str(&guard);
        s.push_str("        let l = phong_safe_normalize(to_light);\n");
        s.push_str(&terms(f));
        if f.attenuation {
            s.push_str(
                "        c = phong_attenuation(phong_length(to_light), light.attenuation) * c;\n",
            );
        }
        s.push_str("        color += c;\n");
        s.push_str(unguard);
        s.push_str(&end);
    }
    if f.spot.present() {
        let (open, end) = light_loop(f.spot, counts, "spot_count", COUNT_OVERRIDES[2]);
        s.push_str(&open);
        let _ = writeln!(s, "        let light = {}[i];", light_array(stage, "spot"));
        s.push_str("        let to_light = light.position - position;\n");
        let (guard, unguard) = range_guard(f, "phong_spot_ranges");
        s.push_str(&guard);
        s.push_str("        let l = phong_safe_normalize(to_light);\n");
        // Per-fragment skip: outside the cone, no other work.
        let _ = writeln!(s, "        let cone = {};", cone(f));
        s.push_str("        if (cone > 0.0) {\n");
        s.push_str(&terms(f));
        if f.attenuation {
            s.push_str("        color += (cone * phong_attenuation(phong_length(to_light), light.attenuation)) * c;\n");
        } else {
            s.push_str("        color += cone * c;\n");
        }
        s.push_str("        }\n");
        s.push_str(unguard);
        s.push_str(&end);
    }
    if f.clamped {
        s.push_str("    return phong_saturate(color);\n}\n");
    } else {
        s.push_str("    return color;\n}\n");
    }
    s
}

/// The WGSL expression of light type `name`'s array (`directional`, `point`, `spot`) in
/// `stage`.
fn light_array(stage: Stage, name: &str) -> String {
    if lights_in_one_block(stage) {
        format!("phong_lights.{name}")
    } else {
        format!("phong_{name}_lights")
    }
}

/// The size of a light type's uniform array.
pub fn array_len(count: LightCount) -> u32 {
    match count {
        LightCount::Exactly(n) | LightCount::UpTo(n) => n,
    }
}

/// Whether the compute stage's light arrays are members of one uniform block,
/// `PhongLights` at binding 2 (`directional`, `point`, `spot`: the types the shader has,
/// in that order, each padded to its array length), rather than a binding per light type
/// (2, 3 and 4) as in the other stages. [`super::light_bindings`] gives the bytes either
/// way.
///
/// Why: llvmpipe (lavapipe 22.3) reads a uniform far faster than a storage value, but
/// with the light loops unrolled some shaders with four or more uniform buffers crash it
/// at their first dispatch (SIGSEGV in its queue thread: the material with three light
/// arrays; the scene block, material, directional and point arrays with the `stable`
/// variant), while every shader with at most three has run. One block keeps every light a
/// uniform in at most three buffers (scene, material, lights): the 8-mixed specialised
/// shader runs 0.95-1.0x a plain packed kernel instead of 2.4x with its spot array in
/// storage (docs/specialisation.md). The fragment stage keeps one block per type, which
/// GLSL ES 300's 16 KiB minimum block size needs for the generic shader's arrays.
pub fn lights_in_one_block(stage: Stage) -> bool {
    stage == Stage::Compute
}

/// The binding of the compute stage's runtime counts: a read-only storage buffer holding
/// binding 0's bytes again (the `PhongSceneUniform` struct, 48 bytes), present where some
/// count is "up to" ([`counts_in_storage`]).
pub const COUNTS_BINDING: u32 = 12;

/// Whether `stage`'s shader for `features` reads its runtime counts from
/// [`COUNTS_BINDING`] rather than from binding 0: the compute stage, where some light type
/// is present with an "up to" count ([`LightCount::overridable`]). lavapipe 22.3 inlines uniform values that decide a loop
/// bound into the shader and recompiles it at each dispatch (docs/specialisation.md), and
/// storage values it does not touch; binding 0 itself stays a uniform, which llvmpipe
/// reads far faster (one load and a broadcast per value, where a storage load loops over
/// the lanes: 4 point lights on a Zen 3, 0.92x the plain packed kernel with binding 0 a
/// uniform, 1.21x with it in storage).
pub fn counts_in_storage(features: &SceneFeatures, stage: Stage) -> bool {
    stage == Stage::Compute
        && [features.directional, features.point, features.spot]
            .into_iter()
            .any(LightCount::overridable)
}

/// Whether the read-only scene binding `binding` (0 to 4, or [`COUNTS_BINDING`] where the
/// shader has it) is a read-only storage buffer in `stage`, rather than a uniform: in the
/// compute stage only the counts binding ([`counts_in_storage`]); in the
/// render stage binding 0 and the spot array (4); nothing in the fragment stage (GLSL 330
/// and ES 300 have no storage buffers). Hosts size their buffers' usages and layouts by it
/// (`phongkit_conform::gpu::scene_buffers`, `phongkit_conform::gpu::scene_bind_group_layout_entries`).
/// The render stage reads its runtime counts from binding 0 in storage, and keeps one
/// binding per light type with the spot array in storage, so that at most three uniform
/// buffers remain ([`lights_in_one_block`] says why).
pub fn is_storage(binding: u32, stage: Stage) -> bool {
    match stage {
        Stage::Compute => binding == COUNTS_BINDING,
        Stage::Render => matches!(binding, 0 | 4),
        Stage::Fragment | Stage::Vertex => false,
    }
}

/// The WGSL address space of the read-only scene binding `binding` in `stage`.
fn space(binding: u32, stage: Stage) -> &'static str {
    if is_storage(binding, stage) {
        "storage, read"
    } else {
        "uniform"
    }
}

fn light_bindings(f: &SceneFeatures, stage: Stage) -> String {
    let mut s = String::new();
    for (count, name) in [f.directional, f.point, f.spot]
        .into_iter()
        .zip(COUNT_OVERRIDES)
    {
        if count.overridable() {
            let _ = writeln!(s, "override {name}: u32 = {RUNTIME_COUNT}u;");
        }
    }
    let arrays = [
        (f.directional, 2, "directional", "PhongDirectionalLight"),
        (f.point, 3, "point", "PhongPointLight"),
        (f.spot, 4, "spot", "PhongSpotLight"),
    ];
    let present = arrays.into_iter().filter(|(count, ..)| count.present());
    if lights_in_one_block(stage) {
        let members: String = present
            .map(|(count, _, name, ty)| format!("    {name}: array<{ty}, {}>,\n", array_len(count)))
            .collect();
        if !members.is_empty() {
            let _ = writeln!(
                s,
                "struct PhongLights {{\n{members}}}\n@group(0) @binding(2) var<uniform> phong_lights: PhongLights;"
            );
        }
    } else {
        for (count, binding, name, ty) in present {
            let n = array_len(count);
            let space = space(binding, stage);
            let _ = writeln!(
                s,
                "@group(0) @binding({binding}) var<{space}> phong_{name}_lights: array<{ty}, {n}>;"
            );
        }
    }
    if f.light_range {
        for (count, binding, name) in [
            (f.point, 7, "phong_point_ranges"),
            (f.spot, 8, "phong_spot_ranges"),
        ] {
            if count.present() {
                let n = array_len(count);
                let _ = writeln!(
                    s,
                    "@group(0) @binding({binding}) var<storage, read> {name}: array<vec4f, {n}>;"
                );
            }
        }
    }
    s
}

fn entry_point(stage: Stage) -> String {
    match stage {
        Stage::Render => RENDER_WGSL.to_string(),
        Stage::Vertex => VERTEX_WGSL.to_string(),
        Stage::Fragment => "
struct PhongFragmentInput {
    @location(0) world_position: vec3f,
    @location(1) normal: vec3f,
}

@fragment
fn phong_fragment_main(input: PhongFragmentInput) -> @location(0) vec4f {
    return vec4f(phong_shade_scene(input.world_position, input.normal, phong_scene.camera), 1.0);
}
"
        .to_string(),
        Stage::Compute => format!(
            "
struct PhongFragment {{
    position: vec3f,
    normal: vec3f,
}}

@group(0) @binding(5) var<storage, read> phong_fragments: array<PhongFragment>;
@group(0) @binding(6) var<storage, read_write> phong_colors: array<vec4f>;

@compute @workgroup_size({WORKGROUP_SIZE})
fn phong_compute_main(@builtin(global_invocation_id) id: vec3u) {{
    let i = id.x;
    if (i >= arrayLength(&phong_fragments)) {{
        return;
    }}
    let f = phong_fragments[i];
    phong_colors[i] = vec4f(phong_shade_scene(f.position, f.normal, phong_scene.camera), 1.0);
}}
"
        ),
    }
}

/// The vertex stage: the transform (binding 11) and `phong_vertex_main`. Positions and
/// normals are in world space (the host folds its model matrix in, or transforms them
/// first); the fragment stage shades them as they arrive.
const VERTEX_WGSL: &str = "
struct PhongTransform {
    view_projection: mat4x4f,
}

struct PhongVertexOutput {
    @builtin(position) clip_position: vec4f,
    @location(0) world_position: vec3f,
    @location(1) normal: vec3f,
}

@group(0) @binding(11) var<uniform> phong_transform: PhongTransform;

@vertex
fn phong_vertex_main(@location(0) position: vec3f, @location(1) normal: vec3f) -> PhongVertexOutput {
    return PhongVertexOutput(phong_transform.view_projection * vec4f(position, 1.0), position, normal);
}
";

/// The scene shader's WGSL before compaction: the library (of the features' variant),
/// then the scene's part (for the vertex stage: its transform and entry point only).
pub fn scene_wgsl(features: &SceneFeatures, stage: Stage) -> String {
    if stage == Stage::Vertex {
        return format!(
            "{}\n// ---- vertex stage generated by phongkit for {features:?} ----\n{VERTEX_WGSL}",
            features.variant.wgsl()
        );
    }
    format!(
        "{}\n// ---- scene shader generated by phongkit for {features:?} ----\n{}{}\n{}{}",
        features.variant.wgsl(),
        uniforms(features, stage),
        light_bindings(features, stage),
        shade_function(features, stage),
        entry_point(stage)
    )
}
