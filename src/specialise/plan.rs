//! The CPU side of specialisation: a plan built once per scene that mirrors the generated
//! `phong_shade_scene` (src/specialise/generate.rs) operation by operation, so a
//! directional-only scene does no point or spot work and a matte one no `pow`.

use glam::Vec3;

use super::error::SpecialiseError;
use super::features::{SceneFeatures, SpotEdge};
use super::range;
use crate::reference::f32 as r;
use crate::scene::{Fragment, Lights, Material, SpotLight};

/// A scene's lights with the work its features need, and nothing else.
#[derive(Clone, Debug)]
pub struct ScenePlan<'a> {
    lights: &'a Lights,
    features: SceneFeatures,
    /// Ranges of the point and spot lights (infinite without range culling).
    ranges: (Vec<f32>, Vec<f32>),
}

impl<'a> ScenePlan<'a> {
    /// Plans `lights` for `features`; fails when the lights do not fit them. With range
    /// culling the ranges are computed for `material`, which must bound (channel by
    /// channel) the materials later shaded.
    ///
    /// ```
    /// use glam::vec3;
    /// use phongkit::reference;
    /// use phongkit::scene::{DirectionalLight, Fragment, Lights, Material};
    /// use phongkit::specialise::{SceneFeatures, ScenePlan};
    ///
    /// let lights = Lights {
    ///     directional: vec![DirectionalLight {
    ///         direction: vec3(0.0, -1.0, -1.0),
    ///         color: vec3(1.0, 1.0, 1.0),
    ///         specular: vec3(1.0, 1.0, 1.0),
    ///     }],
    ///     ..Lights::default()
    /// };
    /// let matte = Material::diffuse(vec3(0.5, 0.5, 0.5));
    /// let plan = ScenePlan::new(&lights, SceneFeatures::of_lights(&lights, false), &matte).unwrap();
    /// let f = Fragment { position: vec3(0.0, 0.0, 0.0), normal: vec3(0.0, 1.0, 0.0), material: matte };
    /// // The same colour as the generic reference, bit for bit, with no specular work.
    /// assert_eq!(plan.shade(&f), reference::f32::shade(&lights, &f));
    /// // Lights the features do not cover are refused.
    /// let two = Lights { directional: vec![lights.directional[0]; 2], ..Lights::default() };
    /// assert!(ScenePlan::new(&two, SceneFeatures::of_lights(&lights, false), &matte).is_err());
    /// ```
    pub fn new(
        lights: &'a Lights,
        features: SceneFeatures,
        material: &Material,
    ) -> Result<ScenePlan<'a>, SpecialiseError> {
        features.admits(lights)?;
        let ranges = if features.light_range {
            range::light_ranges(lights, material)
        } else {
            (
                vec![f32::INFINITY; lights.point.len()],
                vec![f32::INFINITY; lights.spot.len()],
            )
        };
        Ok(ScenePlan {
            lights,
            features,
            ranges,
        })
    }

    fn cone(&self, light: &SpotLight, l: Vec3) -> f32 {
        match self.features.spot_edge {
            SpotEdge::Hard => r::spot_cone_hard(r::spot_theta(light, l), light.cos_outer),
            SpotEdge::Smooth => {
                r::spot_cone_smooth(r::spot_theta(light, l), light.cos_inner, light.cos_outer)
            }
            SpotEdge::Either => r::spot_factor(light, l),
        }
    }

    /// Mirrors `phong_shade_scene` for one fragment (the material is the fragment's).
    pub fn shade(&self, fragment: &Fragment) -> Vec3 {
        let f = &self.features;
        let m = &fragment.material;
        let position = fragment.position;
        let n = r::safe_normalize(fragment.normal);
        let v = r::safe_normalize(self.lights.camera - position);
        let mut color = r::ambient(self.lights.ambient_light, m);
        let shiny = m.specular != Vec3::ZERO;
        let terms = |l: Vec3, color: Vec3, specular: Vec3| {
            let c = r::diffuse(n, l, m.diffuse, color);
            if !f.specular {
                return c;
            }
            // The shader adds `select(0, specular, shiny)`: 0 is added, not skipped.
            c + if shiny {
                r::specular(n, l, v, m.specular, m.shininess, specular)
            } else {
                Vec3::ZERO
            }
        };
        for light in &self.lights.directional {
            color += terms(
                r::safe_normalize(-light.direction),
                light.color,
                light.specular,
            );
        }
        for (light, &range) in self.lights.point.iter().zip(&self.ranges.0) {
            let to_light = light.position - position;
            if f.light_range && r::length(to_light) > range {
                continue;
            }
            let mut c = terms(r::safe_normalize(to_light), light.color, light.specular);
            if f.attenuation {
                c = r::attenuation(r::length(to_light), light.attenuation) * c;
            }
            color += c;
        }
        for (light, &range) in self.lights.spot.iter().zip(&self.ranges.1) {
            let to_light = light.position - position;
            if f.light_range && r::length(to_light) > range {
                continue;
            }
            let l = r::safe_normalize(to_light);
            let cone = self.cone(light, l);
            if cone <= 0.0 {
                continue;
            }
            let c = terms(l, light.color, light.specular);
            color += if f.attenuation {
                (cone * r::attenuation(r::length(to_light), light.attenuation)) * c
            } else {
                cone * c
            };
        }
        if f.clamped { r::saturate(color) } else { color }
    }
}
