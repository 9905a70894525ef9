//! Light counts fixed when a pipeline is created: the values of a scene shader's `override`
//! constants ([`COUNT_OVERRIDES`]) for its "up to" light types.

use super::error::SpecialiseError;
use super::features::{LightCount, SceneFeatures};
use super::generate::COUNT_OVERRIDES;
use crate::scene::Lights;

/// Pipeline constants that fix "up to" light counts of a scene shader (all of them at a
/// scene's counts, [`PipelineCounts::of_lights`], or the absent types' at 0,
/// [`PipelineCounts::light_types_of`]), and what a pipeline created with them takes.
///
/// A pipeline of the generic shader (or of any with "up to" counts) left at the defaults
/// reads its light counts at run time; one created with these constants loops to them as
/// constants, so the driver unrolls the loops as it does for a specialised shader, from
/// the same shader text. Precondition: a pipeline created with them is only given lights
/// of exactly these counts ([`PipelineCounts::admits`]; `gpu::SceneKernel` checks).
///
/// ```
/// use glam::Vec3;
/// use phongkit::scene::{Lights, PointLight};
/// use phongkit::specialise::{LightCount, PipelineCounts, SceneFeatures};
///
/// let four_points = Lights {
///     point: vec![PointLight { position: Vec3::Y, color: Vec3::ONE, specular: Vec3::ONE, attenuation: Vec3::X }; 4],
///     ..Lights::default()
/// };
/// let counts = PipelineCounts::of_lights(&SceneFeatures::GENERIC, &four_points).unwrap();
/// assert_eq!(
///     counts.constants,
///     [
///         ("phong_directional_light_count", 0.0),
///         ("phong_point_light_count", 4.0),
///         ("phong_spot_light_count", 0.0)
///     ]
/// );
/// assert_eq!(counts.admits.point, LightCount::Exactly(4));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PipelineCounts {
    /// `(override name, count)` of each "up to" light type, for wgpu's
    /// `PipelineCompilationOptions::constants`.
    pub constants: Vec<(&'static str, f64)>,
    /// The features a pipeline created with [`PipelineCounts::constants`] takes: the
    /// shader's, with each "up to" count exactly the lights' count.
    pub admits: SceneFeatures,
}

impl PipelineCounts {
    /// The constants that fix the "up to" light types of `features` at the counts of
    /// `lights`. Fails when `lights` do not fit `features`.
    pub fn of_lights(
        features: &SceneFeatures,
        lights: &Lights,
    ) -> Result<PipelineCounts, SpecialiseError> {
        PipelineCounts::fixing(features, lights, |_| true)
    }

    /// The constants that fix at 0 each "up to" light type of `features` that `lights`
    /// has none of, leaving the counts of the others to run time: a pipeline for every
    /// scene with these light types. Fails when `lights` do not fit `features`.
    ///
    /// It pays on lavapipe, which runs a runtime loop's first body for every fragment
    /// even when the count is 0 (docs/specialisation.md).
    ///
    /// ```
    /// use glam::Vec3;
    /// use phongkit::scene::{Lights, PointLight};
    /// use phongkit::specialise::{LightCount, PipelineCounts, SceneFeatures};
    ///
    /// let four_points = Lights {
    ///     point: vec![PointLight { position: Vec3::Y, color: Vec3::ONE, specular: Vec3::ONE, attenuation: Vec3::X }; 4],
    ///     ..Lights::default()
    /// };
    /// let types = PipelineCounts::light_types_of(&SceneFeatures::GENERIC, &four_points).unwrap();
    /// assert_eq!(
    ///     types.constants,
    ///     [("phong_directional_light_count", 0.0), ("phong_spot_light_count", 0.0)]
    /// );
    /// assert_eq!(types.admits.point, LightCount::UpTo(256));
    /// assert_eq!(types.admits.spot, LightCount::Exactly(0));
    /// ```
    pub fn light_types_of(
        features: &SceneFeatures,
        lights: &Lights,
    ) -> Result<PipelineCounts, SpecialiseError> {
        PipelineCounts::fixing(features, lights, |n| n == 0)
    }

    /// The constants that fix each overridable count of `features` whose number of
    /// lights in `lights` satisfies `fix`, at that number.
    fn fixing(
        features: &SceneFeatures,
        lights: &Lights,
        fix: fn(usize) -> bool,
    ) -> Result<PipelineCounts, SpecialiseError> {
        features.admits(lights)?;
        let mut admits = *features;
        let counts = [
            lights.directional.len(),
            lights.point.len(),
            lights.spot.len(),
        ];
        let types = [&mut admits.directional, &mut admits.point, &mut admits.spot];
        let mut constants = Vec::new();
        for ((count, name), n) in types.into_iter().zip(COUNT_OVERRIDES).zip(counts) {
            if count.overridable() && fix(n) {
                constants.push((name, n as f64));
                *count = LightCount::Exactly(n as u32);
            }
        }
        Ok(PipelineCounts { constants, admits })
    }
}
