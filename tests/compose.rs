//! Ways a renderer takes the library: composed by naga_oil (`#import phongkit::phong`),
//! and prepended as text, where only the `phong_`/`Phong` prefix keeps names apart.

use glam::Vec3;
use phongkit::bench::scenes;
use phongkit::specialise::SceneFeatures;
use phongkit::variant::Variant;

/// A user's own compute shader, lighting by imported library functions, on the scene
/// shader's bindings (0 scene, 1 material, 3 four point lights, 5 fragments, 6 colours).
const USER_COMPUTE: &str = r#"
#import phongkit::phong::{PhongMaterial, PhongPointLight, phong_ambient, phong_point, phong_saturate}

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

@group(0) @binding(0) var<storage, read> scene: Scene;
@group(0) @binding(1) var<uniform> material: PhongMaterial;
@group(0) @binding(3) var<uniform> lights: array<PhongPointLight, 4>;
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

#[cfg(feature = "naga_oil")]
#[test]
fn a_naga_oil_composed_shader_runs_on_lavapipe_like_the_reference() {
    use naga_oil::compose::{Composer, NagaModuleDescriptor};
    use phongkit::gpu::SceneKernel;

    for variant in [Variant::Precise, Variant::Stable, Variant::Fast] {
        let mut composer = Composer::default();
        phongkit::compose::add_to(&mut composer, variant).unwrap();
        let module = composer
            .make_naga_module(NagaModuleDescriptor {
                source: USER_COMPUTE,
                file_path: "user_compute.wgsl",
                ..Default::default()
            })
            .unwrap_or_else(|e| panic!("{variant:?}: {}", e.emit_to_string(&composer)));
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap();
        let wgsl =
            naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
                .unwrap();
        // On lavapipe, on the buffers phongkit's own scene shaders get.
        let scene = &scenes::scenes()[2]; // 4 point lights
        let features = SceneFeatures::of_lights(&scene.lights, true);
        let fragments = scenes::fragments(2048, 8.0, scene.material);
        let colors = SceneKernel::from_wgsl(&features, wgsl, "user_main")
            .unwrap()
            .run(&scene.lights, &scene.material, &fragments, 1)
            .unwrap()
            .colors;
        for (f, c) in fragments.iter().zip(&colors) {
            let cpu = variant
                .shade_unclamped(&scene.lights, f)
                .clamp(Vec3::ZERO, Vec3::ONE);
            let gpu = Vec3::new(c[0], c[1], c[2]);
            assert!(
                (gpu - cpu).abs().max_element() < 2e-5,
                "{variant:?}: GPU {gpu} against the reference {cpu} at {f:?}"
            );
        }
    }
}

#[cfg(feature = "naga_oil")]
#[test]
fn every_variant_composes_under_the_import_path() {
    use naga_oil::compose::Composer;
    for variant in Variant::ALL {
        if variant == Variant::F16 {
            // `enable f16;` is not a directive naga_oil 0.23 accepts inside a module.
            continue;
        }
        let mut composer = Composer::default();
        phongkit::compose::add_to(&mut composer, variant)
            .unwrap_or_else(|e| panic!("{variant:?}: {}", e.emit_to_string(&composer)));
        assert!(composer.contains_module(phongkit::compose::IMPORT_PATH));
    }
}

/// Every name the library declares, from naga's module of it.
fn library_names() -> Vec<String> {
    let module = naga::front::wgsl::parse_str(phongkit::WGSL).unwrap();
    let mut names: Vec<String> = module
        .types
        .iter()
        .filter_map(|(_, t)| t.name.clone())
        .chain(module.functions.iter().filter_map(|(_, f)| f.name.clone()))
        .chain(module.constants.iter().filter_map(|(_, c)| c.name.clone()))
        .chain(
            module
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.name.clone()),
        )
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn every_library_name_starts_with_phong_and_a_user_shader_without_it_never_collides() {
    let names = library_names();
    assert!(names.len() >= 19, "{names:?}");
    for n in &names {
        assert!(n.starts_with("phong_") || n.starts_with("Phong"), "{n}");
    }
    // A user shader that declares the names a lighting shader usually has, none with the
    // prefix: prepended, the whole validates.
    let user = r#"
struct Material { ambient: vec3f, diffuse: vec3f, specular: vec3f, shininess: f32 }
struct Light { position: vec3f, color: vec3f }
struct DirectionalLight { direction: vec3f }
struct PointLight { position: vec3f }
struct SpotLight { position: vec3f }
const shininess: f32 = 32.0;
fn safe_normalize(v: vec3f) -> vec3f { return normalize(v); }
fn saturate(c: vec3f) -> vec3f { return clamp(c, vec3f(0.0), vec3f(1.0)); }
fn ambient(a: vec3f) -> vec3f { return a; }
fn diffuse(n: vec3f, l: vec3f) -> f32 { return max(dot(n, l), 0.0); }
fn specular(r: vec3f, v: vec3f, s: f32) -> f32 { return pow(max(dot(r, v), 0.0), s); }
fn attenuation(d: f32) -> f32 { return 1.0 / (1.0 + d * d); }
fn spot_factor(t: f32) -> f32 { return t; }
fn length2(v: vec3f) -> f32 { return dot(v, v); }
fn pow_safe(x: f32, y: f32) -> f32 { return pow(x, y); }
@fragment
fn fs_main(@location(0) n: vec3f) -> @location(0) vec4f {
    let m = PhongMaterial(vec3f(0.1), vec3f(0.5), vec3f(0.9), shininess);
    let sun = PhongDirectionalLight(vec3f(0.0, -1.0, 0.0), vec3f(1.0), vec3f(1.0));
    let c = phong_directional(sun, m, n, vec3f(0.0, 1.0, 0.0)) + vec3f(diffuse(n, n) * attenuation(1.0));
    return vec4f(saturate(c), 1.0);
}
"#;
    let source = format!("{}\n{user}", phongkit::WGSL);
    let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{e}"));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap();
    // And a user name with the prefix does collide, which is why the rule is stated.
    let clash = format!(
        "{}\nfn phong_length(v: vec3f) -> f32 {{ return 0.0; }}",
        phongkit::WGSL
    );
    assert!(naga::front::wgsl::parse_str(&clash).is_err());
}
