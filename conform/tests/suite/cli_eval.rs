//! `phongkit eval`: output format, backends, and the bad-input contract (exit 2, one line
//! naming the field).

use crate::common::tools::eval_colors;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn phongkit(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A command that exits before reading stdin closes the pipe; that is not a failure.
    let _ = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    child.wait_with_output().unwrap()
}

fn lecture() -> String {
    concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/.."),
        "/docs/scenes/lecture.json"
    )
    .to_string()
}

fn colors(out: &Output) -> Vec<[f64; 3]> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eval_colors(std::str::from_utf8(&out.stdout).unwrap())
}

#[test]
fn eval_prints_the_lecture_colours_on_both_cpu_backends() {
    let want = [0.06656854, 0.53254834, 0.13606602];
    for backend in ["reference", "oracle"] {
        let c = colors(&phongkit(
            &["eval", "--scene", &lecture(), "--backend", backend],
            "",
        ));
        assert_eq!(c.len(), 3);
        for ch in 0..3 {
            assert!((c[0][ch] - want[ch]).abs() < 1e-6, "{backend}: {:?}", c[0]);
        }
    }
}

#[test]
fn eval_reads_json_on_stdin_and_toml_by_extension() {
    let json = r#"{"ambient_light":[0.5,0.5,0.5],"material":{"diffuse":[1,1,1]},
                   "fragments":[{"position":[0,0,0],"normal":[0,1,0]}]}"#;
    assert_eq!(
        colors(&phongkit(&["eval", "--scene", "-"], json)),
        vec![[0.5; 3]]
    );
    let dir = crate::common::tools::scratch("eval");
    let toml = dir.join("scene.toml");
    std::fs::write(
        &toml,
        "ambient_light = [0.5, 0.5, 0.5]\n[material]\ndiffuse = [1, 1, 1]\n\
         [[fragments]]\nposition = [0, 0, 0]\nnormal = [0, 1, 0]\n",
    )
    .unwrap();
    assert_eq!(
        colors(&phongkit(&["eval", "--scene", toml.to_str().unwrap()], "")),
        vec![[0.5; 3]]
    );
}

#[test]
fn unclamped_shows_the_overflow_and_clamped_is_exactly_one() {
    let json = r#"{"ambient_light":[3,0.5,2],"material":{"diffuse":[1,1,1]},
                   "fragments":[{"position":[0,0,0],"normal":[0,1,0]}]}"#;
    assert_eq!(
        colors(&phongkit(&["eval", "--scene", "-"], json)),
        vec![[1.0, 0.5, 1.0]]
    );
    assert_eq!(
        colors(&phongkit(&["eval", "--scene", "-", "--unclamped"], json)),
        vec![[3.0, 0.5, 2.0]]
    );
}

/// Each bad input: exit status 2, exactly one line on stderr, naming `needle`.
#[test]
fn bad_input_exits_2_with_one_line_naming_the_field() {
    let frag = r#""fragments":[{"position":[0,0,0],"normal":[0,1,0]}]"#;
    let cases: &[(&str, &str)] = &[
        (
            r#"{"point_lights":[{"position":[0,0,0],"color":[1,1,1],"attenuation":[0,0,0]}]}"#,
            "point_lights[0].attenuation",
        ),
        (
            r#"{"point_lights":[{"position":[0,0,0],"color":[1,1,1]},{"position":[0,0,0],"color":[1,1,1],"attenuation":[1,-1,0]}]}"#,
            "point_lights[1].attenuation",
        ),
        (
            r#"{"point_lights":[{"position":[0,0],"color":[1,1,1]}]}"#,
            "point_lights[0].position",
        ),
        (r#"{"camera":[0,0,1e39]}"#, "camera"),
        (
            r#"{"material":{"diffuse":[1,1,1],"shininess":0}, "fragments":[{"position":[0,0,0],"normal":[0,1,0]}]}"#,
            "material.shininess",
        ),
        (
            r#"{"material":{"diffuse":[1,1,1]}, "fragments":[{"position":[0,0,0],"normal":[0,1,0],"material":{"shininess":-2}}]}"#,
            "fragments[0].material.shininess",
        ),
        (
            r#"{"fragments":[{"position":[0,0,0],"normal":[0,1,0]}]}"#,
            "fragments[0].material.diffuse",
        ),
        (
            r#"{"spot_lights":[{"position":[0,0,0],"direction":[0,-1,0],"color":[1,1,1],"inner_cutoff_deg":30,"outer_cutoff_deg":20}]}"#,
            "spot_lights[0].inner_cutoff_deg",
        ),
        (
            r#"{"spot_lights":[{"position":[0,0,0],"direction":[0,-1,0],"color":[1,1,1],"inner_cutoff_deg":10,"outer_cutoff_deg":190}]}"#,
            "spot_lights[0].outer_cutoff_deg",
        ),
        (
            r#"{"directional_lights":[{"direction":[0,-1,0],"color":[1,1,1],"colour":[1,1,1]}]}"#,
            "directional_lights[0].colour",
        ),
        (
            r#"{"directional_lights":[{"direction":[0,-1,0],"color":[1,-1,1]}]}"#,
            "directional_lights[0].color",
        ),
        (r#"{"ambient_light":"white"}"#, "ambient_light"),
        (
            r#"{"fragments":[{"position":[0,0,0],"normal":[0,1,0]]}"#,
            "line 1",
        ),
        (r#"{} trailing"#, "line 1"),
    ];
    for (json, needle) in cases {
        let json = json.replace("FRAG", frag);
        let out = phongkit(&["eval", "--scene", "-"], &json);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{json}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{json}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{json}: {stderr} does not name {needle}"
        );
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn a_json_syntax_error_gives_its_line_and_column_once() {
    for (json, expected) in [
        (
            "{} trailing",
            "phongkit: line 1, column 4: trailing characters",
        ),
        ("x", "phongkit: line 1, column 1: expected value"),
        // After a field path, the parser's own location stays in its message.
        (
            r#"{"ambient_light":"white"}"#,
            r#"phongkit: ambient_light: invalid type: string "white", expected an array of length 3 at line 1 column 24"#,
        ),
    ] {
        let out = phongkit(&["eval", "--scene", "-"], json);
        assert_eq!(out.status.code(), Some(2), "{json}");
        assert_eq!(String::from_utf8_lossy(&out.stderr).trim_end(), expected);
    }
}

#[test]
fn toml_errors_name_the_field_or_the_line() {
    let dir = crate::common::tools::scratch("toml");
    for (text, needle) in [
        ("camera = [0, 0, nan]\n", "camera"),
        ("camera = [0, 0\n", "line 1"),
        (
            "[[point_lights]]\nposition = [0, 0, 0]\ncolor = [1, 1]\n",
            "point_lights[0].color",
        ),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let out = phongkit(&["eval", "--scene", path.to_str().unwrap()], "");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{text}: {stderr}");
        assert!(stderr.contains(needle), "{text}: {stderr}");
    }
}

#[test]
fn bad_arguments_and_paths_exit_2() {
    for args in [
        vec!["eval", "--scene", "/nonexistent/scene.json"],
        vec!["eval", "--scene", "/"],
        vec!["eval", "--scene", "-", "--backend", "nope"],
        vec!["eval"],
        vec!["frobnicate"],
    ] {
        let out = phongkit(&args, "{}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}
