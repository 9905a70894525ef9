//! Output files. A regular file (or a new one) is replaced atomically: the bytes go to a
//! temporary file beside the target, created exclusively under a random name, synced, then
//! renamed over the target, so a reader, an interrupted run or a concurrent writer sees
//! the old file or a whole new one, never a torn one. A symbolic link is followed and its
//! target replaced the same way. A path that exists and is not a regular file (a device
//! such as `/dev/null` or `/dev/stdout`, a FIFO) is written directly, never replaced;
//! a directory is refused.
//!
//! What a killed run leaves behind: the target is the old file or the new one; at most
//! the temporaries (`.NAME.XXXXXX.phongkit-tmp`) of the files it was writing at that
//! moment, which the next write of the same file removes once they are older than
//! [`STALE_AFTER`] (a write takes milliseconds: older ones have no live writer).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The suffix of every temporary file.
pub const TEMP_SUFFIX: &str = ".phongkit-tmp";

/// Age after which a temporary of the same target is a killed run's leftover.
pub const STALE_AFTER: Duration = Duration::from_secs(600);

/// Where a write goes.
enum Target {
    /// Replace this regular (or absent) file atomically.
    Replace(PathBuf),
    /// Write into this existing special file (device, FIFO) as it is.
    Special(PathBuf),
}

fn invalid(message: &str) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

/// Resolves `path` to where its bytes go, without touching anything.
fn target(path: &Path) -> std::io::Result<Target> {
    if path.as_os_str().is_empty() {
        return Err(invalid("empty path"));
    }
    match std::fs::metadata(path) {
        // Following every link, the kernel's own (`/dev/stdout` -> `/proc/self/fd/1`) too.
        Ok(m) if m.is_dir() => Err(invalid("is a directory")),
        Ok(m) if !m.is_file() => Ok(Target::Special(path.to_path_buf())),
        // A regular file behind a descriptor (`--out /dev/stdout > file`): the shell's
        // file, written in place like any descriptor.
        Ok(_) if path.starts_with("/dev") || path.starts_with("/proc") => {
            Ok(Target::Special(path.to_path_buf()))
        }
        Ok(_) => Ok(Target::Replace(std::fs::canonicalize(path)?)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => new_file(path),
        Err(e) => Err(e),
    }
}

/// Where a path that names no existing file is created: at the end of its chain of
/// symbolic links (a dangling link creates its target), in a directory that exists.
fn new_file(path: &Path) -> std::io::Result<Target> {
    let mut resolved = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&resolved) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&resolved)?;
                resolved = parent(&resolved).join(link);
            }
            Ok(_) => return target(&resolved),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if resolved.file_name().is_none() {
                    return Err(invalid("not a file path"));
                }
                return match std::fs::metadata(parent(&resolved)) {
                    Ok(m) if m.is_dir() => Ok(Target::Replace(resolved)),
                    Ok(_) => Err(invalid("its directory is not a directory")),
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(std::io::Error::new(
                        e.kind(),
                        "its directory does not exist",
                    )),
                    Err(e) => Err(e),
                };
            }
            Err(e) => return Err(e),
        }
    }
    Err(invalid("too many levels of symbolic links"))
}

/// The directory of `path` (`.` for a bare name).
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks, before any work, that `path` can be written: it is a regular file, a special
/// file or absent with an existing directory, and not a directory. Creates nothing.
pub fn check(path: &Path) -> std::io::Result<()> {
    match target(path)? {
        Target::Replace(p) => {
            let dir = parent(&p);
            let m = std::fs::metadata(dir)?;
            if m.permissions().readonly() {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::PermissionDenied,
                    "its directory is read-only",
                ));
            }
            Ok(())
        }
        Target::Special(_) => Ok(()),
    }
}

/// Writes `bytes` to `path` (see the module docs): atomically for a regular or new file,
/// directly for a special file. The temporary file is removed on failure.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("phong.glsl");
/// phongkit_conform::atomic::write(&path, b"// generated").unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"// generated");
/// ```
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    match target(path)? {
        Target::Special(p) => {
            let mut file = std::fs::OpenOptions::new().write(true).open(p)?;
            file.write_all(bytes)?;
            file.flush()
        }
        Target::Replace(p) => replace(&p, bytes),
    }
}

fn replace(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = parent(path);
    let name = path
        .file_name()
        .ok_or_else(|| invalid("not a file path"))?
        .to_string_lossy()
        .into_owned();
    let prefix = format!(".{name}.");
    remove_stale(dir, &prefix);
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(TEMP_SUFFIX);
    // What `File::create` gives a new file: 0666 less the umask (tempfile's own default
    // is 0600).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    // On failure the temporary is dropped, which removes it.
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Removes temporaries of the same target (`prefix`) older than [`STALE_AFTER`]: the
/// leftovers of killed runs. Errors are ignored (another writer may remove them first).
fn remove_stale(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let n = file_name.to_string_lossy();
        if !(n.starts_with(prefix) && n.ends_with(TEMP_SUFFIX)) {
            continue;
        }
        let stale = entry
            .metadata()
            .ok()
            .filter(|m| m.is_file())
            .and_then(|m| m.modified().ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > STALE_AFTER);
        if stale {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_regular_files_and_follows_symlinks() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("out.txt");
        write(&file, b"old").unwrap();
        write(&file, b"new").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"new");
        #[cfg(unix)]
        {
            let link = dir.path().join("link.txt");
            std::os::unix::fs::symlink("out.txt", &link).unwrap();
            write(&link, b"through the link").unwrap();
            assert!(
                std::fs::symlink_metadata(&link)
                    .unwrap()
                    .file_type()
                    .is_symlink()
            );
            assert_eq!(std::fs::read(&file).unwrap(), b"through the link");
        }
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().ends_with(TEMP_SUFFIX))
            .collect();
        assert!(leftovers.is_empty());
    }

    #[test]
    fn special_files_are_written_not_replaced_and_directories_refused() {
        #[cfg(unix)]
        {
            write(Path::new("/dev/null"), b"discarded").unwrap();
            assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
            let full = write(Path::new("/dev/full"), b"no room");
            assert!(full.is_err(), "{full:?}");
            assert!(!std::fs::metadata("/dev/full").unwrap().is_file());
        }
        let dir = tempfile::tempdir().unwrap();
        assert!(write(dir.path(), b"x").is_err());
        assert!(check(dir.path()).is_err());
        assert!(check(&dir.path().join("missing/out.txt")).is_err());
        assert!(check(&dir.path().join("new.txt")).is_ok());
        assert!(
            !dir.path().join("new.txt").exists(),
            "check creates nothing"
        );
        assert!(write(Path::new(""), b"x").is_err());
    }

    #[test]
    fn stale_temporaries_of_the_target_are_removed_and_fresh_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let stale = dir.path().join(format!(".out.txt.abc123{TEMP_SUFFIX}"));
        let fresh = dir.path().join(format!(".out.txt.def456{TEMP_SUFFIX}"));
        let other = dir.path().join(format!(".other.txt.abc123{TEMP_SUFFIX}"));
        for p in [&stale, &fresh, &other] {
            std::fs::write(p, b"torn").unwrap();
        }
        let old = std::time::SystemTime::now() - STALE_AFTER - Duration::from_secs(60);
        for p in [&stale, &other] {
            std::fs::File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(old)
                .unwrap();
        }
        write(&dir.path().join("out.txt"), b"whole").unwrap();
        assert!(!stale.exists(), "a killed run's leftover is removed");
        assert!(fresh.exists(), "a live writer's temporary is kept");
        assert!(other.exists(), "another target's temporary is not touched");
    }
}
