//! The lecture's worked examples (docs/model.md), its erratum and the grazing
//! case: the f32 reference within 1e-6 of the lecture's f64 values; the oracle within
//! 5e-8 (the lecture prints 8 decimals, and the inputs are rounded to f32 first).

use glam::{DVec3, Vec3, dvec3, vec3};
use phongkit::reference;
use phongkit::scene::{Fragment, Lights, Material, PointLight};

const LIGHT: PointLight = PointLight {
    position: vec3(4.0, 5.0, 0.0),
    color: vec3(0.8, 0.8, 0.5),
    specular: vec3(0.8, 0.8, 0.5),
    attenuation: vec3(1.0, 0.0, 0.0),
};

fn lights() -> Lights {
    Lights {
        ambient_light: Vec3::splat(0.1),
        camera: vec3(-4.0, 3.0, 0.0),
        point: vec![LIGHT],
        ..Lights::default()
    }
}

fn fragment(normal: Vec3, specular: f32, shininess: f32) -> Fragment {
    Fragment {
        position: vec3(1.0, 2.0, 0.0),
        normal,
        material: Material {
            specular: Vec3::splat(specular),
            shininess,
            ..Material::diffuse(vec3(0.1, 0.8, 0.3))
        },
    }
}

fn assert_close(what: &str, got: DVec3, want: DVec3, tol: f64) {
    let err = (got - want).abs().max_element();
    assert!(
        err <= tol,
        "{what}: got {got}, want {want}, error {err:e} > {tol:e}"
    );
}

fn check_both(what: &str, f32_value: Vec3, f64_value: DVec3, want: DVec3) {
    assert_close(&format!("{what} (f32)"), f32_value.as_dvec3(), want, 1e-6);
    assert_close(&format!("{what} (f64)"), f64_value, want, 5e-8);
}

#[test]
fn example_1_ambient_and_diffuse() {
    let f = fragment(vec3(0.0, 1.0, 0.0), 0.0, 32.0);
    let want = dvec3(0.06656854, 0.53254834, 0.13606602);
    check_both(
        "I_a + I_d",
        reference::f32::shade(&lights(), &f),
        reference::f64::shade(&lights(), &f),
        want,
    );
    let l = reference::f64::safe_normalize(dvec3(3.0, 3.0, 0.0));
    let i_d = reference::f64::diffuse(
        dvec3(0.0, 1.0, 0.0),
        l,
        dvec3(0.1, 0.8, 0.3),
        LIGHT.color.as_dvec3(),
    );
    assert_close("I_d", i_d, dvec3(0.05656854, 0.45254834, 0.10606602), 1e-6);
    let i_a = reference::f64::ambient(dvec3(0.1, 0.1, 0.1), &f.material);
    assert_close("I_a", i_a, dvec3(0.01, 0.08, 0.03), 1e-8);
}

#[test]
fn example_2_specular() {
    let n = dvec3(0.0, 1.0, 0.0);
    let l = dvec3(1.0, 1.0, 0.0) / 2f64.sqrt();
    let v = reference::f64::safe_normalize(dvec3(-5.0, 1.0, 0.0));
    assert_close("V", v, dvec3(-0.98058068, 0.19611614, 0.0), 1e-8);
    let r = 2.0 * n.dot(l) * n - l;
    assert_close(
        "R.V",
        DVec3::splat(r.dot(v)),
        DVec3::splat(0.83205029),
        1e-8,
    );
    let i_s = dvec3(0.02023399, 0.02023399, 0.01264624);
    let spec64 = reference::f64::specular(n, l, v, DVec3::ONE, 20.0, LIGHT.specular.as_dvec3());
    let spec32 = reference::f32::specular(
        n.as_vec3(),
        l.as_vec3(),
        v.as_vec3(),
        Vec3::ONE,
        20.0,
        LIGHT.specular,
    );
    check_both("I_s", spec32, spec64, i_s);

    let f = fragment(vec3(0.0, 1.0, 0.0), 1.0, 20.0);
    let want = dvec3(0.06656854, 0.53254834, 0.13606602) + i_s;
    check_both(
        "I_a + I_d + I_s",
        reference::f32::shade(&lights(), &f),
        reference::f64::shade(&lights(), &f),
        want,
    );
}

#[test]
fn erratum_unnormalised_view_overflows_and_clamps() {
    // The slide's V = (-5/sqrt2, 1/sqrt2, 0) is not unit: R.V = 3, 3^20 = 3486784401.
    let n = vec3(0.0, 1.0, 0.0);
    let l = vec3(1.0, 1.0, 0.0) / 2f32.sqrt();
    let v = vec3(-5.0, 1.0, 0.0) / 2f32.sqrt();
    let r = 2.0 * n.dot(l) * n - l;
    assert!((r.dot(v) - 3.0).abs() < 1e-6, "R.V = {}", r.dot(v));
    let spec = reference::f32::specular(n, l, v, Vec3::ONE, 20.0, LIGHT.specular);
    let want = 3f64.powi(20) * 0.8;
    assert!(
        ((spec.x as f64) - want).abs() / want < 1e-5,
        "I_s = {spec}, want about {want:e}"
    );
    let total = reference::f32::ambient(Vec3::splat(0.1), &fragment(n, 1.0, 20.0).material)
        + reference::f32::diffuse(n, l, vec3(0.1, 0.8, 0.3), LIGHT.color)
        + spec;
    assert_eq!(
        reference::f32::saturate(total),
        Vec3::ONE,
        "clamps to exactly 1"
    );
    let spec64 = reference::f64::specular(
        n.as_dvec3(),
        l.as_dvec3(),
        v.as_dvec3(),
        DVec3::ONE,
        20.0,
        LIGHT.specular.as_dvec3(),
    );
    assert_eq!(reference::f64::saturate(spec64), DVec3::ONE);
}

#[test]
fn grazing_light_gives_ambient_only() {
    // The set-up's normal (0,0,1): N.L = 0, so diffuse and specular are both 0.
    let f = fragment(vec3(0.0, 0.0, 1.0), 1.0, 20.0);
    let light32 = reference::f32::point(
        &LIGHT,
        &f.material,
        f.position,
        f.normal,
        lights().camera - f.position,
    );
    assert_eq!(light32, Vec3::ZERO);
    let light64 = reference::f64::point(
        &LIGHT,
        &f.material,
        f.position.as_dvec3(),
        f.normal.as_dvec3(),
        (lights().camera - f.position).as_dvec3(),
    );
    assert_eq!(light64, DVec3::ZERO);
    check_both(
        "ambient only",
        reference::f32::shade(&lights(), &f),
        reference::f64::shade(&lights(), &f),
        dvec3(0.01, 0.08, 0.03),
    );
}

#[test]
fn lecture_scene_file_matches_the_worked_examples() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/scenes/lecture.json"
    ))
    .unwrap();
    let scene = phongkit::scene::file::parse(&text, phongkit::scene::file::Format::Json).unwrap();
    let want = [
        dvec3(0.06656854, 0.53254834, 0.13606602),
        dvec3(0.08680253, 0.55278233, 0.14871226),
        dvec3(0.01, 0.08, 0.03),
    ];
    assert_eq!(scene.fragments.len(), want.len());
    for (i, (f, want)) in scene.fragments.iter().zip(want).enumerate() {
        check_both(
            &format!("fragment {i}"),
            reference::f32::shade(&scene.lights, f),
            reference::f64::shade(&scene.lights, f),
            want,
        );
    }
}
