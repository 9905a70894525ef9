//! The streaming conformance run: one producer thread per core draws whole batches of
//! cases, evaluates them on the CPU (reference, cpu-batch, oracle, intervals) and packs
//! them, 512 cases at a time, while the GPU runs an earlier batch; the batches are judged
//! in order, so the report does not depend on the number of producers, and memory stays
//! bounded by a few batches whatever the number of cases.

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
    /// Wall time its producer thread spent on this batch: the cases, every CPU answer
    /// (reference, cpu-batch, oracle, intervals) and the packing.
    produce_time: Duration,
}

/// The CPU's answers for `cases`, appended to `p` with the cases themselves, packed for
/// the GPU. The interval evaluator is the most expensive part of a run.
fn add_answers(p: &mut Prepared, cases: &[Case], job: Job) {
    let start = Instant::now();
    p.reference.extend(
        cases
            .iter()
            .map(|c| Output::of_unclamped((job.reference)(&c.lights, &c.fragment))),
    );
    p.reference_time += start.elapsed();
    let start = Instant::now();
    p.cpu_batch.extend(
        cases
            .iter()
            .map(|c| Output::of_cpu_batch(&c.lights, &c.fragment)),
    );
    p.cpu_batch_time += start.elapsed();
    if job.kind == Kind::Intervals {
        let inputs: Vec<_> = cases.iter().map(|c| (&c.lights, &c.fragment)).collect();
        p.bounds.extend(
            interval::shade_unclamped_all(&inputs)
                .into_iter()
                .map(|b| b.to_array()),
        );
    }
    p.tolerance.extend(
        cases
            .iter()
            .map(|c| job.rule.tolerance(c.fragment.material.shininess)),
    );
    p.oracle.extend(
        cases
            .iter()
            .map(|c| oracle::shade_unclamped(&c.lights, &c.fragment)),
    );
    p.batch.push_cases(cases.iter().map(Case::inputs));
}

/// Cases drawn and answered at a time: they and their answers stay in the caches.
const BLOCK: usize = 512;

impl Prepared {
    /// A batch with no case yet, judged by `kind`.
    fn empty(kind: Kind) -> Prepared {
        Prepared {
            ids: Vec::new(),
            tolerance: Vec::new(),
            kind,
            bounds: Vec::new(),
            expect: Vec::new(),
            oracle: Vec::new(),
            reference: Vec::new(),
            cpu_batch: Vec::new(),
            batch: Batch::default(),
            reference_time: Duration::ZERO,
            cpu_batch_time: Duration::ZERO,
            produce_time: Duration::ZERO,
        }
    }

    /// Empties this batch for the next, its vectors keeping their memory.
    fn clear(&mut self) {
        self.ids.clear();
        self.tolerance.clear();
        self.bounds.clear();
        self.expect.clear();
        self.oracle.clear();
        self.reference.clear();
        self.cpu_batch.clear();
        self.batch.cases.clear();
        self.batch.directional.clear();
        self.batch.point.clear();
        self.batch.spot.clear();
        self.reference_time = Duration::ZERO;
        self.cpu_batch_time = Duration::ZERO;
        self.produce_time = Duration::ZERO;
    }
}

/// How every batch of a run is judged.
#[derive(Clone, Copy)]
struct Job {
    rule: Rule,
    kind: Kind,
    reference: Evaluator,
}

/// One batch of a run: the catalogue, or a range of random case indices.
enum BatchOf {
    Catalogue,
    Random(std::ops::Range<u64>),
}

impl BatchOf {
    /// Draws the batch's cases (random ones of `seed`, [`BLOCK`] at a time over the cases
    /// in `scratch`, whose light vectors keep their memory from block to block) and their
    /// answers into `p` (an empty batch, perhaps one judged before), timed.
    fn prepare(self, seed: u64, job: Job, scratch: &mut Vec<Case>, mut p: Prepared) -> Prepared {
        let start = Instant::now();
        match self {
            BatchOf::Catalogue => {
                let cat = cases::catalogue();
                p.ids.extend(cat.iter().map(|c| CaseId::Catalogue(c.name)));
                p.expect.extend(cat.iter().map(|c| c.expect));
                let cases: Vec<Case> = cat.into_iter().map(|c| c.case).collect();
                add_answers(&mut p, &cases, job);
            }
            BatchOf::Random(range) => {
                let mut next = range.start;
                while next < range.end {
                    let block = next..(next + BLOCK as u64).min(range.end);
                    next = block.end;
                    draw(seed, block.clone(), scratch);
                    p.ids.extend(block.map(CaseId::Random));
                    add_answers(&mut p, scratch, job);
                }
                p.expect.resize(p.ids.len(), Expect::Oracle);
            }
        }
        p.produce_time = start.elapsed();
        p
    }
}

