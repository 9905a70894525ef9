//! The streaming conformance run: cases are generated, evaluated on the CPU (reference
//! and oracle) and packed on one thread while the GPU runs the previous batch, so memory
//! stays bounded by a few batches whatever the number of cases.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use glam::{DVec3, Vec3};

use super::cases::{self, Case, Expect};
use super::options::{Evaluator, Options};
use super::oracle;
use super::report::{BackendStats, CPU_BATCH, CaseId, REFERENCE, Report};
use super::shard::Shard;
use super::verdict::{self, Kind, Output, Rule, Tolerance, Verdict};
use crate::gpu::Gpu;
use crate::runner::{RunError, Runner};
use phongkit::layout::Batch;
use phongkit::reference::interval::{self, Interval};

/// One batch, ready for the GPU, with the CPU's answers.
struct Prepared {
    ids: Vec<CaseId>,
    tolerance: Vec<Tolerance>,
    kind: Kind,
    /// The interval of each unclamped channel (empty for the tolerance verdict).
    bounds: Vec<[Interval; 3]>,
    expect: Vec<Expect>,
    oracle: Vec<DVec3>,
    reference: Vec<Output>,
    /// The CPU batch evaluator's lanes (pow in the lanes), one case at a time.
    cpu_batch: Vec<Output>,
    batch: Batch,
    reference_time: Duration,
    cpu_batch_time: Duration,
    /// Wall time the producer spent on this batch: the cases, every CPU answer (reference,
    /// cpu-batch, oracle, intervals) and the packing, on every core.
    produce_time: Duration,
}

/// `f` over `items` split into one contiguous chunk per core, the results in order.
fn on_every_core<T: Sync, R: Send>(items: &[T], f: impl Fn(&[T]) -> R + Sync) -> Vec<R> {
    let chunk = items
        .len()
        .div_ceil(phongkit::specialise::batch::threads())
        .max(1);
    let f = &f;
    std::thread::scope(|scope| {
        let parts: Vec<_> = items
            .chunks(chunk)
            .map(|part| scope.spawn(move || f(part)))
            .collect();
        parts
            .into_iter()
            .map(|p| p.join().expect("case evaluation does not panic"))
            .collect()
    })
}

/// The CPU's answers for some cases.
#[derive(Default)]
struct Answers {
    tolerance: Vec<Tolerance>,
    bounds: Vec<[Interval; 3]>,
    oracle: Vec<DVec3>,
    reference: Vec<Output>,
    reference_time: Duration,
    cpu_batch: Vec<Output>,
    cpu_batch_time: Duration,
}

/// The CPU's answers for `cases`. The interval evaluator is the most expensive part of a
/// run (about 25x the oracle).
fn answers(cases: &[Case], job: Job) -> Answers {
    let start = Instant::now();
    let reference = cases
        .iter()
        .map(|c| Output::of_unclamped((job.reference)(&c.lights, &c.fragment)))
        .collect();
    let reference_time = start.elapsed();
    let start = Instant::now();
    let cpu_batch = cases
        .iter()
        .map(|c| Output::of_cpu_batch(&c.lights, &c.fragment))
        .collect();
    let cpu_batch_time = start.elapsed();
    let bounds = match job.kind {
        Kind::Intervals => {
            let inputs: Vec<_> = cases.iter().map(|c| (&c.lights, &c.fragment)).collect();
            interval::shade_unclamped_all(&inputs)
                .into_iter()
                .map(|b| b.to_array())
                .collect()
        }
        Kind::Tolerance => Vec::new(),
    };
    Answers {
        tolerance: cases
            .iter()
            .map(|c| job.rule.tolerance(c.fragment.material.shininess))
            .collect(),
        bounds,
        oracle: cases
            .iter()
            .map(|c| oracle::shade_unclamped(&c.lights, &c.fragment))
            .collect(),
        reference,
        reference_time,
        cpu_batch,
        cpu_batch_time,
    }
}

/// Evaluates `cases` on every core and packs them for the GPU.
fn prepare(ids: Vec<CaseId>, cases: Vec<Case>, expect: Vec<Expect>, job: Job) -> Prepared {
    let mut all = Answers::default();
    for part in on_every_core(&cases, |part| answers(part, job)) {
        all.tolerance.extend(part.tolerance);
        all.bounds.extend(part.bounds);
        all.oracle.extend(part.oracle);
        all.reference.extend(part.reference);
        // CPU time: the reference backend's own work.
        all.reference_time += part.reference_time;
        all.cpu_batch.extend(part.cpu_batch);
        all.cpu_batch_time += part.cpu_batch_time;
    }
    Prepared {
        ids,
        kind: job.kind,
        tolerance: all.tolerance,
        bounds: all.bounds,
        expect,
        oracle: all.oracle,
        reference: all.reference,
        cpu_batch: all.cpu_batch,
        batch: Batch::from_cases(cases.iter().map(Case::inputs)),
        reference_time: all.reference_time,
        cpu_batch_time: all.cpu_batch_time,
        produce_time: Duration::ZERO,
    }
}

/// How every batch of a run is judged.
#[derive(Clone, Copy)]
struct Job {
    rule: Rule,
    kind: Kind,
    reference: Evaluator,
}

