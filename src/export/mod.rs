//! Translation of the WGSL library into every target, with naga.
//!
//! The flow is naga's: `front` parses and validates `wgsl/phong.wgsl` (plus, for the
//! backends that need one, a throw-away entry point); each backend module writes one
//! target; [`check_names`] fails the export when naga renamed a public name.

mod front;
mod glsl;
pub mod interface;
pub mod npm;
mod scene;
mod spirv;
mod text;

use std::sync::Arc;

use crate::variant::Variant;

pub use front::validate;
pub use glsl::{GlslVersion, INCLUDE_GUARD, NAGA_VERSION, to_glsl};
pub use scene::{scene_glsl, scene_module, scene_shader};
pub use spirv::{disassemble, to_bytes as spirv_bytes, to_spirv};
pub use text::{to_hlsl, to_msl, to_wgsl};

/// Something the export cannot do. naga's errors (and std's) are kept as
/// [`std::error::Error::source`]; [`ExportError::pretty`] renders naga's diagnostic for a
/// person.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ExportError {
    /// WGSL that does not parse (`what` names it: the library, a scene shader).
    #[error("{what} does not parse: {}", .source.message())]
    Parse {
        /// Which source.
        what: &'static str,
        /// The source, for [`ExportError::pretty`].
        wgsl: Arc<str>,
        /// naga's parse error.
        source: Box<naga::front::wgsl::ParseError>,
    },
    /// WGSL that parses but does not validate.
    #[error("{what} does not validate: {source}")]
    Validate {
        /// Which source.
        what: &'static str,
        /// The source, for [`ExportError::pretty`].
        wgsl: Arc<str>,
        /// naga's validation error, with its spans.
        source: Box<naga::WithSpan<naga::valid::ValidationError>>,
    },
    /// A naga backend failed.
    #[error("{target} backend: {source}")]
    Backend {
        /// Which target.
        target: &'static str,
        /// naga's error.
        source: Arc<dyn std::error::Error + Send + Sync>,
    },
    /// naga's output is not what phongkit ships.
    #[error("{target} backend: {problem}")]
    Output {
        /// Which target.
        target: &'static str,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// naga renamed or dropped a public name of the library.
    #[error(
        "{target}: public name `{name}` is not in naga's output verbatim (renamed by the backend?)"
    )]
    MissingName {
        /// Which target.
        target: &'static str,
        /// The public name that is not in the output verbatim.
        name: &'static str,
    },
    /// `spirv-dis` could not be run.
    #[error("cannot run spirv-dis ({source}); install it with `apt-get install spirv-tools`")]
    ToolMissing {
        /// Why.
        source: Arc<std::io::Error>,
    },
    /// `spirv-dis` failed, or wrote something other than text.
    #[error("spirv-dis failed: {0}")]
    Tool(String),
    /// The target cannot express the request (e.g. a compute shader in GLSL 330).
    #[error("{0}")]
    Unsupported(String),
}

impl ExportError {
    /// A backend error of `target`, naga's error kept as its source.
    pub(crate) fn backend<E: std::error::Error + Send + Sync + 'static>(
        target: &'static str,
    ) -> impl Fn(E) -> ExportError {
        move |source| ExportError::Backend {
            target,
            source: Arc::new(source),
        }
    }

    /// The error for a person: for WGSL that does not parse or validate, naga's
    /// diagnostic with the source lines it points at (several lines); otherwise the
    /// one-line message.
    ///
    /// ```
    /// use phongkit::export::ExportError;
    /// use phongkit::specialise::{SceneFeatures, Stage, scene_wgsl};
    ///
    /// // A parse error, as naga reports it, kept as the error's source.
    /// let e = phongkit::export::validate("the user's shader", "fn f( {").unwrap_err();
    /// assert!(matches!(e, ExportError::Parse { .. }));
    /// assert!(std::error::Error::source(&e).is_some());
    /// assert!(!e.to_string().contains('\n'));
    /// assert!(e.pretty().contains("fn f( {"), "{}", e.pretty());
    /// # let _ = (SceneFeatures::GENERIC, Stage::Compute, scene_wgsl);
    /// ```
    pub fn pretty(&self) -> String {
        match self {
            ExportError::Parse { wgsl, source, .. } => source.emit_to_string(wgsl),
            ExportError::Validate { wgsl, source, .. } => source.emit_to_string(wgsl),
            other => other.to_string(),
        }
    }
}

