//! Scene-specialised shaders: what a scene lacks is absent from every target, every
//! target compiles, the CPU plan equals the reference bit for bit, and on lavapipe the
//! specialised and generic shaders both lie inside the interval verdict.

use crate::common::tools::{phongkit, phongkit_ok, run_ok, scratch, spirv_val};
use glam::Vec3;
use phongkit::export::{self, Exported, GlslVersion, Target};
use phongkit::reference::{self, interval};
use phongkit::specialise::{
    COUNT_OVERRIDES, LightCount, PipelineCounts, SceneFeatures, ScenePlan, SpotEdge, Stage, range,
};
use phongkit::variant::Variant;
use phongkit_conform::bench::scenes as bench;
use phongkit_conform::conformance::cases::random_case;
use phongkit_conform::gpu::SceneKernel;
/// One directional light, no specular: the issue's example of a scene that must not pay.
const MATTE_SUN: SceneFeatures = SceneFeatures {
    directional: LightCount::Exactly(1),
    point: LightCount::Exactly(0),
    spot: LightCount::Exactly(0),
    specular: false,
    attenuation: false,
    spot_edge: SpotEdge::Smooth,
    clamped: true,
    light_range: false,
    variant: Variant::Precise,
};

const ABSENT: &[&str] = &[
    "phong_point",
    "phong_spot",
    "phong_attenuation",
    "PhongPointLight",
    "PhongSpotLight",
    "phong_specular",
];

/// The text targets a stage can be written in.
fn text_targets(stage: Stage) -> Vec<Target> {
    let mut t = vec![
        Target::Wgsl,
        Target::Msl,
        Target::Hlsl,
        Target::Glsl(GlslVersion::Core450),
        Target::Glsl(GlslVersion::Es310),
    ];
    if stage != Stage::Compute {
        t.extend([
            Target::Glsl(GlslVersion::Core330),
            Target::Glsl(GlslVersion::Es300),
        ]);
    }
    t
}

fn text(features: &SceneFeatures, target: Target, stage: Stage) -> String {
    match export::scene_shader(features, target, stage).unwrap() {
        Exported::Text(t) => t,
        Exported::Spirv(_) => panic!("{} is text", target.name()),
    }
}

/// Whether `word` stands in `text` as a whole identifier.
fn has_word(text: &str, word: &str) -> bool {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    text.match_indices(word).any(|(i, _)| {
        !text[..i].chars().next_back().is_some_and(ident)
            && !text[i + word.len()..].chars().next().is_some_and(ident)
    })
}

