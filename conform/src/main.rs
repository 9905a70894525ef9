//! The `phongkit` binary: see `phongkit --help`.

fn main() {
    // Mesa's device-select layer prints `XDG_RUNTIME_DIR is invalid` once per instance
    // without it. SAFETY: nothing else runs yet, so no thread reads the environment.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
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
