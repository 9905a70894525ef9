//! `phongkit render`: the GPU render pipeline against its CPU mirror, exact clamping of
//! overflowing colour, the lecture's exponent figure, the committed pictures in `docs/`,
//! and the command's bad-input contract.

use crate::common::tools::{phongkit, scratch};
use glam::{Vec2, Vec3};
use phongkit::scene::{Scene, file};
use phongkit::variant::Variant;
use phongkit_conform::render::{Camera, Image, image::decode_png, raycast};

fn docs(name: &str) -> String {
    format!("{}/docs/{name}", concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn scene(name: &str) -> Scene {
    file::read(&docs(&format!("scenes/{name}.json"))).unwrap()
}

fn both(scene: &Scene, w: u32, h: u32, variant: Variant) -> (Camera, Image, Image) {
    let camera = Camera::new(scene, w, h).unwrap();
    let gpu = phongkit_conform::render::gpu::render(crate::common::gpu(), scene, &camera, variant)
        .unwrap();
    let cpu = raycast::render(scene, &camera, variant);
    (camera, gpu, cpu)
}

#[test]
fn gpu_render_matches_the_cpu_mirror_on_every_docs_scene() {
    for (name, variant) in [
        ("exponents", Variant::Precise),
        ("four-lights", Variant::Precise),
        ("low-shininess", Variant::Precise),
        ("low-shininess", Variant::BlinnPhong),
    ] {
        let (_, gpu, cpu) = both(&scene(name), 200, 150, variant);
        let d = gpu.diff(&cpu);
        let pixels = gpu.pixels.len();
        // Silhouette pixels may flip between hit and miss; anything else is at most a
        // rounding step.
        assert!(
            d.differing_pixels * 1000 <= pixels && d.mean_steps < 0.05,
            "{name} ({}): {} of {pixels} pixels differ, max {} steps, mean {}",
            variant.name(),
            d.differing_pixels,
            d.max_steps,
            d.mean_steps
        );
    }
}

#[test]
fn overflowing_colour_is_clamped_to_exactly_one_on_the_gpu() {
    let scene = scene("four-lights");
    let (camera, gpu, _) = both(&scene, 160, 120, Variant::Precise);
    let mut overflowing = 0;
    for (i, got) in gpu.pixels.iter().enumerate() {
        let pixel = Vec2::new((i % 160) as f32 + 0.5, (i / 160) as f32 + 0.5);
        let Some(f) = raycast::hit(&camera, &scene.objects, pixel) else {
            continue;
        };
        let unclamped = phongkit::reference::f32::shade_unclamped(&scene.lights, &f);
        for c in 0..3 {
            if unclamped[c] > 1.001 {
                overflowing += 1;
                assert_eq!(got[c], 1.0, "pixel {i} channel {c}: {unclamped}");
            }
            assert!((0.0..=1.0).contains(&got[c]), "pixel {i}: {got}");
        }
    }
    assert!(
        overflowing > 500,
        "the scene overflows: {overflowing} channels"
    );
}

#[test]
fn the_exponent_figure_highlights_shrink_as_the_exponent_grows() {
    let scene = scene("exponents");
    let camera = Camera::new(&scene, 1080, 160).unwrap();
    let image = raycast::render(&scene, &camera, Variant::Precise);
    // Bright pixels per sphere; the spheres' exponents are 1, 2, 4, .., 256.
    let mut sizes = [0usize; 9];
    for (i, p) in image.pixels.iter().enumerate() {
        let pixel = Vec2::new((i % 1080) as f32 + 0.5, (i / 1080) as f32 + 0.5);
        if let Some(f) = raycast::hit(&camera, &scene.objects, pixel)
            && p.y > 0.5
        {
            sizes[f.material.shininess.log2() as usize] += 1;
        }
    }
    assert!(
        sizes.windows(2).all(|w| w[0] > w[1]) && sizes[8] > 0,
        "highlight pixels per sphere, exponents 1..256: {sizes:?}"
    );
}

#[test]
fn committed_pictures_are_current() {
    for (png, name, variant) in [
        ("render-exponents.png", "exponents", Variant::Precise),
        ("render-four-lights.png", "four-lights", Variant::Precise),
        (
            "render-low-shininess-phong.png",
            "low-shininess",
            Variant::Precise,
        ),
        (
            "render-low-shininess-blinn-phong.png",
            "low-shininess",
            Variant::BlinnPhong,
        ),
    ] {
        let (w, h, rgba) = decode_png(&std::fs::read(docs(png)).unwrap()).unwrap();
        let committed = Image {
            width: w,
            height: h,
            pixels: rgba
                .chunks_exact(4)
                .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0)
                .collect(),
        };
        let camera = Camera::new(&scene(name), w, h).unwrap();
        let fresh = raycast::render(&scene(name), &camera, variant);
        let d = committed.diff(&fresh);
        assert!(
            d.max_steps <= 1 && d.differing_pixels * 1000 <= fresh.pixels.len(),
            "docs/{png} is stale (run `make images`): {} pixels differ, max {} steps",
            d.differing_pixels,
            d.max_steps
        );
    }
}

#[test]
fn render_writes_pngs_and_the_difference_map() {
    let dir = scratch("render-cli");
    let out = dir.join("four.png");
    let diff = dir.join("diff.png");
    let run = phongkit(&[
        "render",
        "--scene",
        &docs("scenes/four-lights.json"),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "64x48",
        "--diff",
        diff.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("gpu vs reference: max "), "{stdout}");
    for path in [&out, &diff] {
        let (w, h, _) = decode_png(&std::fs::read(path).unwrap()).unwrap();
        assert_eq!((w, h), (64, 48));
    }
}

#[test]
fn bad_render_input_exits_2_with_one_line_naming_it() {
    let dir = scratch("render-bad");
    let scene_file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let no_objects = scene_file("none.json", r#"{"camera":[0,0,5]}"#);
    let two_shapes = scene_file(
        "two.json",
        r#"{"material":{"diffuse":[1,1,1]},"objects":[{"sphere":{"center":[0,0,0],"radius":1},"plane":{"point":[0,0,0],"normal":[0,1,0]}}]}"#,
    );
    let bad_radius = scene_file(
        "radius.json",
        r#"{"camera":[0,0,5],"material":{"diffuse":[1,1,1]},"objects":[{"sphere":{"center":[0,0,0],"radius":-1}}]}"#,
    );
    let bad_fov = scene_file(
        "fov.json",
        r#"{"camera":{"position":[0,0,5],"fov_deg":180},"material":{"diffuse":[1,1,1]},"objects":[{"sphere":{"center":[0,0,0],"radius":1}}]}"#,
    );
    let same_place = scene_file(
        "eye.json",
        r#"{"camera":{"position":[0,0,0]},"material":{"diffuse":[1,1,1]},"objects":[{"sphere":{"center":[0,0,3],"radius":1}}]}"#,
    );
    let many_lights = scene_file(
        "many.json",
        &format!(
            r#"{{"camera":[0,0,5],"material":{{"diffuse":[1,1,1]}},"objects":[{{"sphere":{{"center":[0,0,0],"radius":1}}}}],"point_lights":[{}]}}"#,
            vec![r#"{"position":[0,3,0],"color":[0.001,0.001,0.001]}"#; 1100].join(",")
        ),
    );
    let good = docs("scenes/four-lights.json");
    let out = dir.join("x.png");
    let out = out.to_str().unwrap();
    let missing_dir = dir.join("no/such/dir/x.png");
    for (args, names) in [
        (vec!["--scene", &no_objects, "--out", out], "objects"),
        (vec!["--scene", &two_shapes, "--out", out], "objects[0]"),
        (
            vec!["--scene", &bad_radius, "--out", out],
            "objects[0].radius",
        ),
        (vec!["--scene", &bad_fov, "--out", out], "camera.fov_deg"),
        (
            vec!["--scene", &many_lights, "--out", out, "--size", "8x8"],
            "max_uniform_buffer_binding_size",
        ),
        (vec!["--scene", &same_place, "--out", out], "camera.look_at"),
        (
            vec!["--scene", &good, "--out", out, "--size", "0x10"],
            "--size",
        ),
        (
            vec!["--scene", &good, "--out", out, "--size", "big"],
            "--size",
        ),
        (
            vec!["--scene", &good, "--out", out, "--backend", "gl"],
            "--backend",
        ),
        (
            vec!["--scene", &good, "--out", out, "--variant", "f64"],
            "--variant",
        ),
        (
            vec![
                "--scene",
                &good,
                "--out",
                missing_dir.to_str().unwrap(),
                "--size",
                "8x8",
            ],
            "no/such/dir",
        ),
    ] {
        let mut full = vec!["render"];
        full.extend(&args);
        let run = phongkit(&full);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(
            stderr.contains(names),
            "{args:?} should name {names}: {stderr}"
        );
    }
}

#[test]
fn the_render_shader_is_the_scene_shader_and_pays_only_for_what_the_scene_has() {
    use phongkit::export::{Exported, Target, scene_shader};
    use phongkit::specialise::Stage;
    use phongkit_conform::render::gpu::render_features;
    let shader = |name: &str| {
        let features = render_features(&scene(name), Variant::Precise);
        let Exported::Text(text) = scene_shader(&features, Target::Wgsl, Stage::Render).unwrap()
        else {
            panic!("WGSL is text")
        };
        text
    };
    // One directional light: no point or spot code, no attenuation.
    let exponents = shader("exponents");
    assert!(exponents.contains("fn render_fragment_main"));
    assert!(exponents.contains("fn phong_shade_scene"));
    for absent in ["phong_point", "phong_spot", "phong_attenuation"] {
        assert!(!exponents.contains(absent), "exponents has {absent}");
    }
    // Four lights: every light type.
    let four = shader("four-lights");
    for present in [
        "phong_point_lights",
        "phong_spot_lights",
        "phong_attenuation",
    ] {
        assert!(four.contains(present), "four-lights lacks {present}");
    }
}

#[test]
fn the_low_shininess_pictures_show_phongs_cut_off_at_r_dot_v_zero() {
    // Pixels lit (N.L > 0) but past 90 degrees between R and V: Phong has no specular
    // there, Blinn-Phong still has some.
    let scene = scene("low-shininess");
    let camera = Camera::new(&scene, 160, 160).unwrap();
    let phong = raycast::render(&scene, &camera, Variant::Precise);
    let blinn = raycast::render(&scene, &camera, Variant::BlinnPhong);
    let l = -scene.lights.directional[0].direction.normalize();
    let (mut past, mut brighter) = (0, 0);
    for (i, (p, b)) in phong.pixels.iter().zip(&blinn.pixels).enumerate() {
        let pixel = Vec2::new((i % 160) as f32 + 0.5, (i / 160) as f32 + 0.5);
        let Some(f) = raycast::hit(&camera, &scene.objects, pixel) else {
            continue;
        };
        let n = f.normal.normalize();
        let v = (scene.lights.camera - f.position).normalize();
        let r = 2.0 * n.dot(l) * n - l;
        if n.dot(l) > 0.05 && r.dot(v) < -0.05 {
            past += 1;
            brighter += usize::from(b.x > p.x + 0.05);
        }
    }
    assert!(
        past > 150,
        "the picture has a region past the cut-off: {past}"
    );
    assert!(
        brighter * 10 > past * 9,
        "Blinn-Phong is brighter there: {brighter} of {past}"
    );
}
