//! Raw OpenGL on Mesa: the committed GLSL includes (`glsl/`) compiled by the driver's own
//! GLSL compiler, with no translation in between (wgpu's GL backend would parse them with
//! naga and write new GLSL). A surfaceless EGL display (`EGL_MESA_platform_surfaceless`)
//! gives a context without a window; on a machine without a GPU, Mesa renders with
//! llvmpipe.
//!
//! [`Context`] creates one; [`compute`] runs the conformance kernel on it (the `gl`
//! conformance backend); [`fragment`] shades conformance cases in a fragment shader on the
//! GLSL 330 and ES 300 includes; [`mod@include`] compiles shaders through the
//! `GL_ARB_shading_language_include` extension.

pub mod compute;
pub mod fragment;
pub mod include;

use glow::HasContext;
use phongkit::export::GlslVersion;

/// The EGL library phongkit loads.
type Egl = khronos_egl::DynamicInstance<khronos_egl::EGL1_5>;

/// What the packages providing Mesa's EGL and OpenGL are called (Debian and Ubuntu).
pub const PACKAGES: &str = "libegl1 libegl-mesa0 libgl1-mesa-dri";

/// `EGL_PLATFORM_SURFACELESS_MESA`.
const PLATFORM_SURFACELESS: khronos_egl::Enum = 0x31DD;

/// A failure of the raw OpenGL path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GlError {
    /// libEGL, a surfaceless display, or a context of the asked version is missing.
    #[error("no OpenGL: {0}; install {PACKAGES}")]
    Missing(String),
    /// An EGL call failed.
    #[error("EGL: {0}")]
    Egl(String),
    /// A shader did not compile: the stage, the driver's log.
    #[error("the {stage} shader does not compile: {}", first_line(.log))]
    Compile {
        /// `compute`, `vertex` or `fragment`.
        stage: &'static str,
        /// The driver's info log.
        log: String,
    },
    /// A program did not link: the driver's log.
    #[error("the program does not link: {}", first_line(.0))]
    Link(String),
    /// A GL call reported an error or a result was unreadable.
    #[error("running on OpenGL: {0}")]
    Run(String),
}

/// The first non-empty line of a driver log.
fn first_line(log: &str) -> &str {
    log.lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("(no log)")
        .trim()
}

/// Which OpenGL a [`Context`] speaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Api {
    /// OpenGL 4.5 core: compute shaders and storage buffers (`glsl/phong-450.glsl`).
    Core45,
    /// OpenGL 3.3 core (`glsl/phong-330.glsl`).
    Core33,
    /// OpenGL ES 3.0 (`glsl/phong-300es.glsl`).
    Es30,
    /// OpenGL ES 3.1: compute shaders (`glsl/phong-310es.glsl`).
    Es31,
}

impl Api {
    /// (EGL API, major, minor, renderable bit, core profile).
    fn egl(self) -> (khronos_egl::Enum, i32, i32, i32, bool) {
        match self {
            Api::Core45 => (khronos_egl::OPENGL_API, 4, 5, khronos_egl::OPENGL_BIT, true),
            Api::Core33 => (khronos_egl::OPENGL_API, 3, 3, khronos_egl::OPENGL_BIT, true),
            Api::Es30 => (
                khronos_egl::OPENGL_ES_API,
                3,
                0,
                khronos_egl::OPENGL_ES3_BIT,
                false,
            ),
            Api::Es31 => (
                khronos_egl::OPENGL_ES_API,
                3,
                1,
                khronos_egl::OPENGL_ES3_BIT,
                false,
            ),
        }
    }

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Api::Core45 => "OpenGL 4.5 core",
            Api::Core33 => "OpenGL 3.3 core",
            Api::Es30 => "OpenGL ES 3.0",
            Api::Es31 => "OpenGL ES 3.1",
        }
    }
}

/// An OpenGL context (surfaceless: no window, no default framebuffer), current on the
/// thread that made it until another is made current: call [`Context::make_current`]
/// before using it when several exist. Use it on that thread only.
pub struct Context {
    /// The GL functions.
    pub gl: glow::Context,
    egl: Egl,
    display: khronos_egl::Display,
    context: khronos_egl::Context,
    api: Api,
}

