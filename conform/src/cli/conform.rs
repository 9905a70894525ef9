//! `phongkit conform`: the GPU-vs-CPU conformance run, or one case in detail.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::CliError;
use crate::backend::Backend;
use crate::conformance::report::{MergeError, Report};
use crate::conformance::shard::Shard;
use crate::conformance::verdict::{Kind, Rule};
use crate::conformance::{self, Options};
/// A comma-separated list of GPU backends.
#[derive(Clone, Debug)]
pub(super) struct BackendList(pub Vec<Backend>);

/// Parses `wgsl,spirv,glsl,gl`.
pub(super) fn parse_backends(text: &str) -> Result<BackendList, String> {
    let mut out = Vec::new();
    for name in text.split(',').map(str::trim) {
        let b = Backend::from_name(name).ok_or_else(|| {
            format!(
                "unknown backend `{name}`, expected a list of wgsl, spirv, glsl, gl, gl-330, gl-300es"
            )
        })?;
        if !out.contains(&b) {
            out.push(b);
        }
    }
    Ok(BackendList(out))
}

/// The verdict, by its command-line name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum VerdictArg {
    /// Each result inside the interval WGSL's accuracy rules allow for the case.
    Intervals,
    /// |result - oracle| <= atol + rtol |oracle| with the constants in docs/conformance.md.
    Tolerance,
}

/// Arguments of `phongkit conform`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ConformArgs {
    #[command(subcommand)]
    merge: Option<ConformCommand>,
    /// Number of random cases (the edge-case catalogue always runs as well).
    #[arg(long, default_value_t = 100_000, value_parser = clap::value_parser!(u64).range(1..))]
    cases: u64,
    /// Seed of the random cases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// GPU backends, comma-separated: wgsl, spirv and glsl on lavapipe (Vulkan); gl
    /// (compute, the 450 include), gl-330 and gl-300es (fragment shaders, one pixel per
    /// case) on Mesa's OpenGL, the includes compiled by Mesa's own GLSL compiler;
    /// browser (the WGSL compiled by Tint in headless Chromium, on its WebGPU).
    #[arg(long, default_value = "wgsl,spirv,glsl,gl,gl-330,gl-300es", value_parser = parse_backends)]
    backends: BackendList,
    /// Write the report as JSON to this file.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Reproduce one case (a random case index or a catalogue name) and print every input
    /// and intermediate.
    #[arg(long)]
    case: Option<String>,
    /// How results are judged.
    #[arg(long, value_enum, default_value_t = VerdictArg::Intervals)]
    verdict: VerdictArg,
    /// Cases per GPU batch (at most 1,048,576; memory grows by about 0.5 KiB a case of
    /// the batch, 550 MiB at the maximum).
    #[arg(long, default_value_t = Options::DEFAULT_BATCH as u64, value_parser = clap::value_parser!(u64).range(1..=1_048_576))]
    batch_size: u64,
    /// Run only shard K of N (1 <= K <= N): the random cases [cases (K-1)/N, cases K/N),
    /// and the catalogue in shard 1. `phongkit conform merge` combines the shards'
    /// `--report` files into the report of the whole run.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
}

#[derive(Subcommand, Debug)]
enum ConformCommand {
    /// Combine the JSON reports of every shard of one run (`--shard K/N --report F`) into
    /// the report of the unsharded run; exit 1 when any shard failed.
    Merge {
        /// The shard reports, each shard exactly once, in any order.
        #[arg(required = true, value_name = "REPORT")]
        reports: Vec<PathBuf>,
        /// Write the merged report as JSON to this file.
        #[arg(long)]
        report: Option<PathBuf>,
    },
}

/// Reads a JSON report.
fn read_report(path: &std::path::Path) -> Result<Report, CliError> {
    let shown = super::one_line(&path.display().to_string());
    let text = std::fs::File::open(path)
        .and_then(phongkit::scene::file::read_limited)
        .map_err(|e| CliError::Input(format!("{shown}: {e}")))?;
    parse_report(&shown, &text)
}

/// A report's JSON `text`, read from the file `shown`; bad input names the file.
pub(crate) fn parse_report(shown: &str, text: &str) -> Result<Report, CliError> {
    serde_json::from_str(text)
        .map_err(|e| CliError::Input(format!("{shown}: not a phongkit conform report: {e}")))
}

