//! The conformance backends: the paths from phongkit's one WGSL source to a driver, by
//! name. Plain names: [`crate::gpu`] builds the wgpu ones and [`crate::gl`] the raw-OpenGL
//! ones, and [`crate::browser`] the Tint one; [`crate::runner`] dispatches a batch to each.

/// A path from the one WGSL source to the driver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Backend {
    /// WGSL source, translated by wgpu's own naga.
    Wgsl,
    /// naga's SPIR-V backend in phongkit, passed through to the driver untouched.
    Spirv,
    /// The exported `glsl/phong-450.glsl` inside a GLSL harness, compiled by
    /// glslangValidator, passed through.
    Glsl,
    /// The same harness with the include pasted in, compiled by Mesa's own GLSL compiler
    /// in an OpenGL 4.5 core context (raw OpenGL through EGL, [`crate::gl`]).
    Gl,
    /// The committed `glsl/phong-330.glsl` in a fragment shader, one pixel per case, in
    /// an OpenGL 3.3 core context ([`crate::gl::fragment`]).
    Gl330,
    /// The committed `glsl/phong-300es.glsl` in a fragment shader, one pixel per case, in
    /// an OpenGL ES 3.0 context ([`crate::gl::fragment`]).
    Gl300es,
    /// The WGSL source compiled by Tint (Dawn) in headless Chromium, on the browser's
    /// WebGPU (SwiftShader's Vulkan there; [`crate::browser`]).
    Browser,
}

impl Backend {
    /// Every backend, in report order.
    pub const ALL: [Backend; 7] = [
        Backend::Wgsl,
        Backend::Spirv,
        Backend::Glsl,
        Backend::Gl,
        Backend::Gl330,
        Backend::Gl300es,
        Backend::Browser,
    ];

    /// Whether it is a wgpu pipeline on the run's device ([`crate::gpu`]).
    pub fn is_wgpu(self) -> bool {
        matches!(self, Backend::Wgsl | Backend::Spirv | Backend::Glsl)
    }

    /// Whether it starts from a WGSL library (and so can run another one: a variant, a
    /// mutant) rather than the committed GLSL includes.
    pub fn is_from_wgsl(self) -> bool {
        matches!(self, Backend::Wgsl | Backend::Spirv | Backend::Browser)
    }

    /// Whether it runs on raw OpenGL ([`crate::gl`]) rather than a wgpu pipeline.
    pub fn is_gl(self) -> bool {
        matches!(self, Backend::Gl | Backend::Gl330 | Backend::Gl300es)
    }

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Wgsl => "wgsl",
            Backend::Spirv => "spirv",
            Backend::Glsl => "glsl",
            Backend::Gl => "gl",
            Backend::Gl330 => "gl-330",
            Backend::Gl300es => "gl-300es",
            Backend::Browser => "browser",
        }
    }

    /// Looks a backend up by its command-line name.
    pub fn from_name(name: &str) -> Option<Backend> {
        Backend::ALL.into_iter().find(|b| b.name() == name)
    }
}
