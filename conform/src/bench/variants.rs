//! `phongkit bench variants`: each variant's run time (lavapipe, timestamp queries; CPU
//! mirror, one thread) against its error (GPU output against the library's f64 oracle).

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use glam::Vec3;

use super::scenes as bench;
use super::stats::median;
use crate::backend::Backend;
use crate::conformance::cases::{Case, random_case};
use crate::gpu::{Gpu, GpuError, SceneKernel};
use crate::runner::{RunError, Runner};
use phongkit::layout::Batch;
use phongkit::reference;
use phongkit::specialise::SceneFeatures;
use phongkit::variant::Variant;

/// One row of the benchmark: a variant, and whether the shininess is an integer (which
/// decides the `pow-int` variant's path).
#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// The variant.
    pub variant: Variant,
    /// Integer shininess (timing scene 32, error cases rounded) or not (32.5, as drawn).
    pub integer_shininess: bool,
}

impl Config {
    /// The rows of the table: every variant with a non-integer shininess, and `pow-int`
    /// also with integer shininess.
    pub fn all() -> Vec<Config> {
        let mut rows: Vec<Config> = Variant::ALL
            .into_iter()
            .map(|variant| Config {
                variant,
                integer_shininess: false,
            })
            .collect();
        rows.push(Config {
            variant: Variant::PowInt,
            integer_shininess: true,
        });
        rows
    }

    /// Its label in the table and the plot.
    pub fn label(&self) -> String {
        match (self.variant, self.integer_shininess) {
            (Variant::PowInt, true) => "pow-int (integer shininess)".into(),
            (Variant::PowInt, false) => "pow-int (Schlick)".into(),
            (v, _) => v.name().into(),
        }
    }
}

/// What one row measured.
#[derive(Clone, Debug)]
pub struct Row {
    /// Its configuration.
    pub config: Config,
    /// Median GPU time per million fragment-light evaluations.
    pub gpu_per_million: Duration,
    /// Its GPU time over the precise row's, dispatch by dispatch (the variants took turns).
    pub gpu_ratios: Vec<f64>,
    /// Median CPU (one thread, the f32 mirror) time per million fragment-light evaluations.
    pub cpu_per_million: Duration,
    /// Largest |GPU - oracle| over the clamped channels of the error cases.
    pub max_error: f64,
    /// 99.9th percentile of |GPU - oracle|.
    pub p999_error: f64,
    /// Fraction of channels whose 8-bit value (round(255 x)) differs from the oracle's.
    pub byte_mismatch: f64,
    /// Largest |GPU - the variant's own formulas in f64|: its numerical error alone,
    /// without the difference of its model (Blinn-Phong, Schlick) from the library's.
    pub max_error_own: f64,
}

/// The error cases: random conformance cases (seed 11), shininess rounded when asked.
fn error_cases(n: usize, integer_shininess: bool) -> Vec<crate::conformance::cases::Case> {
    (0..n as u64)
        .map(|i| random_case(11, i))
        .map(|mut c| {
            if integer_shininess {
                c.fragment.material.shininess = c.fragment.material.shininess.round().max(1.0);
            }
            c
        })
        .collect()
}

/// What `bench variants` measured: the rows, and the CPU batch evaluator
/// ([`phongkit::specialise::shade_batch`], every core) on the GPU's workload, per million
/// fragment-light evaluations, with its thread count.
pub struct Report {
    /// One row per [`Config`].
    pub rows: Vec<Row>,
    /// Median time of the CPU batch evaluator (precise) per million evaluations.
    pub batch_per_million: Duration,
    /// Threads it used.
    pub batch_threads: usize,
}

