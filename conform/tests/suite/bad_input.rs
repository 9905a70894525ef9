//! The table of bad input in docs/reliability.md, row by row: every command line below exits 2 with one
//! line on stderr that names the argument or field, and writes nothing.

use crate::common::tools::{phongkit, phongkit_ok, scratch};

#[test]
fn every_class_of_bad_command_line_input_exits_2_naming_it() {
    let dir = scratch("bad-input");
    let out = dir.join("out.txt");
    let out = out.to_str().unwrap();
    let missing = dir.join("no/such/dir/out.txt");
    let missing = missing.to_str().unwrap();
    let lecture = concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/.."),
        "/docs/scenes/lecture.json"
    );
    let docs = concat!(concat!(env!("CARGO_MANIFEST_DIR"), "/.."), "/docs");
    let scene = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let negative_shininess = scene(
        "negative-shininess.json",
        r#"{"material":{"diffuse":[1,1,1],"shininess":-1}}"#,
    );
    let negative_ambient = scene(
        "negative-ambient.json",
        r#"{"material":{"diffuse":[1,1,1],"ambient":[-1,0,0]}}"#,
    );
    let negative_specular = scene(
        "negative-specular.json",
        r#"{"material":{"diffuse":[1,1,1],"specular":[-1,0,0]}}"#,
    );
    let negative_fov = scene(
        "negative-fov.json",
        r#"{"camera":{"position":[0,0,5],"fov_deg":-5}}"#,
    );
    let far_look_at = scene(
        "far-look-at.json",
        r#"{"camera":{"position":[0,0,5],"look_at":[1e30,0,0]}}"#,
    );
    let camera_typo = scene(
        "camera-typo.json",
        r#"{"camera":{"position":[0,0,5],"fov":40}}"#,
    );
    let newline_out = dir.join("no\nsuch/out.txt");
    let newline_out = newline_out.to_str().unwrap();
    let not_a_report = scene("not-a-report.json", "{}");
    let duplicate_key = scene(
        "duplicate-key.toml",
        "[[point_lights]]\nposition = [0, 1, 0]\ncolor = [1, 1, 1]\ncolor = [1, 1, 1]\n",
    );
    let rows: &[(&[&str], &str)] = &[
        // Unknown names.
        (
            &["eval", "--scene", lecture, "--backend", "metal"],
            "--backend",
        ),
        (&["export", "--target", "glsl-999"], "--target"),
        (
            &["export", "--target", "wgsl", "--variant", "f64"],
            "--variant",
        ),
        (
            &[
                "render",
                "--scene",
                lecture,
                "--out",
                out,
                "--backend",
                "vk",
            ],
            "--backend",
        ),
        // Counts out of range or not representable.
        (&["conform", "--cases", "0"], "--cases"),
        (
            &["conform", "--cases", "99999999999999999999999"],
            "--cases",
        ),
        (&["conform", "--cases", "-5"], "-5"),
        (&["conform", "--cases", "ten"], "--cases"),
        (&["stress", "--cases", "0"], "--cases"),
        (
            &["bench", "variants", "--repetitions", "0"],
            "--repetitions",
        ),
        (&["bench", "specialisation", "--sizes", "0"], "--sizes"),
        (
            &["bench", "specialisation", "--scene", "9 mixed"],
            "unknown scene `9 mixed`",
        ),
        // Paths that cannot be read.
        (
            &["eval", "--scene", "/nonexistent/scene.json"],
            "/nonexistent/scene.json",
        ),
        (&["eval", "--scene", docs], "Is a directory"),
        (
            &["export", "--scene", docs, "--target", "wgsl"],
            "Is a directory",
        ),
        // Outputs that cannot be written.
        (
            &["export", "--target", "wgsl", "--out", missing],
            "no/such/dir",
        ),
        (
            &["export", "--target", "wgsl", "--out", docs],
            "is a directory",
        ),
        (
            &["export", "--all", "--out-dir", lecture],
            "exists and is not a directory",
        ),
        (
            &["export", "--all", "--out-dir", "/dev/null"],
            "--out-dir /dev/null: exists and is not a directory",
        ),
        (
            &["export", "--npm", lecture],
            "exists and is not a directory",
        ),
        (&["export", "--target", "wgsl", "--out", ""], "--out ''"),
        // An output path with a newline is shown escaped, on one line.
        (
            &["export", "--target", "wgsl", "--out", newline_out],
            "no\\nsuch",
        ),
        // Output paths are checked before any work: nothing is written.
        (
            &[
                "render", "--scene", lecture, "--out", out, "--diff", missing,
            ],
            "--diff",
        ),
        (
            &["stress", "--cases", "10", "--report", missing],
            "--report",
        ),
        // Negative numbers reach the value parser, which names the flag.
        (&["conform", "--cases", "-1"], "--cases"),
        (&["conform", "--seed", "-1"], "--seed"),
        (&["conform", "--batch-size", "-1"], "--batch-size"),
        (&["conform", "--case", "-1"], "--case"),
        (
            &["bench", "variants", "--repetitions", "-1"],
            "--repetitions",
        ),
        (
            &["render", "--scene", lecture, "--out", out, "--size", "-5x5"],
            "--size",
        ),
        // A subcommand is required.
        (&[], "requires a subcommand"),
        (&["bench"], "requires a subcommand"),
        // Sizes beyond their documented bounds, refused before any allocation.
        (
            &[
                "bench",
                "specialisation",
                "--cpu-fragments",
                "18446744073709551615",
            ],
            "--cpu-fragments",
        ),
        (
            &["bench", "variants", "--cpu-fragments", "100000000000"],
            "--cpu-fragments",
        ),
        (&["bench", "variants", "--cases", "100000000"], "--cases"),
        (&["conform", "--batch-size", "4194240"], "--batch-size"),
        (
            &[
                "render",
                "--scene",
                lecture,
                "--out",
                out,
                "--size",
                "8192x8192",
            ],
            "4096x4096",
        ),
        (&["eval", "--scene", "/dev/zero"], "limit"),
        // The whole scene file is validated, used or not.
        (
            &["eval", "--scene", &negative_shininess],
            "material.shininess",
        ),
        (
            &["export", "--scene", &negative_ambient, "--target", "wgsl"],
            "material.ambient",
        ),
        (
            &["export", "--scene", &negative_specular, "--target", "wgsl"],
            "material.specular",
        ),
        (&["eval", "--scene", &negative_fov], "camera.fov_deg"),
        (&["eval", "--scene", &far_look_at], "camera.look_at"),
        (&["eval", "--scene", &camera_typo], "camera.fov"),
        (
            &["eval", "--scene", &duplicate_key],
            "duplicate key `color`",
        ),
        // Shards and their reports.
        (&["conform", "--shard", "0/3"], "--shard"),
        (&["conform", "--shard", "4/3"], "--shard"),
        (&["conform", "merge", missing], "no/such/dir"),
        (
            &["conform", "merge", &not_a_report],
            "not a phongkit conform report",
        ),
        (&["conform", "merge", "/dev/zero"], "limit"),
        (
            &["conform", "--cases", "10", "--report", missing],
            "--report",
        ),
        (&["conform", "--cases", "10", "--report", docs], "--report"),
        // A request the target cannot express.
        (
            &["export", "--variant", "f16", "--target", "glsl-450"],
            "glsl-450",
        ),
    ];
    for (args, names) in rows {
        let args: &[&str] = args;
        let run = phongkit(args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("phongkit: "), "{args:?}: {stderr}");
        assert!(
            stderr.contains(names),
            "{args:?} should name {names}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    assert!(
        !std::path::Path::new(out).exists(),
        "nothing was written by a refused command"
    );
}

