//! The `browser` backend: Tint (Dawn) in headless Chromium on SwiftShader. Its results
//! pass the interval verdict, a mutated library fails it, Tint compiles every shipped WGSL
//! artifact, and a Chromium that is missing, exits or hangs is one error with nothing left
//! behind (no process, no profile directory).

use phongkit::layout::Batch;
use phongkit::reference::interval;
use std::collections::BTreeMap;

use phongkit_conform::browser::{Browser, Module, Pipeline};
use phongkit_conform::conformance::cases::{Case, random_case};

fn browser() -> Browser {
    Browser::start().unwrap_or_else(|e| {
        panic!("{e}: run `bash scripts/setup-system.sh` (it installs chromium)")
    })
}

#[test]
fn browser_results_lie_in_the_intervals() {
    let mut b = browser();
    let kernel = b.kernel(phongkit::WGSL).unwrap();
    assert!(
        kernel.messages.iter().all(|m| m.kind != "error"),
        "{:?}",
        kernel.messages
    );
    let cases: Vec<Case> = (0..4096).map(|i| random_case(11, i)).collect();
    let results = b
        .run(&kernel, &Batch::from_cases(cases.iter().map(Case::inputs)))
        .unwrap();
    for (case, r) in cases.iter().zip(&results) {
        let bounds = interval::shade_unclamped(&case.lights, &case.fragment).to_array();
        for (b, &u) in bounds.iter().zip(&r.unclamped) {
            assert!(b.contains(f64::from(u)), "{case:?} {r:?}");
        }
    }
    eprintln!("{}", b.describe());
}

/// Every shipped WGSL artifact, with the pipelines Tint's back end is run on.
fn artifacts() -> Vec<Module> {
    use phongkit::export::{Exported, Target, scene_shader};
    use phongkit::specialise::{PipelineCounts, SceneFeatures, Stage};
    use phongkit::variant::Variant;
    use phongkit_conform::bench::scenes;

    let module = |name: String, code: String, pipelines: Vec<Pipeline>| Module {
        name,
        code,
        pipelines,
    };
    let wgsl = |features: &SceneFeatures, stage: Stage| match scene_shader(
        features,
        Target::Wgsl,
        stage,
    ) {
        Ok(Exported::Text(t)) => t,
        other => panic!("{features:?} {stage:?}: {other:?}"),
    };
    let constants = |c: &[(&str, f64)]| c.iter().map(|&(k, v)| (k.to_string(), v)).collect();
    // A scene shader's three stages: compute, and vertex + fragment as one render pipeline.
    let stages = |name: &str, features: &SceneFeatures, overrides: BTreeMap<String, f64>| {
        vec![
            module(
                format!("{name}: compute"),
                wgsl(features, Stage::Compute),
                vec![Pipeline::Compute {
                    entry: "phong_compute_main".into(),
                    constants: overrides.clone(),
                }],
            ),
            module(
                format!("{name}: vertex + fragment"),
                wgsl(features, Stage::Fragment),
                vec![Pipeline::Render {
                    vertex_code: Some(wgsl(features, Stage::Vertex)),
                    vertex: "phong_vertex_main".into(),
                    vertex_inputs: true,
                    fragment: "phong_fragment_main".into(),
                    constants: overrides,
                }],
            ),
        ]
    };
    let mut out = Vec::new();
    for v in Variant::ALL {
        out.push(module(
            format!("the {} library", v.name()),
            v.wgsl(),
            vec![],
        ));
        out.push(module(
            format!("the conformance kernel on the {} library", v.name()),
            phongkit_conform::shaders::kernel_wgsl(&v.wgsl()),
            vec![Pipeline::compute("conformance_main")],
        ));
    }
    let generic = SceneFeatures::GENERIC;
    out.extend(stages(
        "the generic scene shader, overrides at their defaults",
        &generic,
        BTreeMap::new(),
    ));
    let four = scenes::named("8 mixed").unwrap();
    let counts = PipelineCounts::of_lights(&generic, &four.lights).unwrap();
    out.extend(stages(
        "the generic scene shader, overrides set to 8 mixed",
        &generic,
        constants(&counts.constants),
    ));
    for scene in scenes::scenes() {
        let base =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != glam::Vec3::ZERO);
        for (flags, features) in [
            ("", base),
            (
                " --hdr",
                SceneFeatures {
                    clamped: false,
                    ..base
                },
            ),
            (
                " --light-range",
                SceneFeatures {
                    light_range: true,
                    ..base
                },
            ),
            (
                " --hdr --light-range",
                SceneFeatures {
                    clamped: false,
                    light_range: true,
                    ..base
                },
            ),
        ] {
            if features.light_range && !base.point.present() && !base.spot.present() {
                continue; // range culling is for point and spot lights
            }
            out.extend(stages(
                &format!("{}{flags}", scene.name),
                &features,
                BTreeMap::new(),
            ));
        }
    }
    let lecture = phongkit::scene::file::read("../docs/scenes/four-lights.json").unwrap();
    for v in [Variant::Precise, Variant::BlinnPhong] {
        let features = phongkit_conform::render::gpu::render_features(&lecture, v);
        out.push(module(
            format!("the render shader ({}, four-lights)", v.name()),
            wgsl(&features, Stage::Render),
            vec![Pipeline::Render {
                vertex_code: None,
                vertex: "render_vertex_main".into(),
                vertex_inputs: false,
                fragment: "render_fragment_main".into(),
                constants: BTreeMap::new(),
            }],
        ));
    }
    #[cfg(feature = "naga_oil")]
    out.push(module(
        "the naga_oil composition (examples/naga_oil_import.rs)".into(),
        crate::examples::naga_oil_import::compose().unwrap(),
        vec![],
    ));
    #[cfg(feature = "wesl")]
    out.push(module(
        "the WESL composition (examples/wesl_import.rs)".into(),
        crate::examples::wesl_import::compile_and_validate().unwrap(),
        vec![],
    ));
    out
}

