//! The GPU runner: one wgpu device on lavapipe (Mesa's CPU Vulkan driver) per process, and
//! the conformance kernel built along three independent paths to the driver.
//!
//! The glue is thin: [`Gpu`] is the caller's device or one opened here, `kernel` builds pipelines, and
//! [`Runner`] uploads a batch once and dispatches it on each backend.

mod device;
mod kernel;
mod readback;
mod runner;
pub(crate) mod scene;

use std::fmt;

pub use device::{Adapter, Gpu};
pub use kernel::{Backend, CONFORMANCE_GLSL, CONFORMANCE_WGSL, spirv_from_glsl_include};
pub use readback::{read_buffer, read_texture};
pub use runner::{BackendResults, Batch, Runner, check_limits, max_cases};
pub use scene::{SceneKernel, TimedColors, scene_bind_group_layout_entries, scene_buffers};

/// A GPU step that failed, naming the step.
#[derive(Debug, Clone, PartialEq)]
pub enum GpuError {
    /// No Vulkan CPU adapter (lavapipe) was found.
    NoAdapter(String),
    /// The device could not be created.
    Device(String),
    /// A shader failed to translate or compile.
    Shader {
        /// Which backend.
        backend: &'static str,
        /// What failed.
        message: String,
    },
    /// An external compiler (glslangValidator) is missing or failed.
    Tool(String),
    /// A dispatch, copy or buffer map failed, or the device was lost.
    Run(String),
    /// The batch does not fit the device's limits.
    Limit(String),
    /// The lights (or the buffers) do not fit the scene shader's features.
    Scene(phongkit::specialise::SpecialiseError),
    /// The `gl` backend (raw OpenGL) failed.
    Gl(crate::gl::GlError),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(m) => write!(f, "no GPU adapter: {m}"),
            GpuError::Device(m) => write!(f, "creating the GPU device: {m}"),
            GpuError::Shader { backend, message } => {
                write!(f, "building the {backend} kernel: {message}")
            }
            GpuError::Tool(m) => f.write_str(m),
            GpuError::Run(m) => write!(f, "running on the GPU: {m}"),
            GpuError::Limit(m) => write!(f, "device limit: {m}"),
            GpuError::Scene(e) => write!(f, "the scene does not fit the shader: {e}"),
            GpuError::Gl(e) => write!(f, "the gl backend: {e}"),
        }
    }
}

impl std::error::Error for GpuError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            GpuError::Scene(e) => Some(e),
            GpuError::Gl(e) => Some(e),
            _ => None,
        }
    }
}

impl From<crate::gl::GlError> for GpuError {
    fn from(e: crate::gl::GlError) -> GpuError {
        GpuError::Gl(e)
    }
}

impl From<phongkit::specialise::SpecialiseError> for GpuError {
    fn from(e: phongkit::specialise::SpecialiseError) -> GpuError {
        GpuError::Scene(e)
    }
}
