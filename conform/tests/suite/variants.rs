//! Library variants: composed from the one library, exported to every target, equal to
//! their Rust mirrors on lavapipe, and (stress) `stable` accurate at every scale.

use crate::common::tools::{phongkit, phongkit_ok, run_ok, scratch, spirv_val};
use glam::Vec3;
use phongkit::export::{self, Exported, GlslVersion, Target};
use phongkit::reference::variants::pow_int;
use phongkit::variant::Variant;
use phongkit_conform::backend::Backend;
use phongkit_conform::bench::stress;
use phongkit_conform::conformance::cases::random_case;
use phongkit_conform::conformance::verdict::Rule;
use phongkit_conform::runner::Runner;
#[test]
fn every_variant_replaces_library_functions_and_keeps_every_public_name() {
    // The functions naga finds in a module, by name.
    let names = |wgsl: &str| -> Vec<String> {
        let module = naga::front::wgsl::parse_str(wgsl).unwrap();
        module
            .functions
            .iter()
            .filter_map(|(_, f)| f.name.clone())
            .collect()
    };
    let base = names(phongkit::WGSL);
    for v in Variant::ALL {
        let text = v.wgsl();
        for name in names(&text) {
            let helper =
                name.starts_with(&format!("phong_{}_", v.name().split('-').next().unwrap()));
            assert!(
                base.contains(&name) || helper,
                "{}: {name} neither replaces a library function nor is a phong_{}_ helper",
                v.name(),
                v.name()
            );
        }
        // Each public function is defined exactly once.
        for name in &base {
            assert_eq!(
                text.matches(&format!("\nfn {name}(")).count()
                    + usize::from(text.starts_with(&format!("fn {name}("))),
                1,
                "{}: {name}",
                v.name()
            );
        }
        phongkit::export::check_names("variant", &text).unwrap();
    }
}

#[test]
fn every_variant_exports_to_every_target() {
    let dir = scratch("variants");
    for v in Variant::ALL {
        for target in Target::ALL {
            if v == Variant::F16 && matches!(target, Target::Glsl(_)) {
                // naga's GLSL backend has no f16: a typed refusal, not a backend failure.
                let e = export::export(v, target).unwrap_err();
                assert!(
                    matches!(e, export::ExportError::Unsupported(_)),
                    "{}: {e:?}",
                    target.name()
                );
                continue;
            }
            match export::export(v, target).unwrap_or_else(|e| panic!("{} {e}", v.name())) {
                Exported::Text(text) => {
                    export::check_names(target.name(), &text).unwrap();
                    if let Target::Glsl(g) = target {
                        assert!(text.contains("Do not edit"));
                        if v != Variant::Precise {
                            assert!(text.contains(v.file().unwrap()), "{}", &text[..200]);
                        }
                        // Compile the include inside a small host shader.
                        if matches!(g, GlslVersion::Core450 | GlslVersion::Es310) {
                            let path = dir.join(format!("{}-{}.comp", v.name(), g.target_name()));
                            let precision = if g == GlslVersion::Es310 {
                                "precision highp float;\n"
                            } else {
                                ""
                            };
                            std::fs::write(
                                &path,
                                format!(
                                    "{}\n{precision}{text}\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer Out {{ vec4 o; }};\nvoid main() {{\n    PhongMaterial m = PhongMaterial(vec3(0.1), vec3(0.5), vec3(0.5), 32.0);\n    PhongDirectionalLight l = PhongDirectionalLight(vec3(0.0, -1.0, 0.0), vec3(1.0), vec3(1.0));\n    o = vec4(phong_saturate(phong_directional(l, m, vec3(0.0, 1.0, 0.0), vec3(0.0, 1.0, 1.0))), 1.0);\n}}\n",
                                    g.version_line()
                                ),
                            )
                            .unwrap();
                            let p = path.to_str().unwrap();
                            run_ok("glslangValidator", &[p], p);
                        }
                    }
                }
                Exported::Spirv(words) => {
                    let path = dir.join(format!("{}.spv", v.name()));
                    std::fs::write(&path, export::spirv_bytes(&words)).unwrap();
                    spirv_val(&path);
                }
            }
        }
    }
}

/// How far lavapipe's f16 may be from the f16 mirror, which rounds every operation: the
/// GPU may contract, reorder or evaluate `pow` differently, each a few f16 steps (2^-11
/// relative), and pow multiplies the relative error of R.V by the exponent.
fn f16_tolerance(exponent: f32) -> phongkit_conform::conformance::verdict::Tolerance {
    phongkit_conform::conformance::verdict::Tolerance {
        atol: 2e-3,
        rtol: 4.0 * (1.0 + f64::from(exponent)) / 2048.0,
    }
}