/// Runs phongkit with standard output `out`.
fn with_stdout(args: &[&str], out: std::process::Stdio) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .stdout(out)
        .output()
        .unwrap()
}

#[test]
fn a_failing_standard_output_never_panics_and_results_files_come_first() {
    let dir = scratch("stdout-fails");
    let report = dir.join("report.json");
    let report = report.to_str().unwrap();
    for args in [
        &["--help"][..],
        &["export", "--target", "wgsl"],
        &["conform", "--cases", "10", "--report", report],
    ] {
        // A pipe whose reader is gone: quiet, status 141 (a shell's SIGPIPE status).
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let run = with_stdout(args, writer.into());
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(141), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
        // A full device: exit 1, one line.
        let full = std::fs::File::options()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let run = with_stdout(args, full.into());
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("standard output"), "{stderr}");
    }
    // An output file on a full device: the disk's failure, exit 1, one line naming the flag.
    let out = phongkit(&["export", "--target", "wgsl", "--out", "/dev/full"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("--out /dev/full"), "{stderr}");
    // The report was written before the table failed to print.
    let json = std::fs::read_to_string(report).unwrap();
    assert!(json.contains("\"passed\": true"), "{json}");
}

/// Two shard reports of one small run, through the command as a user makes them.
fn shard_reports(dir: &std::path::Path) -> [String; 2] {
    [1, 2].map(|k| {
        let path = dir.join(format!("shard{k}.json"));
        let out = phongkit(&[
            "conform",
            "--cases",
            "40",
            "--backends",
            "wgsl",
            "--shard",
            &format!("{k}/2"),
            "--report",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        path.to_str().unwrap().to_string()
    })
}

#[test]
fn merge_refuses_bad_shards_and_names_the_file_never_panicking() {
    let dir = scratch("merge-bad-shards");
    let [one, two] = shard_reports(&dir);
    let text = std::fs::read_to_string(&two).unwrap();
    // Shard 0 of 2 and shard 3 of 2 (once exit 101, "index out of bounds").
    for bad in ["0", "3"] {
        let doctored = text.replacen("\"index\": 2", &format!("\"index\": {bad}"), 1);
        assert_ne!(doctored, text);
        let path = dir.join(format!("shard-{bad}.json"));
        std::fs::write(&path, doctored).unwrap();
        let out = phongkit(&["conform", "merge", &one, path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(&format!("shard-{bad}.json")), "{stderr}");
        assert!(stderr.contains("1 <= K <= N"), "{stderr}");
    }
    // Another run's shard: the error names both files, not "report 2".
    let other = dir.join("other.json");
    std::fs::write(&other, text.replacen("\"seed\": 1", "\"seed\": 2", 1)).unwrap();
    let out = phongkit(&["conform", "merge", &one, other.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("other.json") && stderr.contains("shard1.json"),
        "{stderr}"
    );
    assert!(!stderr.contains("report 2"), "{stderr}");
    // The two shards merge.
    phongkit_ok(&["conform", "merge", &one, &two]);
}

#[test]
fn a_tolerance_report_without_its_keys_prints_rather_than_panics() {
    let dir = scratch("merge-tolerance-keys");
    let [one, _] = shard_reports(&dir);
    let mut report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&one).unwrap()).unwrap();
    report["verdict"] = "tolerance".into();
    report["tolerance"] = serde_json::json!({ "rtol": 0.0004 });
    report["shard"] = serde_json::Value::Null;
    let path = dir.join("no-atol.json");
    std::fs::write(&path, report.to_string()).unwrap();
    // Once exit 101 in the table (`self.tolerance["atol"]`).
    let out = phongkit(&["conform", "merge", path.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("(atol missing)") && stdout.contains("4e-4"),
        "{stdout}"
    );
}
