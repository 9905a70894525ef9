//! What a scene has, and so what its shader must contain.

use super::error::SpecialiseError;
use crate::scene::{Lights, Scene};
use crate::variant::Variant;

/// How many lights of one type a shader handles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightCount {
    /// Exactly this many, fixed at compile time (0: the type is absent from the shader).
    Exactly(u32),
    /// A runtime count from the scene uniform, at most this many.
    UpTo(u32),
}

impl LightCount {
    /// Whether the shader has any code for this light type (not for exactly or up to 0).
    pub fn present(self) -> bool {
        !matches!(self, LightCount::Exactly(0) | LightCount::UpTo(0))
    }

    /// Whether the shader has a pipeline-overridable constant for this count (an "up to"
    /// count of a present type: [`super::COUNT_OVERRIDES`]).
    pub fn overridable(self) -> bool {
        matches!(self, LightCount::UpTo(n) if n > 0)
    }
}

/// The spot-cone edges a shader handles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpotEdge {
    /// Every spot light has a hard edge (inner == outer cut-off).
    Hard,
    /// Every spot light has a smooth edge (inner < outer).
    Smooth,
    /// Either, decided per light at run time (`phong_spot_factor`).
    Either,
}

/// Everything a scene shader is specialised on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneFeatures {
    /// Directional lights.
    pub directional: LightCount,
    /// Point lights.
    pub point: LightCount,
    /// Spot lights.
    pub spot: LightCount,
    /// Whether any material is specular (otherwise no `pow` is emitted).
    pub specular: bool,
    /// Whether any point or spot light is attenuated (otherwise attenuation is 1).
    pub attenuation: bool,
    /// Which spot edges occur.
    pub spot_edge: SpotEdge,
    /// Whether the output is clamped to [0, 1] (false: HDR, unclamped).
    pub clamped: bool,
    /// Whether point and spot lights are culled per fragment beyond their range, the
    /// distance past which their contribution is below half an 8-bit step
    /// ([`super::range`]). Off by default: it trades exactness for speed.
    pub light_range: bool,
    /// The library variant the scene shader is composed of ([`Variant::Precise`] unless
    /// asked otherwise).
    pub variant: Variant,
}

/// The documented maxima of the generic shader's runtime light counts.
pub mod generic_limits {
    /// Directional lights.
    pub const DIRECTIONAL: u32 = 16;
    /// Point lights.
    pub const POINT: u32 = 256;
    /// Spot lights.
    pub const SPOT: u32 = 64;
}

impl SceneFeatures {
    /// The generic shader: every light type with runtime counts up to
    /// [`generic_limits`], specular, attenuation, either spot edge, clamped.
    pub const GENERIC: SceneFeatures = SceneFeatures {
        directional: LightCount::UpTo(generic_limits::DIRECTIONAL),
        point: LightCount::UpTo(generic_limits::POINT),
        spot: LightCount::UpTo(generic_limits::SPOT),
        specular: true,
        attenuation: true,
        spot_edge: SpotEdge::Either,
        clamped: true,
        light_range: false,
        variant: Variant::Precise,
    };

    /// The features of `lights` shading materials that are (`specular`) or are not
    /// specular: exact light counts, attenuation only where a light is attenuated, the
    /// spot edges that occur; clamped output; no range culling.
    pub fn of_lights(lights: &Lights, specular: bool) -> SceneFeatures {
        let unattenuated = glam::Vec3::X;
        let attenuation = lights.point.iter().any(|l| l.attenuation != unattenuated)
            || lights.spot.iter().any(|l| l.attenuation != unattenuated);
        let hard = lights
            .spot
            .iter()
            .filter(|l| l.cos_inner <= l.cos_outer)
            .count();
        let spot_edge = match (hard, lights.spot.len()) {
            (0, _) => SpotEdge::Smooth,
            (h, n) if h == n => SpotEdge::Hard,
            _ => SpotEdge::Either,
        };
        SceneFeatures {
            directional: LightCount::Exactly(lights.directional.len() as u32),
            point: LightCount::Exactly(lights.point.len() as u32),
            spot: LightCount::Exactly(lights.spot.len() as u32),
            specular,
            attenuation,
            spot_edge,
            clamped: true,
            light_range: false,
            variant: Variant::Precise,
        }
    }

    /// The features of a scene: specular when any fragment's or object's material is.
    ///
    /// ```
    /// use phongkit::export::{Exported, Target, scene_shader};
    /// use phongkit::scene::file::{Format, parse};
    /// use phongkit::specialise::{LightCount, SceneFeatures, Stage};
    ///
    /// let scene = parse(
    ///     r#"{"directional_lights": [{"direction": [0, -1, 0], "color": [1, 1, 1]}],
    ///         "material": {"diffuse": [0.5, 0.5, 0.5]}, "fragments": [{"position": [0, 0, 0], "normal": [0, 1, 0]}]}"#,
    ///     Format::Json,
    /// )
    /// .unwrap();
    /// let features = SceneFeatures::of_scene(&scene);
    /// assert_eq!(features.directional, LightCount::Exactly(1));
    /// assert!(!features.specular);
    /// // A matte directional scene's shader has no pow, no point or spot code.
    /// let Ok(Exported::Text(wgsl)) = scene_shader(&features, Target::Wgsl, Stage::Fragment) else {
    ///     panic!("WGSL is text");
    /// };
    /// assert!(!wgsl.contains("pow(") && !wgsl.contains("phong_point"));
    /// ```
    pub fn of_scene(scene: &Scene) -> SceneFeatures {
        let materials = (scene.fragments.iter().map(|f| &f.material))
            .chain(scene.objects.iter().map(|o| &o.material));
        let specular = materials
            .into_iter()
            .any(|m| m.specular != glam::Vec3::ZERO);
        SceneFeatures::of_lights(&scene.lights, specular)
    }

    /// Whether `lights` fit this shader (counts within its limits, edges it handles).
    pub fn admits(&self, lights: &Lights) -> Result<(), SpecialiseError> {
        for (name, count, n) in [
            ("directional", self.directional, lights.directional.len()),
            ("point", self.point, lights.point.len()),
            ("spot", self.spot, lights.spot.len()),
        ] {
            let ok = match count {
                LightCount::Exactly(k) => n == k as usize,
                LightCount::UpTo(k) => n <= k as usize,
            };
            if !ok {
                return Err(SpecialiseError::LightCount {
                    kind: name,
                    lights: n,
                    takes: count,
                });
            }
        }
        let edge_ok = |hard: bool| match self.spot_edge {
            SpotEdge::Either => true,
            SpotEdge::Hard => hard,
            SpotEdge::Smooth => !hard,
        };
        if let Some(i) = lights
            .spot
            .iter()
            .position(|l| !edge_ok(l.cos_inner <= l.cos_outer))
        {
            return Err(SpecialiseError::SpotEdge {
                index: i,
                handles: self.spot_edge,
            });
        }
        Ok(())
    }
}