/// The code of a shader without its comment lines (the header names the features).
fn code(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// OpName strings and whether an `OpExtInst ... Pow` occurs, read off SPIR-V words.
fn spirv_names_and_pow(words: &[u32]) -> (Vec<String>, bool) {
    let (mut names, mut pow) = (Vec::new(), false);
    let mut i = 5;
    while i < words.len() {
        let (count, opcode) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        let operands = &words[i + 1..i + count.max(1)];
        match opcode {
            5 => {
                // OpName: target, literal string.
                let bytes: Vec<u8> = operands[1..]
                    .iter()
                    .flat_map(|w| w.to_le_bytes())
                    .take_while(|&b| b != 0)
                    .collect();
                names.push(String::from_utf8(bytes).unwrap());
            }
            12 => pow |= operands[3] == 26, // OpExtInst, GLSL.std.450 Pow
            _ => {}
        }
        i += count.max(1);
    }
    (names, pow)
}

#[test]
fn a_matte_sun_scene_has_no_point_spot_attenuation_or_pow_in_any_target() {
    for stage in [Stage::Fragment, Stage::Compute] {
        for target in text_targets(stage) {
            let code = code(&text(&MATTE_SUN, target, stage));
            for name in ABSENT.iter().chain(&["pow"]) {
                assert!(
                    !code.contains(name),
                    "{} {stage:?} contains {name}",
                    target.name()
                );
            }
            assert!(
                code.contains("phong_diffuse") && code.contains("phong_shade_scene"),
                "{}",
                target.name()
            );
        }
        let Exported::Spirv(words) =
            export::scene_shader(&MATTE_SUN, Target::Spirv, stage).unwrap()
        else {
            panic!()
        };
        let (names, pow) = spirv_names_and_pow(&words);
        assert!(!pow, "SPIR-V {stage:?} has Pow");
        for name in ABSENT {
            assert!(
                !names.iter().any(|n| n == name),
                "SPIR-V {stage:?} names {name}"
            );
        }
        assert!(names.iter().any(|n| n == "phong_diffuse"), "{names:?}");
    }
}

#[test]
fn the_generic_shader_has_everything() {
    // The absence test above can fail: the same checks find every feature here.
    for target in text_targets(Stage::Fragment) {
        let code = code(&text(&SceneFeatures::GENERIC, target, Stage::Fragment));
        // The generic shader composes the library's building blocks, as a specialised one
        // does; it reaches every one of them.
        for name in [
            "PhongPointLight",
            "PhongSpotLight",
            "phong_attenuation",
            "phong_specular",
            "phong_spot_factor",
        ] {
            assert!(has_word(&code, name), "{} lacks {name}", target.name());
        }
        assert!(
            has_word(&code, "pow") || code.contains("metal::pow"),
            "{} lacks pow",
            target.name()
        );
    }
    let Exported::Spirv(words) =
        export::scene_shader(&SceneFeatures::GENERIC, Target::Spirv, Stage::Compute).unwrap()
    else {
        panic!()
    };
    assert!(spirv_names_and_pow(&words).1);
}

#[test]
fn every_scene_shader_compiles_in_every_target() {
    let dir = scratch("scene-shaders");
    let hard_spots = SceneFeatures {
        spot: LightCount::Exactly(2),
        spot_edge: SpotEdge::Hard,
        clamped: false,
        ..MATTE_SUN
    };
    for (k, features) in [MATTE_SUN, SceneFeatures::GENERIC, hard_spots]
        .iter()
        .enumerate()
    {
        for stage in [Stage::Fragment, Stage::Vertex, Stage::Compute] {
            let ext = match stage {
                Stage::Fragment => "frag",
                Stage::Vertex => "vert",
                _ => "comp",
            };
            for target in text_targets(stage) {
                let Target::Glsl(v) = target else { continue };
                let path = dir.join(format!("s{k}-{}.{ext}", v.target_name()));
                std::fs::write(&path, text(features, target, stage)).unwrap();
                let p = path.to_str().unwrap();
                run_ok("glslangValidator", &[p], p);
                if matches!(v, GlslVersion::Core450 | GlslVersion::Es310) {
                    let spv = dir.join(format!("s{k}-{}-{ext}.spv", v.target_name()));
                    run_ok(
                        "glslangValidator",
                        &[
                            "-V",
                            "--target-env",
                            "vulkan1.1",
                            p,
                            "-o",
                            spv.to_str().unwrap(),
                        ],
                        p,
                    );
                    spirv_val(&spv);
                }
            }
            let Exported::Spirv(words) =
                export::scene_shader(features, Target::Spirv, stage).unwrap()
            else {
                panic!()
            };
            let spv = dir.join(format!("s{k}-{ext}.spv"));
            std::fs::write(&spv, export::spirv_bytes(&words)).unwrap();
            spirv_val(&spv);
        }
    }
}

#[test]
fn the_cpu_plan_equals_the_reference_bit_for_bit() {
    for i in 0..20_000 {
        let c = random_case(5, i);
        let features =
            SceneFeatures::of_lights(&c.lights, c.fragment.material.specular != Vec3::ZERO);
        let plan = ScenePlan::new(&c.lights, features, &c.fragment.material).unwrap();
        assert_eq!(
            plan.shade(&c.fragment),
            reference::f32::shade(&c.lights, &c.fragment),
            "case {i}"
        );
    }
    // A plan (and a kernel) refuses lights its features do not cover.
    let four_points = &bench::scenes()[2].lights;
    assert_eq!(four_points.point.len(), 4);
    let err = ScenePlan::new(four_points, MATTE_SUN, &bench::scenes()[2].material).unwrap_err();
    assert!(err.to_string().contains("0 directional lights"), "{err}");
}

#[test]
fn specialised_and_generic_shaders_pass_the_interval_verdict_on_lavapipe() {
    let generic = SceneKernel::new(crate::common::gpu(), &SceneFeatures::GENERIC).unwrap();
    for scene in bench::scenes() {
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let hdr = SceneFeatures {
            clamped: false,
            ..features
        };
        let fragments = bench::fragments(4096, bench::patch_size(&scene), scene.material);
        let (special, special_hdr) = (
            SceneKernel::new(crate::common::gpu(), &features).unwrap(),
            SceneKernel::new(crate::common::gpu(), &hdr).unwrap(),
        );
        let counts = PipelineCounts::of_lights(&SceneFeatures::GENERIC, &scene.lights).unwrap();
        let fixed =
            SceneKernel::with_counts(crate::common::gpu(), &SceneFeatures::GENERIC, &counts)
                .unwrap();
        let types = PipelineCounts::light_types_of(&SceneFeatures::GENERIC, &scene.lights).unwrap();
        let typed = SceneKernel::with_counts(crate::common::gpu(), &SceneFeatures::GENERIC, &types)
            .unwrap();
        let mut generic_colors = Vec::new();
        for (name, kernel, clamped) in [
            ("specialised", &special, true),
            ("specialised HDR", &special_hdr, false),
            ("generic", &generic, true),
            ("generic, counts fixed", &fixed, true),
            ("generic, light types fixed", &typed, true),
        ] {
            let colors = kernel
                .run(&scene.lights, &scene.material, &fragments, 1)
                .unwrap()
                .colors;
            // Fixing counts changes the loops, not one operation of their bodies.
            if name == "generic" {
                generic_colors = colors.clone();
            } else if name.starts_with("generic,") {
                assert_eq!(colors, generic_colors, "{} {name}", scene.name);
            }
            for (f, c) in fragments.iter().zip(&colors) {
                let bounds = interval::shade_unclamped(&scene.lights, f).to_array();
                for ch in 0..3 {
                    let b = if clamped {
                        interval::clamp(bounds[ch], 0.0, 1.0)
                    } else {
                        bounds[ch]
                    };
                    assert!(
                        b.contains(c[ch].into()),
                        "{} {name}: {} outside {b:?} at {f:?}",
                        scene.name,
                        c[ch]
                    );
                }
            }
        }
    }
}

/// Constant loop bounds make lavapipe 22.3 unroll the light loops; some unrolled shaders
/// with four uniform buffers crashed it (SIGSEGV in its queue thread), which is why the
/// compute stage keeps at most three (`phongkit::specialise::is_storage`). Every variant's specialised kernel
/// of every benchmark scene runs here, against its own CPU mirror (f16 rounds to 2^-11
/// per operation and pow multiplies that by the exponent, so it gets 0.25).
#[test]
fn every_variant_of_every_scene_runs_on_lavapipe_and_matches_its_mirror() {
    for scene in bench::scenes() {
        let fragments = bench::fragments(512, bench::patch_size(&scene), scene.material);
        for variant in Variant::ALL {
            let features = SceneFeatures {
                variant,
                ..SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO)
            };
            let colors = SceneKernel::new(crate::common::gpu(), &features)
                .unwrap()
                .run(&scene.lights, &scene.material, &fragments, 1)
                .unwrap()
                .colors;
            let tolerance = if variant == Variant::F16 { 0.25 } else { 1e-3 };
            for (f, c) in fragments.iter().zip(&colors) {
                let mirror = variant
                    .shade_unclamped(&scene.lights, f)
                    .clamp(Vec3::ZERO, Vec3::ONE);
                let got = Vec3::new(c[0], c[1], c[2]);
                assert!(
                    (got - mirror).abs().max_element() <= tolerance,
                    "{} {variant:?}: {got} against {mirror} at {f:?}",
                    scene.name
                );
            }
        }
    }
}

