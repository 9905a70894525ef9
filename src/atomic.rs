//! Atomic file output: write a temporary file beside the target, then rename it over the
//! target, so a reader (or an interrupted run) sees the old file or the new one, never a
//! torn one.

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically. The temporary file lives in the same directory
/// (a rename across file systems would not be atomic) and is removed on failure.
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