/// Writes `report` as JSON to `path`.
fn write_report(report: &Report, path: &std::path::Path) -> Result<(), CliError> {
    let json = serde_json::to_string_pretty(report)
        .map_err(|e| CliError::Internal(format!("formatting the report: {e}")))?;
    super::write_output("--report", path, json.as_bytes())
}

/// The exit of a finished run: 0 when it passed.
fn verdict_of(report: &Report) -> Result<(), CliError> {
    if report.passed {
        Ok(())
    } else {
        Err(CliError::Internal(
            "conformance failed: see the worst cases above".into(),
        ))
    }
}

fn merge(reports: &[PathBuf], out: Option<&std::path::Path>) -> Result<(), CliError> {
    super::check_outputs(&[("--report", out)])?;
    let names: Vec<String> = reports
        .iter()
        .map(|p| super::one_line(&p.display().to_string()))
        .collect();
    let read = reports
        .iter()
        .map(|p| read_report(p))
        .collect::<Result<Vec<_>, CliError>>()?;
    let merged = merge_named(&names, &read)?;
    if let Some(path) = out {
        write_report(&merged, path)?;
    }
    super::stdout(merged.table().as_bytes())?;
    verdict_of(&merged)
}

/// Merges `reports`, read from the files `names` (one each): an error names the file, not
/// its place in the list.
pub(crate) fn merge_named(names: &[String], reports: &[Report]) -> Result<Report, CliError> {
    Report::merge(reports).map_err(|e| {
        let name = |i: usize| names[i - 1].as_str();
        CliError::Input(match e {
            MergeError::Mismatch { report, field } => format!(
                "merge: {} is of another run than {}: its {field} differs",
                name(report),
                name(1)
            ),
            MergeError::Duplicate { report, shard } => {
                format!("merge: {} repeats shard {shard}", name(report))
            }
            e => format!("merge: {e}"),
        })
    })
}

fn progress_bar(total: u64) -> Option<indicatif::ProgressBar> {
    if !std::io::stdout().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// Runs `phongkit conform`.
pub fn run(args: &ConformArgs) -> Result<(), CliError> {
    if let Some(ConformCommand::Merge { reports, report }) = &args.merge {
        return merge(reports, report.as_deref());
    }
    super::check_outputs(&[("--report", args.report.as_deref())])?;
    let backends = args.backends.0.clone();
    let rule = Rule::DEFAULT;
    let verdict = match args.verdict {
        VerdictArg::Intervals => Kind::Intervals,
        VerdictArg::Tolerance => Kind::Tolerance,
    };
    if let Some(text) = &args.case {
        let (id, case, expect) = conformance::find(args.seed, text).ok_or_else(|| {
            CliError::Input(format!(
                "--case {text}: not a case index or a catalogue name"
            ))
        })?;
        let out = conformance::explain(
            super::device().map_err(|e| CliError::Internal(e.to_string()))?,
            args.seed,
            id,
            &case,
            expect,
            &backends,
            verdict,
            rule,
        )?;
        super::stdout(out.text.as_bytes())?;
        // Like a whole run: a failing row is a failing command, for scripts and bisects.
        return if out.failing.is_empty() {
            Ok(())
        } else {
            Err(CliError::Internal(format!(
                "conformance failed on case {id}: {}",
                out.failing.join(", ")
            )))
        };
    }
    let options = Options {
        cases: args.cases,
        seed: args.seed,
        backends,
        verdict,
        rule,
        batch_size: args.batch_size as usize,
        shard: args.shard,
        reference: Options::REFERENCE,
    };
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let catalogue = if shard.has_catalogue() {
        conformance::cases::catalogue().len() as u64
    } else {
        0
    };
    let range = shard.range(args.cases);
    let bar = progress_bar(range.end - range.start + catalogue);
    let gpu = super::device().map_err(|e| CliError::Internal(e.to_string()))?;
    let report = conformance::run::run(gpu, &options, |done| {
        if let Some(b) = &bar {
            b.set_position(done);
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    // The results file first: a failing stdout must not lose a finished run.
    if let Some(path) = &args.report {
        write_report(&report, path)?;
    }
    super::stdout(report.table().as_bytes())?;
    verdict_of(&report)
}
