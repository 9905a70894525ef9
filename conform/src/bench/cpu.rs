//! `phongkit bench cpu`: the CPU batch evaluator ([`phongkit::specialise::shade_batch`])
//! against the scalar f32 reference looped over the same fragments on the same threads
//! (the baseline), and against the batch evaluator's lanes with libm's `powf` and without
//! AVX2 (how it shaded before `pow` ran in the lanes), at several fragment counts, with
//! the fraction of the machine's peak it reaches, measured in the same run ([`peak`]).

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use glam::Vec3;

use super::peak::{self, Peak};
use super::scenes::{BenchScene, fragments, patch_size, scenes};
use super::stats::{cpuinfo, markdown_table, median, per_fragment_light_ns, spread};
use phongkit::reference::lanes::{self, Isa, Pow};
use phongkit::specialise::batch;

/// The default fragment counts.
pub const DEFAULT_SIZES: [usize; 3] = [4096, 65_536, 1 << 20];

/// Floating-point operations of one point-light evaluation in the lanes with its `pow`,
/// counted in `src/reference/lanes/` with add, sub, mul, div and sqrt one each
/// (compares, selects, max, min and integer work not counted): the vector to the light
/// 3, its length 6 and the normalisation by it 3 (the length computed once for the
/// normalisation and the attenuation), attenuation 6, diffuse 11 (with N.L, which the
/// specular term shares), specular 54 ([`POW_FLOP`] and the rest of R.V), the light's
/// sum, scale and accumulation 9. The per-fragment work (normalising N and V, the
/// ambient term: 24) is not counted.
pub const POINT_LIGHT_FLOP: f64 = 92.0;

/// Of [`POINT_LIGHT_FLOP`], what the lanes skip where no fragment of a group needs `pow`
/// for a light: pow 36 (log2 16, the product 1, exp2 19) and its product with k_s i_s 3.
pub const POW_FLOP: f64 = 39.0;

/// Divisions of one point-light evaluation in the lanes, besides `pow`'s: the
/// normalisation of the vector to the light 3 and the attenuation 1.
pub const POINT_LIGHT_DIVISIONS: f64 = 4.0;

/// Square roots of one point-light evaluation: the distance to the light.
pub const POINT_LIGHT_SQUARE_ROOTS: f64 = 1.0;

/// `pow`'s division (log2's `f / (2 + f)`), where it runs.
pub const POW_DIVISIONS: f64 = 1.0;

/// Divisions and square roots of a fragment's own work, shared by its lights: normalising
/// N and V.
pub const FRAGMENT_DIVISIONS: f64 = 6.0;
/// See [`FRAGMENT_DIVISIONS`].
pub const FRAGMENT_SQUARE_ROOTS: f64 = 2.0;

/// The share of group-lights in which the lanes ran `pow` (1 with none).
fn pow_share(runs: lanes::PowRuns) -> f64 {
    if runs.of == 0 {
        1.0
    } else {
        runs.ran as f64 / runs.of as f64
    }
}

/// Flop per point-light evaluation as the lanes ran them, `pow` in `runs.ran` of
/// `runs.of` group-lights ([`lanes::pow_runs`]).
fn flop_run(runs: lanes::PowRuns) -> f64 {
    POINT_LIGHT_FLOP - POW_FLOP * (1.0 - pow_share(runs))
}

/// Divisions and square roots per point-light evaluation of fragments lit by `lights`
/// lights, `pow` as in `runs`, the fragments' own work shared out over their lights.
fn divider_work(runs: lanes::PowRuns, lights: usize) -> (f64, f64) {
    let lights = lights.max(1) as f64;
    (
        POINT_LIGHT_DIVISIONS + POW_DIVISIONS * pow_share(runs) + FRAGMENT_DIVISIONS / lights,
        POINT_LIGHT_SQUARE_ROOTS + FRAGMENT_SQUARE_ROOTS / lights,
    )
}

/// The percentage of the time the divider alone needs for `m_evaluations` M
/// evaluations per second of `work` (divisions, square roots) each, given its measured
/// rates in G lane-divisions and lane-square-roots per second (divisions and square
/// roots take turns on one unit, so their times add up).
fn divider_busy(m_evaluations: f64, work: (f64, f64), rates: (f64, f64)) -> f64 {
    100.0 * m_evaluations / 1e3 * (work.0 / rates.0 + work.1 / rates.1)
}

