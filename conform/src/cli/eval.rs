//! `phongkit eval`: shade a scene file's fragments on one backend.

use clap::{Args, ValueEnum};

use super::CliError;
use crate::backend::Backend;
use crate::runner::{RunError, Runner};
use phongkit::layout::Batch;
use phongkit::reference;
use phongkit::scene::{self, Scene};

/// Which evaluator shades the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EvalBackend {
    /// The f32 CPU reference (mirrors wgsl/phong.wgsl).
    Reference,
    /// The f64 oracle.
    Oracle,
    /// The WGSL kernel on lavapipe.
    Wgsl,
    /// naga's SPIR-V of the kernel on lavapipe (passthrough).
    Spirv,
    /// The exported GLSL 450 include, compiled by glslangValidator, on lavapipe.
    Glsl,
    /// The exported GLSL 450 include, compiled by Mesa's GLSL compiler (raw OpenGL 4.5).
    Gl,
    /// The WGSL kernel compiled by Tint in headless Chromium (WebGPU on SwiftShader).
    Browser,
}

impl EvalBackend {
    fn gpu(self) -> Option<Backend> {
        match self {
            EvalBackend::Reference | EvalBackend::Oracle => None,
            EvalBackend::Wgsl => Some(Backend::Wgsl),
            EvalBackend::Spirv => Some(Backend::Spirv),
            EvalBackend::Glsl => Some(Backend::Glsl),
            EvalBackend::Gl => Some(Backend::Gl),
            EvalBackend::Browser => Some(Backend::Browser),
        }
    }
}

/// Arguments of `phongkit eval`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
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

/// Shades every fragment on the CPU; colours as f64 (exact for the f32 reference).
fn cpu_colors(scene: &Scene, backend: EvalBackend, unclamped: bool) -> Vec<[f64; 3]> {
    let lights = &scene.lights;
    scene
        .fragments
        .iter()
        .map(|f| match (backend, unclamped) {
            (EvalBackend::Oracle, false) => reference::f64::shade(lights, f),
            (EvalBackend::Oracle, true) => reference::f64::shade_unclamped(lights, f),
            (_, false) => reference::f32::shade(lights, f).as_dvec3(),
            (_, true) => reference::f32::shade_unclamped(lights, f).as_dvec3(),
        })
        .map(|c| c.to_array())
        .collect()
}

/// Shades every fragment with the conformance kernel of `backend`, in batches the device
/// can hold.
fn gpu_colors(scene: &Scene, backend: Backend, unclamped: bool) -> Result<Vec<[f64; 3]>, RunError> {
    let mut runner = Runner::new(super::device()?, &[backend])?;
    let mut out = Vec::with_capacity(scene.fragments.len());
    for chunk in scene.fragments.chunks(runner.max_cases().max(1)) {
        let batch = Batch::from_fragments(&scene.lights, chunk);
        for crate::runner::BackendResults { results, .. } in runner.run(&batch)? {
            out.extend(results.iter().map(|r| {
                let c = if unclamped { r.unclamped } else { r.clamped };
                [c[0], c[1], c[2]].map(f64::from)
            }));
        }
    }
    Ok(out)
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
        _ => serde_json::to_string(&Output {
            colors: colors.iter().map(|c| c.map(|x| x as f32)).collect(),
        }),
    }
}

/// Runs `phongkit eval`.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    let scene = scene::file::read(&args.scene).map_err(|e| CliError::Input(e.to_string()))?;
    let colors = match args.backend.gpu() {
        Some(gpu) => gpu_colors(&scene, gpu, args.unclamped)?,
        None => cpu_colors(&scene, args.backend, args.unclamped),
    };
    let json = to_json(colors, args.backend)
        .map_err(|e| CliError::Internal(format!("cannot format colours: {e}")))?;
    super::stdout(format!("{json}\n").as_bytes())
}