#[test]
fn every_variant_on_lavapipe_equals_its_rust_mirror() {
    let cases: Vec<_> = (0..20_000).map(|i| random_case(21, i)).collect();
    let batch = crate::common::batch(&cases);
    for v in Variant::ALL {
        let mut runner =
            Runner::with_library(crate::common::gpu(), &[Backend::Wgsl], &v.wgsl()).unwrap();
        let results = runner.run(&batch).unwrap().remove(0).results;
        let mut worst = 0.0f64;
        for (c, r) in cases.iter().zip(&results) {
            let mirror = v.shade_unclamped(&c.lights, &c.fragment).to_array();
            let exponent = match v {
                Variant::BlinnPhong => 4.0 * c.fragment.material.shininess,
                _ => c.fragment.material.shininess,
            };
            let tol = if v == Variant::F16 {
                f16_tolerance(exponent)
            } else {
                Rule::DEFAULT.tolerance(exponent)
            };
            for (&got, &want) in r.unclamped.iter().zip(&mirror) {
                let (got, want) = (f64::from(got), f64::from(want));
                let err = (got - want).abs();
                assert!(
                    err <= tol.allowed(want),
                    "{}: GPU {got} against mirror {want} ({c:?})",
                    v.name()
                );
                worst = worst.max(err / tol.allowed(want));
            }
        }
        eprintln!("{}: worst error / tolerance {worst:.3}", v.name());
        assert!(
            worst > 0.0 || v == Variant::PowInt,
            "{}: suspiciously exact",
            v.name()
        );
    }
}

#[test]
fn variants_differ_where_they_should() {
    // A shiny case with the light 100 degrees from the viewer's reflection: Phong cuts
    // the highlight off at R.V = 0, Blinn-Phong does not.
    let c = random_case(3, 0);
    let mut c = c;
    c.lights.point.clear();
    c.lights.spot.clear();
    c.lights.directional.truncate(1);
    c.fragment.normal = Vec3::Y;
    c.fragment.position = Vec3::ZERO;
    c.fragment.material.specular = Vec3::ONE;
    c.fragment.material.diffuse = Vec3::ZERO;
    c.fragment.material.ambient = Vec3::ZERO;
    c.fragment.material.shininess = 1.0;
    c.lights.ambient_light = Vec3::ZERO;
    if c.lights.directional.is_empty() {
        c.lights
            .directional
            .push(phongkit::scene::DirectionalLight {
                direction: Vec3::ZERO,
                color: Vec3::ONE,
                specular: Vec3::ONE,
            });
    }
    let a = 10f32.to_radians();
    // L 10 degrees above the horizon on +x; V 10 degrees above the horizon on +x too:
    // R points to -x (up 10 degrees), so R.V < 0.
    c.lights.directional[0].direction = -Vec3::new(a.cos(), a.sin(), 0.0);
    c.lights.directional[0].specular = Vec3::ONE;
    c.lights.camera = Vec3::new(a.cos(), a.sin(), 0.0) * 5.0;
    let phong = Variant::Precise.shade_unclamped(&c.lights, &c.fragment);
    let blinn = Variant::BlinnPhong.shade_unclamped(&c.lights, &c.fragment);
    assert_eq!(phong, Vec3::ZERO, "Phong: R.V <= 0 gives no highlight");
    assert!(blinn.x > 0.0, "Blinn-Phong fades instead: {blinn}");
    // Integer exponents by squaring agree with powf to a few ULP.
    for n in [1u32, 2, 3, 8, 32, 100, 255, 1000] {
        for x in [0.1f32, 0.5, 0.9, 0.999, 1.0] {
            let (s, p) = (pow_int::f32::pow_int_squaring(x, n), x.powf(n as f32));
            assert!(
                (s - p).abs() <= 1e-6 * p.max(1e-30) * n as f32 + f32::MIN_POSITIVE,
                "{x}^{n}: {s} against {p}"
            );
        }
    }
    // Schlick's approximation: exact at 0 and 1.
    assert_eq!(pow_int::f32::pow(1.0, 32.5), 1.0);
    assert_eq!(pow_int::f32::pow(0.0, 32.5), 0.0);
}

#[test]
fn stress_stable_holds_every_scale_and_precise_breaks_where_stated() {
    let rows = stress::run(100, Some(crate::common::gpu())).unwrap();
    assert_eq!(
        stress::safe_scale_range(&rows, Variant::Stable, 1e-5),
        Some((-30, 30))
    );
    let (lo, hi) = stress::safe_scale_range(&rows, Variant::Precise, 1e-5).unwrap();
    assert!(
        (-19..=-15).contains(&lo) && (15..=19).contains(&hi),
        "precise holds for k in [{lo}, {hi}]"
    );
    for r in &rows {
        for (v, cpu, gpu) in &r.cells {
            if *v == Variant::Stable {
                assert_eq!(
                    (cpu.non_finite, gpu.non_finite),
                    (0, 0),
                    "{} {}",
                    r.sweep,
                    r.label
                );
            }
        }
    }
    // A light 1e-30 away: only the stable variant still sees its direction.
    let far = rows
        .iter()
        .find(|r| r.sweep == "light distance" && r.label == "1e-30")
        .unwrap();
    let cell = |v: Variant| far.cells.iter().find(|c| c.0 == v).unwrap().1;
    assert!(cell(Variant::Stable).max_relative < 1e-5);
    assert!(cell(Variant::Precise).max_relative > 0.1);
}

