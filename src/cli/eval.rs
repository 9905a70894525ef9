//! `phongkit eval`: shade a scene file's fragments on one backend.

use std::io::Write;

use clap::{Args, ValueEnum};

use super::CliError;
use crate::reference;
use crate::scene::{self, Scene};

/// Which evaluator shades the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EvalBackend {
    /// The f32 CPU reference (mirrors wgsl/phong.wgsl).
    Reference,
    /// The f64 oracle.
    Oracle,
}

/// Arguments of `phongkit eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Scene file: JSON, or TOML by the .toml extension; `-` reads JSON from stdin.
    #[arg(long)]
    scene: String,
    /// Evaluator to shade with.
    #[arg(long, value_enum, default_value_t = EvalBackend::Reference)]
    backend: EvalBackend,
    /// Print the colour before the final clamp to [0, 1].
    #[arg(long)]
    unclamped: bool,
}

/// Shades every fragment; colours as f64 (exact for the f32 backends).
pub fn colors(scene: &Scene, backend: EvalBackend, unclamped: bool) -> Vec<[f64; 3]> {
    let lights = &scene.lights;
    scene
        .fragments
        .iter()
        .map(|f| match (backend, unclamped) {
            (EvalBackend::Reference, false) => reference::f32::shade(lights, f).as_dvec3(),
            (EvalBackend::Reference, true) => reference::f32::shade_unclamped(lights, f).as_dvec3(),
            (EvalBackend::Oracle, false) => reference::f64::shade(lights, f),
            (EvalBackend::Oracle, true) => reference::f64::shade_unclamped(lights, f),
        })
        .map(|c| c.to_array())
        .collect()
}

#[derive(serde::Serialize)]
struct Output<T> {
    colors: Vec<[T; 3]>,
}

/// Formats colours as `{"colors": [[r,g,b], ...]}`: f32 results as f32 (shortest
/// round-trip text), the oracle's as f64.
fn to_json(colors: Vec<[f64; 3]>, backend: EvalBackend) -> Result<String, serde_json::Error> {
    match backend {
        EvalBackend::Oracle => serde_json::to_string(&Output { colors }),
        EvalBackend::Reference => serde_json::to_string(&Output {
            colors: colors.iter().map(|c| c.map(|x| x as f32)).collect(),
        }),
    }
}

/// Runs `phongkit eval`.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    let scene = scene::file::read(&args.scene).map_err(|e| CliError::Input(e.to_string()))?;
    let json = to_json(colors(&scene, args.backend, args.unclamped), args.backend)
        .map_err(|e| CliError::Internal(format!("cannot format colours: {e}")))?;
    writeln!(std::io::stdout().lock(), "{json}")
        .map_err(|e| CliError::Internal(format!("cannot write to stdout: {e}")))
}
