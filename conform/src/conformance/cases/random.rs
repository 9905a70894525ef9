//! Seeded random cases: case `i` of seed `s` depends on nothing but `(s, i)`.

use glam::{Vec3, vec3};

use phongkit::scene::{
    DirectionalLight, Fragment, LightRef, Lights, Material, PointLight, SpotLight,
};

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

/// Adds one random light of a random type to `lights`.
fn push_random_light(rng: &mut Rng, lights: &mut Lights, fragment: &Fragment) {
    let color = rng.color(4.0);
    let specular = if rng.chance(0.3) {
        color
    } else {
        rng.color(4.0)
    };
    match rng.below(3) {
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
}

/// Removes the last light of `lights` (of any type) if it lies near a branch.
fn last_light_is_near_a_branch(lights: &Lights, fragment: &Fragment) -> bool {
    let last = [
        lights.directional.last().map(LightRef::Directional),
        lights.point.last().map(LightRef::Point),
        lights.spot.last().map(LightRef::Spot),
    ];
    last.into_iter()
        .flatten()
        .any(|l| Geometry::of(l, fragment, lights.camera).near_a_branch(l))
}

/// Random case `index` of `seed`: a fragment (position in [-10, 10]^3, a non-unit normal,
/// material coefficients in [0, 1], shininess log-uniform in [0.5, 1000]), a camera, and
/// 0 to 8 lights of mixed types with colours up to 4, so the sum often overflows. Lights
/// within `BRANCH_MARGIN` (1e-3) of a discontinuity are drawn again.
pub fn random_case(seed: u64, index: u64) -> Case {
    let mut rng = Rng::for_case(seed, index);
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
    let mut lights = Lights {
        ambient_light: rng.color(0.3),
        camera: rng.vec(-20.0, 20.0),
        ..Lights::default()
    };
    let count = rng.below(MAX_RANDOM_LIGHTS + 1);
    for _ in 0..count {
        for _attempt in 0..64 {
            let before = (
                lights.directional.len(),
                lights.point.len(),
                lights.spot.len(),
            );
            push_random_light(&mut rng, &mut lights, &fragment);
            if !last_light_is_near_a_branch(&lights, &fragment) {
                break;
            }
            lights.directional.truncate(before.0);
            lights.point.truncate(before.1);
            lights.spot.truncate(before.2);
        }
    }
    Case { lights, fragment }
}
