//! The `phongkit` command line: argument parsing and the exit-status contract
//! (0 success, 1 internal failure, 2 bad input). Each subcommand lives in its own module.

mod bench;
pub(crate) mod conform;
mod eval;
mod export;
mod plot;
mod render;
mod stress;

use std::fmt;
use std::io::Write as _;
use std::sync::OnceLock;

use clap::{Parser, Subcommand};

use crate::gpu::{Driver, Gpu, GpuError};
/// A failed command, sorted by who is to blame.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (arguments, files, values): exit status 2.
    Input(String),
    /// Anything else: exit status 1.
    Internal(String),
    /// SIGINT or SIGTERM stopped a run (its browser was killed and waited for): exit
    /// status 130, as a shell reports a process stopped by Ctrl-C.
    Interrupted,
    /// Standard output was closed by its reader (`phongkit conform | head`): the process
    /// ends quietly with the status a shell gives a process killed by SIGPIPE (141).
    BrokenPipe,
}

impl CliError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 1,
            CliError::Interrupted => 130,
            CliError::BrokenPipe => 141,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Internal(m) => f.write_str(m),
            CliError::Interrupted => f.write_str("interrupted; the browser was stopped"),
            CliError::BrokenPipe => f.write_str("standard output closed"),
        }
    }
}

impl From<crate::runner::RunError> for CliError {
    /// A failed run is internal (exit status 1), unless a signal stopped it.
    fn from(e: crate::runner::RunError) -> CliError {
        match e {
            crate::runner::RunError::Browser(crate::browser::BrowserError::Interrupted) => {
                CliError::Interrupted
            }
            e => internal(e),
        }
    }
}

/// An internal failure (exit status 1) with `e`'s one-line message.
pub(crate) fn internal(e: impl fmt::Display) -> CliError {
    CliError::Internal(e.to_string())
}

/// Writes `bytes` to standard output and flushes. A closed pipe is
/// [`CliError::BrokenPipe`]; any other failure (a full disk behind a redirection) is an
/// internal error with one line.
pub(crate) fn stdout(bytes: &[u8]) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                CliError::BrokenPipe
            } else {
                CliError::Internal(format!("cannot write to standard output: {e}"))
            }
        })
}

pub(crate) use phongkit::scene::one_line;

/// The Vulkan driver of this process's GPU subcommand (`--driver`), set once by [`run`].
static DRIVER: OnceLock<Driver> = OnceLock::new();

/// The device of every GPU subcommand: the `--driver` adapter (lavapipe by default),
/// opened once per process. That is the command's choice; the crate's entry points take
/// any [`Gpu`].
pub(crate) fn device() -> Result<&'static Gpu, GpuError> {
    static GPU: OnceLock<Result<Gpu, GpuError>> = OnceLock::new();
    GPU.get_or_init(|| Gpu::cpu(*DRIVER.get().unwrap_or(&Driver::Lavapipe)))
        .as_ref()
        .map_err(Clone::clone)
}

/// A bad output path: `FLAG PATH: problem`, on one line.
pub(crate) fn output_error(flag: &str, path: &std::path::Path, e: impl fmt::Display) -> CliError {
    CliError::Input(output_message(flag, path, e))
}

/// `FLAG PATH: problem`, on one line (an empty path shown as `''`).
fn output_message(flag: &str, path: &std::path::Path, e: impl fmt::Display) -> String {
    let path = one_line(&path.display().to_string());
    let path = if path.is_empty() {
        "''".to_string()
    } else {
        path
    };
    format!("{flag} {path}: {}", one_line(&e.to_string()))
}

/// Checks output paths before any work, so a refused command writes nothing.
pub(crate) fn check_outputs(outputs: &[(&str, Option<&std::path::Path>)]) -> Result<(), CliError> {
    for (flag, path) in outputs {
        if let Some(p) = path {
            crate::atomic::check(p).map_err(|e| output_error(flag, p, e))?;
        }
    }
    Ok(())
}

