//! The CPU batch evaluator: the f32 reference sixteen fragments at a time (structure of
//! arrays in SIMD lanes, [`crate::reference::lanes`]) on every core.
//!
//! Fragments are split into one contiguous chunk per core (scoped threads, no pool), each
//! a multiple of [`crate::reference::lanes::LANES`] fragments; each thread shades its
//! chunk that many lanes at a time, with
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

/// Runs `shade(chunk, out_chunk)` on up to `threads` scoped threads, one contiguous chunk
/// of `fragments` (a multiple of [`lanes::LANES`], at least 4,096 fragments unless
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
