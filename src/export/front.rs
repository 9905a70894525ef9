//! The front of the export pipeline: WGSL text to a validated naga module.

use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};

use super::ExportError;

/// Name of the throw-away entry point added for the backends that require one.
pub(super) const ENTRY_POINT: &str = "phongkit_export_entry";

/// A vertex entry point that calls nothing: naga's GLSL backend refuses modules without
/// an entry point, and still writes every function and struct of the module.
const VERTEX_ENTRY: &str = "\n@vertex\nfn phongkit_export_entry() -> @builtin(position) vec4f {\n    return vec4f(0.0);\n}\n";

/// Parses and validates WGSL source.
pub(super) fn parse(source: &str) -> Result<(naga::Module, ModuleInfo), ExportError> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| ExportError::Source(e.emit_to_string(source).replace('\n', " ")))?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .map_err(|e| ExportError::Source(e.emit_to_string(source).replace('\n', " ")))?;
    Ok((module, info))
}

/// The library (WGSL `source`: the default or a variant's) alone.
pub(super) fn library(source: &str) -> Result<(naga::Module, ModuleInfo), ExportError> {
    parse(source)
}

/// The library plus the throw-away vertex entry point [`ENTRY_POINT`].
pub(super) fn library_with_entry(source: &str) -> Result<(naga::Module, ModuleInfo), ExportError> {
    parse(&format!("{source}{VERTEX_ENTRY}"))
}
