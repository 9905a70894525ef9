//! Light ranges: the distance beyond which a point or spot light cannot change an 8-bit
//! output, for per-fragment culling (off by default).
//!
//! A light's contribution to a channel is at most `(k_d i_d + k_s i_s) * attenuation(d)`
//! (N.L <= 1, (R.V)^a <= 1, the cone <= 1). A light's range is the distance where the
//! largest such bound over the channels falls to its share of half an 8-bit step:
//! `0.5 / 255` divided by the number of point and spot lights, so that all culled lights
//! together change no channel by half a step. The error is measured by
//! `phongkit bench specialisation`.

use crate::scene::{Lights, Material};

/// Half an 8-bit step: the most all culled lights together may contribute.
pub const THRESHOLD: f64 = 0.5 / 255.0;

/// The range of a light with diffuse colour `color`, specular colour `specular` and
/// attenuation `(c, l, q)` on `material`, where its bound falls to `threshold`: infinite
/// when the attenuation never brings it there (an unattenuated light), 0 when it starts
/// below.
pub fn range(
    color: glam::Vec3,
    specular: glam::Vec3,
    attenuation: glam::Vec3,
    material: &Material,
    threshold: f64,
) -> f32 {
    let bound = (material.diffuse * color + material.specular * specular).max_element() as f64;
    let (c, l, q) = (
        attenuation.x as f64,
        attenuation.y as f64,
        attenuation.z as f64,
    );
    // Cull where c + l d + q d^2 > bound / threshold.
    let target = bound / threshold - c;
    if target <= 0.0 {
        return 0.0;
    }
    let d = if q > 0.0 {
        (-l + (l * l + 4.0 * q * target).sqrt()) / (2.0 * q)
    } else if l > 0.0 {
        target / l
    } else {
        return f32::INFINITY;
    };
    // Round up, so culling never starts early.
    (d * (1.0 + 1e-6)) as f32
}

/// The ranges of a scene's point lights and spot lights on `material`, each light's
/// threshold its share of [`THRESHOLD`].
pub fn light_ranges(lights: &Lights, material: &Material) -> (Vec<f32>, Vec<f32>) {
    let share = THRESHOLD / (lights.point.len() + lights.spot.len()).max(1) as f64;
    let of = |color, specular, attenuation| range(color, specular, attenuation, material, share);
    (
        lights
            .point
            .iter()
            .map(|l| of(l.color, l.specular, l.attenuation))
            .collect(),
        lights
            .spot
            .iter()
            .map(|l| of(l.color, l.specular, l.attenuation))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn beyond_the_range_the_bound_is_below_the_threshold() {
        let m = Material {
            specular: Vec3::splat(0.5),
            ..Material::diffuse(Vec3::new(0.7, 0.5, 0.3))
        };
        for att in [
            Vec3::new(1.0, 0.09, 0.032),
            Vec3::new(1.0, 0.7, 1.8),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.5, 2.0, 0.0),
        ] {
            let r = range(Vec3::splat(0.8), Vec3::splat(0.8), att, &m, THRESHOLD) as f64;
            let bound = |d: f64| {
                (0.7 * 0.8 + 0.5 * 0.8) / (att.x as f64 + att.y as f64 * d + att.z as f64 * d * d)
            };
            assert!(
                bound(r) <= THRESHOLD * (1.0 + 1e-5),
                "{att}: bound {} at range {r}",
                bound(r)
            );
            assert!(
                bound(r * 0.99) > THRESHOLD,
                "{att}: the range {r} is not the first such distance"
            );
        }
        assert_eq!(
            range(Vec3::ONE, Vec3::ONE, Vec3::X, &m, THRESHOLD),
            f32::INFINITY,
            "unattenuated"
        );
        assert_eq!(
            range(Vec3::splat(1e-4), Vec3::ZERO, Vec3::X, &m, THRESHOLD),
            0.0,
            "too dim to see"
        );
    }

    #[test]
    fn more_lights_get_longer_ranges() {
        let m = Material::diffuse(Vec3::ONE);
        let light = crate::scene::PointLight {
            position: Vec3::ZERO,
            color: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: Vec3::new(1.0, 0.7, 1.8),
        };
        let one = Lights {
            point: vec![light],
            ..Lights::default()
        };
        let many = Lights {
            point: vec![light; 64],
            ..Lights::default()
        };
        assert!(light_ranges(&many, &m).0[0] > 7.0 * light_ranges(&one, &m).0[0]);
    }
}
