//! The README's table of bad input, row by row: every command line below exits 2 with one
//! line on stderr that names the argument or field, and writes nothing.

mod common;

use common::tools::{phongkit, scratch};

#[test]
fn every_class_of_bad_command_line_input_exits_2_naming_it() {
    let dir = scratch("bad-input");
    let out = dir.join("out.txt");
    let out = out.to_str().unwrap();
    let missing = dir.join("no/such/dir/out.txt");
    let missing = missing.to_str().unwrap();
    let lecture = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenes/lecture.json");
    let docs = concat!(env!("CARGO_MANIFEST_DIR"), "/docs");
    let rows: &[(&[&str], &str)] = &[
        // Unknown names.
        (
            &["eval", "--scene", lecture, "--backend", "gl"],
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
            "Is a directory",
        ),
        (&["export", "--all", "--out-dir", missing], "--out-dir"),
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