/// The catalogue as one batch.
fn catalogue_batch(job: Job) -> Prepared {
    let start = Instant::now();
    let cat = cases::catalogue();
    let ids = cat.iter().map(|c| CaseId::Catalogue(c.name)).collect();
    let expect = cat.iter().map(|c| c.expect).collect();
    let mut p = prepare(ids, cat.into_iter().map(|c| c.case).collect(), expect, job);
    p.produce_time = start.elapsed();
    p
}

fn random_batch(seed: u64, range: std::ops::Range<u64>, job: Job) -> Prepared {
    let start = Instant::now();
    let indices: Vec<u64> = range.collect();
    let cases: Vec<Case> = on_every_core(&indices, |part| {
        part.iter()
            .map(|&i| cases::random_case(seed, i))
            .collect::<Vec<_>>()
    })
    .concat();
    let ids = indices.into_iter().map(CaseId::Random).collect();
    let expect = vec![Expect::Oracle; cases.len()];
    let mut p = prepare(ids, cases, expect, job);
    p.produce_time = start.elapsed();
    p
}

/// A GPU result as an [`Output`].
pub(super) fn to_output(r: &phongkit::layout::GpuResult) -> Output {
    Output {
        unclamped: Vec3::from_slice(&r.unclamped[..3]),
        clamped: Vec3::from_slice(&r.clamped[..3]),
    }
}

/// Runs the catalogue and `options.cases` random cases (or the shard's share of them) on
/// every backend on `gpu`, calling `progress` with the number of cases done after each
/// batch.
pub fn run(
    gpu: &Gpu,
    options: &Options,
    mut progress: impl FnMut(u64),
) -> Result<Report, RunError> {
    let start = Instant::now();
    let mut runner = Runner::new(gpu, &options.backends)?;
    let batch_size = options.batch_size.clamp(1, runner.max_cases()) as u64;
    let mut stats: Vec<BackendStats> = [REFERENCE, CPU_BATCH]
        .into_iter()
        .map(str::to_string)
        .chain(options.backends.iter().map(|b| b.name().to_string()))
        .map(BackendStats::new)
        .collect();
    let (tx, rx) = mpsc::sync_channel::<Prepared>(1);
    let mut produced = Duration::ZERO;
    let (seed, total) = (options.seed, options.cases);
    let job = Job {
        rule: options.rule,
        kind: options.verdict,
        reference: options.reference,
    };
    std::thread::scope(|scope| -> Result<(), RunError> {
        let shard = options.shard.unwrap_or(Shard::WHOLE);
        scope.spawn(move || {
            if shard.has_catalogue() && tx.send(catalogue_batch(job)).is_err() {
                return;
            }
            let cases = shard.range(total);
            let mut next = cases.start;
            while next < cases.end {
                let end = (next + batch_size).min(cases.end);
                if tx.send(random_batch(seed, next..end, job)).is_err() {
                    return;
                }
                next = end;
            }
        });
        let mut done = 0;
        for prepared in rx {
            produced += prepared.produce_time;
            let gpu = runner.run(&prepared.batch)?;
            judge_batch(&prepared, &gpu, &mut stats);
            done += prepared.ids.len() as u64;
            progress(done);
        }
        Ok(())
    })?;
    let mut report = Report::new(options, runner.describe(), stats, start.elapsed());
    report.producer_seconds = produced.as_secs_f64();
    Ok(report)
}

impl Prepared {
    /// Records the verdict on each case's output in `outputs` (in case order) in `s`,
    /// with its difference to the f32 reference.
    fn judge_outputs(&self, outputs: impl Iterator<Item = Output>, s: &mut BackendStats) {
        for (i, ((&id, reference), got)) in self
            .ids
            .iter()
            .zip(&self.reference)
            .zip(outputs)
            .enumerate()
        {
            let vs_reference = (got.clamped - reference.clamped).abs().max_element() as f64;
            s.record(id, &self.judge(i, got), vs_reference);
        }
    }

    /// The verdict on output `got` for case `i`.
    fn judge(&self, i: usize, got: Output) -> Verdict {
        let (oracle, expect, tol) = (self.oracle[i], self.expect[i], self.tolerance[i]);
        match self.kind {
            Kind::Intervals => verdict::judge_intervals(got, self.bounds[i], oracle, expect, tol),
            Kind::Tolerance => verdict::judge(got, oracle, expect, tol),
        }
    }
}

fn judge_batch(p: &Prepared, gpu: &[crate::runner::BackendResults], stats: &mut [BackendStats]) {
    let [reference_stats, cpu_batch_stats, gpu_stats @ ..] = stats else {
        unreachable!("run() makes the reference and cpu-batch rows first")
    };
    reference_stats.add_time(p.reference_time);
    for (i, (&id, &reference)) in p.ids.iter().zip(&p.reference).enumerate() {
        reference_stats.record(id, &p.judge(i, reference), 0.0);
    }
    cpu_batch_stats.add_time(p.cpu_batch_time);
    p.judge_outputs(p.cpu_batch.iter().copied(), cpu_batch_stats);
    for (crate::runner::BackendResults { results, time, .. }, s) in gpu.iter().zip(gpu_stats) {
        s.add_time(*time);
        p.judge_outputs(results.iter().map(to_output), s);
    }
}
