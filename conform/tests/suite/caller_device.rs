//! The crate on a device the caller built, as a renderer would: a scene kernel and the
//! conformance runner on it give the bits the `phongkit` command gives on its own
//! lavapipe device.

use phongkit::layout::Batch;
use phongkit::scene::file;
use phongkit::specialise::SceneFeatures;
use phongkit_conform::backend::Backend;
use phongkit_conform::bench::scenes;
use phongkit_conform::gpu::{Gpu, SceneKernel};
use phongkit_conform::runner::Runner;

use crate::common::tools::{eval_colors, phongkit_ok};

/// A renderer's device: its own instance and Vulkan adapter (lavapipe on these machines),
/// with passthrough shaders for the SPIR-V backends when `passthrough`.
fn renderer_device(passthrough: bool) -> (wgpu::Device, wgpu::Queue) {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::VULKAN;
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .expect("a Vulkan adapter: run `bash scripts/setup-system.sh`");
    let features = if passthrough {
        adapter.features() & wgpu::Features::PASSTHROUGH_SHADERS
    } else {
        wgpu::Features::empty()
    };
    pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("a renderer's device"),
        required_features: features,
        ..Default::default()
    }))
    .unwrap()
}

#[test]
fn a_callers_device_gives_the_commands_bits() {
    let (device, queue) = renderer_device(true);
    let gpu = Gpu::from_device(&device, &queue);

    // The conformance runner, against `phongkit eval --backend B` of the same scene.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/scenes/lecture.json");
    let scene = file::read(path).unwrap();
    let batch = Batch::from_fragments(&scene.lights, &scene.fragments);
    let mut runner = Runner::new(&gpu, &[Backend::Wgsl, Backend::Spirv]).unwrap();
    for results in runner.run(&batch).unwrap() {
        let name = results.backend.name();
        let cli = eval_colors(&phongkit_ok(&["eval", "--scene", path, "--backend", name]));
        assert_eq!(cli.len(), results.results.len());
        for (r, c) in results.results.iter().zip(cli) {
            let c = c.map(|x| x as f32);
            assert_eq!(
                r.clamped[..3]
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>(),
                c.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "{name}"
            );
        }
    }

    // A scene kernel, against the same kernel on the device the tests share.
    let scene = scenes::named("8 mixed").unwrap();
    let features = SceneFeatures::of_lights(&scene.lights, true);
    let fragments = scenes::fragments(4096, 8.0, scene.material);
    let run = |gpu: &Gpu| {
        SceneKernel::new(gpu, &features)
            .unwrap()
            .run(&scene.lights, &scene.material, &fragments, 1)
            .unwrap()
            .colors
    };
    let mine = run(&gpu);
    let shared = run(crate::common::gpu());
    assert_eq!(mine.len(), fragments.len());
    let bits =
        |c: &Vec<[f32; 4]>| -> Vec<u32> { c.iter().flatten().map(|x| x.to_bits()).collect() };
    assert_eq!(bits(&mine), bits(&shared));
}

#[test]
fn a_device_without_passthrough_runs_wgsl_and_refuses_the_spirv_backends_by_name() {
    let (device, queue) = renderer_device(false);
    let gpu = Gpu::from_device(&device, &queue);
    Runner::new(&gpu, &[Backend::Wgsl]).unwrap();
    for backend in [Backend::Spirv, Backend::Glsl] {
        let e = Runner::new(&gpu, &[backend])
            .err()
            .expect("refused")
            .to_string();
        assert!(
            e.contains("PASSTHROUGH_SHADERS") && e.contains(backend.name()),
            "{e}"
        );
    }
}
