//! `phongkit bench`: measurements that belong in benchmarks, not in tests.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::CliError;
use crate::gpu::Gpu;
use crate::specialise::bench;
use crate::variant::bench as variants;

/// Arguments of `phongkit bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchWhat,
}

#[derive(Subcommand, Debug)]
enum BenchWhat {
    /// Specialised against generic scene shaders (GPU, timestamp queries) and the CPU plan
    /// against the generic reference, for six scenes.
    Specialisation {
        /// Fragments per GPU dispatch.
        #[arg(long, default_value_t = 1 << 20, value_parser = clap::value_parser!(u64).range(1..=4_194_240))]
        fragments: u64,
        /// Fragments shaded on the CPU per run.
        #[arg(long, default_value_t = 1 << 17, value_parser = clap::value_parser!(u64).range(1..))]
        cpu_fragments: u64,
        /// Alternating runs of each side; the medians are reported.
        #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Also write the Markdown table to this file.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Every library variant: GPU and CPU time per million fragment-light evaluations
    /// against its error (max, 99.9th percentile, 8-bit mismatches) to the f64 oracle.
    Variants {
        /// Fragments per GPU dispatch (the 8-mixed scene).
        #[arg(long, default_value_t = 1 << 19, value_parser = clap::value_parser!(u64).range(1..=4_194_240))]
        fragments: u64,
        /// Fragments shaded on the CPU per run.
        #[arg(long, default_value_t = 1 << 16, value_parser = clap::value_parser!(u64).range(1..))]
        cpu_fragments: u64,
        /// Runs of each side; the medians are reported.
        #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Random cases for the error columns.
        #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
        cases: u64,
        /// Also write the Markdown table to this file.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Also write the time-against-error plot (SVG) to this file.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
}

/// Runs `phongkit bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    match &args.what {
        BenchWhat::Specialisation {
            fragments,
            cpu_fragments,
            repetitions,
            report,
        } => {
            let (n, cpu, reps) = (
                *fragments as usize,
                *cpu_fragments as usize,
                *repetitions as usize,
            );
            let internal = |e: crate::gpu::GpuError| CliError::Internal(e.to_string());
            let rows = bench::run(n, cpu, reps).map_err(internal)?;
            let adapter = Gpu::shared().map_err(internal)?.describe();
            let table = bench::table(&rows, &adapter, n, cpu, reps);
            print!("{table}");
            if let Some(path) = report {
                crate::atomic::write(path, table.as_bytes())
                    .map_err(|e| CliError::Input(format!("--report {}: {e}", path.display())))?;
            }
            Ok(())
        }
        BenchWhat::Variants {
            fragments,
            cpu_fragments,
            repetitions,
            cases,
            report,
            plot,
        } => {
            let internal = |e: crate::gpu::GpuError| CliError::Internal(e.to_string());
            let (n, cases) = (*fragments as usize, *cases as usize);
            let measured = variants::run(n, *cpu_fragments as usize, *repetitions as usize, cases)
                .map_err(internal)?;
            let adapter = Gpu::shared().map_err(internal)?.describe();
            let table = variants::table(&measured, &adapter, n, cases);
            print!("{table}");
            if let Some(path) = report {
                crate::atomic::write(path, table.as_bytes())
                    .map_err(|e| CliError::Input(format!("--report {}: {e}", path.display())))?;
            }
            if let Some(path) = plot {
                variants::plot(&measured.rows, path)
                    .map_err(|e| CliError::Input(format!("--plot {}: {e}", path.display())))?;
            }
            Ok(())
        }
    }
}
