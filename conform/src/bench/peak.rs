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
//! ```
//! use phongkit::reference::lanes::Isa;
//! use phongkit_conform::bench::peak::{Peak, gflops};
//!
//! let g = gflops(Peak::MulAdd, Isa::Baseline, 1, 2_000_000).unwrap();
//! assert!(g > 0.1, "{g}");
//! // The divider: G lane-divisions per second.
//! let d = gflops(Peak::Divide, Isa::Baseline, 1, 200_000).unwrap();
//! assert!(d > 0.01, "{d}");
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
    let threads = threads.max(1);
    let chunk = (iterations / CHUNKS_PER_THREAD).max(1);
    let chunks = (iterations * threads as u64).div_ceil(chunk);
    let mut best: f64 = 0.0;
    for _ in 0..3 {
        let taken = AtomicU64::new(0);
        let work = || {
            while taken.fetch_add(1, Ordering::Relaxed) < chunks {
                black_box(kernel(peak, isa, black_box(chunk)));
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
        let flop = flop_per_iteration(peak, isa) as f64 * (chunks * chunk) as f64;
        best = best.max(flop / start.elapsed().as_secs_f64() / 1e9);
    }
    Some(best)
}
