//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod tools;

use std::sync::OnceLock;

use phongkit::layout::Batch;
use phongkit_conform::conformance::cases::Case;
use phongkit_conform::gpu::Gpu;

/// `cases` in the conformance kernel's layout, each with lights of its own.
pub fn batch(cases: &[Case]) -> Batch {
    Batch::from_cases(cases.iter().map(Case::inputs))
}
/// The device the GPU tests share: lavapipe, opened once per test binary as the
/// `phongkit` command opens it (`tests::device` checks that a device a test builds itself
/// gives the same bits).
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::lavapipe().expect("lavapipe: run `bash scripts/setup-system.sh`"))
}

/// A user's own compute shader on the compute scene shader's bindings (0 scene, 1 material,
/// 2 the lights block, here four point lights, 5 fragments, 6 colours), lighting by the library's functions, after the
/// line that imports them (`#import` for naga_oil, `import` for WESL).
pub const USER_COMPUTE_BODY: &str = r#"
struct Scene {
    ambient_light: vec3f,
    directional_count: u32,
    camera: vec3f,
    point_count: u32,
    spot_count: u32,
}

struct Fragment {
    position: vec3f,
    normal: vec3f,
}

@group(0) @binding(0) var<uniform> scene: Scene;
@group(0) @binding(1) var<uniform> material: PhongMaterial;
@group(0) @binding(2) var<uniform> lights: array<PhongPointLight, 4>;
@group(0) @binding(5) var<storage, read> fragments: array<Fragment>;
@group(0) @binding(6) var<storage, read_write> colors: array<vec4f>;

@compute @workgroup_size(64)
fn user_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if (i >= arrayLength(&fragments)) {
        return;
    }
    let f = fragments[i];
    var c = phong_ambient(scene.ambient_light, material);
    for (var k = 0u; k < 4u; k++) {
        c += phong_point(lights[k], material, f.position, f.normal, scene.camera - f.position);
    }
    colors[i] = vec4f(phong_saturate(c), 1.0);
}
"#;

/// The names `USER_COMPUTE_BODY` imports.
pub const USER_COMPUTE_IMPORTS: &str =
    "phongkit::phong::{PhongMaterial, PhongPointLight, phong_ambient, phong_point, phong_saturate}";

/// Runs the compiled user compute shader `wgsl` (entry `user_main`, on
/// `USER_COMPUTE_BODY`'s bindings) on lavapipe with the 4-point-light bench scene, and
/// checks every colour against `cpu` (the clamped colour the shader's library gives),
/// within 2e-5; `what` names the shader in a failure.
pub fn user_compute_matches(
    wgsl: String,
    cpu: impl Fn(&phongkit::scene::Lights, &phongkit::scene::Fragment) -> glam::Vec3,
    what: &str,
) {
    use phongkit_conform::bench::scenes;
    let scene = &scenes::scenes()[2]; // 4 point lights
    let features = phongkit::specialise::SceneFeatures::of_lights(&scene.lights, true);
    let fragments = scenes::fragments(2048, 8.0, scene.material);
    let colors = phongkit_conform::gpu::SceneKernel::from_wgsl(gpu(), &features, wgsl, "user_main")
        .unwrap()
        .run(&scene.lights, &scene.material, &fragments, 1)
        .unwrap()
        .colors;
    for (f, c) in fragments.iter().zip(&colors) {
        let want = cpu(&scene.lights, f);
        let gpu = glam::Vec3::new(c[0], c[1], c[2]);
        assert!(
            (gpu - want).abs().max_element() < 2e-5,
            "{what}: GPU {gpu} against the reference {want} at {f:?}"
        );
    }
}