/// Runs every row: timing on the "8 mixed" scene (`fragments` fragments on the GPU,
/// `cpu_fragments` on the CPU, `repetitions` alternating runs), errors on `cases`
/// random cases through the WGSL conformance kernel, all on `gpu`.
pub fn run(
    gpu: &Gpu,
    fragments: usize,
    cpu_fragments: usize,
    repetitions: usize,
    cases: usize,
) -> Result<Report, RunError> {
    let scene = &bench::scenes()[3];
    let lights_per_fragment = scene.lights.count() as f64;
    let per_million = |t: Duration, n: usize| t.div_f64(n as f64 * lights_per_fragment / 1e6);
    let configs = Config::all();
    let material = |c: &Config| phongkit::scene::Material {
        shininess: if c.integer_shininess { 32.0 } else { 32.5 },
        ..scene.material
    };
    // CPU first: lavapipe's threads would disturb it afterwards.
    let mut cpu = Vec::new();
    for c in &configs {
        let frags = bench::fragments(cpu_fragments, 8.0, material(c));
        let mut times = Vec::new();
        // One untimed pass first (caches, clock), then the timed ones.
        for k in 0..=repetitions {
            let t = Instant::now();
            let sum: f32 = frags
                .iter()
                .map(|f| c.variant.shade_unclamped(&scene.lights, f).x)
                .sum();
            std::hint::black_box(sum);
            if k > 0 {
                times.push(t.elapsed());
            }
        }
        cpu.push(per_million(median(times), cpu_fragments));
    }
    // The batch evaluator on the GPU's own workload (precise, non-integer shininess).
    let frags = bench::fragments(fragments, 8.0, material(&configs[0]));
    let mut out = vec![Vec3::ZERO; frags.len()];
    let mut times = Vec::new();
    for k in 0..=repetitions {
        let t = Instant::now();
        phongkit::specialise::shade_batch(&scene.lights, &frags, &mut out)
            .map_err(GpuError::from)?;
        if k > 0 {
            times.push(t.elapsed());
        }
    }
    let batch_per_million = per_million(median(times), fragments);
    // The GPU: every variant's kernel built and warmed first (llvmpipe compiles a
    // pipeline's shader at its first dispatch, a one-time cost that is not the kernel's),
    // then the variants take turns, one dispatch each, so that a spell of load falls on
    // all alike and each ratio to precise is measured side by side.
    let kernels = configs
        .iter()
        .map(|c| {
            let features = SceneFeatures {
                variant: c.variant,
                ..SceneFeatures::of_lights(&scene.lights, true)
            };
            let kernel = SceneKernel::new(gpu, &features)?;
            let frags = bench::fragments(fragments, 8.0, material(c));
            kernel.run(&scene.lights, &material(c), &frags, 1)?;
            Ok((kernel, frags))
        })
        .collect::<Result<Vec<_>, RunError>>()?;
    let mut gpu_times = vec![Vec::new(); configs.len()];
    for _ in 0..repetitions {
        for (k, (kernel, frags)) in kernels.iter().enumerate() {
            let c = &configs[k];
            gpu_times[k].extend(kernel.run(&scene.lights, &material(c), frags, 1)?.times);
        }
    }
    let ratios: Vec<Vec<f64>> = gpu_times
        .iter()
        .map(|t| {
            t.iter()
                .zip(&gpu_times[0])
                .map(|(a, p)| a.as_secs_f64() / p.as_secs_f64().max(1e-12))
                .collect()
        })
        .collect();
    let mut rows = Vec::new();
    for (((c, cpu_per_million), times), gpu_ratios) in
        configs.into_iter().zip(cpu).zip(gpu_times).zip(ratios)
    {
        let gpu_per_million = per_million(median(times), fragments);
        let (max_error, p999_error, byte_mismatch, max_error_own) = errors(gpu, &c, cases)?;
        rows.push(Row {
            config: c,
            gpu_per_million,
            gpu_ratios,
            cpu_per_million,
            max_error,
            p999_error,
            byte_mismatch,
            max_error_own,
        });
    }
    Ok(Report {
        rows,
        batch_per_million,
        batch_threads: phongkit::specialise::batch::threads(),
    })
}