/// M fragment-light evaluations per second: `fragments` fragments of `lights` lights
/// each in `time` (NaN without a time).
fn m_evaluations_per_s(fragments: usize, lights: usize, time: Option<Duration>) -> f64 {
    (fragments * lights) as f64 / time.map_or(f64::NAN, |t| t.as_secs_f64()) / 1e6
}

/// GFLOP/s of `m_evaluations` M point-light evaluations per second of `flop` each.
fn gflops(m_evaluations: f64, flop: f64) -> f64 {
    m_evaluations * flop / 1e3
}

/// The percentage of `peak` GFLOP/s that `m_evaluations` M evaluations per second of
/// `flop` each reach.
fn percent_of_peak(m_evaluations: f64, flop: f64, peak: f64) -> f64 {
    100.0 * gflops(m_evaluations, flop) / peak
}

/// Cycles a thread takes per evaluation when `threads` threads at `ghz` GHz each run
/// `m_evaluations` M evaluations per second between them.
fn cycles_per_evaluation(m_evaluations: f64, threads: usize, ghz: f64) -> f64 {
    threads as f64 * ghz * 1e3 / m_evaluations
}

/// What a kernel runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// `reference::f32::shade` per fragment, on the batch evaluator's threads.
    Scalar,
    /// The lanes with this `pow` on this instruction set, on the batch's threads.
    Lanes(Pow, Isa),
}

impl Kernel {
    /// Its name in the table.
    pub fn name(self) -> String {
        match self {
            Kernel::Scalar => "scalar reference (baseline)".into(),
            Kernel::Lanes(pow, isa) => {
                let pow = match pow {
                    Pow::Lanes => "lane pow",
                    Pow::Libm => "libm pow",
                };
                format!("lanes, {pow}, {}", isa.name())
            }
        }
    }

    fn run(self, scene: &BenchScene, frags: &[phongkit::scene::Fragment], out: &mut [Vec3]) {
        let threads = batch::threads();
        match self {
            Kernel::Scalar => batch::on_threads(frags, out, threads, |f, o| {
                for (f, o) in f.iter().zip(o) {
                    *o = phongkit::reference::f32::shade(&scene.lights, f);
                }
            }),
            Kernel::Lanes(pow, isa) => batch::on_threads(frags, out, threads, |f, o| {
                lanes::shade_all_with(&scene.lights, f, o, pow, isa)
            }),
        }
    }
}

/// The kernels in table order: the baseline, the lanes as they were (libm pow, the
/// build's baseline instructions), lane pow on the baseline, the batch evaluator's
/// choice on this CPU, and where the CPU has FMA the fused lanes ([`Isa::Avx2Fma`]: not
/// bit-identical, so never the batch evaluator's choice).
pub fn kernels() -> Vec<Kernel> {
    let mut k = vec![
        Kernel::Scalar,
        Kernel::Lanes(Pow::Libm, Isa::Baseline),
        Kernel::Lanes(Pow::Lanes, Isa::Baseline),
    ];
    if Isa::detected() != Isa::Baseline {
        k.push(Kernel::Lanes(Pow::Lanes, Isa::detected()));
    }
    if Isa::Avx2Fma.runs_here() {
        k.push(Kernel::Lanes(Pow::Lanes, Isa::Avx2Fma));
    }
    k
}

/// One scene's measurements.
pub struct SceneRow {
    /// Scene name.
    pub name: &'static str,
    /// Number of lights.
    pub lights: usize,
    /// Per kernel (in [`kernels`] order), the median time at each size.
    pub times: Vec<Vec<Duration>>,
}

