//! The text targets besides GLSL: WGSL (normalised by naga), MSL and HLSL.

use naga::back::{hlsl, msl, wgsl};

use super::{ExportError, check_names, front};
use crate::variant::Variant;

/// The library (`variant`) as naga writes WGSL back: normalised formatting, comments dropped.
pub fn to_wgsl(variant: Variant) -> Result<String, ExportError> {
    let (module, info) = front::library(&variant.wgsl())?;
    let text = wgsl::write_string(&module, &info, wgsl::WriterFlags::empty())
        .map_err(ExportError::backend("wgsl"))?;
    check_names("wgsl", &text)?;
    Ok(text)
}

/// Metal Shading Language (MSL 2.0) of the library: functions and structs, no entry point.
pub fn to_msl(variant: Variant) -> Result<String, ExportError> {
    let (module, info) = front::library(&variant.wgsl())?;
    let options = msl::Options {
        lang_version: (2, 0),
        ..msl::Options::default()
    };
    let (text, _) = msl::write_string(&module, &info, &options, &msl::PipelineOptions::default())
        .map_err(ExportError::backend("msl"))?;
    check_names("msl", &text)?;
    Ok(text)
}

/// HLSL (shader model 5.1) of the library: functions and structs, no entry point.
pub fn to_hlsl(variant: Variant) -> Result<String, ExportError> {
    let (module, info) = front::library(&variant.wgsl())?;
    let options = hlsl::Options {
        shader_model: hlsl::ShaderModel::V5_1,
        ..hlsl::Options::default()
    };
    let pipeline = hlsl::PipelineOptions::default();
    let mut text = String::new();
    hlsl::Writer::new(&mut text, &options, &pipeline)
        .write(&module, &info, None)
        .map_err(ExportError::backend("hlsl"))?;
    check_names("hlsl", &text)?;
    Ok(text)
}
