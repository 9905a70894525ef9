//! The npm package `web/`: its generated files are current; packed and installed into a
//! new project (offline), node imports strings equal to the crate's WGSL byte for byte,
//! the `wesl` linker links a user shader from its WESL bundle and Tint compiles the
//! result in headless Chromium, and TypeScript accepts its declarations. Needs node, npm
//! and `npm ci --prefix web/test` (`make test` runs it); nothing skips without them.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::tools::{Scratch, scratch};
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

/// The demo's page and script with freshly generated assets, in a directory of its own.
fn demo_site() -> (Scratch, Vec<(String, phongkit::scene::Scene)>) {
    let dir = scratch("web-demo");
    for f in [
        "index.html",
        "demo.js",
        "scene-file.js",
        "three.html",
        "three-example.js",
    ] {
        std::fs::copy(repo().join("web/demo").join(f), dir.join(f)).unwrap();
    }
    // The scene file the page's test drops on itself.
    std::fs::copy(
        repo().join("docs/scenes/four-lights.json"),
        dir.join("dropped.json"),
    )
    .unwrap();
    let scenes: Vec<(String, phongkit::scene::Scene)> =
        ["exponents", "four-lights", "low-shininess"]
            .iter()
            .map(|n| {
                let path = repo().join(format!("docs/scenes/{n}.json"));
                (
                    n.to_string(),
                    phongkit::scene::file::read(path.to_str().unwrap()).unwrap(),
                )
            })
            .collect();
    for a in phongkit_conform::demo::assets(&scenes).unwrap() {
        let path = dir.join(&a.path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, a.bytes).unwrap();
    }
    (dir, scenes)
}

/// 8-bit RGBA of the page's f32 pixels, as phongkit quantises.
fn to_rgba8(floats: &[u8]) -> Vec<u8> {
    let floats: Vec<f32> = bytemuck::pod_collect_to_vec(floats);
    floats
        .chunks_exact(4)
        .flat_map(|p| {
            [p[0], p[1], p[2]]
                .map(phongkit_conform::render::image::to_8bit)
                .into_iter()
                .chain([255])
        })
        .collect()
}

/// The 8-bit steps between two RGBA8 images: (share of pixels within one step, largest).
fn steps(a: &[u8], b: &[u8]) -> (f64, u8) {
    assert_eq!(a.len(), b.len());
    let per_pixel: Vec<u8> = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap())
        .collect();
    let within = per_pixel.iter().filter(|&&s| s <= 1).count() as f64 / per_pixel.len() as f64;
    (within, per_pixel.into_iter().max().unwrap_or(0))
}

/// The issue's bar for a browser picture against `phongkit render` on the CPU: at most one
/// 8-bit step on at least 99.9% of the pixels, and none more than 4 steps off.
fn assert_like_the_cpu(got: &[u8], cpu: &[u8], what: &str) {
    let (within, max) = steps(got, cpu);
    eprintln!("{what}: {within} of the pixels within one 8-bit step of the CPU, max {max}");
    assert!(
        within >= 0.999 && max <= 4,
        "{what}: {within} within one step, max {max}"
    );
}

#[test]
fn the_demo_page_renders_like_phongkit_render_switches_variants_and_checks_the_browser() {
    use phongkit_conform::render::{Camera, raycast};
    let (dir, scenes) = demo_site();
    let mut b = Browser::open_site(&dir, "index.html?test").unwrap();
    let scene = &scenes.iter().find(|(n, _)| n == "four-lights").unwrap().1;
    let (w, h) = phongkit_conform::demo::size("four-lights");
    let camera = Camera::new(scene, w, h).unwrap();
    let cpu = |v: Variant| raycast::render(scene, &camera, v).to_rgba8();

    let precise = to_rgba8(&b.report("pixels-precise").unwrap());
    assert_like_the_cpu(&precise, &cpu(Variant::Precise), "demo, precise");
    let blinn = to_rgba8(&b.report("pixels-blinn-phong").unwrap());
    assert_like_the_cpu(&blinn, &cpu(Variant::BlinnPhong), "demo, blinn-phong");
    let (_, changed) = steps(&precise, &blinn);
    assert!(
        changed > 4,
        "the variant switch changed the pixels by {changed} steps at most"
    );
    let overflow = b.report("pixels-overflow").unwrap();
    let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&overflow);
    assert!(
        floats.iter().any(|&c| c > 1.0),
        "the HDR shader leaves overflowing channels above 1"
    );

    let check: serde_json::Value = serde_json::from_slice(&b.report("check").unwrap()).unwrap();
    // four-lights.json dropped on the page, parsed and packed in JavaScript: the same
    // picture as phongkit's own packing.
    let dropped = b.report("pixels-dropped");
    let dropped =
        to_rgba8(&dropped.unwrap_or_else(|e| panic!("{e}: {:?}", b.report("dropped-error"))));
    assert_like_the_cpu(
        &dropped,
        &cpu(Variant::Precise),
        "demo, a dropped scene file",
    );
    let bad = String::from_utf8(b.report("dropped-error").unwrap()).unwrap();
    assert!(
        bad.contains("point_lights[0].color: components must lie in"),
        "{bad}"
    );
    assert_eq!(check["cases"], 10_000, "{check}");
    assert_eq!(check["failures"], 0, "{check}");
    eprintln!("demo, check this browser: {check}");
    let errors: serde_json::Value = serde_json::from_slice(&b.report("errors").unwrap()).unwrap();
    assert_eq!(errors, serde_json::json!([]), "the page logged errors");

    // The README's picture is this page's own read-back (headless canvases are blank).
    let png = phongkit_conform::render::image::encode_png(w, h, &precise).unwrap();
    std::fs::write(dir.join("web-demo.png"), &png).unwrap();
    let committed = std::fs::read(repo().join("docs/web-demo.png")).unwrap_or_default();
    let committed =
        phongkit_conform::render::image::decode_png(&committed).map(|(_, _, rgba)| rgba);
    assert!(
        committed
            .as_ref()
            .is_ok_and(|c| c.len() == precise.len() && steps(c, &precise).1 <= 1),
        "docs/web-demo.png is stale: copy {}",
        dir.join("web-demo.png").display()
    );
}

#[test]
fn three_js_renders_the_four_lights_scene_with_phongkits_wgsl_like_phongkit_render() {
    use phongkit_conform::render::{Camera, raycast};
    let three = tools().join("three");
    assert!(
        three.join("build/three.webgpu.js").is_file(),
        "run `npm ci --prefix web/test`"
    );
    let (dir, scenes) = demo_site();
    std::os::unix::fs::symlink(&three, dir.join("three")).unwrap();
    let mut b = Browser::open_site(&dir, "three.html?test").unwrap();
    let pixels = b.report("three-pixels");
    let errors = b
        .report("three-errors")
        .map(|e| String::from_utf8_lossy(&e).into_owned());
    let pixels = pixels.unwrap_or_else(|e| panic!("{e}; the page: {errors:?}"));
    assert_eq!(errors.unwrap(), "[]");
    let scene = &scenes.iter().find(|(n, _)| n == "four-lights").unwrap().1;
    let (w, h) = phongkit_conform::demo::size("four-lights");
    let cpu =
        raycast::render(scene, &Camera::new(scene, w, h).unwrap(), Variant::Precise).to_rgba8();
    assert_like_the_cpu(&to_rgba8(&pixels), &cpu, "three.js");
}
