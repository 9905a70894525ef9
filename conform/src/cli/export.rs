//! `phongkit export`: write the library in one target, or every GLSL include.

use std::path::{Path, PathBuf};

use clap::Args;

use super::CliError;
use phongkit::export::{self, Exported, GlslVersion, Target};
use phongkit::specialise::{SceneFeatures, Stage};
use phongkit::variant::Variant;

pub(super) fn parse_variant(name: &str) -> Result<Variant, String> {
    Variant::from_name(name)
        .ok_or_else(|| format!("unknown variant, expected one of {}", Variant::names()))
}

fn parse_target(name: &str) -> Result<Target, String> {
    Target::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Target::ALL.iter().map(|t| t.name()).collect();
        format!("unknown target, expected one of {}", names.join(", "))
    })
}

/// Arguments of `phongkit export`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["target", "all", "npm", "demo"])))]
pub struct ExportArgs {
    /// Target: wgsl, glsl-330, glsl-450, glsl-300es, glsl-310es, spirv, msl, hlsl.
    #[arg(long, value_parser = parse_target)]
    target: Option<Target>,
    /// Output file; standard output when absent or `-`.
    #[arg(long, conflicts_with = "all")]
    out: Option<String>,
    /// With `--target spirv`: print SPIR-V assembly text instead of the binary module.
    #[arg(long)]
    disassemble: bool,
    /// Write every GLSL include (phong-330.glsl, ...) into --out-dir.
    #[arg(long, requires = "out_dir")]
    all: bool,
    /// Directory for --all, created when missing. Each file in it is replaced atomically;
    /// the set of files is not.
    #[arg(long, requires = "all")]
    out_dir: Option<PathBuf>,
    /// Write the scene shader specialised for this scene file instead of the library.
    #[arg(long, requires = "target", conflicts_with_all = ["all", "generic"])]
    scene: Option<String>,
    /// Write the generic scene shader (every light type, runtime counts; in WGSL the counts
    /// are also override constants a pipeline may fix).
    #[arg(long, requires = "target", conflicts_with = "all")]
    generic: bool,
    /// Entry point of a scene shader.
    #[arg(long, value_enum, default_value_t = StageArg::Fragment)]
    stage: StageArg,
    /// With --scene: leave the colour unclamped (HDR output).
    #[arg(long, requires = "scene")]
    hdr: bool,
    /// With --scene or --generic: cull point and spot lights beyond their range (their
    /// contribution below half an 8-bit step; ranges bound at binding 7 and 8).
    #[arg(long)]
    light_range: bool,
    /// Write the generated parts of the npm package (package.json, index.js and its
    /// types, the WGSL and GLSL files, the WESL bundle) into this directory: `web`.
    #[arg(long, conflicts_with_all = ["target", "all", "variant"])]
    npm: Option<PathBuf>,
    /// Write the live demo's assets (webgpu.js and assets/: render shaders, the scenes'
    /// bind groups, the check's cases and intervals) into this directory: `web/demo`.
    #[arg(long, conflicts_with_all = ["target", "all", "variant", "npm"])]
    demo: Option<PathBuf>,
    /// With --demo: the scene files (every *.json with objects in this directory).
    #[arg(long, requires = "demo", default_value = "docs/scenes")]
    scenes: PathBuf,
    /// Library variant: precise (default), stable, fast, blinn-phong, pow-int. With --all
    /// the files are named phong-VARIANT-330.glsl and so on.
    #[arg(long, value_parser = parse_variant, default_value = "precise")]
    variant: Variant,
}

/// A scene shader's stage, by its command-line name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum StageArg {
    /// `phong_fragment_main`, for renderers.
    Fragment,
    /// `phong_vertex_main`, the vertex shader whose outputs the fragment stage reads.
    Vertex,
    /// `phong_compute_main`, for conformance and benchmarks.
    Compute,
}

/// The scene features asked for, if a scene shader is asked for.
fn scene_features(args: &ExportArgs) -> Result<Option<SceneFeatures>, CliError> {
    let mut features = if args.generic {
        SceneFeatures::GENERIC
    } else if let Some(path) = &args.scene {
        let scene =
            phongkit::scene::file::read(path).map_err(|e| CliError::Input(e.to_string()))?;
        SceneFeatures {
            clamped: !args.hdr,
            ..SceneFeatures::of_scene(&scene)
        }
    } else if args.light_range {
        return Err(CliError::Input(
            "--light-range: only with --scene or --generic".into(),
        ));
    } else {
        return Ok(None);
    };
    features.light_range = args.light_range;
    features.variant = args.variant;
    Ok(Some(features))
}