#[test]
fn range_culling_changes_no_colour_by_half_an_8_bit_step() {
    let half_step = 0.5 / 255.0;
    let scene = bench::scenes()
        .into_iter()
        .find(|s| s.name.contains("short-range"))
        .unwrap();
    let features = SceneFeatures::of_lights(&scene.lights, true);
    let ranged = SceneFeatures {
        light_range: true,
        ..features
    };
    // The ranges are short enough to cull: every light's range is below the patch's size.
    let size = bench::patch_size(&scene);
    let (ranges, _) = range::light_ranges(&scene.lights, &scene.material);
    assert!(ranges.iter().all(|&r| r < size), "{ranges:?}");
    let fragments = bench::fragments(16_384, size, scene.material);
    let max_diff = |a: &[Vec3], b: &[Vec3]| {
        a.iter()
            .zip(b)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0f32, f32::max)
    };
    // CPU: the culled plan against the exact one.
    let shade = |f: SceneFeatures| -> Vec<Vec3> {
        let plan = ScenePlan::new(&scene.lights, f, &scene.material).unwrap();
        fragments.iter().map(|x| plan.shade(x)).collect()
    };
    let (exact, culled) = (shade(features), shade(ranged));
    let cpu_error = max_diff(&exact, &culled);
    assert!(cpu_error <= half_step, "CPU culling error {cpu_error}");
    assert!(cpu_error > 0.0, "nothing was culled");
    // GPU: the range-culled kernel against the exact one, on lavapipe.
    let run = |f: &SceneFeatures| -> Vec<Vec3> {
        let colors = SceneKernel::new(crate::common::gpu(), f)
            .unwrap()
            .run(&scene.lights, &scene.material, &fragments, 1)
            .unwrap()
            .colors;
        colors.iter().map(|c| Vec3::new(c[0], c[1], c[2])).collect()
    };
    let gpu_error = max_diff(&run(&features), &run(&ranged));
    assert!(gpu_error <= half_step, "GPU culling error {gpu_error}");
    // Range culling compiles where storage buffers exist and is refused where they do not.
    let generic_ranged = SceneFeatures {
        light_range: true,
        ..SceneFeatures::GENERIC
    };
    for target in [
        Target::Wgsl,
        Target::Spirv,
        Target::Glsl(GlslVersion::Core450),
        Target::Glsl(GlslVersion::Es310),
    ] {
        export::scene_shader(&generic_ranged, target, Stage::Fragment).unwrap();
    }
    let err = export::scene_shader(
        &generic_ranged,
        Target::Glsl(GlslVersion::Core330),
        Stage::Fragment,
    )
    .unwrap_err();
    assert!(err.to_string().contains("storage buffers"), "{err}");
}