impl Context {
    /// A surfaceless context for `api`, current on this thread.
    ///
    /// ```no_run
    /// use glow::HasContext;
    /// let ctx = phongkit_conform::gl::Context::new(phongkit_conform::gl::Api::Core45).unwrap();
    /// println!("{}", ctx.describe()); // e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6"
    /// ```
    pub fn new(api: Api) -> Result<Context, GlError> {
        // SAFETY: libEGL.so.1 is the system's EGL library, which follows the EGL API.
        let egl = unsafe { Egl::load_required() }
            .map_err(|e| GlError::Missing(format!("cannot load libEGL.so.1 with EGL 1.5 ({e})")))?;
        // SAFETY: DEFAULT_DISPLAY with no attributes is a valid request for this platform.
        let display = unsafe {
            egl.get_platform_display(
                PLATFORM_SURFACELESS,
                khronos_egl::DEFAULT_DISPLAY,
                &[khronos_egl::ATTRIB_NONE],
            )
        }
        .map_err(|e| GlError::Missing(format!("no surfaceless EGL display ({e})")))?;
        egl.initialize(display).map_err(|e| {
            GlError::Missing(format!("eglInitialize on the surfaceless display ({e})"))
        })?;
        let (egl_api, major, minor, renderable, core) = api.egl();
        egl.bind_api(egl_api)
            .map_err(|e| GlError::Egl(format!("eglBindAPI ({e})")))?;
        let config = egl
            .choose_first_config(
                display,
                &[
                    khronos_egl::RENDERABLE_TYPE,
                    renderable,
                    khronos_egl::SURFACE_TYPE,
                    0,
                    khronos_egl::NONE,
                ],
            )
            .map_err(|e| GlError::Egl(format!("eglChooseConfig ({e})")))?
            .ok_or_else(|| GlError::Missing(format!("no EGL config renders {}", api.name())))?;
        let mut attributes = vec![
            khronos_egl::CONTEXT_MAJOR_VERSION,
            major,
            khronos_egl::CONTEXT_MINOR_VERSION,
            minor,
        ];
        if core {
            attributes.extend([
                khronos_egl::CONTEXT_OPENGL_PROFILE_MASK,
                khronos_egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
            ]);
        }
        attributes.push(khronos_egl::NONE);
        let context = egl
            .create_context(display, config, None, &attributes)
            .map_err(|e| GlError::Missing(format!("no {} context ({e})", api.name())))?;
        egl.make_current(display, None, None, Some(context))
            .map_err(|e| GlError::Egl(format!("eglMakeCurrent without a surface ({e})")))?;
        // SAFETY: the context is current on this thread; the loader returns EGL's entry
        // points for it (null for unknown names, which glow treats as absent).
        let gl = unsafe {
            glow::Context::from_loader_function(|name| {
                egl.get_proc_address(name)
                    .map_or(std::ptr::null(), |f| f as *const std::ffi::c_void)
            })
        };
        Ok(Context {
            gl,
            egl,
            display,
            context,
            api,
        })
    }

    /// Makes this context current on this thread again (after another [`Context`] was
    /// made or used on it). Every runner calls it before its GL calls.
    pub fn make_current(&self) -> Result<(), GlError> {
        self.egl
            .make_current(self.display, None, None, Some(self.context))
            .map_err(|e| GlError::Egl(format!("eglMakeCurrent ({e})")))
    }

    /// Which API it speaks.
    pub fn api(&self) -> Api {
        self.api
    }

    /// The renderer and version strings, e.g. `llvmpipe (LLVM 15.0.6, 256 bits), 4.5
    /// (Core Profile) Mesa 22.3.6`.
    pub fn describe(&self) -> String {
        if let Err(e) = self.make_current() {
            return e.to_string();
        }
        // SAFETY: the context is current.
        unsafe {
            format!(
                "{}, {}",
                self.gl.get_parameter_string(glow::RENDERER),
                self.gl.get_parameter_string(glow::VERSION)
            )
        }
    }

    /// An EGL or GL entry point by name (for extensions glow does not wrap).
    fn proc_address(&self, name: &str) -> Option<extern "system" fn()> {
        self.egl.get_proc_address(name)
    }

    /// Compiles `source` as a shader of `kind` (`glow::COMPUTE_SHADER`, ...).
    pub fn shader(&self, kind: u32, source: &str) -> Result<glow::Shader, GlError> {
        let gl = &self.gl;
        // SAFETY: the context is current; the shader object is checked before use.
        unsafe {
            let shader = gl.create_shader(kind).map_err(GlError::Run)?;
            gl.shader_source(shader, source);
            gl.compile_shader(shader);
            self.compiled(shader, kind)
        }
    }

    /// `shader` if it compiled, else its log (and the shader is deleted).
    fn compiled(&self, shader: glow::Shader, kind: u32) -> Result<glow::Shader, GlError> {
        let gl = &self.gl;
        // SAFETY: the context is current and `shader` is one of its shaders.
        unsafe {
            if gl.get_shader_compile_status(shader) {
                return Ok(shader);
            }
            let log = gl.get_shader_info_log(shader);
            gl.delete_shader(shader);
            Err(GlError::Compile {
                stage: stage_name(kind),
                log,
            })
        }
    }

