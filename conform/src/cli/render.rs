//! `phongkit render`: ray-cast a scene's objects on the GPU or the CPU reference, write a
//! PNG, and optionally the CPU-vs-GPU difference map.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};

use super::CliError;
use super::export::parse_variant;
use crate::gpu::GpuError;
use crate::render::{self, Camera, Image, RenderError, raycast};
use phongkit::variant::Variant;

/// Who renders the image written to `--out`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RenderBackend {
    /// wgpu's render pipeline on lavapipe (`wgsl/render.wgsl`).
    Gpu,
    /// The CPU mirror of the render shader and the f32 reference.
    Reference,
}

/// Arguments of `phongkit render`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct RenderArgs {
    /// Scene file with `objects` and a camera (see docs/rendering.md).
    #[arg(long)]
    scene: String,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    /// Image size, WIDTHxHEIGHT (each side 1 to 8192, at most 4096 x 4096 pixels).
    #[arg(long, default_value = "640x480", allow_hyphen_values = true)]
    size: String,
    /// Who renders `--out`.
    #[arg(long, value_enum, default_value_t = RenderBackend::Gpu)]
    backend: RenderBackend,
    /// Also render on the other side and write the heat map of |gpu - reference| here.
    #[arg(long)]
    diff: Option<PathBuf>,
    /// The library variant the shader and the reference use.
    #[arg(long, value_parser = parse_variant, default_value = "precise")]
    variant: Variant,
}

/// Bad scenes, sizes and output paths are the user's (exit 2); the rest is ours.
fn error(e: RenderError) -> CliError {
    match e {
        // The library's message without the flag; the command names it.
        RenderError::Size(m) => CliError::Input(format!("--size: {m}")),
        RenderError::Scene(_) | RenderError::Write(_) => CliError::Input(e.to_string()),
        RenderError::Gpu(_) | RenderError::Png(_) => CliError::Internal(e.to_string()),
    }
}

/// Writes a PNG.
fn write(flag: &str, image: &Image, path: &std::path::Path) -> Result<(), CliError> {
    let bytes = image.encode_png().map_err(error)?;
    super::write_output(flag, path, &bytes)
}

/// Runs `phongkit render`.
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    super::check_outputs(&[("--out", Some(&args.out)), ("--diff", args.diff.as_deref())])?;
    let (width, height) = render::parse_size(&args.size).map_err(error)?;
    let scene =
        phongkit::scene::file::read(&args.scene).map_err(|e| CliError::Input(e.to_string()))?;
    let camera = Camera::new(&scene, width, height).map_err(error)?;
    // A scene beyond the device's limits is the user's to shrink: bad input.
    let gpu = |scene| {
        super::device()
            .and_then(|gpu| crate::render::gpu::render(gpu, scene, &camera, args.variant))
            .map_err(|e| match e {
                GpuError::Limit(_) => CliError::Input(e.to_string()),
                e => CliError::Internal(e.to_string()),
            })
    };
    let start = Instant::now();
    let image = match args.backend {
        RenderBackend::Gpu => gpu(&scene)?,
        RenderBackend::Reference => raycast::render(&scene, &camera, args.variant),
    };
    let elapsed = start.elapsed();
    // Every file first, then what is printed: a failing stdout loses nothing.
    let diff = match &args.diff {
        Some(_) => {
            let other = match args.backend {
                RenderBackend::Gpu => raycast::render(&scene, &camera, args.variant),
                RenderBackend::Reference => gpu(&scene)?,
            };
            Some(image.diff(&other))
        }
        None => None,
    };
    write("--out", &image, &args.out)?;
    if let (Some(d), Some(path)) = (&diff, &args.diff) {
        write("--diff", &d.heat_map, path)?;
    }
    let mut text = format!(
        "{} {width}x{height} ({}, {} variant) in {:.1} ms -> {}\n",
        match args.backend {
            RenderBackend::Gpu => "rendered on the GPU",
            RenderBackend::Reference => "rendered by the CPU reference",
        },
        args.size,
        args.variant.name(),
        elapsed.as_secs_f64() * 1e3,
        args.out.display()
    );
    if let (Some(d), Some(path)) = (&diff, &args.diff) {
        text.push_str(&format!(
            "gpu vs reference: max {} 8-bit steps, mean {:.5}, {} of {} pixels differ; \
             before quantisation max |difference| {:.1e}, {} pixels differ -> {}\n",
            d.max_steps,
            d.mean_steps,
            d.differing_pixels,
            image.pixels.len(),
            d.max_abs,
            d.differing_floats,
            path.display()
        ));
    }
    super::stdout(text.as_bytes())
}
