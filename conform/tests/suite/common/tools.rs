//! Running the external tools the tests need (glslangValidator, spirv-val): a missing
//! tool fails the test with the line that installs it; it never skips.

use std::path::Path;
use std::process::{Command, Output};

/// Runs `tool` with `args`; panics with the install line when the tool is missing.
pub fn run(tool: &str, args: &[&str]) -> Output {
    Command::new(tool).args(args).output().unwrap_or_else(|e| {
        panic!(
            "cannot run {tool} ({e}): install it with `bash scripts/setup-system.sh` \
             (apt-get install -y glslang-tools spirv-tools)"
        )
    })
}

/// Runs `tool` and asserts it succeeded, showing its output otherwise.
pub fn run_ok(tool: &str, args: &[&str], what: &str) {
    let out = run(tool, args);
    assert!(
        out.status.success(),
        "{tool} {args:?} failed on {what}:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A scratch directory of a test: created exclusively under the system temp dir, with a
/// random name that starts with the test's, and removed with everything in it when
/// dropped. It derefs to its path.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

/// A fresh [`Scratch`] directory named for the test.
pub fn scratch(name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("phongkit-{name}-"))
            .tempdir()
            .unwrap(),
    )
}

/// `spirv-val` on a SPIR-V file.
pub fn spirv_val(path: &Path) {
    run_ok(
        "spirv-val",
        &[path.to_str().unwrap()],
        &path.display().to_string(),
    );
}

/// Runs the `phongkit` binary of this build with `args`.
pub fn phongkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs the `phongkit` binary with `args`, asserts it succeeded (showing its standard error
/// and output otherwise) and returns its standard output, which must be UTF-8.
pub fn phongkit_ok(args: &[&str]) -> String {
    let out = phongkit(args);
    assert!(
        out.status.success(),
        "phongkit {args:?}: {}{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8(out.stdout).expect("phongkit's standard output is UTF-8")
}

/// The `colors` of `phongkit eval`'s JSON output, `[r, g, b]` per fragment.
pub fn eval_colors(stdout: &str) -> Vec<[f64; 3]> {
    let v: serde_json::Value = serde_json::from_str(stdout).unwrap();
    serde_json::from_value(v["colors"].clone()).unwrap()
}

/// `wgsl` parsed and validated by naga (every validation flag, no capabilities); panics
/// with naga's message, naming `what`, when it is not.
pub fn valid_wgsl(wgsl: &str, what: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(wgsl)
        .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(wgsl)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{what}: {e}"));
    module
}
