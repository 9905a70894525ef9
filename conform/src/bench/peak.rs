//! The machine's floating-point peak, measured (for `phongkit bench cpu`'s fraction of
//! peak) rather than assumed from a flop-per-cycle figure: throughput kernels on the
//! batch evaluator's threads and instruction set. Each runs independent dependency
//! chains (enough to hide the latency of two pipes) over registers only:
//!
//! - [`Peak::MulAdd`]: separate multiplies and adds, half each, as the lanes run (they use
//!   no FMA, so their results are the same bits on every instruction set); its peak is
//!   what the lanes could reach;
//! - [`Peak::Fma`]: fused multiply-adds (two flop each), the machine's nominal peak;
//! - [`Peak::Divide`] and [`Peak::SquareRoot`]: the divider's throughput (one flop a lane
//!   each, as `phongkit bench cpu` counts them), which bounds the lanes' divisions and
//!   square roots from below however well the rest of their work overlaps.
//!
//! [`clock_ghz`] measures the clock the threads run at (turbo included, which the nominal
//! clock of `/proc/cpuinfo` leaves out): chains of dependent integer adds, one a cycle on
//! every x86-64 core, so that a rate can be turned into cycles, the figure that compares
//! machines.
//!
//! ```
//! use phongkit::reference::lanes::Isa;
//! use phongkit_conform::bench::peak::{Peak, gflops};
//!
//! let g = gflops(Peak::MulAdd, Isa::Baseline, 1, 2_000_000).unwrap();
//! assert!(g > 0.1, "{g}");
//! // The divider: G lane-divisions per second.
//! let d = gflops(Peak::Divide, Isa::Baseline, 1, 200_000).unwrap();
//! assert!(d > 0.01, "{d}");
//! # #[cfg(target_arch = "x86_64")]
//! # {
//! // The clock, in GHz.
//! let ghz = phongkit_conform::bench::peak::clock_ghz(1, 1_000_000).unwrap();
//! assert!(ghz > 0.1, "{ghz}");
//! # }
//! ```

use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use phongkit::reference::lanes::Isa;
use phongkit::specialise::batch;

/// A peak kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Peak {
    /// Separate multiplies and adds (the no-FMA lanes' instruction mix).
    MulAdd,
    /// Fused multiply-adds.
    Fma,
    /// Divisions.
    Divide,
    /// Square roots.
    SquareRoot,
}

impl Peak {
    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Peak::MulAdd => "multiply + add",
            Peak::Fma => "FMA",
            Peak::Divide => "divide",
            Peak::SquareRoot => "square root",
        }
    }
}

/// Chains per operation kind: latency 3-5 cycles times 2 pipes, within 16 registers.
const CHAINS: usize = 6;
/// FMA chains (one operation kind, so more of them).
const FMA_CHAINS: usize = 10;
/// Division and square-root chains: enough to cover a latency of 10-20 cycles at one
/// every 3-5 cycles.
const DIVIDER_CHAINS: usize = 6;