#[test]
fn tint_compiles_every_shipped_wgsl_artifact_without_a_message() {
    let mut b = browser();
    let f16 = b.info().features.iter().any(|f| f == "shader-f16");
    let mut refused = Vec::new();
    let all = artifacts();
    for m in &all {
        let compiled = b.compile(m).unwrap();
        let f16_module = m.code.contains("enable f16;");
        if f16_module && !f16 {
            // The adapter has no shader-f16: Tint must refuse `enable f16;`, and say so.
            let errors = compiled.all_errors().join("; ");
            assert!(errors.contains("f16"), "{}: {errors}", m.name);
            eprintln!("{}: refused without shader-f16: {errors}", m.name);
            continue;
        }
        if !compiled.messages.is_empty() || !compiled.errors.is_empty() {
            refused.push(format!(
                "{}: {:?} {:?}",
                m.name, compiled.messages, compiled.errors
            ));
        }
    }
    assert!(refused.is_empty(), "{}", refused.join("\n"));
    assert!(all.len() > 40, "{} artifacts", all.len());
    eprintln!("Tint compiled {} artifacts on {}", all.len(), b.describe());
}

// ---- failures: one line, exit status 1, nothing left behind ----

use crate::common::tools::scratch;

/// `phongkit conform --cases 10 --backends browser` with Chromium replaced by `script`
/// (written to `dir`).
fn conform_with_chromium(
    dir: &std::path::Path,
    script: &str,
    timeout: &str,
) -> std::process::Output {
    let path = dir.join("chromium");
    std::fs::write(&path, format!("#!/bin/bash\n{script}\n")).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "10", "--backends", "browser"])
        .env(phongkit_conform::browser::CHROMIUM_ENV, &path)
        .env(phongkit_conform::browser::TIMEOUT_ENV, timeout)
        .output()
        .unwrap()
}

fn one_line_exit_1(out: &std::process::Output, wanted: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains(wanted), "{stderr}");
}

