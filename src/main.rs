//! The `phongkit` binary: see `phongkit --help`.

fn main() {
    if let Err(e) = phongkit::cli::run(std::env::args_os()) {
        eprintln!("phongkit: {e}");
        std::process::exit(e.exit_code());
    }
}
