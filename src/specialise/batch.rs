//! The CPU batch evaluator: the f32 reference eight fragments at a time (structure of
//! arrays in SIMD lanes, [`crate::reference::lanes`]) on every core.
//!
//! Fragments are split into one contiguous chunk per core (scoped threads, no pool), each
//! a multiple of eight fragments; each thread shades its chunk eight lanes at a time, with
//! AVX2 where the CPU has it (detected at run time) and `pow` in the lanes. Each colour
//! lies inside its WGSL interval; it differs from [`crate::reference::f32::shade`] only
//! through `pow`, by a few ULP of the specular power.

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
/// use phongkit::bench::scenes;
/// use phongkit::reference;
///
/// let scene = &scenes::scenes()[3]; // 8 mixed lights
/// let fragments = scenes::fragments(100, 8.0, scene.material);
/// let mut out = vec![Vec3::ZERO; fragments.len()];
/// phongkit::specialise::shade_batch(&scene.lights, &fragments, &mut out).unwrap();
/// for (f, c) in fragments.iter().zip(&out) {
///     // The scalar reference differs only through pow, by a few ULP.
///     assert!((*c - reference::f32::shade(&scene.lights, f)).abs().max_element() < 1e-5);
/// }
/// assert!(phongkit::specialise::shade_batch(&scene.lights, &fragments, &mut []).is_err());
/// # let _ = vec3(0.0, 0.0, 0.0);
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

/// Runs `shade(chunk, out_chunk)` on up to `threads` scoped threads, one contiguous chunk
/// of `fragments` (a multiple of eight, at least 4,096 fragments unless
/// there are fewer) and the matching part of `out` each. Precondition: `out` is as long
/// as `fragments`. The batch evaluator and the CPU benchmark's baseline share it.
pub fn on_threads(
    fragments: &[Fragment],
    out: &mut [Vec3],
    threads: usize,
    shade: impl Fn(&[Fragment], &mut [Vec3]) + Sync,
) {
    let threads = threads.clamp(1, fragments.len().div_ceil(MIN_PER_THREAD).max(1));
    let chunk = fragments
        .len()
        .div_ceil(threads)
        .next_multiple_of(lanes::LANES)
        .max(lanes::LANES);
    let shade = &shade;
    std::thread::scope(|s| {
        for (f, o) in fragments.chunks(chunk).zip(out.chunks_mut(chunk)) {
            s.spawn(move || shade(f, o));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::scenes as bench;

    /// The batch's colours: those of one thread's lanes, bit for bit, and within 1e-5
    /// of the scalar reference (they differ through `pow` only).
    fn check(scene: &bench::BenchScene, frags: &[Fragment], out: &[Vec3]) {
        let mut one_thread = vec![Vec3::NAN; frags.len()];
        lanes::shade_all(&scene.lights, frags, &mut one_thread);
        for ((f, o), t) in frags.iter().zip(out).zip(&one_thread) {
            assert_eq!(
                o.to_array().map(f32::to_bits),
                t.to_array().map(f32::to_bits)
            );
            let reference = crate::reference::f32::shade(&scene.lights, f);
            assert!(
                (*o - reference).abs().max_element() < 1e-5,
                "{}: {o} against {reference}",
                scene.name
            );
        }
    }

    #[test]
    fn a_batch_is_its_lanes_on_every_thread() {
        for scene in bench::scenes() {
            let frags = bench::fragments(10_000, bench::patch_size(&scene), scene.material);
            let mut out = vec![Vec3::NAN; frags.len()];
            shade_batch(&scene.lights, &frags, &mut out).unwrap();
            check(&scene, &frags, &out);
        }
        // Lengths that are not multiples of the lanes or of the threads.
        let scene = &bench::scenes()[3];
        for (n, threads) in [(1, 1), (13, 2), (8195, 3)] {
            let frags = bench::fragments(n, 8.0, scene.material);
            let mut out = vec![Vec3::NAN; n];
            shade_batch_on(&scene.lights, &frags, &mut out, threads).unwrap();
            check(scene, &frags, &out);
        }
        let scene = &bench::scenes()[0];
        let frags = bench::fragments(10, 8.0, scene.material);
        let err = shade_batch(&scene.lights, &frags, &mut [Vec3::ZERO; 3]).unwrap_err();
        assert_eq!(
            err,
            SpecialiseError::OutputLength {
                colours: 3,
                fragments: 10
            }
        );
        assert_eq!(err.to_string(), "out: 3 colours for 10 fragments");
    }
}
