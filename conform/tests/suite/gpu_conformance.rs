//! The conformance suite on lavapipe, Mesa's OpenGL and Tint in Chromium: every catalogue
//! case and 100,000 random cases on every backend. A missing driver fails these
//! tests; nothing skips.

use crate::common::tools::{eval_colors, phongkit, phongkit_ok};
use glam::Vec3;
use phongkit::reference;
use phongkit_conform::backend::Backend;
use phongkit_conform::conformance::Options;
use phongkit_conform::conformance::cases::{self, Expect};
use phongkit_conform::conformance::report::Report;
use phongkit_conform::conformance::run;
use phongkit_conform::conformance::shard::Shard;
use phongkit_conform::conformance::verdict::{self, Kind, Output, Rule};
use phongkit_conform::runner::Runner;
fn options(cases: u64, seed: u64) -> Options {
    Options {
        cases,
        seed,
        backends: Backend::ALL.to_vec(),
        verdict: Kind::Intervals,
        rule: Rule::DEFAULT,
        batch_size: Options::DEFAULT_BATCH,
        shard: None,
        reference: Options::REFERENCE,
    }
}

#[test]
fn catalogue_and_100k_random_cases_pass_on_every_backend() {
    let report = run::run(crate::common::gpu(), &options(100_000, 2026), |_| {})
        .expect("lavapipe runs the suite");
    let catalogue = cases::catalogue().len() as u64;
    assert!(report.passed, "{}", report.table());
    assert_eq!(
        report.backends.len(),
        9,
        "reference, cpu-batch, three Vulkan, three OpenGL and the browser backends"
    );
    for (name, s) in &report.backends {
        assert_eq!(s.cases, 100_000 + catalogue, "{name}");
        assert_eq!(s.failures, 0, "{name}");
        // The errors are real rounding, not zero (which would mean the oracle compared
        // with itself). What the interval verdict promises is that every result lies
        // inside its interval (no failures, above); the ratio to the half-width has no
        // bound (an interval need not be centred on the oracle: 1.11 with seed 7).
        assert!(
            s.max_abs_error_vs_oracle > 0.0 && s.max_ratio.is_finite() && s.max_ratio > 0.0,
            "{name}: {s:?}"
        );
    }
    assert!(report.adapter.contains("llvmpipe"), "{}", report.adapter);
}

#[test]
fn batching_does_not_change_the_results() {
    let a = run::run(crate::common::gpu(), &options(5_000, 9), |_| {}).unwrap();
    let b = run::run(
        crate::common::gpu(),
        &Options {
            batch_size: 777,
            ..options(5_000, 9)
        },
        |_| {},
    )
    .unwrap();
    for (name, s) in &a.backends {
        let t = &b.backends[name];
        assert_eq!(
            s.max_abs_error_vs_oracle, t.max_abs_error_vs_oracle,
            "{name}"
        );
        assert_eq!(s.max_ratio, t.max_ratio, "{name}");
    }
}

/// Both verdicts reject a GPU result moved just beyond its bound: the suite can fail.
#[test]
fn a_gpu_result_moved_beyond_its_bound_fails() {
    let cat = cases::catalogue();
    let all: Vec<_> = cat.iter().map(|c| c.case.clone()).collect();
    let mut runner = Runner::new(crate::common::gpu(), &Backend::ALL).unwrap();
    for phongkit_conform::runner::BackendResults {
        backend, results, ..
    } in runner.run(&crate::common::batch(&all)).unwrap()
    {
        for (c, r) in cat.iter().zip(&results) {
            let oracle = reference::f64::shade_unclamped(&c.case.lights, &c.case.fragment);
            let got = Output {
                unclamped: Vec3::from_slice(&r.unclamped[..3]),
                clamped: Vec3::from_slice(&r.clamped[..3]),
            };
            let tol = Rule::DEFAULT.tolerance(c.case.fragment.material.shininess);
            let v = verdict::judge(got, oracle, c.expect, tol);
            assert!(v.passed(), "{} on {}: {v:?}", c.name, backend.name());
            // Move the first channel strictly inside (0, 1) by 1.5x the allowed error.
            if let Some(ch) = (0..3).find(|&ch| oracle[ch] > 0.01 && oracle[ch] < 0.9) {
                let mut bad = got;
                let delta = (1.5 * tol.allowed(oracle[ch])) as f32;
                bad.unclamped[ch] += delta;
                bad.clamped[ch] += delta;
                assert!(
                    !verdict::judge(bad, oracle, Expect::Oracle, tol).passed(),
                    "{}",
                    c.name
                );
            }
        }
    }
}

