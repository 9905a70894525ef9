//! The interval evaluator four lights at a time, for many cases: the intervals of
//! [`super::shade_unclamped`], bit for bit, at a fraction of the cost.
//!
//! Each rule of `super::arith` is written once more over four lanes (`arith` here), by the
//! same f64 operations in the same order with every branch a select, and `wgsl/phong.wgsl`
//! over those lanes below, mirroring `super::phong` function by function. A lane is one
//! (case, light) pair: the pairs of every light type are evaluated four at a time, then
//! each case adds its ambient term and its lights' terms in the shading order, as
//! `super::shade_unclamped` does. A branch that `super::phong` takes on one side only is
//! computed on both sides here, and each lane keeps the sides its condition allows, so
//! the result is the same interval.

#[cfg(target_arch = "x86_64")]
mod arith;
#[cfg(target_arch = "x86_64")]
mod phong;
#[cfg(target_arch = "x86_64")]
mod simd;

use super::vec::IVec3;
use crate::scene::{Fragment, Lights};

/// [`super::shade_unclamped`] of every case, in order, four lights at a time in AVX2
/// registers (case by case where the CPU has no AVX2): the same intervals, bit for bit.
///
/// ```
/// use glam::{Vec3, vec3};
/// use phongkit::reference::interval;
/// use phongkit::scene::{Fragment, Lights, Material, PointLight};
///
/// let lights = Lights {
///     camera: vec3(0.0, 3.0, 6.0),
///     point: vec![PointLight {
///         position: vec3(1.0, 4.0, 2.0),
///         color: Vec3::splat(0.8),
///         specular: Vec3::ONE,
///         attenuation: vec3(1.0, 0.09, 0.032),
///     }],
///     ..Lights::default()
/// };
/// let fragments: Vec<Fragment> = (0..5)
///     .map(|i| Fragment {
///         position: vec3(i as f32, 0.0, 0.0),
///         normal: Vec3::Y,
///         material: Material::diffuse(vec3(0.7, 0.5, 0.3)),
///     })
///     .collect();
/// let cases: Vec<_> = fragments.iter().map(|f| (&lights, f)).collect();
/// let all = interval::shade_unclamped_all(&cases);
/// for (bounds, (l, f)) in all.iter().zip(&cases) {
///     assert_eq!(*bounds, interval::shade_unclamped(l, f));
/// }
/// ```
pub fn shade_unclamped_all(cases: &[(&Lights, &Fragment)]) -> Vec<IVec3> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // A block of cases at a time, so that its frames, pairs and terms stay in the
        // caches.
        return cases
            .chunks(BLOCK)
            // SAFETY: the CPU has AVX2, the only feature the function enables.
            .flat_map(|block| unsafe { phong::shade_all(block) })
            .collect();
    }
    one_at_a_time(cases)
}

/// Cases per block of [`shade_unclamped_all`].
#[cfg(target_arch = "x86_64")]
const BLOCK: usize = 512;

/// The scalar evaluator case by case: the lanes' answer where there is no AVX2.
fn one_at_a_time(cases: &[(&Lights, &Fragment)]) -> Vec<IVec3> {
    cases
        .iter()
        .map(|(l, f)| super::shade_unclamped(l, f))
        .collect()
}

#[cfg(test)]
mod tests;
