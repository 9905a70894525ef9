//! Seeded random cases: case `i` of seed `s` depends on nothing but `(s, i)`.

use glam::{Vec3, vec3};

use phongkit::scene::{
    DirectionalLight, Fragment, LightRef, Lights, Material, PointLight, SpotLight,
};

use super::geometry::Frame;
use super::{Case, Geometry, Rng};

/// The largest number of lights in a random case.
pub const MAX_RANDOM_LIGHTS: u64 = 8;

fn random_attenuation(rng: &mut Rng) -> Vec3 {
    if rng.chance(0.3) {
        return Vec3::X;
    }
    let c = if rng.chance(0.2) {
        0.0
    } else {
        rng.range(0.05, 2.0)
    };
    vec3(
        c,
        rng.range(0.0, 1.0),
        rng.range(if c == 0.0 { 0.01 } else { 0.0 }, 0.5),
    )
}

fn random_light_position(rng: &mut Rng, fragment: Vec3) -> Vec3 {
    fragment + rng.direction().normalize() * rng.log_range(0.01, 100.0)
}

/// Adds one random light of a random type to `lights`; returns its type's index (0
/// directional, 1 point, 2 spot).
fn push_random_light(rng: &mut Rng, lights: &mut Lights, fragment: &Fragment) -> u64 {
    let color = rng.color(4.0);
    let specular = if rng.chance(0.3) {
        color
    } else {
        rng.color(4.0)
    };
    let kind = rng.below(3);
    match kind {
        0 => lights.directional.push(DirectionalLight {
            direction: rng.direction(),
            color,
            specular,
        }),
        1 => lights.point.push(PointLight {
            position: random_light_position(rng, fragment.position),
            color,
            specular,
            attenuation: random_attenuation(rng),
        }),
        _ => {
            let position = random_light_position(rng, fragment.position);
            // Aim near the fragment, so the cone matters.
            let aim = (fragment.position - position).normalize() + rng.vec(-0.5, 0.5);
            let inner = rng.range(0.0, 60.0) as f64;
            let outer = if rng.chance(0.2) {
                inner
            } else {
                inner + rng.range(0.5, 30.0) as f64
            };
            let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(inner, outer);
            lights.spot.push(SpotLight {
                position,
                direction: aim,
                color,
                specular,
                attenuation: random_attenuation(rng),
                cos_inner,
                cos_outer,
            });
        }
    }
    kind
}

/// Whether the light just added to `lights` (of type `kind`, as `push_random_light`
/// returns it) lies near a branch at `frame`. Every light before it passed this check
/// when it was added, and its geometry has not changed since.
fn newest_light_is_near_a_branch(lights: &Lights, kind: u64, frame: &Frame) -> bool {
    let newest = match kind {
        0 => lights.directional.last().map(LightRef::Directional),
        1 => lights.point.last().map(LightRef::Point),
        _ => lights.spot.last().map(LightRef::Spot),
    };
    newest.is_some_and(|l| Geometry::at(l, frame).near_a_branch(l))
}

/// A random case's fragment; `lights` emptied (their vectors keep their memory) and given
/// the case's ambient light and camera.
fn fragment_and_empty_lights(rng: &mut Rng, lights: &mut Lights) -> Fragment {
    let diffuse = rng.color(1.0);
    let material = Material {
        ambient: if rng.chance(0.5) {
            diffuse
        } else {
            rng.color(1.0)
        },
        diffuse,
        specular: if rng.chance(0.2) {
            Vec3::ZERO
        } else {
            rng.color(1.0)
        },
        shininess: rng.log_range(0.5, 1000.0),
    };
    let fragment = Fragment {
        position: rng.vec(-10.0, 10.0),
        normal: rng.direction(),
        material,
    };
    lights.ambient_light = rng.color(0.3);
    lights.camera = rng.vec(-20.0, 20.0);
    lights.directional.clear();
    lights.point.clear();
    lights.spot.clear();
    fragment
}

/// Random case `index` of `seed`: a fragment (position in [-10, 10]^3, a non-unit normal,
/// material coefficients in [0, 1], shininess log-uniform in [0.5, 1000]), a camera, and
/// 0 to 8 lights of mixed types with colours up to 4, so the sum often overflows. Lights
/// within `BRANCH_MARGIN` (1e-3) of a discontinuity are drawn again.
pub fn random_case(seed: u64, index: u64) -> Case {
    let mut lights = Lights::default();
    let fragment = draw(seed, index, &mut lights);
    Case { lights, fragment }
}

/// [`random_case`] written over `case`, reusing its light vectors' memory (a run draws
/// millions of cases; this way it allocates for the first batch only).
///
/// ```
/// use phongkit_conform::conformance::cases::{random_case, random_case_into};
///
/// let mut case = random_case(1, 0);
/// random_case_into(1, 5, &mut case);
/// assert_eq!(case, random_case(1, 5));
/// ```
pub fn random_case_into(seed: u64, index: u64, case: &mut Case) {
    case.fragment = draw(seed, index, &mut case.lights);
}

/// Draws random case `index` of `seed`: its lights into `lights`, its fragment returned.
fn draw(seed: u64, index: u64, lights: &mut Lights) -> Fragment {
    let mut rng = Rng::for_case(seed, index);
    let fragment = fragment_and_empty_lights(&mut rng, lights);
    let count = rng.below(MAX_RANDOM_LIGHTS + 1);
    let frame = Frame::of(&fragment, lights.camera);
    for _ in 0..count {
        for _attempt in 0..64 {
            let before = (
                lights.directional.len(),
                lights.point.len(),
                lights.spot.len(),
            );
            let kind = push_random_light(&mut rng, lights, &fragment);
            if !newest_light_is_near_a_branch(lights, kind, &frame) {
                break;
            }
            lights.directional.truncate(before.0);
            lights.point.truncate(before.1);
            lights.spot.truncate(before.2);
        }
    }
    fragment
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `random_case`'s light loop as first written: after each draw, the last light of
    /// every type is checked, each with the fragment's geometry computed afresh.
    fn random_case_checking_every_type(seed: u64, index: u64) -> Case {
        let mut rng = Rng::for_case(seed, index);
        let mut lights = Lights::default();
        let fragment = fragment_and_empty_lights(&mut rng, &mut lights);
        for _ in 0..rng.below(MAX_RANDOM_LIGHTS + 1) {
            for _attempt in 0..64 {
                let before = (
                    lights.directional.len(),
                    lights.point.len(),
                    lights.spot.len(),
                );
                push_random_light(&mut rng, &mut lights, &fragment);
                let last = [
                    lights.directional.last().map(LightRef::Directional),
                    lights.point.last().map(LightRef::Point),
                    lights.spot.last().map(LightRef::Spot),
                ];
                let near = last
                    .into_iter()
                    .flatten()
                    .any(|l| Geometry::of(l, &fragment, lights.camera).near_a_branch(l));
                if !near {
                    break;
                }
                lights.directional.truncate(before.0);
                lights.point.truncate(before.1);
                lights.spot.truncate(before.2);
            }
        }
        Case { lights, fragment }
    }

    #[test]
    fn checking_the_newest_light_draws_the_same_cases() {
        let mut with_lights = 0;
        for i in 0..20_000 {
            let case = random_case(3, i);
            assert_eq!(case, random_case_checking_every_type(3, i), "case {i}");
            with_lights += usize::from(case.lights.count() > 0);
        }
        assert!(with_lights > 15_000, "{with_lights}");
    }
}