/// Writes an output file atomically ([`crate::atomic::write`]), naming `flag` on failure:
/// bad input (exit status 2) where the path is at fault (a missing folder, no permission, a
/// read-only file system), an internal failure (exit status 1) where the disk is (full, an
/// I/O error), as for standard output ([`stdout`]).
pub(crate) fn write_output(
    flag: &str,
    path: &std::path::Path,
    bytes: &[u8],
) -> Result<(), CliError> {
    crate::atomic::write(path, bytes).map_err(|e| write_error(flag, path, e))
}

/// A failed write or folder creation for `flag`'s `path`: bad input where the path is at
/// fault, internal where the disk is ([`write_output`]).
pub(crate) fn write_error(flag: &str, path: &std::path::Path, e: std::io::Error) -> CliError {
    if path_at_fault(&e) {
        output_error(flag, path, e)
    } else {
        CliError::Internal(output_message(flag, path, e))
    }
}

/// Whether a failed write is the named path's fault rather than the disk's.
fn path_at_fault(e: &std::io::Error) -> bool {
    use std::io::ErrorKind::*;
    matches!(
        e.kind(),
        NotFound
            | PermissionDenied
            | AlreadyExists
            | InvalidInput
            | InvalidFilename
            | NotADirectory
            | IsADirectory
            | ReadOnlyFilesystem
    )
}

/// Phong lighting written once in WGSL: evaluate, export, check.
#[derive(Parser, Debug)]
#[command(
    name = "phongkit",
    version,
    about,
    subcommand_required = true,
    arg_required_else_help = false
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The Vulkan driver of the wgsl, spirv and glsl backends, scene kernels and renders
    /// (the gl backends are Mesa's OpenGL either way)
    #[arg(long, global = true, value_enum, default_value_t = DriverArg::Lavapipe)]
    driver: DriverArg,
}

/// `--driver`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum DriverArg {
    /// Mesa's lavapipe (package mesa-vulkan-drivers)
    Lavapipe,
    /// SwiftShader, as Debian's chromium ships it
    Swiftshader,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Shade the fragments of a scene file and print {"colors": [[r,g,b], ...]}.
    Eval(eval::EvalArgs),
    /// Translate the WGSL library with naga: GLSL includes, SPIR-V, MSL, HLSL, WGSL.
    Export(export::ExportArgs),
    /// Run the conformance suite: every GPU backend on lavapipe against the f64 oracle.
    Conform(conform::ConformArgs),
    /// Benchmarks: `bench specialisation`, `bench layouts`, `bench variants`, `bench cpu`.
    Bench(bench::BenchArgs),
    /// Ray-cast a scene's spheres and planes on the GPU (or the CPU reference) into a PNG,
    /// optionally with the CPU-vs-GPU difference map.
    Render(render::RenderArgs),
    /// Numerical stability of every variant: scales 10^-30..10^30, grazing angles,
    /// shininess 1e-3..1e4, R near V, lights 1e-30 away.
    Stress(stress::StressArgs),
}

/// What a command line asks for.
#[derive(Debug)]
pub enum Parsed {
    /// A command to run.
    Run(Cli),
    /// `--help` or `--version`: this text for standard output.
    Print(String),
}

/// Parses a command line (the program name first). Usage errors become
/// [`CliError::Input`] with clap's message folded onto one line.
pub fn parse<I, T>(args: I) -> Result<Parsed, CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match Cli::try_parse_from(args) {
        Ok(cli) => Ok(Parsed::Run(cli)),
        // --help, --version: clap's text on stdout.
        Err(e) if !e.use_stderr() => Ok(Parsed::Print(e.to_string())),
        Err(e) => {
            // clap's message up to its usage block, folded onto one line.
            let text = e.to_string();
            let message: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
                .collect();
            let message = one_line(&message.join(" "));
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            Err(CliError::Input(format!("{message} (see --help)")))
        }
    }
}

/// Parses the arguments and runs the command; `--help` and `--version` print and
/// succeed.
pub fn run<I, T>(args: I) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match parse(args)? {
        Parsed::Run(cli) => cli,
        Parsed::Print(text) => return stdout(text.as_bytes()),
    };
    let _ = DRIVER.set(match cli.driver {
        DriverArg::Lavapipe => Driver::Lavapipe,
        DriverArg::Swiftshader => Driver::SwiftShader,
    });
    match cli.command {
        Command::Eval(args) => eval::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Conform(args) => conform::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Stress(args) => stress::run(&args),
    }
}