#[test]
fn export_scene_cli() {
    let dir = scratch("export-scene");
    let scene = dir.join("sun.json");
    std::fs::write(
        &scene,
        r#"{"camera":[0,0,5],"material":{"diffuse":[0.8,0.6,0.4]},
            "directional_lights":[{"direction":[0,-1,-1],"color":[1,1,1]}],
            "fragments":[{"position":[0,0,0],"normal":[0,0,1]}]}"#,
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let text = phongkit_ok(&[
        "export", "--scene", s, "--target", "glsl-330", "--stage", "fragment",
    ]);
    assert!(
        text.starts_with("#version 330 core\n// Generated by phongkit"),
        "{}",
        &text[..80]
    );
    assert!(!code(&text).contains("pow"));
    let hdr = phongkit(&["export", "--scene", s, "--target", "wgsl", "--hdr"]);
    assert!(!code(&String::from_utf8(hdr.stdout).unwrap()).contains("phong_saturate"));
    let generic = phongkit(&[
        "export",
        "--generic",
        "--target",
        "wgsl",
        "--stage",
        "compute",
    ]);
    assert!(
        String::from_utf8(generic.stdout)
            .unwrap()
            .contains("phong_compute_main")
    );
    for args in [
        vec![
            "export", "--scene", s, "--target", "glsl-330", "--stage", "compute",
        ],
        vec!["export", "--scene", "/nonexistent.json", "--target", "wgsl"],
        vec![
            "export", "--scene", s, "--target", "wgsl", "--stage", "geometry",
        ],
        vec!["export", "--scene", s],
    ] {
        let out = phongkit(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

/// The public bind group layout entries build pipelines of the exported scene shaders:
/// compute, and a render pipeline of the vertex and fragment stages together.
#[test]
fn scene_shaders_build_with_the_public_bind_group_layouts() {
    use phongkit_conform::gpu::scene_bind_group_layout_entries;
    use std::borrow::Cow;
    let gpu = crate::common::gpu();
    let device = &gpu.device;
    let module = |f: &SceneFeatures, stage| {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: None,
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(phongkit::specialise::scene_wgsl(
                f, stage,
            ))),
        })
    };
    let ranged = SceneFeatures {
        light_range: true,
        ..SceneFeatures::of_lights(&bench::scenes()[3].lights, true)
    };
    for features in [MATTE_SUN, SceneFeatures::GENERIC, ranged] {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let layout_of = |entries: &[wgpu::BindGroupLayoutEntry]| {
            let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: None,
                entries,
            });
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &[Some(&group)],
                immediate_size: 0,
            })
        };
        let compute = layout_of(&scene_bind_group_layout_entries(&features, Stage::Compute));
        let _ = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: None,
            layout: Some(&compute),
            module: &module(&features, Stage::Compute),
            entry_point: Some(Stage::Compute.entry_point()),
            compilation_options: Default::default(),
            cache: None,
        });
        if !features.light_range {
            let mut entries = scene_bind_group_layout_entries(&features, Stage::Fragment);
            entries.extend(scene_bind_group_layout_entries(&features, Stage::Vertex));
            let render = layout_of(&entries);
            let vertex = module(&features, Stage::Vertex);
            let fragment = module(&features, Stage::Fragment);
            let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
            let _ = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(&render),
                vertex: wgpu::VertexState {
                    module: &vertex,
                    entry_point: Some(Stage::Vertex.entry_point()),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 24,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &fragment,
                    entry_point: Some(Stage::Fragment.entry_point()),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::TextureFormat::Rgba8Unorm.into())],
                }),
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                multiview_mask: None,
                cache: None,
            });
        }
        let error = pollster::block_on(scope.pop());
        assert!(error.is_none(), "{features:?}: {error:?}");
    }
    // Missing the lights block the shader reads, the layout is refused.
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let mut entries = scene_bind_group_layout_entries(&SceneFeatures::GENERIC, Stage::Compute);
    entries.retain(|e| e.binding != 2);
    let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &entries,
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&group)],
        immediate_size: 0,
    });
    let _ = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: Some(&layout),
        module: &module(&SceneFeatures::GENERIC, Stage::Compute),
        entry_point: Some(Stage::Compute.entry_point()),
        compilation_options: Default::default(),
        cache: None,
    });
    assert!(pollster::block_on(scope.pop()).is_some());
}

