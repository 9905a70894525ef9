//! The examples for dependents are tests too (in the spirit of wgpu's example tests):
//! `wgsl_include` is compared with a committed reference image, `glsl_include` (wgpu's GL
//! backend) with the same sphere shaded by the Rust reference.

use glam::Vec3;
use phongkit::reference::f32 as reference;
use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight};
use phongkit_conform::render::image::{decode_png, steps, to_8bit};

#[allow(dead_code)]
#[path = "../../examples/wgsl_include.rs"]
mod wgsl_include;

#[allow(dead_code)]
#[path = "../../examples/glsl_include.rs"]
mod glsl_include;

#[cfg(feature = "naga_oil")]
#[allow(dead_code)]
#[path = "../../../examples/naga_oil_import.rs"]
pub(crate) mod naga_oil_import;

#[allow(dead_code)]
#[path = "../../examples/gl_multiple_lights.rs"]
mod gl_multiple_lights;

#[cfg(feature = "wesl")]
#[allow(dead_code)]
#[path = "../../../examples/wesl_import.rs"]
pub(crate) mod wesl_import;

#[cfg(feature = "wesl")]
#[test]
fn wesl_import_compiles_to_valid_wgsl_and_runs_on_lavapipe_like_the_reference() {
    let wgsl = wesl_import::compile_and_validate().unwrap();
    assert!(
        wgsl.contains("fn fs_main") && wgsl.contains("phong_point"),
        "{wgsl}"
    );
    // The compute shader, on lavapipe, on the buffers phongkit's own scene shaders get.
    use crate::common::{USER_COMPUTE_BODY, USER_COMPUTE_IMPORTS};
    let source = format!("import {USER_COMPUTE_IMPORTS};\n{USER_COMPUTE_BODY}");
    let wgsl = wesl_import::compile(&source).unwrap();
    crate::common::user_compute_matches(wgsl, reference::shade, "the WESL-compiled shader");
    // A shader importing a name the package lacks fails with the name.
    let e =
        wesl_import::compile("import phongkit::phong::phong_nothing;\n@compute @workgroup_size(1) fn main() { phong_nothing(); }")
            .unwrap_err();
    assert!(e.contains("phong_nothing"), "{e}");
    // WESL mangles the imported names, so a user's own `phong_length` does not collide
    // (it does when the library is prepended: `wgsl_library`).
    let own = wesl_import::compile(
        "import phongkit::phong::{PhongMaterial, phong_ambient};\nfn phong_length(v: vec3f) -> f32 { return 2.0; }\n@compute @workgroup_size(1) fn main() { let c = phong_ambient(vec3f(phong_length(vec3f(1.0))), PhongMaterial(vec3f(0.1), vec3f(0.2), vec3f(0.3), 4.0)); }",
    )
    .unwrap();
    crate::common::tools::valid_wgsl(&own, "a user's phong_length beside the imports");
}

#[test]
fn gl_multiple_lights_on_mesa_matches_the_reference_per_pixel() {
    use gl_multiple_lights::{SIZE, fragment, lights, maps, render};
    let pixels = render().unwrap();
    let (diffuse, specular) = maps();
    let mut worst = 0f32;
    let mut lit_by_spot = 0;
    let no_spot = Lights {
        spot: Vec::new(),
        ..lights()
    };
    for j in 0..SIZE {
        for i in 0..SIZE {
            let f = fragment(i, j, &diffuse, &specular);
            let want = reference::shade(&lights(), &f);
            let p = ((j * SIZE + i) * 4) as usize;
            worst = worst.max(
                (Vec3::from_slice(&pixels[p..p + 3]) - want)
                    .abs()
                    .max_element(),
            );
            if (want - reference::shade(&no_spot, &f)).max_element() > 0.05 {
                lit_by_spot += 1;
            }
        }
    }
    assert!(worst < 1e-4, "largest difference to the reference {worst}");
    assert!(
        lit_by_spot > 50,
        "the spot light lights {lit_by_spot} pixels"
    );
    // A tutorial shader without the N.L gate changes some colours, not most.
    let changed = gl_multiple_lights::gate_study(20_000);
    assert!((0.01..0.3).contains(&changed), "{changed}");
}

#[cfg(feature = "naga_oil")]
#[test]
fn naga_oil_import_composes_the_library_into_a_valid_shader() {
    let wgsl = naga_oil_import::compose().unwrap();
    // The imported functions are in it (under naga_oil's mangled names), and it is
    // valid WGSL again.
    assert!(wgsl.contains("fn fs_main"), "{wgsl}");
    assert!(wgsl.matches("phong_point").count() >= 1, "{wgsl}");
    crate::common::tools::valid_wgsl(&wgsl, "the composed shader");
}

