//! The wgpu glue: the device (the caller's, or one opened here), the conformance kernel as
//! wgpu pipelines along three paths to the driver, and scene kernels. Thin: the maths is
//! phongkit's, the batch layout is [`phongkit::layout::Batch`], and
//! [`crate::runner::Runner`] drives a conformance run.

mod device;
pub(crate) mod dispatch;
mod kernel;
mod readback;
pub(crate) mod scene;
mod timing;

pub use device::{Adapter, Driver, Gpu};
pub use kernel::spirv_from_glsl_include;
pub use readback::{read_buffer, read_texture};
pub use scene::{SceneKernel, TimedColors, scene_bind_group_layout_entries, scene_buffers};
pub(crate) use timing::timed_dispatch;

/// A GPU step that failed, naming the step.
#[derive(Debug, Clone, thiserror::Error)]
pub enum GpuError {
    /// No Vulkan CPU adapter (lavapipe) was found.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The device could not be created.
    #[error("creating the GPU device: {0}")]
    Device(String),
    /// A shader failed to translate or compile (wgpu's or naga's message).
    #[error("building the {backend} kernel: {message}")]
    Shader {
        /// Which backend.
        backend: &'static str,
        /// What failed.
        message: String,
    },
    /// An external compiler (glslangValidator) is missing or failed.
    #[error("{0}")]
    Tool(String),
    /// A dispatch, copy or buffer map failed, or the device was lost.
    #[error("running on the GPU: {0}")]
    Run(String),
    /// The batch does not fit the device's limits.
    #[error("device limit: {0}")]
    Limit(String),
    /// The lights (or the buffers) do not fit the scene shader's features.
    #[error("the scene does not fit the shader: {0}")]
    Scene(#[from] phongkit::specialise::SpecialiseError),
    /// phongkit's export could not write the scene shader.
    #[error(transparent)]
    Export(#[from] phongkit::export::ExportError),
}