#[test]
fn variant_cli() {
    let out = phongkit(&["export", "--variant", "nope", "--target", "wgsl"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("unknown variant") && err.contains("blinn-phong"),
        "{err}"
    );
    let text = phongkit_ok(&["export", "--variant", "stable", "--target", "glsl-450"]);
    assert!(text.starts_with(
        "// Generated from wgsl/phong.wgsl with wgsl/variants/stable.wgsl by `phongkit export --variant stable --target glsl-450`"
    ), "{}", &text[..200]);
    let dir = scratch("variant-cli");
    let (report, plot, stress_report) = (
        dir.join("variants.md"),
        dir.join("variants.svg"),
        dir.join("stress.md"),
    );
    // The plot is written as every output is (`atomic::write`): through a symbolic link
    // into the link's target, the link left as it is, no temporary left beside it.
    let plot_target = dir.join("plot-target.svg");
    std::os::unix::fs::symlink(&plot_target, &plot).unwrap();
    let out = phongkit(&[
        "bench",
        "variants",
        "--fragments",
        "4096",
        "--cpu-fragments",
        "512",
        "--repetitions",
        "2",
        "--cases",
        "2000",
        "--report",
        report.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = std::fs::read_to_string(&report).unwrap();
    for v in Variant::ALL {
        assert!(table.contains(&format!("| {}", v.name())), "{table}");
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Pareto front"));
    assert!(plot.symlink_metadata().unwrap().is_symlink());
    assert_eq!(std::fs::read_to_string(&plot_target).unwrap(), svg);
    let mut names: Vec<String> = std::fs::read_dir(&*dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["plot-target.svg", "variants.md", "variants.svg"]);
    phongkit_ok(&[
        "stress",
        "--cases",
        "10",
        "--report",
        stress_report.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&stress_report).unwrap();
    assert!(
        text.contains(
            "- stable: relative error under 1e-5 with no NaN/inf for scale 10^k, k from -30 to 30"
        ),
        "{text}"
    );
    let out = phongkit(&["stress", "--cases", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn f16_saturates_overflowing_terms_and_stays_near_the_oracle() {
    use phongkit::scene::{Fragment, Lights, Material, SpotLight};
    use phongkit_conform::conformance::cases::Case;
    // Colours of 1e6 overflow f16 (max 65504); a spot light's cone factor of 0 must
    // still give 0, not 0 * inf = NaN, and inside the cone the term saturates.
    let huge = Vec3::splat(1e6);
    let spot = |aim: Vec3| SpotLight {
        position: Vec3::new(0.0, 5.0, 0.0),
        direction: aim,
        color: huge,
        specular: huge,
        attenuation: Vec3::X,
        cos_inner: 0.99,
        cos_outer: 0.98,
    };
    let case = |aim| Case {
        lights: Lights {
            camera: Vec3::new(0.0, 5.0, 1.0),
            spot: vec![spot(aim)],
            ..Lights::default()
        },
        fragment: Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Y,
            material: Material {
                ambient: Vec3::ZERO,
                diffuse: huge,
                specular: huge,
                shininess: 8.0,
            },
        },
    };
    let cases = [case(-Vec3::Y), case(Vec3::X)];
    let mut runner =
        Runner::with_library(crate::common::gpu(), &[Backend::Wgsl], &Variant::F16.wgsl()).unwrap();
    let gpu = runner
        .run(&crate::common::batch(&cases))
        .unwrap()
        .remove(0)
        .results;
    for (c, r) in cases.iter().zip(&gpu) {
        let mirror = Variant::F16.shade_unclamped(&c.lights, &c.fragment);
        assert!(mirror.is_finite(), "mirror {mirror}");
        assert!(r.unclamped[..3].iter().all(|x| x.is_finite()), "{r:?}");
    }
    assert!(
        gpu[0].unclamped[0] >= 65504.0,
        "inside the cone: {:?}",
        gpu[0]
    );
    assert_eq!(&gpu[1].unclamped[..3], &[0.0; 3], "outside the cone");
    // On ordinary cases f16 is within a few f16 steps of the f64 oracle.
    let mut worst = 0.0f64;
    for i in 0..2000 {
        let c = random_case(5, i);
        let got = Variant::F16
            .shade_unclamped(&c.lights, &c.fragment)
            .as_dvec3();
        let want = phongkit::reference::f64::shade_unclamped(&c.lights, &c.fragment);
        let allowed = f16_tolerance(c.fragment.material.shininess);
        for ch in 0..3 {
            worst = worst.max((got[ch] - want[ch]).abs() / allowed.allowed(want[ch]));
        }
    }
    assert!(
        worst < 1.0 && worst > 0.01,
        "f16 against the oracle: {worst}"
    );
}