/// Flop of one iteration of `peak` on `isa`'s vectors.
fn flop_per_iteration(peak: Peak, isa: Isa) -> u64 {
    let lanes = match isa {
        Isa::Baseline => 4,
        Isa::Avx2 | Isa::Avx2Fma => 8,
    };
    match peak {
        Peak::MulAdd => (2 * CHAINS * lanes) as u64,
        Peak::Fma => (2 * FMA_CHAINS * lanes) as u64,
        Peak::Divide | Peak::SquareRoot => (DIVIDER_CHAINS * lanes) as u64,
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{CHAINS, DIVIDER_CHAINS, FMA_CHAINS};
    use std::arch::x86_64::*;

    /// SAFETY: SSE2 is part of x86-64.
    pub fn mul_add_sse2(iterations: u64, m: f32, a: f32) -> f32 {
        unsafe {
            let (vm, va) = (_mm_set1_ps(m), _mm_set1_ps(a));
            let mut x = [_mm_set1_ps(1.0); CHAINS];
            let mut y = [_mm_set1_ps(0.0); CHAINS];
            for _ in 0..iterations {
                for k in 0..CHAINS {
                    x[k] = _mm_mul_ps(x[k], vm);
                    y[k] = _mm_add_ps(y[k], va);
                }
            }
            let mut s = _mm_setzero_ps();
            for k in 0..CHAINS {
                s = _mm_add_ps(s, _mm_add_ps(x[k], y[k]));
            }
            _mm_cvtss_f32(s)
        }
    }

    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub unsafe fn mul_add_avx2(iterations: u64, m: f32, a: f32) -> f32 {
        let (vm, va) = (_mm256_set1_ps(m), _mm256_set1_ps(a));
        let mut x = [_mm256_set1_ps(1.0); CHAINS];
        let mut y = [_mm256_set1_ps(0.0); CHAINS];
        for _ in 0..iterations {
            for k in 0..CHAINS {
                x[k] = _mm256_mul_ps(x[k], vm);
                y[k] = _mm256_add_ps(y[k], va);
            }
        }
        let mut s = _mm256_setzero_ps();
        for k in 0..CHAINS {
            s = _mm256_add_ps(s, _mm256_add_ps(x[k], y[k]));
        }
        _mm256_cvtss_f32(s)
    }

    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn fma_avx2(iterations: u64, m: f32, a: f32) -> f32 {
        let (vm, va) = (_mm256_set1_ps(m), _mm256_set1_ps(a));
        let mut x = [_mm256_set1_ps(1.0); FMA_CHAINS];
        for _ in 0..iterations {
            for v in x.iter_mut() {
                *v = _mm256_fmadd_ps(*v, vm, va);
            }
        }
        let mut s = _mm256_setzero_ps();
        for v in x {
            s = _mm256_add_ps(s, v);
        }
        _mm256_cvtss_f32(s)
    }

    /// Division chains x <- m / x (x takes turns between 1.5 and m / 1.5) if `divide`,
    /// else square-root chains x <- sqrt(x) (x goes to 1; the divider's time does not
    /// depend on the value).
    /// SAFETY: SSE2 is part of x86-64.
    pub fn divider_sse2(iterations: u64, m: f32, divide: bool) -> f32 {
        unsafe {
            let vm = _mm_set1_ps(m);
            let mut x = [_mm_set1_ps(1.5); DIVIDER_CHAINS];
            for _ in 0..iterations {
                for v in x.iter_mut() {
                    *v = if divide {
                        _mm_div_ps(vm, *v)
                    } else {
                        _mm_sqrt_ps(*v)
                    };
                }
            }
            let mut s = _mm_setzero_ps();
            for v in x {
                s = _mm_add_ps(s, v);
            }
            _mm_cvtss_f32(s)
        }
    }

    /// [`divider_sse2`] on 256-bit registers.
    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub unsafe fn divider_avx2(iterations: u64, m: f32, divide: bool) -> f32 {
        let vm = _mm256_set1_ps(m);
        let mut x = [_mm256_set1_ps(1.5); DIVIDER_CHAINS];
        for _ in 0..iterations {
            for v in x.iter_mut() {
                *v = if divide {
                    _mm256_div_ps(vm, *v)
                } else {
                    _mm256_sqrt_ps(*v)
                };
            }
        }
        let mut s = _mm256_setzero_ps();
        for v in x {
            s = _mm256_add_ps(s, v);
        }
        _mm256_cvtss_f32(s)
    }

    /// `iterations` (at least one) times [`super::CLOCK_ADDS`] dependent additions of
    /// `step` to one register, then `x` plus all of them. An add of two registers waits one
    /// cycle for its operand on every x86-64 core (a register operand, not an immediate,
    /// which some renamers fold); the loop's counter is a second chain beside it.
    pub fn add_chain(iterations: u64, step: u64, mut x: u64) -> u64 {
        // SAFETY: registers only: the asm reads and writes its own operands, touches no
        // memory or stack, and the compiler treats the flags as clobbered.
        unsafe {
            std::arch::asm!(
                "2:",
                ".rept {adds}",
                "add {x}, {step}",
                ".endr",
                "dec {n}",
                "jnz 2b",
                x = inout(reg) x,
                step = in(reg) step,
                adds = const super::CLOCK_ADDS,
                n = inout(reg) iterations.max(1) => _,
                options(nomem, nostack),
            );
        }
        x
    }
}

/// One thread's run of `peak` on `isa`, `iterations` times; `None` where this CPU or
/// build lacks it (FMA needs AVX2 and FMA; FMA on the baseline is not measured).
fn kernel(peak: Peak, isa: Isa, iterations: u64) -> Option<f32> {
    // Values that stay normal: x shrinks by 6e-8 a step, y grows by 1e-7.
    let (m, a) = (black_box(0.99999994_f32), black_box(1e-7_f32));
    #[cfg(target_arch = "x86_64")]
    {
        let (avx2, fma) = (Isa::Avx2.runs_here(), Isa::Avx2Fma.runs_here());
        match (peak, isa) {
            (Peak::MulAdd, Isa::Baseline) => Some(x86::mul_add_sse2(iterations, m, a)),
            // SAFETY: AVX2 (and FMA) detected above.
            (Peak::MulAdd, Isa::Avx2) if avx2 => {
                Some(unsafe { x86::mul_add_avx2(iterations, m, a) })
            }
            (Peak::Fma, Isa::Avx2) if fma => Some(unsafe { x86::fma_avx2(iterations, m, a) }),
            (Peak::Divide | Peak::SquareRoot, Isa::Baseline) => {
                Some(x86::divider_sse2(iterations, m, peak == Peak::Divide))
            }
            (Peak::Divide | Peak::SquareRoot, Isa::Avx2) if avx2 => {
                Some(unsafe { x86::divider_avx2(iterations, m, peak == Peak::Divide) })
            }
            _ => None,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (peak, isa, iterations, m, a);
        None
    }
}

/// Chunks per thread of a run: the work is shared out as the batch evaluator shares out
/// fragments (`phongkit::specialise::batch::on_threads`), so that on a shared machine a
/// core slowed by other work slows the peak as much as it slows the lanes.
const CHUNKS_PER_THREAD: u64 = batch::CHUNKS_PER_THREAD as u64;

/// GFLOP/s of `peak` on `isa` with `threads` threads running at once (the calling thread
/// and scoped threads), `iterations` per thread in all, taken a chunk at a time until
/// none is left: the best of three runs. `None` where this CPU lacks the instructions.
pub fn gflops(peak: Peak, isa: Isa, threads: usize, iterations: u64) -> Option<f64> {
    kernel(peak, isa, 1)?;
    let flop = flop_per_iteration(peak, isa) as f64;
    let rate = best_rate(threads, iterations, flop, |n| {
        black_box(kernel(peak, isa, black_box(n)));
    });
    Some(rate / 1e9)
}

/// Dependent adds in one iteration of [`clock_ghz`]'s loop.
const CLOCK_ADDS: u64 = 16;

/// The clock in GHz of each of `threads` threads running at once, measured: chains of
/// dependent integer adds (one a cycle), `iterations` loops of sixteen adds per thread in
/// all, shared out in chunks as [`gflops`] shares its work (so a thread slowed by other
/// work on a shared machine counts as a slower clock), the best of three runs. It is the
/// clock of integer work: a core that lowers its clock for 256-bit arithmetic would run
/// the peaks slower than it. `None` off x86-64.
pub fn clock_ghz(threads: usize, iterations: u64) -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        let threads = threads.max(1);
        let step = black_box(1);
        let adds = best_rate(threads, iterations, CLOCK_ADDS as f64, |n| {
            black_box(x86::add_chain(black_box(n), step, 0));
        });
        Some(adds / threads as f64 / 1e9)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (threads, iterations);
        None
    }
}

