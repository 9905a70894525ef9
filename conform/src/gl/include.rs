//! Shaders that `#include` the committed GLSL files through
//! `GL_ARB_shading_language_include` (desktop GL; Mesa has it): the host registers each
//! include as a named string whose name starts with `/` (`glNamedStringARB`), the shader
//! says `#extension GL_ARB_shading_language_include : require` and
//! `#include "phong-330.glsl"`, and it is compiled with `glCompileShaderIncludeARB` and a
//! search path. Mesa refuses `/` itself as a search path (GL_INVALID_VALUE), so phongkit
//! registers the files under `/phongkit`; an absolute `#include "/phongkit/phong-330.glsl"`
//! needs no search path and compiles with plain `glCompileShader`. glow wraps neither
//! call, so they are loaded from EGL by name.

use std::ffi::{CString, c_char};

use glow::HasContext;

use super::{Context, GlError};

/// `GL_SHADER_INCLUDE_ARB`.
const SHADER_INCLUDE: u32 = 0x8DAE;

/// The extension's name.
pub const EXTENSION: &str = "GL_ARB_shading_language_include";

/// `glNamedStringARB(type, namelen, name, stringlen, string)`.
type NamedString = extern "system" fn(u32, i32, *const c_char, i32, *const c_char);
/// `glCompileShaderIncludeARB(shader, count, path, length)`.
type CompileShaderInclude = extern "system" fn(u32, i32, *const *const c_char, *const i32);

impl Context {
    /// Whether the context has [`EXTENSION`].
    pub fn has_shader_include(&self) -> bool {
        self.gl.supported_extensions().contains(EXTENSION)
    }

    /// Registers `text` as the include `name` (which must start with `/`).
    pub fn named_string(&self, name: &str, text: &str) -> Result<(), GlError> {
        let f: NamedString = self.include_entry("glNamedStringARB")?;
        if !name.starts_with('/') {
            return Err(GlError::Run(format!(
                "include name `{name}`: ARB include names start with `/`"
            )));
        }
        let (name_c, text_c) = (c_string(name)?, c_string(text)?);
        f(
            SHADER_INCLUDE,
            name.len() as i32,
            name_c.as_ptr(),
            text.len() as i32,
            text_c.as_ptr(),
        );
        self.check("glNamedStringARB")
    }

    /// Compiles `source`, whose `#include "/..."` lines name strings registered with
    /// [`Context::named_string`], searching `paths`.
    pub fn shader_with_includes(
        &self,
        kind: u32,
        source: &str,
        paths: &[&str],
    ) -> Result<glow::Shader, GlError> {
        let compile: CompileShaderInclude = self.include_entry("glCompileShaderIncludeARB")?;
        let paths: Vec<CString> = paths
            .iter()
            .map(|p| c_string(p))
            .collect::<Result<_, _>>()?;
        let pointers: Vec<*const c_char> = paths.iter().map(|p| p.as_ptr()).collect();
        let gl = &self.gl;
        // SAFETY: the context is current; `pointers` outlives the call and holds
        // null-terminated strings (length null: the GL reads to the terminator).
        unsafe {
            let shader = gl.create_shader(kind).map_err(GlError::Run)?;
            gl.shader_source(shader, source);
            compile(
                shader.0.get(),
                pointers.len() as i32,
                pointers.as_ptr(),
                std::ptr::null(),
            );
            // Mesa reports a bad search path (`/` itself) as GL_INVALID_VALUE, not in the log.
            if let Err(e) = self.check("glCompileShaderIncludeARB") {
                gl.delete_shader(shader);
                return Err(e);
            }
            self.compiled(shader, kind)
        }
    }

    /// An ARB include entry point, or an error naming the extension.
    fn include_entry<F: Copy>(&self, name: &str) -> Result<F, GlError> {
        if !self.has_shader_include() {
            return Err(GlError::Missing(format!(
                "{} has no {EXTENSION}",
                self.api.name()
            )));
        }
        let f = self
            .proc_address(name)
            .ok_or_else(|| GlError::Missing(format!("no {name}")))?;
        assert_eq!(std::mem::size_of::<F>(), std::mem::size_of_val(&f));
        // SAFETY: F is the extension's signature for `name` (the types above), and a
        // function pointer of one signature may be transmuted to another of the same size.
        Ok(unsafe { std::mem::transmute_copy::<extern "system" fn(), F>(&f) })
    }
}

fn c_string(s: &str) -> Result<CString, GlError> {
    CString::new(s).map_err(|_| GlError::Run("a NUL byte in a shader string".into()))
}
