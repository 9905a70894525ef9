//! The npm package `web/`: its generated files are current; packed and installed into a
//! new project (offline), node imports strings equal to the crate's WGSL byte for byte,
//! the `wesl` linker links a user shader from its WESL bundle and Tint compiles the
//! result in headless Chromium, and TypeScript accepts its declarations. Needs node, npm
//! and `npm ci --prefix web/test` (`make test` runs it); nothing skips without them.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::tools::scratch;
use phongkit::variant::Variant;
use phongkit_conform::browser::{Browser, Module, Pipeline};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

#[test]
fn the_npm_package_is_current() {
    for file in phongkit::export::npm::files().unwrap() {
        let path = repo().join("web").join(&file.path);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == file.contents,
            "{} is stale or missing: refresh it with `phongkit export --npm web`",
            path.display()
        );
    }
}

/// Runs `program args` in `dir`; its stdout, or a panic with its stderr.
fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| {
            panic!("`{program}`: {e}: install node and npm (apt-get install nodejs npm)")
        });
    assert!(
        out.status.success(),
        "`{program} {}` in {}: {}{}",
        args.join(" "),
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The web tests' own tools (`npm ci --prefix web/test`).
fn tools() -> PathBuf {
    let tools = repo().join("web/test/node_modules");
    for tool in ["wesl", "typescript"] {
        assert!(
            tools.join(tool).is_dir(),
            "{} is missing: run `npm ci --prefix web/test` (make test does)",
            tools.join(tool).display()
        );
    }
    tools
}

#[test]
fn the_packed_package_installs_and_serves_node_wesl_tint_and_typescript() {
    let tools = tools();
    let dir = scratch("npm-package");
    // npm pack, and the tarball installed into a new project, offline.
    let tarball = run(
        &repo().join("web"),
        "npm",
        &[
            "pack",
            "--silent",
            "--pack-destination",
            dir.to_str().unwrap(),
        ],
    );
    let tarball = dir.join(tarball.trim());
    assert!(tarball.is_file(), "{}", tarball.display());
    let consumer = dir.join("consumer");
    std::fs::create_dir_all(&consumer).unwrap();
    std::fs::write(
        consumer.join("package.json"),
        r#"{"name": "consumer", "private": true, "type": "module"}"#,
    )
    .unwrap();
    for f in ["consumer.mjs", "consumer.ts", "tsconfig.json"] {
        std::fs::copy(repo().join("web/test/consumer").join(f), consumer.join(f)).unwrap();
    }
    run(
        &consumer,
        "npm",
        &[
            "install",
            "--offline",
            "--no-audit",
            "--no-fund",
            "--no-package-lock",
            "--ignore-scripts",
            tarball.to_str().unwrap(),
        ],
    );
    for tool in ["wesl", "typescript"] {
        std::os::unix::fs::symlink(tools.join(tool), consumer.join("node_modules").join(tool))
            .unwrap();
    }
    // Only what `files` lists is in the package.
    let installed = consumer.join("node_modules/phongkit");
    assert!(installed.join("weslBundle.js").is_file() && !installed.join("test").exists());

    // node: the strings and the files the exports resolve to, byte for byte.
    let out: serde_json::Value =
        serde_json::from_str(&run(&consumer, "node", &["consumer.mjs"])).unwrap();
    assert_eq!(out["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(out["phong"], phongkit::WGSL);
    assert_eq!(out["files"]["wgsl/phong.wgsl"], phongkit::WGSL);
    for v in Variant::ALL {
        assert_eq!(out["variants"][v.name()], v.wgsl().as_str(), "{}", v.name());
    }
    assert_eq!(
        out["files"]["wgsl/phong-stable.wgsl"],
        Variant::Stable.wgsl().as_str()
    );
    let include = std::fs::read_to_string(repo().join("glsl/phong-300es.glsl")).unwrap();
    assert_eq!(out["glsl"]["300es"], include.as_str());
    assert_eq!(out["files"]["glsl/phong-300es.glsl"], include.as_str());

    // wesl: the linked shader holds both variants' phong_point, and Tint compiles it.
    let linked = out["linked"].as_str().unwrap();
    assert!(
        linked.contains("fn phong_point(") && linked.contains("phong_stable_max_abs"),
        "{linked}"
    );
    let mut browser = Browser::start().unwrap();
    let compiled = browser
        .compile(&Module {
            name: "the WESL-linked user shader".into(),
            code: linked.into(),
            pipelines: vec![Pipeline::compute("main")],
        })
        .unwrap();
    assert!(
        compiled.messages.is_empty() && compiled.errors.is_empty(),
        "{compiled:?}\n{linked}"
    );

    // TypeScript accepts the declarations (and they are strict: consumer.ts expects an
    // error on a name that is not a variant).
    let tsc = tools.join("typescript/bin/tsc");
    run(
        &consumer,
        "node",
        &[tsc.to_str().unwrap(), "-p", "tsconfig.json"],
    );
}
