//! `phongkit export` and the library API behind it: committed GLSL includes are fresh,
//! every include compiles with glslang inside a host shader, SPIR-V validates, every
//! target keeps the public names.

use std::path::{Path, PathBuf};

use crate::common::tools::{phongkit, phongkit_ok, run_ok, scratch, spirv_val};
use phongkit::export::{self, GlslVersion, Target};
use phongkit::variant::Variant;

fn repo(path: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join(path)
}

#[test]
fn committed_glsl_includes_are_fresh() {
    for v in GlslVersion::ALL {
        let path = repo("glsl").join(v.file_name());
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        let fresh = export::to_glsl(Variant::Precise, v).unwrap();
        assert!(
            committed == fresh,
            "{} is stale or missing: refresh it with `cargo run --features cli -- export --all --out-dir glsl`",
            path.display()
        );
    }
}

#[test]
fn glsl_includes_are_includes() {
    for v in GlslVersion::ALL {
        let text = export::to_glsl(Variant::Precise, v).unwrap();
        let first = text.lines().next().unwrap();
        assert!(
            first.starts_with("// Generated from wgsl/phong.wgsl by `phongkit export")
                && first.contains("Do not edit"),
            "{first}"
        );
        for forbidden in ["#version", "#extension", "void main", "precision "] {
            let code: Vec<&str> = text.lines().filter(|l| !l.starts_with("//")).collect();
            assert!(
                !code.join("\n").contains(forbidden),
                "{}: has {forbidden}",
                v.file_name()
            );
        }
        assert!(text.contains("#ifndef PHONGKIT_PHONG_GLSL\n#define PHONGKIT_PHONG_GLSL\n"));
        assert!(text.trim_end().ends_with("#endif // PHONGKIT_PHONG_GLSL"));
        export::check_names(v.target_name(), &text).unwrap();
    }
}

/// Statements that call every public function and construct every struct.
const CALL_EVERYTHING: &str = r#"
    PhongMaterial m = PhongMaterial(vec3(0.1), vec3(0.5), vec3(1.0), 32.0);
    PhongDirectionalLight d = PhongDirectionalLight(vec3(0.0, -1.0, 0.0), vec3(1.0), vec3(1.0));
    PhongPointLight p = PhongPointLight(vec3(0.0, 2.0, 0.0), vec3(1.0), vec3(1.0), vec3(1.0, 0.0, 0.0));
    PhongSpotLight s = PhongSpotLight(vec3(0.0, 2.0, 0.0), vec3(0.0, -1.0, 0.0), vec3(1.0), vec3(1.0),
                                      vec3(1.0, 0.0, 0.0), 0.9, 0.8);
    vec3 n = phong_safe_normalize(vec3(0.0, 3.0, 0.0));
    vec3 c = phong_ambient(vec3(0.1), m)
        + phong_diffuse(n, n, m.diffuse, d.color)
        + phong_specular(n, n, n, m.specular, m.shininess, d.specular)
        + vec3(phong_attenuation(1.0, p.attenuation) * phong_spot_factor(s, n))
        + vec3(phong_spot_cone_hard(phong_spot_theta(s, n), 0.5) + phong_spot_cone_smooth(0.7, 0.9, 0.5))
        + phong_directional(d, m, n, n)
        + phong_point(p, m, vec3(0.0), n, n)
        + phong_spot(s, m, vec3(0.0), n, n);
"#;

/// A host shader of the given stage around the include text (pasted in).
fn host_shader(v: GlslVersion, include: &str) -> (String, &'static str) {
    let es = matches!(v, GlslVersion::Es300 | GlslVersion::Es310);
    let precision = if es { "precision highp float;\n" } else { "" };
    let (stage, head, store) = match v {
        GlslVersion::Core330 | GlslVersion::Es300 => (
            "frag",
            "layout(location = 0) out vec4 frag_color;\n",
            "frag_color = vec4(phong_saturate(c), 1.0);",
        ),
        GlslVersion::Core450 | GlslVersion::Es310 => (
            "comp",
            "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer Out { vec4 result[]; };\n",
            "result[gl_GlobalInvocationID.x] = vec4(phong_saturate(c), 1.0);",
        ),
    };
    let text = format!(
        "{}\n{precision}{include}\n{head}void main() {{\n{CALL_EVERYTHING}    {store}\n}}\n",
        v.version_line()
    );
    (text, stage)
}

#[test]
fn every_include_compiles_with_glslang_in_a_host_shader() {
    let dir = scratch("glslang");
    for v in GlslVersion::ALL {
        let (text, stage) = host_shader(v, &export::to_glsl(Variant::Precise, v).unwrap());
        let src = dir.join(format!("host-{}.{stage}", v.target_name()));
        std::fs::write(&src, &text).unwrap();
        let src = src.to_str().unwrap();
        run_ok("glslangValidator", &[src], v.file_name());
        if matches!(v, GlslVersion::Core450 | GlslVersion::Es310) {
            let spv = dir.join(format!("host-{}.spv", v.target_name()));
            let spv_path = spv.to_str().unwrap();
            run_ok(
                "glslangValidator",
                &["-V", "--target-env", "vulkan1.1", src, "-o", spv_path],
                v.file_name(),
            );
            spirv_val(&spv);
        }
    }
}