/// Units per second (`per_iteration` a unit of `run`'s iterations) of `threads` threads
/// running `run` at once, `iterations` per thread in all, taken a chunk at a time until
/// none is left: the best of three runs.
fn best_rate(threads: usize, iterations: u64, per_iteration: f64, run: impl Fn(u64) + Sync) -> f64 {
    let threads = threads.max(1);
    let chunk = (iterations / CHUNKS_PER_THREAD).max(1);
    let chunks = (iterations * threads as u64).div_ceil(chunk);
    let mut best: f64 = 0.0;
    for _ in 0..3 {
        let taken = AtomicU64::new(0);
        let work = || {
            while taken.fetch_add(1, Ordering::Relaxed) < chunks {
                run(chunk);
            }
        };
        let work = &work;
        let start = Instant::now();
        std::thread::scope(|s| {
            for _ in 1..threads {
                s.spawn(work);
            }
            work();
        });
        let units = per_iteration * (chunks * chunk) as f64;
        best = best.max(units / start.elapsed().as_secs_f64());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_clock_loop_runs_its_adds_in_one_chain() {
        // Each iteration adds `step` CLOCK_ADDS times to the one register.
        assert_eq!(x86::add_chain(1000, 3, 5), 5 + 1000 * CLOCK_ADDS * 3);
        // No iteration count runs zero iterations (the counter would wrap).
        assert_eq!(x86::add_chain(0, 1, 0), CLOCK_ADDS);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_measured_clock_is_a_clock_a_core_can_have() {
        // Adds that did not wait for each other would read several times the clock: four
        // ALUs give 12-24 GHz on 3-6 GHz cores. A loaded test machine reads lower, not
        // higher.
        let ghz = clock_ghz(1, 2_000_000).unwrap();
        assert!(ghz > 0.2 && ghz < 7.0, "{ghz} GHz");
    }
}
