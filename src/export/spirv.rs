//! SPIR-V: naga's SPIR-V backend on the library, and a disassembly through `spirv-dis`.

use naga::back::spv;

use super::{ExportError, front};
use crate::variant::Variant;

/// A SPIR-V 1.3 module of the library (`variant`), with an `OpName` for every struct, member and
/// function. It has no entry point, so naga declares the `Linkage` capability; naga writes
/// no `LinkageAttributes`, so the module is for inspection and tooling, not for
/// `spirv-link` (a runnable kernel is built from the WGSL with its own entry point).
pub fn to_spirv(variant: Variant) -> Result<Vec<u32>, ExportError> {
    let (module, info) = front::library(&variant.wgsl())?;
    let options = spv::Options {
        lang_version: (1, 3),
        flags: spv::WriterFlags::DEBUG,
        ..spv::Options::default()
    };
    spv::write_vec(&module, &info, &options, None).map_err(ExportError::backend("spirv"))
}

/// The module's bytes, little-endian, as a `.spv` file holds them.
pub fn to_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// SPIR-V assembly text of a module, written by `spirv-dis` (package `spirv-tools`).
pub fn disassemble(words: &[u32]) -> Result<String, ExportError> {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let missing = |e: std::io::Error| ExportError::ToolMissing {
        source: std::sync::Arc::new(e),
    };
    let mut child = Command::new("spirv-dis")
        .args(["--raw-id", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(missing)?;
    let mut stdin = child.stdin.take().expect("stdin is piped");
    stdin.write_all(&to_bytes(words)).map_err(missing)?;
    drop(stdin);
    let out = child.wait_with_output().map_err(missing)?;
    if !out.status.success() {
        return Err(ExportError::Tool(
            String::from_utf8_lossy(&out.stderr).trim().to_string(),
        ));
    }
    String::from_utf8(out.stdout)
        .map_err(|e| ExportError::Tool(format!("it wrote non-UTF-8 text: {e}")))
}