#[test]
fn the_450_include_works_through_the_include_directive() {
    let dir = scratch("include-directive");
    let (text, _) = host_shader(
        GlslVersion::Core450,
        "#extension GL_GOOGLE_include_directive : require\n#include \"phong-450.glsl\"\n#include \"phong-450.glsl\"\n",
    );
    let src = dir.join("host.comp");
    std::fs::write(&src, text).unwrap();
    let glsl_dir = format!("-I{}", repo("glsl").display());
    let spv = dir.join("host.spv");
    run_ok(
        "glslangValidator",
        &[
            &glsl_dir,
            "-V",
            src.to_str().unwrap(),
            "-o",
            spv.to_str().unwrap(),
        ],
        "#include of glsl/phong-450.glsl, twice (include guard)",
    );
    spirv_val(&spv);
}

#[test]
fn spirv_module_validates_and_disassembles() {
    let words = export::to_spirv(Variant::Precise).unwrap();
    assert_eq!(words[0], 0x0723_0203, "SPIR-V magic number");
    let dir = scratch("spirv");
    let path = dir.join("phong.spv");
    std::fs::write(&path, export::spirv_bytes(&words)).unwrap();
    spirv_val(&path);
    let text = export::disassemble(&words).unwrap();
    assert!(text.contains("OpCapability Linkage"), "{text}");
    for name in phongkit::PUBLIC_NAMES {
        assert!(
            text.contains(&format!("\"{name}\"")),
            "OpName or OpMemberName {name} missing"
        );
    }
}

#[test]
fn text_targets_keep_every_public_name() {
    for t in [Target::Wgsl, Target::Msl, Target::Hlsl] {
        let export::Exported::Text(text) = export::export(Variant::Precise, t).unwrap() else {
            panic!("{} is text", t.name())
        };
        export::check_names(t.name(), &text).unwrap();
    }
    // The normalised WGSL is valid WGSL again.
    let wgsl = export::to_wgsl(Variant::Precise).unwrap();
    crate::common::tools::valid_wgsl(&wgsl, "the normalised WGSL");
}

#[test]
fn header_names_the_naga_in_use() {
    // The headers name `NAGA_VERSION`; the lock file must resolve naga (the one wgpu uses
    // as well: there is one naga in the lock) to exactly that version.
    let lock = std::fs::read_to_string(repo("Cargo.lock")).unwrap();
    let nagas: Vec<&str> = lock
        .split("[[package]]")
        .filter(|p| p.contains("\nname = \"naga\"\n"))
        .collect();
    assert_eq!(nagas.len(), 1, "one naga in Cargo.lock");
    let version = format!("version = \"{}\"", export::NAGA_VERSION);
    assert!(
        nagas[0].contains(&version),
        "Cargo.lock's naga is not {version}"
    );
}

#[test]
fn cli_writes_files_and_stdout() {
    let dir = scratch("export-cli");
    phongkit_ok(&["export", "--all", "--out-dir", dir.to_str().unwrap()]);
    for v in GlslVersion::ALL {
        let written = std::fs::read_to_string(dir.join(v.file_name())).unwrap();
        assert_eq!(written, export::to_glsl(Variant::Precise, v).unwrap());
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    let stdout = phongkit(&["export", "--target", "glsl-300es"]);
    assert_eq!(
        String::from_utf8(stdout.stdout).unwrap(),
        export::to_glsl(Variant::Precise, GlslVersion::Es300).unwrap()
    );
    let spv = dir.join("phong.spv");
    assert!(
        phongkit(&[
            "export",
            "--target",
            "spirv",
            "--out",
            spv.to_str().unwrap()
        ])
        .status
        .success()
    );
    assert_eq!(
        std::fs::read(&spv).unwrap(),
        export::spirv_bytes(&export::to_spirv(Variant::Precise).unwrap())
    );
    let dis = phongkit(&["export", "--target", "spirv", "--disassemble"]);
    assert!(
        String::from_utf8(dis.stdout)
            .unwrap()
            .contains("OpCapability Shader")
    );
}

#[test]
fn cli_bad_targets_and_paths_exit_2_with_one_line() {
    let cases: &[&[&str]] = &[
        &["export", "--target", "glsl-460"],
        &[
            "export",
            "--target",
            "wgsl",
            "--out",
            "/nonexistent-dir/phong.wgsl",
        ],
        &["export", "--target", "wgsl", "--out", "/"],
        &["export", "--all", "--out-dir", "/dev/null/glsl"],
        &["export", "--all"],
        &["export"],
        &["export", "--target", "msl", "--disassemble"],
    ];
    for args in cases {
        let out = phongkit(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

#[test]
fn export_all_creates_a_missing_out_dir() {
    let base = scratch("export-new-dir");
    let dir = base.join("a/b");
    phongkit_ok(&["export", "--all", "--out-dir", dir.to_str().unwrap()]);
    assert!(dir.join("phong-450.glsl").is_file());
}

#[test]
fn atomic_write_replaces_whole_files_and_cleans_up() {
    let dir = scratch("atomic");
    let path = dir.join("out.txt");
    phongkit_conform::atomic::write(&path, b"old").unwrap();
    phongkit_conform::atomic::write(&path, b"new contents").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"new contents");
    assert!(phongkit_conform::atomic::write(&dir.join("missing/out.txt"), b"x").is_err());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only out.txt remains"
    );
}
