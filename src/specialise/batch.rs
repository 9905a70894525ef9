//! The CPU batch evaluator: the f32 reference 24 fragments at a time (structure of
//! arrays in SIMD lanes, [`crate::reference::lanes`]) on every core.
//!
//! Fragments are split into chunks (each a multiple of [`crate::reference::lanes::LANES`]
//! fragments, about sixteen per thread) that the calling thread and one scoped thread per
//! further core take in turn until none is left (no pool), so that a core slowed by other
//! work on a shared machine does not hold the batch back; each shades its chunks that
//! many lanes at a time, with
//! AVX2 where the CPU has it (detected at run time) and `pow` in the lanes. Each colour
//! lies inside its WGSL interval; it differs from [`crate::reference::f32::shade`] only
//! through `pow`, by a few ULP of the specular power.

use std::sync::{Mutex, PoisonError};

use glam::Vec3;

use super::error::SpecialiseError;
use crate::reference::lanes;
use crate::scene::{Fragment, Lights};

/// Fewer fragments than this per thread are not worth a thread.
const MIN_PER_THREAD: usize = 4096;

/// Shades `fragments` lit by `lights` into `out` (the clamped colour of each, in order)
/// on every available core. `out` must be as long as `fragments`.
///
/// ```
/// use glam::{Vec3, vec3};
/// use phongkit::reference;
/// use phongkit::scene::{DirectionalLight, Fragment, Lights, Material};
///
/// let lights = Lights {
///     camera: vec3(0.0, 3.0, 6.0),
///     directional: vec![DirectionalLight {
///         direction: vec3(-0.3, -1.0, -0.5),
///         color: Vec3::splat(0.8),
///         specular: Vec3::ONE,
///     }],
///     ..Lights::default()
/// };
/// let material = Material { shininess: 32.0, specular: Vec3::ONE, ..Material::diffuse(vec3(0.7, 0.5, 0.3)) };
/// let fragments: Vec<Fragment> = (0..100)
///     .map(|i| Fragment {
///         position: vec3(i as f32 * 0.1, 0.0, 0.0),
///         normal: vec3(0.01 * i as f32, 1.0, 0.0),
///         material,
///     })
///     .collect();
/// let mut out = vec![Vec3::ZERO; fragments.len()];
/// phongkit::specialise::shade_batch(&lights, &fragments, &mut out).unwrap();
/// for (f, c) in fragments.iter().zip(&out) {
///     // The scalar reference differs only through pow, by a few ULP.
///     assert!((*c - reference::f32::shade(&lights, f)).abs().max_element() < 1e-5);
/// }
/// assert!(phongkit::specialise::shade_batch(&lights, &fragments, &mut []).is_err());
/// ```
pub fn shade_batch(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
) -> Result<(), SpecialiseError> {
    shade_batch_on(lights, fragments, out, threads())
}

/// The number of threads a batch uses: the available parallelism.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// [`shade_batch`] on up to `threads` threads.
pub fn shade_batch_on(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    threads: usize,
) -> Result<(), SpecialiseError> {
    if out.len() != fragments.len() {
        return Err(SpecialiseError::OutputLength {
            colours: out.len(),
            fragments: fragments.len(),
        });
    }
    on_threads(fragments, out, threads, |f, o| {
        lanes::shade_all(lights, f, o)
    });
    Ok(())
}

/// Chunks per thread [`on_threads`] aims at: enough that the threads finish close
/// together when one of them is slowed, few enough that taking one costs nothing next to
/// shading it. (`phongkit bench cpu`'s peak kernels share out their work by it too.)
pub const CHUNKS_PER_THREAD: usize = 16;

/// Runs `shade(chunk, out_chunk)` over `fragments` and the matching parts of `out` on up
/// to `threads` threads (the calling thread and scoped threads; at least 4,096 fragments
/// each unless there are fewer), each taking the next chunk until none is left. Chunks
/// are multiples of [`lanes::LANES`] fragments, 1,024 to 16,384 of them. Precondition:
/// `out` is as long as `fragments`. The batch evaluator and the CPU benchmark's baseline
/// share it.
pub fn on_threads(
    fragments: &[Fragment],
    out: &mut [Vec3],
    threads: usize,
    shade: impl Fn(&[Fragment], &mut [Vec3]) + Sync,
) {
    let threads = threads.clamp(1, fragments.len().div_ceil(MIN_PER_THREAD).max(1));
    if threads == 1 {
        shade(fragments, out);
        return;
    }
    let chunk = (fragments.len() / (threads * CHUNKS_PER_THREAD))
        .clamp(1024, 16384)
        .next_multiple_of(lanes::LANES);
    let chunks = Mutex::new(fragments.chunks(chunk).zip(out.chunks_mut(chunk)));
    let work = || loop {
        // The lock is held only to take a chunk; `next` cannot panic, so the lock is
        // never poisoned (and a poisoned one still hands out the remaining chunks).
        let next = chunks.lock().unwrap_or_else(PoisonError::into_inner).next();
        match next {
            Some((f, o)) => shade(f, o),
            None => break,
        }
    };
    let work = &work;
    std::thread::scope(|s| {
        for _ in 1..threads {
            s.spawn(work);
        }
        work();
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Material;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn every_fragment_is_shaded_once_into_its_own_place() {
        for (n, threads) in [
            (0, 2),
            (1, 4),
            (4097, 2),
            (8195, 3),
            (100_000, 2),
            (300_001, 7),
        ] {
            let fragments: Vec<Fragment> = (0..n)
                .map(|i| Fragment {
                    position: Vec3::splat(i as f32),
                    normal: Vec3::Y,
                    material: Material::diffuse(Vec3::ONE),
                })
                .collect();
            let mut out = vec![Vec3::NAN; n];
            let (calls, shaded) = (AtomicUsize::new(0), AtomicUsize::new(0));
            on_threads(&fragments, &mut out, threads, |f, o| {
                assert_eq!(f.len(), o.len());
                // Whole groups of lanes, but for the last chunk.
                let last = f.as_ptr_range().end == fragments.as_ptr_range().end;
                assert!(last || f.len() % lanes::LANES == 0, "{} fragments", f.len());
                calls.fetch_add(1, Ordering::Relaxed);
                shaded.fetch_add(f.len(), Ordering::Relaxed);
                for (f, o) in f.iter().zip(o) {
                    assert!(o.is_nan(), "shaded twice");
                    *o = f.position;
                }
            });
            assert_eq!(shaded.into_inner(), n, "{n} fragments, {threads} threads");
            assert!(
                out.iter()
                    .enumerate()
                    .all(|(i, o)| *o == Vec3::splat(i as f32))
            );
            // At least 1,024 fragments a chunk.
            let calls = calls.into_inner();
            assert!(calls <= n.div_ceil(1024).max(1), "{calls} chunks for {n}");
        }
    }
}
