//! `phongkit stress`: every variant at extreme inputs, on the CPU and on lavapipe.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::bench::stress;
use phongkit::variant::Variant;

/// Arguments of `phongkit stress`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct StressArgs {
    /// Cases per bucket.
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    cases: u64,
    /// Also write the Markdown table to this file.
    #[arg(long)]
    report: Option<PathBuf>,
}

/// The relative error the `stable` variant must keep at every scale.
pub const STABLE_LIMIT: f64 = 1e-5;

/// Runs `phongkit stress`.
pub fn run(args: &StressArgs) -> Result<(), CliError> {
    super::check_outputs(&[("--report", args.report.as_deref())])?;
    let n = args.cases as usize;
    let gpu = super::device().map_err(super::internal)?;
    let rows = stress::run(n, Some(gpu)).map_err(super::internal)?;
    let mut text = format!(
        "Written by `phongkit stress --cases {n}`.\n\n{}\nGPU: {}.\n\n{}",
        crate::bench::stats::machine(),
        gpu.describe(),
        stress::table(&rows, n, true)
    );
    text.push('\n');
    for v in Variant::ALL {
        let range = match stress::safe_scale_range(&rows, v, STABLE_LIMIT) {
            Some((lo, hi)) => format!("k from {lo} to {hi}"),
            None => "not even at k = 0".into(),
        };
        text.push_str(&format!(
            "- {}: relative error under {STABLE_LIMIT:e} with no NaN/inf for scale 10^k, {range}\n",
            v.name()
        ));
    }
    if let Some(path) = &args.report {
        super::write_output("--report", path, text.as_bytes())?;
    }
    super::stdout(text.as_bytes())
}
