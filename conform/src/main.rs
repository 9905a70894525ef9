//! The `phongkit` binary: see `phongkit --help`.

fn main() {
    // Mesa's device-select layer prints `XDG_RUNTIME_DIR is invalid` once per instance
    // without it. SAFETY: nothing else runs yet, so no thread reads the environment.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    // `--driver swiftshader`: Debian's chromium ships SwiftShader's Vulkan ICD outside the
    // loader's search path; name it unless the caller already chose driver files.
    // SAFETY: as above, no other thread yet.
    let swiftshader =
        std::env::args_os().any(|a| a == "swiftshader" || a == "--driver=swiftshader");
    let icd = phongkit_conform::gpu::Driver::SWIFTSHADER_ICD;
    if swiftshader
        && std::env::var_os("VK_ADD_DRIVER_FILES").is_none()
        && std::path::Path::new(icd).is_file()
    {
        unsafe { std::env::set_var("VK_ADD_DRIVER_FILES", icd) };
    }
    if let Err(e) = phongkit_conform::cli::run(std::env::args_os()) {
        if !matches!(e, phongkit_conform::cli::CliError::BrokenPipe) {
            // A closed stderr is not worth a panic: the exit status still tells.
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "phongkit: {e}");
        }
        std::process::exit(e.exit_code());
    }
}