#[test]
fn wgsl_include_matches_its_reference_image() {
    let rgba = wgsl_include::render().unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/suite/reference/wgsl_include.png"
    );
    let (w, h, reference_image) = decode_png(&std::fs::read(path).unwrap()).unwrap();
    assert_eq!((w, h), (wgsl_include::SIZE, wgsl_include::SIZE));
    assert_eq!(rgba.len(), reference_image.len());
    let d = steps(&rgba, &reference_image);
    let mean = d.iter().map(|&s| f64::from(s)).sum::<f64>() / d.len() as f64;
    let far_off = d.iter().filter(|&&s| s > 4).count();
    // Thresholds: a mean under half a step, and under 0.5% of pixels more than 4 steps
    // off (rasterisation rules may move an edge pixel). If the change is intended, run
    // `cargo run --example wgsl_include -- tests/reference/wgsl_include.png`.
    assert!(
        mean < 0.5 && far_off * 200 < d.len(),
        "mean {mean} steps, {far_off} pixels more than 4 steps off"
    );
}

#[test]
fn wgsl_include_centre_is_the_reference_colour_of_the_sphere_front() {
    let rgba = wgsl_include::render().unwrap();
    let m = Material {
        ambient: Vec3::new(0.1, 0.15, 0.4),
        diffuse: Vec3::new(0.2, 0.35, 0.9),
        specular: Vec3::splat(0.9),
        shininess: 48.0,
    };
    let lights = Lights {
        ambient_light: Vec3::splat(0.15),
        camera: wgsl_include::CAMERA,
        directional: vec![DirectionalLight {
            direction: Vec3::new(-1.0, -1.0, -1.5),
            color: Vec3::splat(0.9),
            specular: Vec3::ONE,
        }],
        point: vec![PointLight {
            position: Vec3::new(2.0, -1.0, 2.0),
            color: Vec3::new(1.2, 0.5, 0.1),
            specular: Vec3::new(1.0, 0.6, 0.2),
            attenuation: Vec3::new(1.0, 0.2, 0.05),
        }],
        spot: vec![],
    };
    let front = Fragment {
        position: Vec3::Z,
        normal: Vec3::Z,
        material: m,
    };
    let want = reference::shade(&lights, &front);
    let n = wgsl_include::SIZE as usize;
    let centre = &rgba[(n / 2 * n + n / 2) * 4..][..3];
    for c in 0..3 {
        assert!(
            centre[c].abs_diff(to_8bit(want[c])) <= 3,
            "centre {centre:?}, reference {want}"
        );
    }
}

#[test]
fn glsl_include_on_the_gl_backend_matches_the_reference() {
    let rgba = glsl_include::render().unwrap();
    let n = glsl_include::SIZE;
    let m = Material {
        ambient: Vec3::new(0.3, 0.1, 0.1),
        diffuse: Vec3::new(0.8, 0.3, 0.2),
        specular: Vec3::splat(0.9),
        shininess: 32.0,
    };
    let lights = Lights {
        ambient_light: Vec3::splat(0.1),
        camera: Vec3::new(0.0, 0.0, 10.0),
        directional: vec![DirectionalLight {
            direction: Vec3::splat(-1.0),
            color: Vec3::splat(0.8),
            specular: Vec3::ONE,
        }],
        point: vec![PointLight {
            position: Vec3::new(-2.0, 1.0, 2.0),
            color: Vec3::new(0.3, 0.5, 1.0),
            specular: Vec3::splat(0.5),
            attenuation: Vec3::new(1.0, 0.1, 0.02),
        }],
        spot: vec![],
    };
    let mut want = Vec::with_capacity(rgba.len());
    let mut lit = 0;
    for y in 0..n {
        for x in 0..n {
            let px = 2.0 * (x as f32 + 0.5) / n as f32 - 1.0;
            let py = 1.0 - 2.0 * (y as f32 + 0.5) / n as f32;
            let rr = glsl_include::RADIUS * glsl_include::RADIUS - (px * px + py * py);
            let c = if rr < 0.0 {
                Vec3::ZERO
            } else {
                lit += 1;
                let p = Vec3::new(px, py, rr.sqrt());
                reference::shade(
                    &lights,
                    &Fragment {
                        position: p,
                        normal: p,
                        material: m,
                    },
                )
            };
            want.extend([to_8bit(c.x), to_8bit(c.y), to_8bit(c.z), 255]);
        }
    }
    assert!(lit > 10_000, "the sphere covers the image: {lit}");
    assert_eq!(rgba.len(), want.len());
    let d = steps(&rgba, &want);
    let off = d.iter().filter(|&&s| s > 1).count();
    eprintln!(
        "GL vs reference: max {} steps, {off} of {} pixels more than 1 step off",
        d.iter().max().unwrap(),
        d.len()
    );
    // GL is not bit-identical to the reference; the edge of the disc may flip.
    assert!(
        off * 200 < d.len(),
        "{off} of {} pixels more than 1 step off the reference",
        d.len()
    );
}