    /// Links `shaders` into a program (and deletes them). The link log is returned as
    /// well, since Mesa reports unwritten varyings only as link warnings.
    pub fn program(&self, shaders: &[glow::Shader]) -> Result<(glow::Program, String), GlError> {
        let gl = &self.gl;
        // SAFETY: the context is current and the shaders are its own, compiled.
        unsafe {
            let program = gl.create_program().map_err(GlError::Run)?;
            for &s in shaders {
                gl.attach_shader(program, s);
            }
            gl.link_program(program);
            for &s in shaders {
                gl.detach_shader(program, s);
                gl.delete_shader(s);
            }
            let log = gl.get_program_info_log(program);
            if !gl.get_program_link_status(program) {
                gl.delete_program(program);
                return Err(GlError::Link(log));
            }
            Ok((program, log))
        }
    }

    /// An RGBA32F texture of `width` x `height` texels, nearest-sampled, holding `data`
    /// (RGBA32F bytes, `width * height * 16` of them) or uninitialised. It is left bound
    /// to the active texture unit.
    pub fn rgba32f_texture(
        &self,
        width: usize,
        height: usize,
        data: Option<&[u8]>,
    ) -> Result<glow::Texture, GlError> {
        // SAFETY: the context is current (by the caller's use of it); `data` holds
        // width x height RGBA32F texels, as documented.
        unsafe {
            let max = self.gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE).max(0) as usize;
            if width > max || height > max {
                return Err(GlError::Run(format!(
                    "a {width} x {height} texture, MAX_TEXTURE_SIZE is {max}"
                )));
            }
            if data.is_some_and(|d| d.len() != width * height * 16) {
                return Err(GlError::Run("texture data of the wrong size".into()));
            }
            let gl = &self.gl;
            let t = gl.create_texture().map_err(GlError::Run)?;
            gl.bind_texture(glow::TEXTURE_2D, Some(t));
            for filter in [glow::TEXTURE_MIN_FILTER, glow::TEXTURE_MAG_FILTER] {
                gl.tex_parameter_i32(glow::TEXTURE_2D, filter, glow::NEAREST as i32);
            }
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA32F as i32,
                width as i32,
                height as i32,
                0,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelUnpackData::Slice(data),
            );
            Ok(t)
        }
    }

    /// A framebuffer drawing to `targets` (colour attachments 0, 1, ...), bound, with
    /// every attachment a draw buffer; an error if GL finds it incomplete.
    pub fn framebuffer(&self, targets: &[glow::Texture]) -> Result<glow::Framebuffer, GlError> {
        let gl = &self.gl;
        // SAFETY: the context is current; the textures are its own.
        unsafe {
            let fbo = gl.create_framebuffer().map_err(GlError::Run)?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
            let attachments: Vec<u32> = (0..targets.len() as u32)
                .map(|i| glow::COLOR_ATTACHMENT0 + i)
                .collect();
            for (&a, &t) in attachments.iter().zip(targets) {
                gl.framebuffer_texture_2d(glow::FRAMEBUFFER, a, glow::TEXTURE_2D, Some(t), 0);
            }
            gl.draw_buffers(&attachments);
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            if status != glow::FRAMEBUFFER_COMPLETE {
                gl.delete_framebuffer(fbo);
                return Err(GlError::Run(format!(
                    "the framebuffer is incomplete (0x{status:04x})"
                )));
            }
            Ok(fbo)
        }
    }

    /// Colour attachment `index` of the bound framebuffer, `width` x `height` RGBA32F
    /// pixels, row 0 at the bottom.
    pub fn read_rgba32f(
        &self,
        index: u32,
        width: usize,
        height: usize,
    ) -> Result<Vec<f32>, GlError> {
        let mut pixels = vec![0f32; width * height * 4];
        // SAFETY: the context is current; `pixels` holds width x height RGBA floats.
        unsafe {
            self.gl.read_buffer(glow::COLOR_ATTACHMENT0 + index);
            self.gl.read_pixels(
                0,
                0,
                width as i32,
                height as i32,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(bytemuck::cast_slice_mut(&mut pixels))),
            );
        }
        self.check("reading the framebuffer")?;
        Ok(pixels)
    }

    /// `Err` naming `what` if GL reports an error.
    pub fn check(&self, what: &str) -> Result<(), GlError> {
        // SAFETY: the context is current.
        let e = unsafe { self.gl.get_error() };
        if e == glow::NO_ERROR {
            Ok(())
        } else {
            Err(GlError::Run(format!("{what}: GL error 0x{e:04x}")))
        }
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
    }
}

fn stage_name(kind: u32) -> &'static str {
    match kind {
        glow::COMPUTE_SHADER => "compute",
        glow::VERTEX_SHADER => "vertex",
        glow::FRAGMENT_SHADER => "fragment",
        _ => "other",
    }
}

/// The committed include for `version` (`450`, `330`, `310es`, `300es`), with its header,
/// as a host pastes it after its own `#version` line
/// ([`phongkit::export::GlslVersion::committed_include`]).
pub fn include_text(version: &str) -> Option<&'static str> {
    GlslVersion::ALL
        .into_iter()
        .find(|v| v.target_name().strip_prefix("glsl-") == Some(version))
        .map(GlslVersion::committed_include)
}