/// The generic shader's light counts are pipeline constants in WGSL, read at run time
/// when a pipeline leaves them at their defaults; the other targets have no pipeline
/// constants, and there the counts are the runtime ones.
#[test]
fn only_wgsl_keeps_the_light_count_overrides() {
    for target in text_targets(Stage::Fragment) {
        let text = text(&SceneFeatures::GENERIC, target, Stage::Fragment);
        for name in COUNT_OVERRIDES {
            if target == Target::Wgsl {
                assert!(text.contains(&format!("override {name}: u32 = 4294967295u;")));
            } else {
                // Their defaults, folded in (GLSL) or written as constants (MSL).
                assert!(!text.contains("override"), "{} {name}", target.name());
            }
        }
    }
    // A specialised shader's counts are constants already: nothing to override.
    let wgsl = text(&MATTE_SUN, Target::Wgsl, Stage::Compute);
    assert!(!wgsl.contains("override"), "{wgsl}");
}

#[test]
fn a_pipeline_with_fixed_counts_takes_only_those_counts() {
    let scenes = bench::scenes();
    let (four_points, eight_mixed) = (&scenes[2], &scenes[3]);
    let counts = PipelineCounts::of_lights(&SceneFeatures::GENERIC, &four_points.lights).unwrap();
    let kernel =
        SceneKernel::with_counts(crate::common::gpu(), &SceneFeatures::GENERIC, &counts).unwrap();
    let fragments = bench::fragments(64, 8.0, eight_mixed.material);
    let e = kernel
        .run(&eight_mixed.lights, &eight_mixed.material, &fragments, 1)
        .err()
        .unwrap();
    assert!(
        e.to_string()
            .contains("3 directional lights, the shader takes Exactly(0)"),
        "{e}"
    );
    // With only the absent types fixed, any number of point lights runs; other types do not.
    let types =
        PipelineCounts::light_types_of(&SceneFeatures::GENERIC, &four_points.lights).unwrap();
    let kernel =
        SceneKernel::with_counts(crate::common::gpu(), &SceneFeatures::GENERIC, &types).unwrap();
    let sixty_four = &scenes[4];
    let runtime = SceneKernel::new(crate::common::gpu(), &SceneFeatures::GENERIC).unwrap();
    let run = |k: &SceneKernel| {
        k.run(&sixty_four.lights, &sixty_four.material, &fragments, 1)
            .unwrap()
            .colors
    };
    assert_eq!(run(&kernel), run(&runtime));
    assert!(
        kernel
            .run(&eight_mixed.lights, &eight_mixed.material, &fragments, 1)
            .is_err()
    );
}