#[test]
fn a_missing_crashing_hanging_or_adapterless_chromium_is_one_line_and_exit_1() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "10", "--backends", "browser"])
        .env(
            phongkit_conform::browser::CHROMIUM_ENV,
            "/nonexistent/chromium",
        )
        .output()
        .unwrap();
    one_line_exit_1(&out, "apt-get install chromium");
    let dir = scratch("browser-stand-in");
    // A Chromium that crashes at every launch: three launches, then one line naming each.
    let out = conform_with_chromium(
        &dir,
        "echo x >> \"$(dirname \"$0\")/launches\"; echo 'Trace/breakpoint trap' >&2; exit 133",
        "20",
    );
    one_line_exit_1(&out, "exit status: 133), then `");
    let launches = std::fs::read_to_string(dir.join("launches")).unwrap();
    assert_eq!(launches.lines().count(), 3, "{launches}");
    // A hang: the stand-in (and the sleep it started, in its process group) is killed.
    let start = std::time::Instant::now();
    let out = conform_with_chromium(&dir, "echo $$ > \"$(dirname \"$0\")/pid\"; sleep 600", "2");
    one_line_exit_1(&out, "did not load the page within 2 s");
    assert!(start.elapsed().as_secs() < 30, "{:?}", start.elapsed());
    let pid = std::fs::read_to_string(dir.join("pid")).unwrap();
    assert_eq!(
        group_members(pid.trim().parse().unwrap()),
        Vec::<u32>::new()
    );
    // A browser whose page finds no WebGPU adapter (the page's own words, posted as it does).
    let no_adapter = r#"url="${@: -1}"; port="${url#http://127.0.0.1:}"; port="${port%/}"
body='{"error":"navigator.gpu.requestAdapter() returned no adapter"}'
exec 3<>/dev/tcp/127.0.0.1/$port
printf 'POST /hello HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: %d\r\n\r\n%s' ${#body} "$body" >&3
cat <&3 >/dev/null; sleep 600"#;
    one_line_exit_1(
        &conform_with_chromium(&dir, no_adapter, "20"),
        "has no WebGPU: navigator.gpu.requestAdapter() returned no adapter",
    );
}

/// A Chromium that crashes at its first launch (SIGSEGV before the page loads, as a
/// loaded machine sees now and then) is launched again: the run passes and its report
/// says what happened.
#[test]
fn a_chromium_that_crashes_at_its_first_launch_is_launched_again_and_the_report_says_so() {
    let dir = scratch("browser-crash-once");
    let script = "marker=\"$(dirname \"$0\")/crashed\"
if [ ! -e \"$marker\" ]; then touch \"$marker\"; kill -SEGV $$; fi
exec chromium \"$@\"";
    let out = conform_with_chromium(&dir, script, "60");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(0), "{stdout}{stderr}");
    assert!(
        stdout.contains("(started after 1 crash at launch: `")
            && stdout.contains("` exited (signal: 11 (SIGSEGV)))"),
        "{stdout}"
    );
}

/// The processes whose process group is `group`.
fn group_members(group: u32) -> Vec<u32> {
    std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|pid| {
            let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
            // pid (comm) state ppid pgrp ...: the fields after the last ')'.
            let fields: Vec<&str> = stat
                .rsplit(')')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .collect();
            fields.get(2) == Some(&group.to_string().as_str()) && fields.first() != Some(&"Z")
        })
        .collect()
}

/// What `poll` gives, polled every 50 ms until it gives something; fails naming `what`
/// after `seconds`.
fn within<T>(seconds: u64, what: &str, mut poll: impl FnMut() -> Option<T>) -> T {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(seconds);
    loop {
        if let Some(found) = poll() {
            return found;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "no {what} within {seconds} s"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// The entries of `dir` whose names Chromium gives its singleton socket's directory.
fn chromium_singletons(dir: &std::path::Path) -> Vec<std::ffi::OsString> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.file_name()))
        .filter(|name| name.to_string_lossy().starts_with("org.chromium."))
        .collect()
}

#[test]
fn a_dropped_browser_leaves_no_process_and_no_temporary_directory() {
    let system = std::env::temp_dir();
    let before = chromium_singletons(&system);
    let b = browser();
    let (pid, dir) = (b.pid(), b.profile_dir().unwrap());
    assert!(
        group_members(pid).len() > 1,
        "Chromium runs helpers in its group"
    );
    assert!(dir.is_dir());
    // Chromium's singleton socket is in the browser's own temporary directory, not the
    // system's, where a killed Chromium leaves it behind.
    within(
        10,
        &format!("singleton directory in {}", dir.display()),
        || (!chromium_singletons(&dir).is_empty()).then_some(()),
    );
    drop(b);
    assert_eq!(group_members(pid), Vec::<u32>::new());
    assert!(!dir.exists(), "{}", dir.display());
    let left: Vec<_> = chromium_singletons(&system)
        .into_iter()
        .filter(|name| !before.contains(name))
        .collect();
    assert_eq!(
        left,
        Vec::<std::ffi::OsString>::new(),
        "in {}",
        system.display()
    );
}