/// What `phongkit bench cpu` measured.
pub struct Measured {
    /// Fragment counts, ascending.
    pub sizes: Vec<usize>,
    /// Alternating rounds.
    pub rounds: usize,
    /// Runs of each kernel per round.
    pub repetitions: usize,
    /// Threads every kernel ran on.
    pub threads: usize,
    /// The kernels, in column order.
    pub kernels: Vec<Kernel>,
    /// The 4-point and 8-mixed scenes.
    pub scenes: Vec<SceneRow>,
    /// The measured peaks on the same threads ([`peak`]): kernel, instruction set,
    /// GFLOP/s (`None` where the CPU lacks the instructions).
    pub peaks: Vec<(Peak, Isa, Option<f64>)>,
    /// The multiply + add peak of the batch evaluator's instruction set on one thread
    /// alone (GFLOP/s): against it the threads' peak says whether the threads slowed each
    /// other (the report says which).
    pub one_thread_peak: Option<f64>,
    /// Round by round at 4 point lights and the largest size: the batch evaluator's
    /// kernel's M evaluations/s and the multiply + add peak of its instruction set
    /// measured right after it (GFLOP/s), so that a fraction compares the two under the
    /// same load of a shared machine.
    pub rounds_of_four: Vec<(f64, f64)>,
    /// How often the lanes ran `pow` for the 4 point lights at the largest size.
    pub pow_runs_of_four: lanes::PowRuns,
    /// The divider of the batch evaluator's instruction set on the same threads
    /// ([`Peak::Divide`], [`Peak::SquareRoot`]): G lane-divisions and lane-square-roots
    /// per second (`None` where the CPU lacks the instructions).
    pub divider: Option<(f64, f64)>,
    /// The clock of each thread in GHz, measured on the same threads after the peaks
    /// ([`peak::clock_ghz`]; `None` where it cannot be).
    pub clock: Option<f64>,
}

/// Iterations of the peak kernel measured in each round (a tenth of [`PEAK_ITERATIONS`]).
const ROUND_PEAK_ITERATIONS: u64 = PEAK_ITERATIONS / 10;

/// Iterations of each peak kernel per thread (about 0.1-0.3 s on 2-core machines).
const PEAK_ITERATIONS: u64 = 50_000_000;

/// Iterations of each divider kernel per thread (an iteration takes five to ten times as
/// long as a multiply + add one).
const DIVIDER_ITERATIONS: u64 = PEAK_ITERATIONS / 8;

/// Iterations of the clock's chains per thread (16 adds each: about 0.25 s at 3 GHz).
const CLOCK_ITERATIONS: u64 = PEAK_ITERATIONS;

/// The divider's rates on the batch evaluator's instruction set ([`Measured::divider`]).
fn divider(threads: usize) -> Option<(f64, f64)> {
    let rate = |p| peak::gflops(p, Isa::detected(), threads, DIVIDER_ITERATIONS);
    Some((rate(Peak::Divide)?, rate(Peak::SquareRoot)?))
}

/// The peaks that bound the kernels of [`kernels`]: multiply + add on the baseline and
/// on the detected instruction set (the lanes' mix), FMA on AVX2.
fn peaks(threads: usize) -> Vec<(Peak, Isa, Option<f64>)> {
    let mut out = vec![(Peak::MulAdd, Isa::Baseline)];
    if Isa::detected() == Isa::Avx2 {
        out.push((Peak::MulAdd, Isa::Avx2));
        out.push((Peak::Fma, Isa::Avx2));
    }
    out.into_iter()
        .map(|(p, isa)| (p, isa, peak::gflops(p, isa, threads, PEAK_ITERATIONS)))
        .collect()
}

/// Runs the 4-point and 8-mixed scenes: at each of `sizes` fragments, `rounds` rounds in
/// which every kernel in turn shades them `repetitions` times (after one untimed run);
/// a kernel's time is the median of its round medians.
pub fn run(sizes: &[usize], rounds: usize, repetitions: usize) -> Measured {
    let kernels = kernels();
    let batch_kernel = kernels
        .iter()
        .position(|&k| k == Kernel::Lanes(Pow::Lanes, Isa::detected()));
    let mut rows = Vec::new();
    let mut rounds_of_four = Vec::new();
    let mut pow_runs_of_four = lanes::PowRuns { of: 0, ran: 0 };
    for scene in scenes()
        .into_iter()
        .filter(|s| matches!(s.name, "4 point" | "8 mixed"))
    {
        let mut times = vec![Vec::new(); kernels.len()];
        for &n in sizes {
            let frags = fragments(n, patch_size(&scene), scene.material);
            // The 4 point lights at the largest size: where the fraction of peak is taken.
            let four_at_largest = scene.name == "4 point" && Some(&n) == sizes.last();
            if four_at_largest {
                pow_runs_of_four = lanes::pow_runs(&scene.lights, &frags);
            }
            let mut out = vec![Vec3::ZERO; n];
            let mut round_medians = vec![Vec::new(); kernels.len()];
            for k in &kernels {
                k.run(&scene, &frags, &mut out);
            }
            for _ in 0..rounds {
                for (k, kernel) in kernels.iter().enumerate() {
                    let mut t = Vec::new();
                    for _ in 0..repetitions {
                        let start = Instant::now();
                        kernel.run(&scene, &frags, &mut out);
                        t.push(start.elapsed());
                        std::hint::black_box(&out);
                    }
                    round_medians[k].push(median(t));
                }
                if let (true, Some(k)) = (four_at_largest, batch_kernel) {
                    let rate = m_evaluations_per_s(
                        n,
                        scene.lights.count(),
                        round_medians[k].last().copied(),
                    );
                    let peak = peak::gflops(
                        Peak::MulAdd,
                        Isa::detected(),
                        batch::threads(),
                        ROUND_PEAK_ITERATIONS,
                    );
                    rounds_of_four.push((rate, peak.unwrap_or(f64::NAN)));
                }
            }
            for (k, m) in round_medians.into_iter().enumerate() {
                times[k].push(median(m));
            }
        }
        rows.push(SceneRow {
            name: scene.name,
            lights: scene.lights.count(),
            times,
        });
    }
    Measured {
        sizes: sizes.to_vec(),
        rounds,
        repetitions,
        threads: batch::threads(),
        kernels,
        scenes: rows,
        peaks: peaks(batch::threads()),
        one_thread_peak: peak::gflops(Peak::MulAdd, Isa::detected(), 1, PEAK_ITERATIONS),
        rounds_of_four,
        pow_runs_of_four,
        divider: divider(batch::threads()),
        clock: peak::clock_ghz(batch::threads(), CLOCK_ITERATIONS),
    }
}

