//! GLSL includes: naga's GLSL output of the library, made into an include file.
//!
//! naga's GLSL backend has no library mode, so the library is written with a throw-away
//! vertex entry point; the `#version`, `#extension` and `precision` lines and `void main`
//! are then dropped and an include guard is put around what is left.

use naga::back::glsl;

use super::{ExportError, check_names, front};
use crate::variant::Variant;

/// The GLSL versions phongkit exports includes for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GlslVersion {
    /// `#version 330 core` (OpenGL 3.3).
    Core330,
    /// `#version 450 core` (OpenGL 4.5, Vulkan GLSL).
    Core450,
    /// `#version 300 es` (OpenGL ES 3.0, WebGL 2).
    Es300,
    /// `#version 310 es` (OpenGL ES 3.1).
    Es310,
}

impl GlslVersion {
    /// Every version, in the order of the committed files.
    pub const ALL: [GlslVersion; 4] = [
        GlslVersion::Core330,
        GlslVersion::Core450,
        GlslVersion::Es300,
        GlslVersion::Es310,
    ];

    /// The export target name, e.g. `glsl-300es`.
    pub fn target_name(self) -> &'static str {
        match self {
            GlslVersion::Core330 => "glsl-330",
            GlslVersion::Core450 => "glsl-450",
            GlslVersion::Es300 => "glsl-300es",
            GlslVersion::Es310 => "glsl-310es",
        }
    }

    /// The committed include's file name, e.g. `phong-300es.glsl`.
    pub fn file_name(self) -> &'static str {
        match self {
            GlslVersion::Core330 => "phong-330.glsl",
            GlslVersion::Core450 => "phong-450.glsl",
            GlslVersion::Es300 => "phong-300es.glsl",
            GlslVersion::Es310 => "phong-310es.glsl",
        }
    }

    /// The committed include (`glsl/<file_name>`, header included), as a host pastes it
    /// after its own `#version` line. A test (`phongkit-conform`'s export tests) fails
    /// when it is not what [`to_glsl`] of [`Variant::Precise`] writes now.
    ///
    /// ```
    /// use phongkit::export::GlslVersion;
    /// assert!(GlslVersion::Core330.committed_include().contains("phong_point("));
    /// ```
    pub const fn committed_include(self) -> &'static str {
        match self {
            GlslVersion::Core330 => include_str!("../../glsl/phong-330.glsl"),
            GlslVersion::Core450 => include_str!("../../glsl/phong-450.glsl"),
            GlslVersion::Es300 => include_str!("../../glsl/phong-300es.glsl"),
            GlslVersion::Es310 => include_str!("../../glsl/phong-310es.glsl"),
        }
    }

    /// The `#version` line a host shader must start with.
    pub fn version_line(self) -> &'static str {
        match self {
            GlslVersion::Core330 => "#version 330 core",
            GlslVersion::Core450 => "#version 450 core",
            GlslVersion::Es300 => "#version 300 es",
            GlslVersion::Es310 => "#version 310 es",
        }
    }

    fn naga_version(self) -> glsl::Version {
        match self {
            GlslVersion::Core330 => glsl::Version::Desktop(330),
            GlslVersion::Core450 => glsl::Version::Desktop(450),
            GlslVersion::Es300 => glsl::Version::new_gles(300),
            GlslVersion::Es310 => glsl::Version::new_gles(310),
        }
    }
}

/// naga's complete GLSL shader (library + throw-away entry point) for `version`.
fn naga_glsl(variant: Variant, version: GlslVersion) -> Result<String, ExportError> {
    let (module, info) = front::library_with_entry(&variant.wgsl())?;
    let options = glsl::Options {
        version: version.naga_version(),
        writer_flags: glsl::WriterFlags::empty(),
        ..glsl::Options::default()
    };
    let pipeline = glsl::PipelineOptions {
        shader_stage: naga::ShaderStage::Vertex,
        entry_point: front::ENTRY_POINT.to_string(),
        multiview: None,
    };
    let backend_error = ExportError::backend::<glsl::Error>(version.target_name());
    let mut out = String::new();
    let mut writer = glsl::Writer::new(
        &mut out,
        &module,
        &info,
        &options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .map_err(&backend_error)?;
    writer.write().map_err(backend_error)?;
    Ok(out)
}

/// Drops the shader-only parts of naga's output: directives and `void main`.
fn strip_shader_parts(glsl: &str) -> String {
    let mut out = Vec::new();
    let mut in_main = false;
    for line in glsl.lines() {
        if in_main {
            in_main = line != "}";
            continue;
        }
        if line.starts_with("void main(") {
            in_main = !line.ends_with('}');
            continue;
        }
        if line.starts_with("#version")
            || line.starts_with("#extension")
            || line.starts_with("precision ")
        {
            continue;
        }
        out.push(line);
    }
    // Trim the blank lines left at either end.
    let text = out.join("\n");
    format!("{}\n", text.trim_matches('\n'))
}

/// The include guard macro of every GLSL include.
pub const INCLUDE_GUARD: &str = "PHONGKIT_PHONG_GLSL";

/// The GLSL include of the library (`variant`) for `version`: a generated-file header, an include
/// guard, and naga's structs and functions, with every public name verbatim.
///
/// The include has no `#version`, `#extension` or `precision` line: the host shader
/// supplies them (ES shaders need `precision highp float;` before the include).
///
/// ```
/// use phongkit::export::{GlslVersion, to_glsl};
/// use phongkit::variant::Variant;
///
/// let include = to_glsl(Variant::Precise, GlslVersion::Core330).unwrap();
/// assert!(include.contains("vec3 phong_point(PhongPointLight"));
/// // The committed include is this text (a test fails when it is stale).
/// assert_eq!(include, std::fs::read_to_string("glsl/phong-330.glsl").unwrap());
/// ```
pub fn to_glsl(variant: Variant, version: GlslVersion) -> Result<String, ExportError> {
    super::check_supported(variant, super::Target::Glsl(version))?;
    let body = strip_shader_parts(&naga_glsl(variant, version)?);
    if body.contains("main(") {
        return Err(ExportError::Output {
            target: version.target_name(),
            problem: "naga's output still has an entry point after stripping `void main`",
        });
    }
    check_names(version.target_name(), &body)?;
    Ok(format!(
        "// Generated from {origin} by `phongkit export {variant_arg}--target {target}` (naga {naga}). Do not edit.\n\
         // {refresh}\n\
         // Host shader: start with `{version_line}`{precision}, then include this file.\n\
         #ifndef {INCLUDE_GUARD}\n\
         #define {INCLUDE_GUARD}\n\n\
         {body}\n\
         #endif // {INCLUDE_GUARD}\n",
        target = version.target_name(),
        origin = match variant.file() {
            Some(file) => format!("wgsl/phong.wgsl with {file}"),
            None => "wgsl/phong.wgsl".into(),
        },
        variant_arg = match variant {
            Variant::Precise => String::new(),
            v => format!("--variant {} ", v.name()),
        },
        refresh = match variant {
            Variant::Precise =>
                "Refresh every include with `phongkit export --all --out-dir glsl`.",
            _ => "Refresh it with the same command.",
        },
        naga = NAGA_VERSION,
        version_line = version.version_line(),
        precision = match version {
            GlslVersion::Es300 | GlslVersion::Es310 => " and `precision highp float;`",
            _ => "",
        },
    ))
}

/// The naga version the exports are made with (pinned in Cargo.toml).
pub const NAGA_VERSION: &str = "30.0.2";