/// The variant's GPU errors against the library's f64 oracle on `n` random cases.
fn errors(gpu: &Gpu, c: &Config, n: usize) -> Result<(f64, f64, f64, f64), RunError> {
    let cases = error_cases(n, c.integer_shininess);
    let mut runner = Runner::with_library(gpu, &[Backend::Wgsl], &c.variant.wgsl())?;
    let mut errors = Vec::with_capacity(cases.len() * 3);
    let mut mismatches = 0usize;
    let mut max_own = 0.0f64;
    for chunk in cases.chunks(32_768) {
        let results = runner.run(&Batch::from_cases(chunk.iter().map(Case::inputs)))?;
        for (case, r) in chunk.iter().zip(&results[0].results) {
            let oracle = reference::f64::shade(&case.lights, &case.fragment).to_array();
            let own = c
                .variant
                .shade_unclamped_f64(&case.lights, &case.fragment)
                .clamp(glam::DVec3::ZERO, glam::DVec3::ONE)
                .to_array();
            for ch in 0..3 {
                let got = f64::from(r.clamped[ch]);
                errors.push((got - oracle[ch]).abs());
                max_own = max_own.max((got - own[ch]).abs());
                let byte = |x: f64| (x * 255.0).round();
                mismatches += usize::from(byte(got) != byte(oracle[ch]));
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let max = errors.last().copied().unwrap_or(0.0);
    let p999 = errors
        .get((errors.len() as f64 * 0.999) as usize)
        .copied()
        .unwrap_or(max);
    Ok((
        max,
        p999,
        mismatches as f64 / errors.len().max(1) as f64,
        max_own,
    ))
}

/// The Markdown table of a report, and a line comparing the CPU batch evaluator with
/// lavapipe.
pub fn table(report: &Report, adapter: &str, fragments: usize, cases: usize) -> String {
    let rows = &report.rows;
    let ns = |d: Duration| d.as_secs_f64() * 1e3;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}\n\nGPU: {adapter}, the 8-mixed scene (8 lights) on {fragments} fragments, timestamp queries, the variants taking turns dispatch by dispatch, median; CPU: the f32 mirror on one thread. Errors: the GPU's clamped output on {cases} random cases against the library's f64 oracle.\n",
        super::stats::machine()
    );
    let header = [
        "variant",
        "GPU ms per M evaluations",
        "GPU time / precise, dispatch by dispatch (median, min..max)",
        "CPU ms per M evaluations",
        "max abs error",
        "99.9th percentile",
        "8-bit outputs differing",
        "max abs error vs its own formulas in f64",
    ]
    .map(String::from);
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.config.label(),
                format!("{:.2}", ns(r.gpu_per_million)),
                super::stats::ratio_spread(&r.gpu_ratios),
                format!("{:.2}", ns(r.cpu_per_million)),
                format!("{:.2e}", r.max_error),
                format!("{:.2e}", r.p999_error),
                format!("{:.4}%", 100.0 * r.byte_mismatch),
                format!("{:.2e}", r.max_error_own),
            ]
        })
        .collect();
    t.push_str(&super::stats::markdown_table(&header, &cells));
    if let Some(precise) = rows.first() {
        let _ = writeln!(
            t,
            "\nCPU batch evaluator (`shade_batch`, {} threads, the same {fragments} fragments): {:.2} ms per M evaluations, {:.2}x lavapipe's precise throughput.",
            report.batch_threads,
            ns(report.batch_per_million),
            precise.gpu_per_million.as_secs_f64()
                / report.batch_per_million.as_secs_f64().max(1e-12)
        );
    }
    t
}

/// Whether row `a` is dominated by another row (no slower on the GPU and no less
/// accurate at the 99.9th percentile, one of them strictly).
pub fn dominated(rows: &[Row], a: &Row) -> bool {
    rows.iter().any(|b| {
        b.gpu_per_million <= a.gpu_per_million
            && b.p999_error <= a.p999_error
            && (b.gpu_per_million < a.gpu_per_million || b.p999_error < a.p999_error)
    })
}
