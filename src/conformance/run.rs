//! The streaming conformance run: cases are generated, evaluated on the CPU (reference
//! and oracle) and packed on one thread while the GPU runs the previous batch, so memory
//! stays bounded by a few batches whatever the number of cases.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use glam::{DVec3, Vec3};

use super::cases::{self, Case, Expect};
use super::report::{BackendStats, CaseId, Report};
use super::verdict::{self, Output, Rule, Tolerance};
use crate::gpu::{Backend, Batch, GpuError, Runner};
use crate::layout::GpuCase;
use crate::reference;

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Number of random cases (the catalogue always runs too).
    pub cases: u64,
    /// Seed of the random cases.
    pub seed: u64,
    /// GPU backends to check.
    pub backends: Vec<Backend>,
    /// The acceptance rule.
    pub rule: Rule,
    /// Cases per GPU batch.
    pub batch_size: usize,
}

impl Options {
    /// The default batch size: 32768 cases (4 MiB of cases, 1 MiB of results).
    pub const DEFAULT_BATCH: usize = 32768;
}

/// Packs cases for the GPU: each case's lights go to the three arrays in case order.
pub fn pack(cases: &[Case]) -> Batch {
    let mut batch = Batch::default();
    batch.cases.reserve(cases.len());
    for c in cases {
        let offsets = batch.push_lights(&c.lights);
        batch
            .cases
            .push(GpuCase::new(&c.fragment, &c.lights, offsets));
    }
    batch
}

/// One batch, ready for the GPU, with the CPU's answers.
struct Prepared {
    ids: Vec<CaseId>,
    tolerance: Vec<Tolerance>,
    expect: Vec<Expect>,
    oracle: Vec<DVec3>,
    reference: Vec<Output>,
    batch: Batch,
    reference_time: Duration,
}

fn prepare(ids: Vec<CaseId>, cases: Vec<Case>, expect: Vec<Expect>, rule: Rule) -> Prepared {
    let tolerance = cases
        .iter()
        .map(|c| rule.tolerance(c.fragment.material.shininess))
        .collect();
    let start = Instant::now();
    let reference = cases
        .iter()
        .map(|c| {
            let unclamped = reference::f32::shade_unclamped(&c.lights, &c.fragment);
            Output {
                unclamped,
                clamped: reference::f32::saturate(unclamped),
            }
        })
        .collect();
    let reference_time = start.elapsed();
    let oracle = cases
        .iter()
        .map(|c| reference::f64::shade_unclamped(&c.lights, &c.fragment))
        .collect();
    Prepared {
        ids,
        tolerance,
        expect,
        oracle,
        reference,
        batch: pack(&cases),
        reference_time,
    }
}

/// The catalogue as one batch.
fn catalogue_batch(rule: Rule) -> Prepared {
    let cat = cases::catalogue();
    let ids = cat.iter().map(|c| CaseId::Catalogue(c.name)).collect();
    let expect = cat.iter().map(|c| c.expect).collect();
    prepare(ids, cat.into_iter().map(|c| c.case).collect(), expect, rule)
}

fn random_batch(seed: u64, range: std::ops::Range<u64>, rule: Rule) -> Prepared {
    let ids = range.clone().map(CaseId::Random).collect();
    let cases: Vec<Case> = range.map(|i| cases::random_case(seed, i)).collect();
    let expect = vec![Expect::Oracle; cases.len()];
    prepare(ids, cases, expect, rule)
}

fn to_output(r: &crate::layout::GpuResult) -> Output {
    Output {
        unclamped: Vec3::from_slice(&r.unclamped[..3]),
        clamped: Vec3::from_slice(&r.clamped[..3]),
    }
}

/// Runs the catalogue and `options.cases` random cases on every backend, calling
/// `progress` with the number of cases done after each batch.
pub fn run(options: &Options, mut progress: impl FnMut(u64)) -> Result<Report, GpuError> {
    let start = Instant::now();
    let mut runner = Runner::new(&options.backends)?;
    let batch_size = options.batch_size.clamp(1, runner.max_cases()) as u64;
    let mut stats: Vec<BackendStats> = std::iter::once("reference".to_string())
        .chain(options.backends.iter().map(|b| b.name().to_string()))
        .map(BackendStats::new)
        .collect();
    let (tx, rx) = mpsc::sync_channel::<Prepared>(1);
    let (seed, total, rule) = (options.seed, options.cases, options.rule);
    std::thread::scope(|scope| -> Result<(), GpuError> {
        scope.spawn(move || {
            if tx.send(catalogue_batch(rule)).is_err() {
                return;
            }
            let mut next = 0;
            while next < total {
                let end = (next + batch_size).min(total);
                if tx.send(random_batch(seed, next..end, rule)).is_err() {
                    return;
                }
                next = end;
            }
        });
        let mut done = 0;
        for prepared in rx {
            let gpu = runner.run(&prepared.batch)?;
            judge_batch(&prepared, &gpu, &mut stats);
            done += prepared.ids.len() as u64;
            progress(done);
        }
        Ok(())
    })?;
    Ok(Report::new(
        options,
        runner.describe(),
        stats,
        start.elapsed(),
    ))
}

fn judge_batch(p: &Prepared, gpu: &[crate::gpu::BackendResults], stats: &mut [BackendStats]) {
    let (reference_stats, gpu_stats) = stats.split_first_mut().expect("reference row");
    reference_stats.add_time(p.reference_time);
    let cases = || {
        let judged = p.ids.iter().zip(&p.tolerance).zip(&p.oracle).zip(&p.expect);
        judged
            .map(|(((id, tol), oracle), expect)| (*id, *tol, *oracle, *expect))
            .zip(&p.reference)
    };
    for ((id, tol, oracle, expect), &reference) in cases() {
        let v = verdict::judge(reference, oracle, expect, tol);
        reference_stats.record(id, &v, 0.0);
    }
    for ((_, results, time), s) in gpu.iter().zip(gpu_stats) {
        s.add_time(*time);
        for (((id, tol, oracle, expect), reference), result) in cases().zip(results) {
            let got = to_output(result);
            let v = verdict::judge(got, oracle, expect, tol);
            let vs_reference = (got.clamped - reference.clamped).abs().max_element() as f64;
            s.record(id, &v, vs_reference);
        }
    }
}
