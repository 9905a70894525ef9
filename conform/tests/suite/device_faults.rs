//! Device faults end in a clear error naming the step that failed, exit status 1, and no
//! panic: no Vulkan adapter, a shader that fails to compile (an edited include, a broken
//! library), and a device lost mid-run.

use std::process::Command;

use phongkit::layout::Batch;
use phongkit::scene::{Fragment, Lights, Material, PointLight};
use phongkit_conform::backend::Backend;
use phongkit_conform::gpu::{Gpu, GpuError, spirv_from_glsl_include};
use phongkit_conform::runner::{RunError, Runner};
fn one_case() -> Batch {
    let lights = Lights {
        camera: glam::Vec3::Z,
        point: vec![PointLight {
            position: glam::Vec3::ONE,
            color: glam::Vec3::ONE,
            specular: glam::Vec3::ONE,
            attenuation: glam::Vec3::X,
        }],
        ..Lights::default()
    };
    let fragment = Fragment {
        position: glam::Vec3::ZERO,
        normal: glam::Vec3::Z,
        material: Material::diffuse(glam::Vec3::splat(0.5)),
    };
    Batch::from_fragments(&lights, &[fragment])
}

#[test]
fn without_a_vulkan_adapter_gpu_commands_exit_1_naming_the_package() {
    for args in [
        &["conform", "--cases", "10"][..],
        &[
            "eval",
            "--scene",
            "docs/scenes/lecture.json",
            "--backend",
            "wgsl",
        ],
        &[
            "render",
            "--scene",
            "docs/scenes/four-lights.json",
            "--out",
            "/tmp/phongkit-no-adapter.png",
            "--size",
            "8x8",
        ],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_phongkit"))
            .args(args)
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
            // The Vulkan loader finds no driver manifest: no adapter at all.
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("no GPU adapter") && stderr.contains("mesa-vulkan-drivers"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn an_edited_glsl_include_that_does_not_compile_names_glslang_and_the_error() {
    let committed = include_str!("../../../glsl/phong-450.glsl");
    let edited = committed.replacen("vec3 phong_ambient(", "vec3 phong_ambient(float oops, ", 1);
    let e = spirv_from_glsl_include(&edited).unwrap_err();
    let GpuError::Shader { backend, message } = &e else {
        panic!("expected a shader error, got {e:?}");
    };
    assert_eq!(*backend, "glsl");
    assert!(message.starts_with("glslangValidator: ERROR"), "{message}");
    assert!(
        e.to_string().starts_with("building the glsl kernel: "),
        "{e}"
    );
    // The committed include itself compiles.
    spirv_from_glsl_include(committed).unwrap();
}

#[test]
fn a_broken_wgsl_library_is_a_shader_error_on_each_backend() {
    let broken = phongkit::WGSL.replacen("fn phong_saturate(", "fn phong_saturate(oops ", 1);
    for backend in [Backend::Wgsl, Backend::Spirv] {
        match Runner::with_library(crate::common::gpu(), &[backend], &broken) {
            Err(RunError::Gpu(GpuError::Shader { backend: b, .. })) => {
                assert_eq!(b, backend.name())
            }
            Err(e) => panic!("{backend:?}: expected a shader error, got {e}"),
            Ok(_) => panic!("{backend:?}: a broken library built"),
        }
    }
}

#[test]
fn a_device_lost_mid_run_is_an_error_not_a_panic() {
    // A device of this test's own (the others share crate::common::gpu()), as a
    // renderer hands in its device: destroying it touches no other test.
    let gpu = Gpu::lavapipe().unwrap();
    let mut runner = Runner::new(&gpu, &[Backend::Wgsl]).unwrap();
    runner.run(&one_case()).unwrap();
    gpu.device.destroy();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runner.run(&one_case())));
    match result {
        Ok(Err(RunError::Gpu(GpuError::Run(m)))) => assert!(!m.is_empty()),
        Ok(Err(e)) => panic!("expected a run error, got {e}"),
        Ok(Ok(_)) => panic!("a destroyed device returned results"),
        Err(_) => panic!("a destroyed device panicked"),
    }
}