#[test]
fn eval_on_each_gpu_backend_matches_the_reference() {
    let scene = concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/.."),
        "/docs/scenes/lecture.json"
    );
    let colors = |backend| {
        eval_colors(&phongkit_ok(&[
            "eval",
            "--scene",
            scene,
            "--backend",
            backend,
        ]))
    };
    let want = colors("oracle");
    for backend in ["wgsl", "spirv", "glsl", "gl"] {
        let got = colors(backend);
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            for ch in 0..3 {
                assert!(
                    (g[ch] - w[ch]).abs() <= Rule::DEFAULT.tolerance(20.0).allowed(w[ch]),
                    "{backend}: {g:?} vs {w:?}"
                );
            }
        }
    }
}

#[test]
fn conform_cli_reports_json_and_reproduces_cases() {
    let dir = crate::common::tools::scratch("conform");
    let report = dir.join("report.json");
    let out = phongkit(&[
        "conform",
        "--cases",
        "3000",
        "--seed",
        "5",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("PASSED") && table.contains("glsl") && table.contains("cases/s"),
        "{table}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["cases"], 3000);
    assert_eq!(json["seed"], 5);
    assert_eq!(json["passed"], true);
    for b in [
        "wgsl",
        "spirv",
        "glsl",
        "gl",
        "gl-330",
        "gl-300es",
        "reference",
        "cpu-batch",
    ] {
        for key in [
            "max_abs_error_vs_oracle",
            "max_abs_error_vs_reference",
            "failures",
            "cases_per_second",
        ] {
            assert!(json["backends"][b][key].is_number(), "{b}.{key} in {json}");
        }
    }
    let one = phongkit(&["conform", "--seed", "5", "--case", "17"]);
    let text = String::from_utf8(one.stdout).unwrap();
    assert!(
        text.starts_with("case 17 (seed 5)") && text.contains("glsl") && text.contains("N.L"),
        "{text}"
    );
    let named = phongkit(&[
        "conform",
        "--case",
        "reflection-beyond-90-degrees",
        "--backends",
        "wgsl",
    ]);
    assert!(String::from_utf8(named.stdout).unwrap().contains("R.V -"));
}

#[test]
fn conform_cli_rejects_bad_arguments_with_exit_2() {
    for args in [
        vec!["conform", "--cases", "0"],
        vec!["conform", "--cases", "99999999999999999999999"],
        vec!["conform", "--backends", "wgsl,metal"],
        vec!["conform", "--case", "no-such-case"],
        vec![
            "conform",
            "--report",
            "/nonexistent-dir/r.json",
            "--cases",
            "10",
        ],
    ] {
        let out = phongkit(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

/// The 2000 random cases the mutation tests judge.
fn mutation_cases() -> Vec<cases::Case> {
    (0..2000).map(|i| cases::random_case(31, i)).collect()
}

/// How many of `results` (for `cases`, in order) fail the interval verdict.
fn interval_failure_count(cases: &[cases::Case], results: &[phongkit::layout::GpuResult]) -> usize {
    use phongkit::reference::interval;
    let tol = Rule::DEFAULT.tolerance(1.0);
    cases
        .iter()
        .zip(results)
        .filter(|(c, r)| {
            let got = Output {
                unclamped: Vec3::from_slice(&r.unclamped[..3]),
                clamped: Vec3::from_slice(&r.clamped[..3]),
            };
            let bounds = interval::shade_unclamped(&c.lights, &c.fragment).to_array();
            let oracle = reference::f64::shade_unclamped(&c.lights, &c.fragment);
            !verdict::judge_intervals(got, bounds, oracle, Expect::Oracle, tol).passed()
        })
        .count()
}

/// Judges `library` (a copy of wgsl/phong.wgsl) on the mutation cases with the interval
/// verdict; returns the number of failures per backend.
fn interval_failures(library: &str) -> Vec<(Backend, usize)> {
    let cases = mutation_cases();
    let mut runner = Runner::with_library(
        crate::common::gpu(),
        &[Backend::Wgsl, Backend::Spirv, Backend::Browser],
        library,
    )
    .unwrap();
    runner
        .run(&crate::common::batch(&cases))
        .unwrap()
        .into_iter()
        .map(|r| (r.backend, interval_failure_count(&cases, &r.results)))
        .collect()
}

#[test]
fn a_kernel_with_a_missing_normalize_fails_the_interval_verdict() {
    // Control: the library itself, through the same path, passes every case.
    for (b, failures) in interval_failures(phongkit::WGSL) {
        assert_eq!(failures, 0, "{}", b.name());
    }
    // The mutant: point lights use the raw, non-unit normal.
    let line = "    let n = phong_safe_normalize(normal);\n    let v = phong_safe_normalize(view_dir);\n    let to_light = light.position - position;";
    assert_eq!(
        phongkit::WGSL.matches(line).count(),
        2,
        "phong_point and phong_spot"
    );
    let mutant = phongkit::WGSL.replacen(
        line,
        &line.replace("phong_safe_normalize(normal)", "normal"),
        1,
    );
    for (b, failures) in interval_failures(&mutant) {
        // Random normals have lengths in [0.1, 10]; most lit point-light cases change.
        assert!(
            failures > 500,
            "{}: only {failures} of 2000 cases caught",
            b.name()
        );
    }
}

/// Failures on the mutation cases of raw-GL results from `run`.
fn gl_interval_failures(
    run: impl Fn(&phongkit::layout::Batch) -> Vec<phongkit::layout::GpuResult>,
) -> usize {
    let cases = mutation_cases();
    interval_failure_count(&cases, &run(&crate::common::batch(&cases)))
}

/// `include` with phong_point's normal no longer normalised (naga's names for it).
fn without_normalize(include: &str) -> String {
    let line = "    vec3 _e5 = phong_safe_normalize(normal_1);\n";
    assert_eq!(include.matches(line).count(), 1, "phong_point's normal");
    include.replace(line, "    vec3 _e5 = normal_1;\n")
}

#[test]
fn an_include_with_a_missing_normalize_fails_on_mesas_own_compiler() {
    use phongkit_conform::gl::compute::ComputeRunner;
    use phongkit_conform::gl::fragment::{FragmentRunner, Version};
    let compute = |include: &str| {
        let runner = ComputeRunner::with_include(include).unwrap();
        gl_interval_failures(|b| runner.run(b).unwrap())
    };
    let include = phongkit_conform::gl::include_text("450").unwrap();
    assert_eq!(compute(include), 0, "the committed 450 include");
    let failures = compute(&without_normalize(include));
    assert!(failures > 500, "450: only {failures} of 2000 cases caught");
    for (version, name) in [(Version::Core330, "330"), (Version::Es300, "300es")] {
        let fragment = |include: &str| {
            let runner = FragmentRunner::with_include(version, include).unwrap();
            gl_interval_failures(|b| runner.run(b).unwrap())
        };
        let include = phongkit_conform::gl::include_text(name).unwrap();
        assert_eq!(fragment(include), 0, "the committed {name} include");
        let failures = fragment(&without_normalize(include));
        assert!(
            failures > 500,
            "{name}: only {failures} of 2000 cases caught"
        );
    }
}

/// Without a usable libEGL the gl backend fails, naming the packages, never skips.
#[test]
fn the_gl_backend_without_egl_fails_naming_the_packages() {
    let dir = crate::common::tools::scratch("no-egl");
    for name in ["libEGL.so.1", "libEGL.so"] {
        std::fs::write(dir.join(name), "not a library").unwrap();
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "10", "--backends", "gl"])
        .env("LD_LIBRARY_PATH", &*dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("libEGL.so.1") && stderr.contains("libegl-mesa0 libgl1-mesa-dri"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

/// The fields of a report that a merge must reproduce exactly (not the timings).
fn outcome(r: &Report) -> String {
    let backends: Vec<String> = r
        .backends
        .iter()
        .map(|(name, s)| {
            format!(
                "{name}: {} {} {} {} {} {} {:?}",
                s.cases,
                s.failures,
                s.max_abs_error_vs_oracle,
                s.max_abs_error_vs_reference,
                s.max_ratio,
                s.unbounded_cases,
                s.worst
            )
        })
        .collect();
    format!(
        "{} {} {} {:?} {:?} {:?}\n{}",
        r.cases,
        r.seed,
        r.passed,
        r.shard,
        r.verdict,
        r.tolerance,
        backends.join("\n")
    )
}

#[test]
fn merged_shard_reports_equal_the_unsharded_run() {
    let whole = run::run(crate::common::gpu(), &options(3_000, 77), |_| {}).unwrap();
    for count in [2u64, 3, 7] {
        // Through JSON, as `phongkit conform merge` reads them.
        let shards: Vec<Report> = (1..=count)
            .rev()
            .map(|index| {
                let r = run::run(
                    crate::common::gpu(),
                    &Options {
                        shard: Some(Shard { index, count }),
                        ..options(3_000, 77)
                    },
                    |_| {},
                )
                .unwrap();
                serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap()
            })
            .collect();
        let per_shard: u64 = shards.iter().map(|r| r.backends["wgsl"].cases).sum();
        assert_eq!(per_shard, whole.backends["wgsl"].cases, "{count} shards");
        let merged = Report::merge(&shards).unwrap();
        assert_eq!(outcome(&merged), outcome(&whole), "{count} shards");
        // A missing or repeated shard is refused.
        assert!(Report::merge(&shards[1..]).is_err());
        let mut twice = shards.clone();
        twice[0] = shards[1].clone();
        assert!(Report::merge(&twice).is_err());
    }
}

/// An application's device: lavapipe when asked for, any adapter otherwise.
#[test]
fn applications_choose_their_adapter() {
    use phongkit_conform::gpu::{Adapter, Gpu};
    let lavapipe = Gpu::open(Adapter::Lavapipe).unwrap();
    assert!(
        lavapipe.describe().contains("llvmpipe"),
        "{}",
        lavapipe.describe()
    );
    assert_eq!(lavapipe.info.device_type, wgpu::DeviceType::Cpu);
    let any = Gpu::open(Adapter::Any).unwrap();
    assert!(!any.describe().is_empty());
}

#[test]
fn explain_names_the_rows_that_fail_so_conform_case_can_exit_1() {
    use phongkit_conform::conformance;
    let (id, case, expect) = conformance::find(1, "point-attenuated").unwrap();
    let explain = |expect| {
        conformance::explain(
            crate::common::gpu(),
            1,
            id,
            &case,
            expect,
            &[Backend::Wgsl],
            Kind::Intervals,
            Rule::DEFAULT,
        )
        .unwrap()
    };
    let passing = explain(expect);
    assert!(passing.failing.is_empty(), "{}", passing.text);
    // The same case held to a value it does not have: every row fails, by name.
    let wrong = explain(Expect::Exact(Vec3::splat(0.5)));
    assert_eq!(
        wrong.failing,
        ["reference", "cpu-batch", "wgsl"],
        "{}",
        wrong.text
    );
    // And the command: a passing case exits 0.
    phongkit_ok(&["conform", "--case", "point-attenuated"]);
}