/// Every export target, by its command-line name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The library as naga writes WGSL back (normalised, flattened).
    Wgsl,
    /// A GLSL include for one version.
    Glsl(GlslVersion),
    /// A SPIR-V module of the library.
    Spirv,
    /// Metal Shading Language.
    Msl,
    /// HLSL (shader model 5.1).
    Hlsl,
}

impl Target {
    /// All targets, in the order the CLI lists them.
    pub const ALL: [Target; 8] = [
        Target::Wgsl,
        Target::Glsl(GlslVersion::Core330),
        Target::Glsl(GlslVersion::Core450),
        Target::Glsl(GlslVersion::Es300),
        Target::Glsl(GlslVersion::Es310),
        Target::Spirv,
        Target::Msl,
        Target::Hlsl,
    ];

    /// The command-line name, e.g. `glsl-300es`.
    pub fn name(self) -> &'static str {
        match self {
            Target::Wgsl => "wgsl",
            Target::Glsl(v) => v.target_name(),
            Target::Spirv => "spirv",
            Target::Msl => "msl",
            Target::Hlsl => "hlsl",
        }
    }

    /// Looks a target up by its command-line name.
    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }
}

/// What an export produced.
#[derive(Clone, Debug, PartialEq)]
pub enum Exported {
    /// Shader source text.
    Text(String),
    /// A SPIR-V module, as words.
    Spirv(Vec<u32>),
}

/// Fails with [`ExportError::Unsupported`] where naga cannot write `variant` in `target`:
/// naga 30's GLSL backend has no f16 scalars, so the `f16` variant has no GLSL.
pub fn check_supported(variant: Variant, target: Target) -> Result<(), ExportError> {
    if variant == Variant::F16 && matches!(target, Target::Glsl(_)) {
        return Err(ExportError::Unsupported(format!(
            "{}: naga {NAGA_VERSION}'s GLSL backend has no f16; export the f16 variant to wgsl, spirv, msl or hlsl",
            target.name()
        )));
    }
    Ok(())
}

/// Translates the library (`variant`) into `target`.
///
/// ```
/// use phongkit::export::{Exported, Target, export};
/// use phongkit::variant::Variant;
///
/// let Exported::Spirv(words) = export(Variant::Precise, Target::Spirv).unwrap() else {
///     panic!("SPIR-V is binary");
/// };
/// assert_eq!(words[0], 0x0723_0203); // the SPIR-V magic number
/// let Exported::Text(msl) = export(Variant::Stable, Target::Msl).unwrap() else {
///     panic!("MSL is text");
/// };
/// assert!(msl.contains("phong_safe_normalize"));
/// ```
pub fn export(variant: Variant, target: Target) -> Result<Exported, ExportError> {
    Ok(match target {
        Target::Wgsl => Exported::Text(to_wgsl(variant)?),
        Target::Glsl(v) => Exported::Text(to_glsl(variant, v)?),
        Target::Spirv => Exported::Spirv(to_spirv(variant)?),
        Target::Msl => Exported::Text(to_msl(variant)?),
        Target::Hlsl => Exported::Text(to_hlsl(variant)?),
    })
}

/// Whether `word` stands in `text` as a whole identifier.
fn has_identifier(text: &str, word: &str) -> bool {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    text.match_indices(word).any(|(i, _)| {
        let before = text[..i].chars().next_back();
        let after = text[i + word.len()..].chars().next();
        !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
    })
}

/// Fails with the first public name of [`crate::PUBLIC_NAMES`] that is not in `text`
/// as a whole identifier.
pub fn check_names(target: &'static str, text: &str) -> Result<(), ExportError> {
    match crate::PUBLIC_NAMES
        .iter()
        .find(|name| !has_identifier(text, name))
    {
        Some(name) => Err(ExportError::MissingName { target, name }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_match_whole_words_only() {
        assert!(has_identifier("vec3 phong_spot(x)", "phong_spot"));
        assert!(!has_identifier("vec3 phong_spot_factor(x)", "phong_spot"));
        assert!(!has_identifier("vec3 phong_spot_(x)", "phong_spot"));
        assert!(!has_identifier("xphong_spot", "phong_spot"));
    }

    #[test]
    fn a_renamed_name_is_reported() {
        let text = crate::WGSL.replace("phong_saturate", "phong_saturate_");
        assert!(matches!(
            check_names("test", &text),
            Err(ExportError::MissingName {
                target: "test",
                name: "phong_saturate"
            })
        ));
        check_names("test", crate::WGSL).unwrap();
    }

    #[test]
    fn target_names_round_trip() {
        for t in Target::ALL {
            assert_eq!(Target::from_name(t.name()), Some(t));
        }
        assert_eq!(Target::from_name("glsl-460"), None);
    }
}