/// A request the target cannot express is bad input; any other export failure is ours.
fn internal(e: export::ExportError) -> CliError {
    match e {
        export::ExportError::Unsupported(m) => CliError::Input(m),
        e => CliError::Internal(e.to_string()),
    }
}

/// Writes `files` (path under `dir`, bytes) into `dir`, creating directories: each file
/// atomically, the set not (as `--out-dir`).
fn write_all(
    flag: &str,
    dir: &Path,
    files: impl Iterator<Item = (String, Vec<u8>)>,
) -> Result<(), CliError> {
    for (relative, bytes) in files {
        let path = dir.join(relative);
        if let Some(parent) = path.parent() {
            create_dir(flag, parent)?;
        }
        super::write_output(flag, &path, &bytes)?;
    }
    Ok(())
}

/// `dir` and its parents, created where missing; a `dir` that exists as something else
/// (a file, a device) is the argument's fault, and said so rather than as `EEXIST`.
fn create_dir(flag: &str, dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            super::output_error(flag, dir, "exists and is not a directory")
        } else {
            super::write_error(flag, dir, e)
        }
    })
}

/// The renderable scenes of `dir` (its `*.json` files with objects), by file stem.
fn demo_scenes(dir: &Path) -> Result<Vec<(String, phongkit::scene::Scene)>, CliError> {
    let bad = |e: &dyn std::fmt::Display| super::output_error("--scenes", dir, e);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| bad(&e))?
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let mut out = Vec::new();
    for path in paths {
        let scene = phongkit::scene::file::read(&path.to_string_lossy())
            .map_err(|e| CliError::Input(e.to_string()))?;
        if !scene.objects.is_empty() {
            let name = path
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            out.push((name, scene));
        }
    }
    Ok(out)
}

/// Runs `phongkit export`.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    if let Some(dir) = &args.demo {
        let scenes = demo_scenes(&args.scenes)?;
        let assets = crate::demo::assets(&scenes).map_err(super::internal)?;
        return write_all("--demo", dir, assets.into_iter().map(|a| (a.path, a.bytes)));
    }
    if let Some(dir) = &args.npm {
        let files = export::npm::files().map_err(internal)?;
        return write_all(
            "--npm",
            dir,
            files.into_iter().map(|f| (f.path, f.contents.into_bytes())),
        );
    }
    if let Some(dir) = &args.out_dir {
        // Created when missing. Each file is replaced atomically on its own; the set is
        // not (a killed run can leave some files new and the others old).
        create_dir("--out-dir", dir)?;
        for version in GlslVersion::ALL {
            let text = export::to_glsl(args.variant, version).map_err(internal)?;
            let name = match args.variant {
                Variant::Precise => version.file_name().to_string(),
                v => version
                    .file_name()
                    .replacen("phong-", &format!("phong-{}-", v.name()), 1),
            };
            super::write_output("--out-dir", &dir.join(name), text.as_bytes())?;
        }
        return Ok(());
    }
    let out = args.out.as_deref().filter(|p| *p != "-").map(Path::new);
    super::check_outputs(&[("--out", out)])?;
    let target = args
        .target
        .ok_or_else(|| CliError::Input("give --target or --all".into()))?;
    if args.disassemble && target != Target::Spirv {
        return Err(CliError::Input(
            "--disassemble: only valid with --target spirv".into(),
        ));
    }
    let stage = match args.stage {
        StageArg::Fragment => Stage::Fragment,
        StageArg::Vertex => Stage::Vertex,
        StageArg::Compute => Stage::Compute,
    };
    let exported = match scene_features(args)? {
        Some(features) => export::scene_shader(&features, target, stage).map_err(internal)?,
        None => export::export(args.variant, target).map_err(internal)?,
    };
    let bytes = match exported {
        Exported::Text(text) => text.into_bytes(),
        Exported::Spirv(words) if args.disassemble => {
            export::disassemble(&words).map_err(internal)?.into_bytes()
        }
        Exported::Spirv(words) => export::spirv_bytes(&words),
    };
    match args.out.as_deref() {
        None | Some("-") => super::stdout(&bytes),
        Some(path) => super::write_output("--out", Path::new(path), &bytes),
    }
}
