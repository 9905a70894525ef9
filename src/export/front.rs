//! The front of the export pipeline: WGSL text to a validated naga module.

use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};

use super::ExportError;

/// Name of the throw-away entry point added for the backends that require one.
pub(super) const ENTRY_POINT: &str = "phongkit_export_entry";

/// A vertex entry point that calls nothing: naga's GLSL backend refuses modules without
/// an entry point, and still writes every function and struct of the module.
const VERTEX_ENTRY: &str = "\n@vertex\nfn phongkit_export_entry() -> @builtin(position) vec4f {\n    return vec4f(0.0);\n}\n";

/// Parses and validates WGSL `source` (`what` names it in an error).
pub(super) fn parse(
    what: &'static str,
    source: &str,
) -> Result<(naga::Module, ModuleInfo), ExportError> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| ExportError::Parse {
        what,
        wgsl: source.into(),
        source: Box::new(e),
    })?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .map_err(|e| ExportError::Validate {
            what,
            wgsl: source.into(),
            source: Box::new(e),
        })?;
    Ok((module, info))
}

/// Parses and validates a WGSL shader of your own (the library prepended, say) with every
/// validation flag and capability, as phongkit's exports are; `what` names it in an
/// error, and [`ExportError::pretty`] shows naga's diagnostic.
pub fn validate(what: &'static str, wgsl: &str) -> Result<naga::Module, ExportError> {
    parse(what, wgsl).map(|(module, _)| module)
}

/// The library (WGSL `source`: the default or a variant's) alone.
pub(super) fn library(source: &str) -> Result<(naga::Module, ModuleInfo), ExportError> {
    parse("the library", source)
}

/// The library plus the throw-away vertex entry point [`ENTRY_POINT`].
pub(super) fn library_with_entry(source: &str) -> Result<(naga::Module, ModuleInfo), ExportError> {
    parse("the library", &format!("{source}{VERTEX_ENTRY}"))
}