/// Random cases `indices` of `seed` in `cases`, over the cases already there.
fn draw(seed: u64, indices: std::ops::Range<u64>, cases: &mut Vec<Case>) {
    let n = (indices.end - indices.start) as usize;
    cases.truncate(n);
    let reused = cases.len() as u64;
    for (case, i) in cases.iter_mut().zip(indices.clone()) {
        cases::random_case_into(seed, i, case);
    }
    cases.extend((indices.start + reused..indices.end).map(|i| cases::random_case(seed, i)));
}

/// The batches of `shard` of a run of `total` random cases, in order: the catalogue
/// (first shard only), then the shard's random cases `batch_size` at a time.
#[derive(Clone, Copy)]
struct Batches {
    catalogue: bool,
    /// The random cases' indices, `start..end`.
    start: u64,
    end: u64,
    batch_size: u64,
}

impl Batches {
    fn new(shard: Shard, total: u64, batch_size: u64) -> Batches {
        let cases = shard.range(total);
        Batches {
            catalogue: shard.has_catalogue(),
            start: cases.start,
            end: cases.end,
            batch_size,
        }
    }

    /// How many batches.
    fn len(self) -> u64 {
        u64::from(self.catalogue) + (self.end - self.start).div_ceil(self.batch_size)
    }

    /// Batch `j` (below [`Batches::len`]).
    fn get(self, j: u64) -> BatchOf {
        if self.catalogue && j == 0 {
            return BatchOf::Catalogue;
        }
        let start = self.start + (j - u64::from(self.catalogue)) * self.batch_size;
        BatchOf::Random(start..start.saturating_add(self.batch_size).min(self.end))
    }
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
///
/// ```
/// use phongkit_conform::backend::Backend;
/// use phongkit_conform::conformance::verdict::{Kind, Rule};
/// use phongkit_conform::conformance::{Options, run};
/// use phongkit_conform::gpu::Gpu;
///
/// let gpu = Gpu::lavapipe().unwrap(); // or Gpu::from_device(&device, &queue)
/// let options = Options {
///     cases: 2_000,
///     seed: 1,
///     backends: vec![Backend::Wgsl, Backend::Spirv],
///     verdict: Kind::Intervals,
///     rule: Rule::DEFAULT,
///     batch_size: Options::DEFAULT_BATCH,
///     shard: None,
///     reference: Options::REFERENCE,
/// };
/// let report = run::run(&gpu, &options, |_done| {}).unwrap();
/// assert!(report.passed, "{}", report.table());
/// // A row per backend, beside the f32 reference's and the CPU batch evaluator's.
/// let rows: Vec<&str> = report.backends.keys().map(String::as_str).collect();
/// assert_eq!(rows, ["cpu-batch", "reference", "spirv", "wgsl"]);
/// assert!(report.backends.values().all(|b| b.failures == 0 && b.cases > 2_000));
/// ```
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
    let mut produced = Duration::ZERO;
    let (seed, total) = (options.seed, options.cases);
    let job = Job {
        rule: options.rule,
        kind: options.verdict,
        reference: options.reference,
    };
    let batches = Batches::new(options.shard.unwrap_or(Shard::WHOLE), total, batch_size);
    let producers = (phongkit::specialise::batch::threads() as u64).clamp(1, batches.len().max(1));
    std::thread::scope(|scope| -> Result<(), RunError> {
        // Producer `k` prepares batches k, k + producers, ... on its own core, one batch
        // ahead of the GPU; the batches are judged in order, so the report does not depend
        // on the number of producers. Each producer gets its judged batches back to fill
        // again, so a run allocates for its first few batches only.
        let queues: Vec<_> = (0..producers)
            .map(|k| {
                let (tx, rx) = mpsc::sync_channel::<Prepared>(1);
                let (back, judged) = mpsc::channel::<Prepared>();
                scope.spawn(move || {
                    let mut scratch = Vec::new();
                    for j in (k..batches.len()).step_by(producers as usize) {
                        let mut empty = judged
                            .try_recv()
                            .unwrap_or_else(|_| Prepared::empty(job.kind));
                        empty.clear();
                        let p = batches.get(j).prepare(seed, job, &mut scratch, empty);
                        if tx.send(p).is_err() {
                            return;
                        }
                    }
                });
                (rx, back)
            })
            .collect();
        let mut done = 0;
        for j in 0..batches.len() {
            let (queue, back) = &queues[(j % producers) as usize];
            // A producer stops early only by panicking; the scope then passes its panic on.
            let Ok(prepared) = queue.recv() else { break };
            produced += prepared.produce_time;
            let gpu = runner.run(&prepared.batch)?;
            judge_batch(&prepared, &gpu, &mut stats);
            done += prepared.ids.len() as u64;
            progress(done);
            // The producer may have finished: then the batch is dropped here.
            let _ = back.send(prepared);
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
