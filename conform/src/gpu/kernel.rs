//! The conformance kernel as wgpu pipelines, built along three independent paths to the
//! driver (the `wgsl`, `spirv` and `glsl` backends).

use std::borrow::Cow;

use super::{Gpu, GpuError};
use crate::backend::Backend;
use crate::shaders::{CONFORMANCE_GLSL, WORKGROUP_SIZE, kernel_wgsl};
use phongkit::export::GlslVersion;

/// The committed include the GLSL kernel compiles against.
const PHONG_450: &str = GlslVersion::Core450.committed_include();

const ENTRY_POINT: &str = "conformance_main";

fn shader_error(backend: Backend) -> impl Fn(String) -> GpuError {
    move |message| GpuError::Shader {
        backend: backend.name(),
        message,
    }
}

/// naga's SPIR-V of the WGSL kernel on `library` (the WGSL source of the Phong functions).
pub fn spirv_from_wgsl(library: &str) -> Result<Vec<u32>, GpuError> {
    let err = shader_error(Backend::Spirv);
    let source = kernel_wgsl(library);
    let module =
        naga::front::wgsl::parse_str(&source).map_err(|e| err(e.emit_to_string(&source)))?;
    // f16 for the `f16` variant's library (the device requests SHADER_F16 where offered).
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::SHADER_FLOAT16,
    )
    .validate(&module)
    .map_err(|e| err(e.emit_to_string(&source)))?;
    let options = naga::back::spv::Options {
        lang_version: (1, 3),
        flags: naga::back::spv::WriterFlags::empty(),
        ..Default::default()
    };
    let pipeline = naga::back::spv::PipelineOptions {
        shader_stage: naga::ShaderStage::Compute,
        entry_point: ENTRY_POINT.to_string(),
    };
    naga::back::spv::write_vec(&module, &info, &options, Some(&pipeline))
        .map_err(|e| err(e.to_string()))
}

/// glslangValidator's SPIR-V of the GLSL kernel and the committed 450 include, compiled
/// once per process.
pub fn spirv_from_glsl() -> Result<Vec<u32>, GpuError> {
    static SPIRV: std::sync::OnceLock<Result<Vec<u32>, GpuError>> = std::sync::OnceLock::new();
    SPIRV
        .get_or_init(|| spirv_from_glsl_include(PHONG_450))
        .clone()
}

/// glslangValidator's SPIR-V of the GLSL kernel `#include`-ing `include` as
/// `phong-450.glsl` (e.g. an edited copy of the committed include). A broken include is a
/// [`GpuError::Shader`] naming glslangValidator's first error.
pub fn spirv_from_glsl_include(include: &str) -> Result<Vec<u32>, GpuError> {
    // A fresh directory of a random name, created exclusively, removed when dropped.
    let dir = tempfile::Builder::new()
        .prefix("phongkit-glsl-kernel-")
        .tempdir()
        .map_err(|e| GpuError::Tool(format!("creating a temporary directory: {e}")))?;
    compile_glsl_in(dir.path(), include)
}

fn compile_glsl_in(dir: &std::path::Path, include: &str) -> Result<Vec<u32>, GpuError> {
    let io = |e: std::io::Error| {
        GpuError::Tool(format!(
            "preparing the GLSL kernel in {}: {e}",
            dir.display()
        ))
    };
    // `dir` exists: a fresh temporary directory (spirv_from_glsl_include).
    std::fs::write(dir.join("phong-450.glsl"), include).map_err(io)?;
    let src = dir.join("conformance.comp");
    std::fs::write(&src, CONFORMANCE_GLSL).map_err(io)?;
    let spv = dir.join("conformance.spv");
    let out = std::process::Command::new("glslangValidator")
        .arg(format!("-I{}", dir.display()))
        .args(["-V", "--target-env", "vulkan1.1", "-o"])
        .arg(&spv)
        .arg(&src)
        .output()
        .map_err(|e| {
            GpuError::Tool(format!(
                "cannot run glslangValidator ({e}); install it with `apt-get install glslang-tools`"
            ))
        })?;
    if !out.status.success() {
        let text = String::from_utf8_lossy(&out.stdout);
        let first_error = text
            .lines()
            .find(|l| l.contains("ERROR"))
            .unwrap_or("failed");
        return Err(shader_error(Backend::Glsl)(format!(
            "glslangValidator: {first_error}"
        )));
    }
    let bytes = std::fs::read(&spv).map_err(io)?;
    if bytes.len() % 4 != 0 {
        return Err(shader_error(Backend::Glsl)(
            "SPIR-V size is not a multiple of 4".into(),
        ));
    }
    Ok(bytes
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect())
}

/// The bind group layout every backend's pipeline shares (see `src/shaders/conformance.wgsl`).
pub(super) fn bind_group_layout(gpu: &Gpu) -> wgpu::BindGroupLayout {
    let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let uniform = wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    gpu.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("conformance"),
            entries: &[
                uniform,
                storage(1, true),
                storage(2, true),
                storage(3, true),
                storage(4, true),
                storage(5, false),
            ],
        })
}

/// The compute pipeline of one wgpu backend: `wgsl` and `spirv` on `library` (the WGSL
/// Phong functions); `glsl` on the committed `glsl/phong-450.glsl` (`library` unused).
pub(super) fn pipeline(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    backend: Backend,
    library: &str,
) -> Result<wgpu::ComputePipeline, GpuError> {
    if !backend.is_wgpu() {
        return Err(shader_error(backend)(format!(
            "the {} backend is not a wgpu pipeline",
            backend.name()
        )));
    }
    let passthrough = wgpu::Features::PASSTHROUGH_SHADERS;
    if backend != Backend::Wgsl && !gpu.device.features().contains(passthrough) {
        // A caller's device (Gpu::from_device) may lack it; wgpu would not say why.
        return Err(shader_error(backend)(
            "the device lacks Features::PASSTHROUGH_SHADERS, which the SPIR-V backends \
             need: request it when creating the device"
                .into(),
        ));
    }
    let device = &gpu.device;
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = match backend {
        Backend::Wgsl => device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("conformance-wgsl"),
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(kernel_wgsl(library))),
        }),
        _ => {
            let words = if backend == Backend::Spirv {
                spirv_from_wgsl(library)?
            } else {
                spirv_from_glsl()?
            };
            let entry = [wgpu::PassthroughShaderEntryPoint {
                name: Cow::Borrowed(if backend == Backend::Spirv {
                    ENTRY_POINT
                } else {
                    "main"
                }),
                workgroup_size: (WORKGROUP_SIZE, 1, 1),
            }];
            // SAFETY: the SPIR-V comes from naga or glslang, was validated by them, and
            // its bindings match `layout` (checked by tests/layout.rs and the GPU tests).
            unsafe {
                device.create_shader_module_passthrough(wgpu::ShaderModuleDescriptorPassthrough {
                    label: Some(backend.name()),
                    entry_points: Cow::Borrowed(&entry),
                    spirv: Some(Cow::Owned(words)),
                    ..Default::default()
                })
            }
        }
    };
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("conformance"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(backend.name()),
        layout: Some(&pipeline_layout),
        module: &module,
        entry_point: Some(if backend == Backend::Glsl {
            "main"
        } else {
            ENTRY_POINT
        }),
        compilation_options: Default::default(),
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(shader_error(backend)(e.to_string()));
    }
    Ok(pipeline)
}