#[test]
fn bench_layouts_times_every_candidate_baseline_at_each_size() {
    let stdout = phongkit_ok(&[
        "bench",
        "layouts",
        "--sizes",
        "1024,4096",
        "--repetitions",
        "2",
    ]);
    for kernel in phongkit_conform::bench::layouts::KERNELS {
        // Two scenes at two sizes.
        assert_eq!(
            stdout.matches(&format!("| {kernel} |")).count(),
            4,
            "{kernel}\n{stdout}"
        );
    }
    assert!(
        stdout.starts_with("Written by `phongkit bench layouts") && stdout.contains("Machine: "),
        "{stdout}"
    );
    // The fastest packed kernel is each group's yardstick: its ratio is exactly 1.
    assert!(
        stdout.matches("| 1.00 (1.00..1.00) |").count() >= 4,
        "{stdout}"
    );
}

#[test]
fn bench_specialisation_times_the_chosen_scenes_only() {
    let stdout = phongkit_ok(&[
        "bench",
        "specialisation",
        "--sizes",
        "1024,4096",
        "--rounds",
        "1",
        "--repetitions",
        "1",
        "--cpu-fragments",
        "256",
        "--scene",
        "4 point",
        "--scene",
        "1 directional, no specular",
    ]);
    assert!(
        stdout.starts_with(
            "Written by `phongkit bench specialisation --sizes 1024,4096 --cpu-fragments 256 --rounds 1 --repetitions 1 --scene \"4 point\" --scene \"1 directional, no specular\"`."
        ),
        "{stdout}"
    );
    let kernels = phongkit_conform::bench::specialisation::KERNELS;
    for kernel in kernels {
        assert_eq!(
            stdout.matches(&format!(" | {kernel} |")).count(),
            2,
            "{kernel}\n{stdout}"
        );
    }
    // In the scenes' order, whatever the flags' order; the others not run.
    let four = stdout
        .find("| 4 point (4 lights) | baseline |")
        .expect(&stdout);
    let matte = stdout
        .find("| 1 directional, no specular (1 lights) | baseline |")
        .expect(&stdout);
    assert!(matte < four, "{stdout}");
    for absent in ["| 8 mixed", "| 64 point", "| 1 directional (1 lights)"] {
        assert!(!stdout.contains(absent), "{absent}\n{stdout}");
    }
}
