//! `phongkit bench`: measurements that belong in benchmarks, not in tests.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::CliError;
use crate::bench::cpu;
use crate::bench::scenes::{self as bench_scenes, BenchScene};
use crate::bench::specialisation as bench;
use crate::bench::variants;

/// Arguments of `phongkit bench`.
#[derive(Args, Debug)]
#[command(subcommand_required = true, arg_required_else_help = false)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchWhat,
}

#[derive(Subcommand, Debug)]
enum BenchWhat {
    /// Specialised and generic scene shaders against a hand-written baseline kernel (GPU,
    /// timestamp queries, at several fragment counts: fixed cost, per-fragment-light cost,
    /// ratios), and the CPU plan against the generic reference, for six scenes or those
    /// named by `--scene`.
    #[command(allow_negative_numbers = true)]
    Specialisation {
        /// Fragment counts per GPU dispatch, ascending, at least two (1 to 4,194,240
        /// each): the first gives the fixed cost, the last two the slope.
        #[arg(long, value_delimiter = ',', default_values_t = bench::DEFAULT_SIZES.map(|n| n as u64), value_parser = clap::value_parser!(u64).range(1..=4_194_240))]
        sizes: Vec<u64>,
        /// Fragments shaded on the CPU per run.
        #[arg(long, default_value_t = 1 << 17, value_parser = clap::value_parser!(u64).range(1..=16_777_216))]
        cpu_fragments: u64,
        /// Alternating rounds; each kernel's time is the median of its round medians.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
        rounds: u64,
        /// Dispatches of each kernel per round; the kernels take turns, one dispatch each.
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Only this scene, by its name in the report; repeat for more (`--scene "4 point"
        /// --scene "8 mixed"`: more rounds in the same time). Every scene by default.
        #[arg(long = "scene", value_name = "NAME", value_parser = bench_scene)]
        scenes: Vec<String>,
        /// Also write the Markdown tables to this file.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// The CPU batch evaluator (lanes, pow in the lanes, AVX2 where the CPU has it)
    /// against the scalar reference on the same threads and against the lanes with libm
    /// pow on the baseline instructions, at several fragment counts, with the fraction of
    /// peak.
    Cpu {
        /// Fragment counts, ascending, at least two (1 to 16,777,216 each).
        #[arg(long, value_delimiter = ',', default_values_t = cpu::DEFAULT_SIZES.map(|n| n as u64), value_parser = clap::value_parser!(u64).range(1..=16_777_216))]
        sizes: Vec<u64>,
        /// Alternating rounds; each kernel's time is the median of its round medians.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
        rounds: u64,
        /// Runs of each kernel per round.
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Also write the Markdown table to this file.
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Every library variant: GPU and CPU time per million fragment-light evaluations
    /// against its error (max, 99.9th percentile, 8-bit mismatches) to the f64 oracle.
    #[command(allow_negative_numbers = true)]
    Variants {
        /// Fragments per GPU dispatch (the 8-mixed scene).
        #[arg(long, default_value_t = 1 << 19, value_parser = clap::value_parser!(u64).range(1..=4_194_240))]
        fragments: u64,
        /// Fragments shaded on the CPU per run.
        #[arg(long, default_value_t = 1 << 16, value_parser = clap::value_parser!(u64).range(1..=16_777_216))]
        cpu_fragments: u64,
        /// Runs of each side; the medians are reported.
        #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Random cases for the error columns (at most 2,000,000: they are held in memory,
        /// a few hundred bytes each with their lights and results).
        #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..=2_000_000))]
        cases: u64,
        /// Also write the Markdown table to this file.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Also write the time-against-error plot (SVG) to this file.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Candidate baselines for `bench specialisation` (packed uniform or storage lights,
    /// workgroup 64 or 256) side by side with `baseline.wgsl` and the specialised scene
    /// shader, 4 point and 8 mixed lights (GPU, timestamp queries).
    Layouts {
        /// Fragment counts per dispatch (1 to 4,194,240 each).
        #[arg(long, value_delimiter = ',', default_values_t = [1_048_576u64, 4_194_240], value_parser = clap::value_parser!(u64).range(1..=4_194_240))]
        sizes: Vec<u64>,
        /// Turns of every kernel (one dispatch each).
        #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repetitions: u64,
        /// Also write the Markdown table to this file.
        #[arg(long)]
        report: Option<PathBuf>,
    },
}

/// Runs `phongkit bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    match &args.what {
        BenchWhat::Specialisation {
            sizes,
            cpu_fragments,
            rounds,
            repetitions,
            scenes,
            report,
        } => {
            super::check_outputs(&[("--report", report.as_deref())])?;
            let sizes = ascending(sizes)?;
            let chosen: Vec<BenchScene> = bench_scenes::scenes()
                .into_iter()
                .filter(|s| scenes.is_empty() || scenes.iter().any(|name| name == s.name))
                .collect();
            let gpu = super::device().map_err(super::internal)?;
            let measured = bench::run(
                gpu,
                &chosen,
                &sizes,
                *cpu_fragments as usize,
                *rounds as usize,
                *repetitions as usize,
            )
            .map_err(super::internal)?;
            let adapter = gpu.describe();
            let sizes: Vec<String> = sizes.iter().map(usize::to_string).collect();
            let table = format!(
                "Written by `phongkit bench specialisation --sizes {} --cpu-fragments {cpu_fragments} --rounds {rounds} --repetitions {repetitions}{}`.\n\n{}",
                sizes.join(","),
                scenes
                    .iter()
                    .map(|s| format!(" --scene \"{s}\""))
                    .collect::<String>(),
                bench::table(&measured, &adapter)
            );
            report_and_print(report.as_deref(), &table)
        }
        BenchWhat::Cpu {
            sizes,
            rounds,
            repetitions,
            report,
        } => {
            super::check_outputs(&[("--report", report.as_deref())])?;
            let sizes = ascending(sizes)?;
            let measured = cpu::run(&sizes, *rounds as usize, *repetitions as usize);
            let sizes: Vec<String> = sizes.iter().map(usize::to_string).collect();
            let table = format!(
                "Written by `phongkit bench cpu --sizes {} --rounds {rounds} --repetitions {repetitions}`.\n\n{}",
                sizes.join(","),
                cpu::table(&measured)
            );
            report_and_print(report.as_deref(), &table)
        }
        BenchWhat::Variants {
            fragments,
            cpu_fragments,
            repetitions,
            cases,
            report,
            plot,
        } => {
            super::check_outputs(&[("--report", report.as_deref()), ("--plot", plot.as_deref())])?;
            let (n, cases) = (*fragments as usize, *cases as usize);
            let gpu = super::device().map_err(super::internal)?;
            let measured = variants::run(
                gpu,
                n,
                *cpu_fragments as usize,
                *repetitions as usize,
                cases,
            )
            .map_err(super::internal)?;
            let adapter = gpu.describe();
            let table = format!(
                "Written by `phongkit bench variants --fragments {n} --cpu-fragments {cpu_fragments} --repetitions {repetitions} --cases {cases}`.\n\n{}",
                variants::table(&measured, &adapter, n, cases)
            );
            if let Some(path) = report {
                super::write_output("--report", path, table.as_bytes())?;
            }
            if let Some(path) = plot {
                let svg = super::plot::plot(&measured.rows);
                super::write_output("--plot", path, svg.as_bytes())?;
            }
            super::stdout(table.as_bytes())
        }
        BenchWhat::Layouts {
            sizes,
            repetitions,
            report,
        } => {
            super::check_outputs(&[("--report", report.as_deref())])?;
            let gpu = super::device().map_err(super::internal)?;
            let sizes: Vec<usize> = sizes.iter().map(|&n| n as usize).collect();
            let measured = crate::bench::layouts::run(gpu, &sizes, *repetitions as usize)
                .map_err(super::internal)?;
            let list: Vec<String> = sizes.iter().map(usize::to_string).collect();
            let table = format!(
                "Written by `phongkit bench layouts --sizes {} --repetitions {repetitions}`.\n\n{}",
                list.join(","),
                crate::bench::layouts::table(&measured, &gpu.describe())
            );
            report_and_print(report.as_deref(), &table)
        }
    }
}

/// Writes `table` to `--report` when given, then to stdout (the report first: a failing
/// stdout must not lose a finished run).
fn report_and_print(report: Option<&std::path::Path>, table: &str) -> Result<(), CliError> {
    if let Some(path) = report {
        super::write_output("--report", path, table.as_bytes())?;
    }
    super::stdout(table.as_bytes())
}

/// `--scene`'s value parser: the name of a benchmark scene.
fn bench_scene(name: &str) -> Result<String, String> {
    match bench_scenes::named(name) {
        Some(scene) => Ok(scene.name.to_string()),
        None => {
            let names: Vec<String> = bench_scenes::scenes()
                .iter()
                .map(|s| format!("\"{}\"", s.name))
                .collect();
            Err(format!(
                "unknown scene `{}`, expected one of {}",
                super::one_line(name),
                names.join(", ")
            ))
        }
    }
}

/// `--sizes` as fragment counts: at least two, ascending.
fn ascending(sizes: &[u64]) -> Result<Vec<usize>, CliError> {
    let sizes: Vec<usize> = sizes.iter().map(|&n| n as usize).collect();
    if sizes.len() < 2 || sizes.windows(2).any(|w| w[0] >= w[1]) {
        return Err(CliError::Input(
            "--sizes: give at least two fragment counts, ascending".into(),
        ));
    }
    Ok(sizes)
}
