//! The `phongkit` command line: argument parsing and the exit-status contract
//! (0 success, 1 internal failure, 2 bad input). Each subcommand lives in its own module.

mod bench;
mod conform;
mod eval;
mod export;
mod render;
mod stress;

use std::fmt;

use clap::{Parser, Subcommand};

/// A failed command, sorted by who is to blame.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (arguments, files, values): exit status 2.
    Input(String),
    /// Anything else: exit status 1.
    Internal(String),
}

impl CliError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Internal(m) => f.write_str(m),
        }
    }
}

/// Phong lighting written once in WGSL: evaluate, export, check.
#[derive(Parser, Debug)]
#[command(name = "phongkit", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Shade the fragments of a scene file and print {"colors": [[r,g,b], ...]}.
    Eval(eval::EvalArgs),
    /// Translate the WGSL library with naga: GLSL includes, SPIR-V, MSL, HLSL, WGSL.
    Export(export::ExportArgs),
    /// Run the conformance suite: every GPU backend on lavapipe against the f64 oracle.
    Conform(conform::ConformArgs),
    /// Benchmarks: `phongkit bench specialisation`, `phongkit bench variants`.
    Bench(bench::BenchArgs),
    /// Ray-cast a scene's spheres and planes on the GPU (or the CPU reference) into a PNG,
    /// optionally with the CPU-vs-GPU difference map.
    Render(render::RenderArgs),
    /// Numerical stability of every variant: scales 10^-30..10^30, grazing angles,
    /// shininess 1e-3..1e4, R near V, lights 1e-30 away.
    Stress(stress::StressArgs),
}

/// Parses the arguments and runs the command. Usage errors become [`CliError::Input`]
/// with clap's first line; `--help` and `--version` print and succeed.
pub fn run<I, T>(args: I) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version: clap's text on stdout.
            print!("{e}");
            return Ok(());
        }
        Err(e) => {
            // clap's message up to its usage block, folded onto one line.
            let text = e.to_string();
            let message: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
                .collect();
            let message = message.join(" ");
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            return Err(CliError::Input(format!("{message} (see --help)")));
        }
    };
    match cli.command {
        Command::Eval(args) => eval::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Conform(args) => conform::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Stress(args) => stress::run(&args),
    }
}