/// The fraction of the peak round by round: each round's kernel rate against the peak
/// measured right after it, counting [`POINT_LIGHT_FLOP`] per evaluation and counting
/// the flop run (`pow` as in `runs`). `None` without rounds.
fn rounds_line(rounds: &[(f64, f64)], size: usize, runs: lanes::PowRuns) -> Option<String> {
    if rounds.is_empty() {
        return None;
    }
    let fractions = |flop: f64| -> Vec<f64> {
        rounds
            .iter()
            .map(|&(rate, peak)| percent_of_peak(rate, flop, peak))
            .collect()
    };
    let rates: Vec<f64> = rounds.iter().map(|r| r.0).collect();
    let peaks: Vec<f64> = rounds.iter().map(|r| r.1).collect();
    Some(format!(
        "Round by round at {size} fragments (each round's 4-point-light median against the multiply + add peak measured right after it, so that both see the same load of a shared machine; {} rounds, median (min..max)): the fraction of the peak in percent **{}** counting the flop run, {} counting every evaluation's pow; the kernel {} M evaluations/s, the peak {} GFLOP/s.",
        rounds.len(),
        spread(&fractions(flop_run(runs)), 1),
        spread(&fractions(POINT_LIGHT_FLOP), 1),
        spread(&rates, 1),
        spread(&peaks, 1)
    ))
}

/// The band, as shares of `threads` times one thread's peak, in which the threads' peak
/// says that the threads did not slow each other and the load held still.
const WHOLE_CORES: (f64, f64) = (0.9, 1.05);

/// What the threads' peak `all` against one thread's `one` (both GFLOP/s) says about the
/// host: `threads` threads on cores of their own run `threads` times one thread's peak;
/// fewer, they slowed each other (one core, or cores shared with other work); more, one
/// thread alone was slowed by a load that came and went. Within the band it says nothing
/// of a load that slows every thread alike: the peaks' flop per cycle show that.
fn threads_line(threads: usize, one: f64, all: f64) -> String {
    let times = all / one;
    let n = threads as f64;
    let verdict = if times < WHOLE_CORES.0 * n {
        "**the threads slowed each other (sharing cores, or cores shared with other work): this run's fractions are not comparable with another run's**"
    } else if times > WHOLE_CORES.1 * n {
        "**one thread alone ran slower than each of them: the host's load changed during the run, and its fractions are not comparable with another run's**"
    } else {
        "the threads did not slow each other (a load slowing them all alike shows instead in the peaks' flop per cycle, below what the pipes give)"
    };
    format!(
        "On one thread alone the same multiply + add peak reads {one:.1} GFLOP/s; the {threads} threads' {all:.1} are {times:.2}x that, where {threads} threads on cores of their own give {threads}x: {verdict}."
    )
}

