//! The CPU batch evaluator: a scene's [`ScenePlan`] over many fragments, on every core.
//!
//! Fragments are split into one contiguous chunk per core (scoped threads, no pool); each
//! thread runs the plan, so a batch does no work its scene lacks. The result is
//! bit-identical to [`crate::reference::f32::shade`] (the plan is). Not done: explicit
//! SIMD across fragments (structure of arrays); the per-fragment loop is scalar glam.

use glam::Vec3;

use super::{SceneFeatures, ScenePlan};
use crate::scene::{Fragment, Lights};

/// Fewer fragments than this per thread are not worth a thread.
const MIN_PER_THREAD: usize = 4096;

/// Shades `fragments` lit by `lights` into `out` (the clamped colour of each, in order)
/// on every available core. `out` must be as long as `fragments`.
pub fn shade_batch(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
) -> Result<(), String> {
    let specular = fragments.iter().any(|f| f.material.specular != Vec3::ZERO);
    let features = SceneFeatures::of_lights(lights, specular);
    let material = fragments
        .first()
        .map_or(crate::scene::Material::diffuse(Vec3::ZERO), |f| f.material);
    let plan = ScenePlan::new(lights, features, &material)?;
    plan_batch(&plan, fragments, out, threads())
}

/// The number of threads a batch uses: the available parallelism.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Shades `fragments` with `plan` into `out` on up to `threads` threads.
pub fn plan_batch(
    plan: &ScenePlan<'_>,
    fragments: &[Fragment],
    out: &mut [Vec3],
    threads: usize,
) -> Result<(), String> {
    if out.len() != fragments.len() {
        return Err(format!(
            "out: {} colours for {} fragments",
            out.len(),
            fragments.len()
        ));
    }
    let threads = threads.clamp(1, fragments.len().div_ceil(MIN_PER_THREAD).max(1));
    let chunk = fragments.len().div_ceil(threads).max(1);
    std::thread::scope(|s| {
        for (f, o) in fragments.chunks(chunk).zip(out.chunks_mut(chunk)) {
            s.spawn(move || {
                for (f, o) in f.iter().zip(o) {
                    *o = plan.shade(f);
                }
            });
        }
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::specialise::bench;

    #[test]
    fn a_batch_equals_the_reference_bit_for_bit() {
        for scene in bench::scenes() {
            let frags = bench::fragments(10_000, bench::patch_size(&scene), scene.material);
            let mut out = vec![Vec3::NAN; frags.len()];
            shade_batch(&scene.lights, &frags, &mut out).unwrap();
            for (f, o) in frags.iter().zip(&out) {
                assert_eq!(
                    *o,
                    crate::reference::f32::shade(&scene.lights, f),
                    "{}",
                    scene.name
                );
            }
        }
        let scene = &bench::scenes()[0];
        let frags = bench::fragments(10, 8.0, scene.material);
        let err = shade_batch(&scene.lights, &frags, &mut [Vec3::ZERO; 3]).unwrap_err();
        assert_eq!(err, "out: 3 colours for 10 fragments");
    }
}