#[test]
fn ctrl_c_stops_chromium_and_removes_its_profile() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "100000000", "--backends", "browser"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Chromium is phongkit's child, the leader of its own process group. Between the
    // fork and the exec the child still reads as phongkit, so wait for the command line
    // that names the profile.
    let (chromium, profile) = within(60, "Chromium started", || {
        let children = std::fs::read_to_string(format!("/proc/{0}/task/{0}/children", child.id()))
            .unwrap_or_default();
        children.split_whitespace().find_map(|pid| {
            let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).ok()?;
            let profile = String::from_utf8_lossy(&cmdline)
                .split('\0')
                .find_map(|a| {
                    a.strip_prefix("--user-data-dir=")
                        .map(std::path::PathBuf::from)
                })?;
            Some((pid.parse::<u32>().ok()?, profile))
        })
    });
    std::thread::sleep(std::time::Duration::from_secs(3)); // into the run
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    let mut stderr = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert_eq!(group_members(chromium), Vec::<u32>::new());
    assert!(!profile.parent().unwrap().exists(), "{}", profile.display());
}

/// What naga (wgpu's front end) says of `code`: `None` when it accepts it.
fn naga_refusal(code: &str) -> Option<String> {
    let module = match naga::front::wgsl::parse_str(code) {
        Ok(m) => m,
        Err(e) => return Some(e.emit_to_string(code)),
    };
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .err()
    .map(|e| e.emit_to_string(code))
}

/// Where naga (wgpu's front end) and Tint disagree, as docs/conformance.md lists it:
/// uniformity analysis (naga accepts a barrier or a derivative in non-uniform control
/// flow, Tint refuses) and unreachable code (Tint warns, naga is silent). Both refuse
/// const-evaluated errors alike. phongkit's shaders avoid all of these (Tint compiles
/// them without a message, above).
#[test]
fn naga_and_tint_differ_on_uniformity_and_unreachable_code() {
    let mut b = browser();
    let probes = [
        (
            "a barrier in non-uniform control flow",
            "@group(0) @binding(0) var<storage, read_write> data: array<u32>;\n@compute @workgroup_size(64) fn main(@builtin(local_invocation_index) i: u32) {\n  if (data[i] > 0u) { workgroupBarrier(); }\n}\n",
            false,
            Some("error: 'workgroupBarrier' must only be called from uniform control flow"),
        ),
        (
            "a derivative in non-uniform control flow",
            "@fragment fn main(@location(0) x: f32) -> @location(0) vec4f {\n  var d = 0.0;\n  if (x > 0.5) { d = dpdx(x); }\n  return vec4f(d);\n}\n",
            false,
            Some("error: 'dpdx' must only be called from uniform control flow"),
        ),
        (
            "code after a return",
            "@compute @workgroup_size(1) fn main() { return; let x = 1; }\n",
            false,
            Some("warning: code is unreachable"),
        ),
        (
            "a const division by zero",
            "@compute @workgroup_size(1) fn main() { let x = 1.0 / 0.0; }\n",
            true,
            Some("error: '1.0 / 0.0' cannot be represented as 'abstract-float'"),
        ),
        (
            "an unused parameter",
            "fn f(a: f32) -> f32 { return 1.0; }\n@compute @workgroup_size(1) fn main() { _ = f(1.0); }\n",
            false,
            None,
        ),
    ];
    for (name, code, naga_refuses, tint_says) in probes {
        assert_eq!(naga_refusal(code).is_some(), naga_refuses, "naga on {name}");
        let module = Module {
            name: name.into(),
            code: code.into(),
            pipelines: vec![],
        };
        let tint = b.compile(&module).unwrap();
        let first = tint
            .messages
            .first()
            .map(|m| format!("{}: {}", m.kind, m.message));
        assert_eq!(
            first.as_deref(),
            tint_says,
            "Tint on {name}: {:?}",
            tint.messages
        );
    }
}