/// The Markdown table of `m`, and the batch evaluator's fraction of peak.
pub fn table(m: &Measured) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "{}\n", super::stats::machine());
    let _ = writeln!(
        t,
        "CPU: {}, {} threads, the batch evaluator's lanes on {}; per size, {} alternating rounds of {} runs of each kernel, the median of the round medians. M evaluations/s is fragment-light evaluations at the largest size; ns per fragment-light is the slope between the two largest sizes; cycles of a thread per evaluation are at the largest size and the clock measured in the run (below); ratios are speed-ups over the lanes with libm pow on the baseline instructions (the batch evaluator before pow ran in the lanes).\n",
        cpuinfo("model name").unwrap_or_else(|| "unknown model".into()),
        m.threads,
        Isa::detected().name(),
        m.rounds,
        m.repetitions
    );
    let sizes: Vec<String> = m.sizes.iter().map(usize::to_string).collect();
    let mut header = vec!["scene".to_string(), "kernel".to_string()];
    header.extend(sizes.iter().map(|s| format!("ms at {s}")));
    header.push("M evaluations/s".into());
    header.push("ns per fragment-light".into());
    header.push("cycles of a thread per evaluation".into());
    header.push(format!("speed-up ({})", sizes.join(" / ")));
    let mut rows = Vec::new();
    let rate = |times: &[Duration], lights: usize| {
        m_evaluations_per_s(*m.sizes.last().unwrap_or(&0), lights, times.last().copied())
    };
    for s in &m.scenes {
        let before = &s.times[1];
        for (k, times) in m.kernels.iter().zip(&s.times) {
            let mut row = vec![format!("{} ({} lights)", s.name, s.lights), k.name()];
            row.extend(
                times
                    .iter()
                    .map(|d| format!("{:.3}", d.as_secs_f64() * 1e3)),
            );
            let m_evaluations = rate(times, s.lights);
            row.push(format!("{m_evaluations:.1}"));
            row.push(format!(
                "{:.2}",
                per_fragment_light_ns(&m.sizes, times, s.lights)
            ));
            row.push(m.clock.map_or("n/a".into(), |ghz| {
                format!(
                    "{:.1}",
                    cycles_per_evaluation(m_evaluations, m.threads, ghz)
                )
            }));
            let speed_up: Vec<String> = times
                .iter()
                .zip(before)
                .map(|(a, b)| format!("{:.2}", b.as_secs_f64() / a.as_secs_f64().max(1e-12)))
                .collect();
            row.push(speed_up.join(" / "));
            rows.push(row);
        }
    }
    t.push_str(&markdown_table(&header, &rows));
    if let Some(four) = m.scenes.iter().find(|s| s.name == "4 point") {
        let rate_of = |kernel: Kernel| {
            m.kernels
                .iter()
                .position(|&k| k == kernel)
                .map(|i| rate(&four.times[i], four.lights))
        };
        let best = rate_of(Kernel::Lanes(Pow::Lanes, Isa::detected())).unwrap_or(f64::NAN);
        let run = flop_run(m.pow_runs_of_four);
        let peak_of = |peak: Peak, isa: Isa| {
            m.peaks
                .iter()
                .find(|(p, i, _)| (*p, *i) == (peak, isa))
                .and_then(|(.., g)| *g)
        };
        // The fraction of `peak` that `rate` M evaluations/s of `flop` each reach.
        let percent = |rate: f64, flop: f64, peak: Option<f64>| {
            peak.map_or("n/a".to_string(), |g| {
                format!("{:.1}%", percent_of_peak(rate, flop, g))
            })
        };
        let _ = writeln!(
            t,
            "\nMeasured peaks on the same {} threads (`conform/src/bench/peak.rs`: independent chains of 128- or 256-bit operations in registers, shared out in chunks as the fragments are, the best of 3 runs), per cycle at the clock measured on the same threads after them, {} (chains of dependent integer adds, one a cycle: `peak::clock_ghz`; /proc/cpuinfo's nominal clock is {}):\n",
            m.threads,
            m.clock
                .map_or("not measured".to_string(), |g| format!("{g:.2} GHz")),
            super::stats::nominal_clock_ghz()
                .map_or("unknown".to_string(), |g| format!("{g:.2} GHz"))
        );
        let mut rows = Vec::new();
        for &(p, isa, g) in &m.peaks {
            let per_cycle = match (g, m.clock) {
                (Some(g), Some(ghz)) => format!("{:.1}", g / ghz / m.threads as f64),
                _ => "n/a".into(),
            };
            rows.push(vec![
                format!("{}, {}", p.name(), isa.name()),
                g.map_or("not on this CPU".into(), |g| format!("{g:.1}")),
                per_cycle,
                percent(best, run, g),
                percent(best, POINT_LIGHT_FLOP, g),
            ]);
        }
        let header = [
            "peak kernel",
            "GFLOP/s",
            "flop per cycle per thread",
            "4 point lights (lanes, lane pow, bit-identical ISA) of it, the flop run",
            "counting every evaluation's pow",
        ]
        .map(String::from);
        t.push_str(&markdown_table(&header, &rows));
        let threads_peak = peak_of(Peak::MulAdd, Isa::detected());
        if let (Some(one), Some(all)) = (m.one_thread_peak, threads_peak) {
            let _ = writeln!(t, "\n{}", threads_line(m.threads, one, all));
        }
        let runs = m.pow_runs_of_four;
        let _ = writeln!(
            t,
            "\nFraction of peak, 4 point lights: {best:.1} M evaluations/s. An evaluation with its pow is {POINT_LIGHT_FLOP} flop (counted in `conform/src/bench/cpu.rs`); the lanes ran pow in {} of {} group-lights ({:.1}%, `phongkit::reference::lanes::pow_runs`) and skip its {POW_FLOP} flop in the others, so they ran {run:.1} flop per evaluation: {:.1} GFLOP/s ({:.1} counting every evaluation's pow). The lanes use no FMA (it would change the bits between instruction sets), so the multiply + add peak of their instruction set is the one they can reach.",
            runs.ran,
            runs.of,
            100.0 * pow_share(runs),
            gflops(best, run),
            gflops(best, POINT_LIGHT_FLOP),
        );
        if let Some(ghz) = m.clock {
            let cycles = cycles_per_evaluation(best, m.threads, ghz);
            let _ = writeln!(
                t,
                "\nIn cycles, the figure to compare between machines: at the measured {ghz:.2} GHz on {} threads the lanes take {cycles:.2} cycles of a thread per evaluation ({:.0} per group of {} fragments and light) and run {:.2} flop a cycle a thread.",
                m.threads,
                cycles * lanes::LANES as f64,
                lanes::LANES,
                run / cycles,
            );
        }
        if let Some(line) = rounds_line(&m.rounds_of_four, *m.sizes.last().unwrap_or(&0), runs) {
            let _ = writeln!(t, "\n{line}");
        }
        if let Some(rates) = m.divider {
            let work = divider_work(runs, four.lights);
            let _ = writeln!(
                t,
                "\nThe divider, measured the same way (independent chains of {isa} divisions, then of square roots, on the same threads): {:.1} G lane-divisions/s and {:.1} G lane-square-roots/s. At 4 point lights the lanes run {:.2} divisions and {:.2} square roots per evaluation (per light {POINT_LIGHT_DIVISIONS} divisions, the vector to the light's normalisation and the attenuation, and its length's {POINT_LIGHT_SQUARE_ROOTS} square root; log2's {POW_DIVISIONS} division where pow runs; per fragment N's and V's normalisations, {FRAGMENT_DIVISIONS} and {FRAGMENT_SQUARE_ROOTS}, shared by its {} lights), so at {best:.1} M evaluations/s the divider alone is busy **{:.0}%** of the time (divisions and square roots take turns on one unit): the least time they take, however well the rest of the work overlaps them.",
                rates.0,
                rates.1,
                work.0,
                work.1,
                four.lights,
                divider_busy(best, work, rates),
                isa = Isa::detected().name(),
            );
        }
        if let Some(fused) = rate_of(Kernel::Lanes(Pow::Lanes, Isa::Avx2Fma)) {
            let _ = writeln!(
                t,
                "\nWith FMA (`avx2+fma`: the dot products, the attenuation and pow's polynomials fused; the same flop, an FMA counted as two; its colours lie in the WGSL intervals, `conform/tests/suite/library_fixtures.rs`): {fused:.1} M evaluations/s = {:.1} GFLOP/s of the flop run, {:.2}x the bit-identical lanes, {} of the FMA peak and {} of the multiply + add peak.",
                gflops(fused, run),
                fused / best,
                percent(fused, run, peak_of(Peak::Fma, Isa::Avx2)),
                percent(fused, run, peak_of(Peak::MulAdd, Isa::Avx2))
            );
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_line_gives_the_median_fraction_and_its_spread() {
        // pow in half the group-lights: 92 - 39 / 2 = 72.5 flop run per evaluation, so
        // 100M evaluations/s = 7.25 GFLOP/s: 10% of 72.5, 5% of 145; counting every
        // pow (92 flop), 12.7% and 6.3%.
        let half = lanes::PowRuns { of: 8, ran: 4 };
        let rounds = [(100.0, 72.5), (100.0, 145.0), (200.0, 72.5)];
        let line = rounds_line(&rounds, 1024, half).unwrap();
        assert!(line.contains("percent **10.0 (5.0..20.0)** counting the flop run, 12.7 (6.3..25.4) counting every"), "{line}");
        assert!(line.contains("3 rounds"), "{line}");
        assert!(line.contains("at 1024 fragments"), "{line}");
        assert!(rounds_line(&[], 1024, half).is_none());
    }

    #[test]
    fn the_divider_is_busy_for_each_division_and_square_root_at_its_measured_rate() {
        // pow in half the group-lights, 4 lights: 4 + 0.5 + 6/4 = 6 divisions and
        // 1 + 2/4 = 1.5 square roots per evaluation.
        let half = lanes::PowRuns { of: 8, ran: 4 };
        let work = divider_work(half, 4);
        assert_eq!(work, (6.0, 1.5));
        // 100M evaluations/s: 0.6 G divisions/s of 3 G is 20% of the time, 0.15 G
        // square roots/s of 1 G 15% more.
        assert!((divider_busy(100.0, work, (3.0, 1.0)) - 35.0).abs() < 1e-9);
        // One light carries all of the fragment's own work.
        assert_eq!(divider_work(half, 1), (10.5, 3.0));
    }

    #[test]
    fn the_threads_peak_against_one_thread_s_tells_a_shared_host() {
        let whole = threads_line(2, 100.0, 195.0);
        assert!(
            whole.contains("are 1.95x that") && whole.contains("did not slow"),
            "{whole}"
        );
        let shared = threads_line(2, 100.0, 170.0);
        assert!(
            shared.contains("1.70x") && shared.contains("not comparable"),
            "{shared}"
        );
        // The band is 90% to 105% of the threads.
        assert!(threads_line(4, 10.0, 36.0).contains("did not slow"));
        assert!(threads_line(4, 10.0, 35.9).contains("slowed each other"));
        assert!(threads_line(4, 10.0, 42.0).contains("did not slow"));
        assert!(threads_line(2, 66.5, 187.6).contains("load changed"));
    }

    #[test]
    fn cycles_per_evaluation_share_the_threads_clocks_out_over_the_evaluations() {
        // 2 threads at 3 GHz: 6e9 cycles a second for 600M evaluations, 10 each.
        assert!((cycles_per_evaluation(600.0, 2, 3.0) - 10.0).abs() < 1e-12);
        assert!((cycles_per_evaluation(300.0, 1, 3.0) - 10.0).abs() < 1e-12);
    }

    /// A made-up run: every kernel of [`kernels`] at 1,000 and 2,000 fragments, the
    /// batch evaluator's lanes 10 ns a fragment-light plus 10 us, the libm-pow lanes
    /// (the speed-ups' reference) twice as slow, `pow` in half the group-lights.
    fn made_up(clock: Option<f64>) -> Measured {
        let kernels = kernels();
        let us = |u: u64| Duration::from_nanos(u * 1000);
        let times = |lights: u64| -> Vec<Vec<Duration>> {
            kernels
                .iter()
                .map(|&k| {
                    let slow = if k == Kernel::Lanes(Pow::Libm, Isa::Baseline) {
                        2
                    } else {
                        1
                    };
                    [1000, 2000]
                        .map(|n| us(slow * (10 + n * lights / 100)))
                        .to_vec()
                })
                .collect()
        };
        let mut peaks = Vec::new();
        if Isa::detected() != Isa::Baseline {
            peaks.push((Peak::MulAdd, Isa::Baseline, Some(50.0)));
        }
        peaks.push((Peak::MulAdd, Isa::detected(), Some(100.0)));
        peaks.push((Peak::Fma, Isa::Avx2, None));
        Measured {
            sizes: vec![1000, 2000],
            rounds: 3,
            repetitions: 5,
            threads: 2,
            kernels: kernels.clone(),
            scenes: vec![
                SceneRow {
                    name: "4 point",
                    lights: 4,
                    times: times(4),
                },
                SceneRow {
                    name: "8 mixed",
                    lights: 8,
                    times: times(8),
                },
            ],
            peaks,
            one_thread_peak: Some(50.0),
            rounds_of_four: vec![(90.0, 100.0), (100.0, 100.0), (110.0, 100.0)],
            pow_runs_of_four: lanes::PowRuns { of: 8, ran: 4 },
            divider: Some((3.0, 1.0)),
            clock,
        }
    }

    /// Asserts that `table` holds each of `lines`.
    fn assert_holds(table: &str, lines: &[&str]) {
        for line in lines {
            assert!(table.contains(line), "no {line:?} in\n{table}");
        }
    }

    #[test]
    fn the_table_reports_each_kernel_and_the_fraction_of_the_measured_peak() {
        let t = table(&made_up(Some(2.5)));
        let lanes = Kernel::Lanes(Pow::Lanes, Isa::detected()).name();
        let isa = Isa::detected().name();
        let per_group = format!(
            "56.25 cycles of a thread per evaluation ({:.0} per group of {} fragments",
            56.25 * lanes::LANES as f64,
            lanes::LANES
        );
        assert_holds(
            &t,
            &[
                // 2,000 fragments of 4 lights in 90 us: 88.9M evaluations/s, 10 ns a
                // fragment-light between the sizes, 2 threads at 2.5 GHz: 56.2 cycles
                // each; twice as fast as the libm-pow lanes.
                &format!(
                    "| 4 point (4 lights) | {lanes} | 0.050 | 0.090 | 88.9 | 10.00 | 56.2 | 2.00 / 2.00 |"
                ),
                "| 8 mixed (8 lights) | scalar reference (baseline) | 0.090 | 0.170 | 94.1 | 10.00 | 53.1 | 2.00 / 2.00 |",
                "| lanes, libm pow, baseline | 0.100 | 0.180 | 44.4 | 20.00 | 112.5 | 1.00 / 1.00 |",
                // pow in half the group-lights: 72.5 flop run, 6.44 GFLOP/s, 6.4% of the
                // 100 GFLOP/s peak (8.2% counting every pow's 92); the FMA peak not on
                // this CPU.
                &format!("| multiply + add, {isa} | 100.0 | 20.0 | 6.4% | 8.2% |"),
                "| FMA, avx2 | not on this CPU | n/a | n/a | n/a |",
                "ran pow in 4 of 8 group-lights (50.0%",
                "so they ran 72.5 flop per evaluation: 6.4 GFLOP/s (8.2 counting",
                "the 2 threads' 100.0 are 2.00x that",
                &per_group,
                "run 1.29 flop a cycle a thread",
                "**7.2 (6.5..8.0)** counting the flop run, 9.2 (8.3..10.1)",
                // 6 divisions of 3 G/s and 1.5 square roots of 1 G/s at 88.9M
                // evaluations/s: 17.8% + 13.3%.
                "busy **31%**",
            ],
        );
        // The fused lanes, where this CPU runs them: as fast as the unfused ones here.
        assert_eq!(t.contains("With FMA"), Isa::Avx2Fma.runs_here(), "{t}");
        if Isa::Avx2Fma.runs_here() {
            assert_holds(
                &t,
                &[
                    "88.9 M evaluations/s = 6.4 GFLOP/s of the flop run, 1.00x the bit-identical lanes, n/a of the FMA peak and 6.4% of the multiply + add peak",
                ],
            );
        }
    }

    #[test]
    fn without_a_measured_clock_the_table_gives_no_cycles() {
        let t = table(&made_up(None));
        assert_holds(
            &t,
            &[
                "| 88.9 | 10.00 | n/a | 2.00 / 2.00 |",
                "at the clock measured on the same threads after them, not measured",
                "| multiply + add, ",
            ],
        );
        assert!(!t.contains("In cycles"), "{t}");
        assert!(!t.contains("| 20.0 |"), "{t}");
    }

    #[test]
    fn the_flop_run_leaves_out_pow_where_it_did_not_run() {
        let flop = |ran| flop_run(lanes::PowRuns { of: 10, ran });
        assert_eq!(flop(10), POINT_LIGHT_FLOP);
        assert_eq!(flop(0), POINT_LIGHT_FLOP - POW_FLOP);
        assert_eq!(flop(4), 92.0 - 0.6 * 39.0);
        assert_eq!(flop_run(lanes::PowRuns { of: 0, ran: 0 }), POINT_LIGHT_FLOP);
    }
}
