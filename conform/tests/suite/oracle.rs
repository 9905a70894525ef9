//! The oracle is independent of the reference: a bug planted in the reference's body
//! (the one `phong_evaluator!` body of phongkit's f32 reference and its f64 twin) fails
//! only the `reference` row, under both verdicts, and the correct rows are not blamed.

use glam::{Vec3, vec3};
use phongkit::scene::{Fragment, Lights};
use phongkit_conform::backend::Backend;
use phongkit_conform::conformance::verdict::{Kind, Rule};
use phongkit_conform::conformance::{Options, run};

/// The measured bug of the issue: attenuation with d for d^2. 1 / (c + l d + q d) is the
/// body's own formula on the coefficients (c, l + q, 0), so this is the shared body with
/// the bug, term for term.
fn planted(lights: &Lights, fragment: &Fragment) -> Vec3 {
    let mut lights = lights.clone();
    let bug = |a: Vec3| vec3(a.x, a.y + a.z, 0.0);
    for p in &mut lights.point {
        p.attenuation = bug(p.attenuation);
    }
    for s in &mut lights.spot {
        s.attenuation = bug(s.attenuation);
    }
    phongkit::reference::f32::shade_unclamped(&lights, fragment)
}

#[test]
fn a_bug_in_the_references_body_blames_only_the_reference_under_both_verdicts() {
    for verdict in [Kind::Intervals, Kind::Tolerance] {
        let options = Options {
            cases: 20_000,
            seed: 5,
            backends: vec![Backend::Wgsl, Backend::Spirv, Backend::Glsl],
            verdict,
            rule: Rule::DEFAULT,
            batch_size: Options::DEFAULT_BATCH,
            shard: None,
            reference: planted,
        };
        let report = run::run(crate::common::gpu(), &options, |_| {}).unwrap();
        let table = report.table();
        let reference = &report.backends["reference"];
        assert!(
            reference.failures > 2_000,
            "{}: {} failures\n{table}",
            verdict.name(),
            reference.failures
        );
        for row in ["cpu-batch", "wgsl", "spirv", "glsl"] {
            let s = &report.backends[row];
            assert_eq!(s.failures, 0, "{}: {row}\n{table}", verdict.name());
            assert!(
                s.worst.iter().all(|w| w.failure.is_none()),
                "{row}\n{table}"
            );
        }
        assert!(table.contains("rows sharing its code: none"), "{table}");
        assert!(report.shares_code_with_oracle.is_empty());
    }
}
