//! Conformance cases: seeded random scenes (one fragment each) and a named catalogue of
//! edge cases.
//!
//! Random case `i` of seed `s` depends on nothing but `(s, i)`, so any case can be
//! regenerated alone (`phongkit conform --seed S --case I`).

use glam::{DVec3, Vec3, vec3};

use crate::reference::f64 as oracle;
use crate::scene::{DirectionalLight, Fragment, LightRef, Lights, Material, PointLight, SpotLight};

/// One fragment and everything that lights it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Ambient light, camera and lights.
    pub lights: Lights,
    /// The fragment to shade.
    pub fragment: Fragment,
}

/// SplitMix64: tiny, fast, and the same on every platform.
pub struct Rng(u64);

impl Rng {
    /// The generator of case `index` of `seed`.
    pub fn for_case(seed: u64, index: u64) -> Rng {
        let mut r = Rng(seed ^ 0x9E37_79B9_7F4A_7C15);
        let s = r.next_u64();
        Rng(s ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi), as f32.
    pub fn range(&mut self, lo: f64, hi: f64) -> f32 {
        (lo + (hi - lo) * self.unit()) as f32
    }

    /// Log-uniform in [lo, hi].
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f32 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp() as f32
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    /// Each component uniform in [lo, hi).
    pub fn vec(&mut self, lo: f64, hi: f64) -> Vec3 {
        vec3(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// A direction of random length in [0.1, 10] (not unit: the shader normalises).
    pub fn direction(&mut self) -> Vec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            let len = v.length();
            if len > 0.05 && len <= 1.0 {
                return v / len * self.log_range(0.1, 10.0);
            }
        }
    }

    fn color(&mut self, max: f64) -> Vec3 {
        self.vec(0.0, max)
    }
}

/// The largest number of lights in a random case.
pub const MAX_RANDOM_LIGHTS: u64 = 8;

/// How close a random case may come to a discontinuity of the model (N.L = 0, R.V = 0,
/// a spot's outer edge). Nearer than this, f32 rounding can flip the branch (or is
/// amplified without bound) and a fixed tolerance against the f64 oracle is no measure
/// of the f32 result; the catalogue tests those edges with exact geometry instead.
const BRANCH_MARGIN: f64 = 1e-3;

/// The f64 geometry of one light at one fragment, as `wgsl/phong.wgsl` computes it.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Unit normal.
    pub n: DVec3,
    /// Unit vector to the camera.
    pub v: DVec3,
    /// Unit vector to the light.
    pub l: DVec3,
    /// Distance to the light (0 for a directional light).
    pub distance: f64,
    /// N.L.
    pub n_dot_l: f64,
    /// R.V, with R = 2 (N.L) N - L.
    pub r_dot_v: f64,
    /// The spot cone's theta = -L.aim (1 for other lights).
    pub theta: f64,
}

impl Geometry {
    /// The geometry of `light` at `fragment` seen from `camera`.
    pub fn of(light: LightRef<'_>, fragment: &Fragment, camera: Vec3) -> Geometry {
        let p = fragment.position.as_dvec3();
        let n = oracle::safe_normalize(fragment.normal.as_dvec3());
        let v = oracle::safe_normalize(camera.as_dvec3() - p);
        let (to_light, aim) = match light {
            LightRef::Directional(d) => (-d.direction.as_dvec3(), None),
            LightRef::Point(l) => (l.position.as_dvec3() - p, None),
            LightRef::Spot(s) => (s.position.as_dvec3() - p, Some(s.direction.as_dvec3())),
        };
        let l = oracle::safe_normalize(to_light);
        let n_dot_l = n.dot(l);
        let r = 2.0 * n_dot_l * n - l;
        Geometry {
            n,
            v,
            l,
            distance: match light {
                LightRef::Directional(_) => 0.0,
                _ => to_light.length(),
            },
            n_dot_l,
            r_dot_v: r.dot(v),
            theta: aim.map_or(1.0, |a| (-l).dot(oracle::safe_normalize(a))),
        }
    }

    /// Whether f32 rounding could flip one of the model's branches for this light, or
    /// the spot cone is ill-conditioned: just inside a smooth outer edge the spot factor
    /// (theta - cos_outer) / (cos_inner - cos_outer) has a relative condition number of
    /// about 1 / (theta - cos_outer), so f32's rounding of theta is amplified past any
    /// fixed relative tolerance. (A hard edge is a discontinuity there.)
    fn near_a_branch(&self, light: LightRef<'_>) -> bool {
        let near_cone_edge = match light {
            LightRef::Spot(s) => (self.theta - f64::from(s.cos_outer)).abs() < BRANCH_MARGIN,
            _ => false,
        };
        self.n_dot_l.abs() < BRANCH_MARGIN
            || (self.n_dot_l > 0.0 && self.r_dot_v.abs() < BRANCH_MARGIN)
            || near_cone_edge
    }
}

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

/// What a catalogue case must produce, beyond agreeing with the oracle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    /// Only the general verdict against the oracle.
    Oracle,
    /// The final colour within the tolerance of this value (the lecture's numbers).
    Close(DVec3),
    /// The final colour exactly equal to this value, bit for bit.
    Exact(Vec3),
    /// The marked channels of the final colour exactly 1 (overflow clamped); the others
    /// by the general verdict.
    Saturated([bool; 3]),
}

/// A named edge case.
#[derive(Clone, Debug)]
pub struct CatalogueCase {
    /// Stable name, usable as `phongkit conform --case NAME`.
    pub name: &'static str,
    /// What it exercises.
    pub about: &'static str,
    /// The case.
    pub case: Case,
    /// Its expected behaviour.
    pub expect: Expect,
}

const LECTURE_LIGHT: PointLight = PointLight {
    position: vec3(4.0, 5.0, 0.0),
    color: vec3(0.8, 0.8, 0.5),
    specular: vec3(0.8, 0.8, 0.5),
    attenuation: vec3(1.0, 0.0, 0.0),
};

fn lecture_case(normal: Vec3, specular: f32, light: PointLight) -> Case {
    Case {
        lights: Lights {
            ambient_light: Vec3::splat(0.1),
            camera: vec3(-4.0, 3.0, 0.0),
            point: vec![light],
            ..Lights::default()
        },
        fragment: Fragment {
            position: vec3(1.0, 2.0, 0.0),
            normal,
            material: Material {
                specular: Vec3::splat(specular),
                shininess: 20.0,
                ..Material::diffuse(vec3(0.1, 0.8, 0.3))
            },
        },
    }
}

/// A fragment at the origin facing +y, lit by `lights`, with ambient 0.1 and a camera
/// above and to the side.
fn up_case(material: Material, setup: impl FnOnce(&mut Lights)) -> Case {
    let mut lights = Lights {
        ambient_light: Vec3::splat(0.1),
        camera: vec3(-3.0, 4.0, 0.0),
        ..Lights::default()
    };
    setup(&mut lights);
    Case {
        lights,
        fragment: Fragment {
            position: Vec3::ZERO,
            normal: vec3(0.0, 2.0, 0.0),
            material,
        },
    }
}

fn shiny() -> Material {
    Material {
        ambient: vec3(0.2, 0.4, 0.6),
        diffuse: vec3(0.5, 0.5, 0.5),
        specular: Vec3::ONE,
        shininess: 8.0,
    }
}

/// The ambient term alone, as the f32 evaluator (and any correctly rounded GPU) computes
/// it: one multiplication per channel, so it is exact to expect.
fn ambient_only(case: &Case) -> Expect {
    Expect::Exact(crate::reference::f32::saturate(
        case.lights.ambient_light * case.fragment.material.ambient,
    ))
}

/// Lit: the oracle's colour, which must be brighter than ambient alone (the cases on a
/// hard edge, where `>=` against `>` decides).
fn lit(case: &Case) -> Expect {
    let c = oracle::shade(&case.lights, &case.fragment);
    let ambient = case.lights.ambient_light * case.fragment.material.ambient;
    assert!(c.x > f64::from(ambient.x) + 0.1, "the edge case is lit");
    Expect::Close(c)
}

/// A matte fragment lit from straight above by an attenuated point light 2 away.
fn attenuated_case() -> Case {
    let material = Material {
        ambient: vec3(0.2, 0.4, 0.6),
        diffuse: vec3(0.5, 0.25, 0.75),
        specular: Vec3::ZERO,
        shininess: 8.0,
    };
    up_case(material, |l| {
        l.point.push(PointLight {
            position: vec3(0.0, 2.0, 0.0),
            color: Vec3::splat(0.6),
            specular: Vec3::ZERO,
            attenuation: vec3(1.0, 0.5, 0.25),
        })
    })
}

/// [`attenuated_case`] by hand, not by the oracle: ambient 0.1 k_a plus k_d 0.6 (N.L = 1)
/// over 1 + 0.5 * 2 + 0.25 * 2^2 = 3.
fn attenuated_by_hand() -> DVec3 {
    let ka = DVec3::new(0.2, 0.4, 0.6).as_vec3().as_dvec3();
    let kd = DVec3::new(0.5, 0.25, 0.75).as_vec3().as_dvec3();
    0.1f32 as f64 * ka + kd * (0.6f32 as f64) / 3.0
}

/// A matte fragment at the origin under a smooth spot light (cut-offs 10 and 20
/// degrees) 2 above and about 15 degrees off its axis.
fn smooth_spot_case() -> Case {
    let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(10.0, 20.0);
    let x = (2.0 * 15f64.to_radians().tan()) as f32;
    up_case(attenuated_case().fragment.material, |l| {
        l.spot.push(SpotLight {
            position: vec3(x, 2.0, 0.0),
            direction: vec3(0.0, -1.0, 0.0),
            color: Vec3::splat(0.6),
            specular: Vec3::ZERO,
            attenuation: Vec3::X,
            cos_inner,
            cos_outer,
        })
    })
}

/// [`smooth_spot_case`] by hand: with L = (x, 2, 0) / |(x, 2, 0)| both N.L and theta are
/// 2 / |(x, 2, 0)|; the cone factor is (theta - cos_outer) / (cos_inner - cos_outer).
fn smooth_spot_by_hand(case: &Case) -> DVec3 {
    let light = &case.lights.spot[0];
    let m = &case.fragment.material;
    let x = f64::from(light.position.x);
    let cos_theta = 2.0 / (x * x + 4.0).sqrt();
    let (ci, co) = (f64::from(light.cos_inner), f64::from(light.cos_outer));
    let factor = ((cos_theta - co) / (ci - co)).clamp(0.0, 1.0);
    assert!(factor > 0.2 && factor < 0.8, "on the smooth part: {factor}");
    0.1f32 as f64 * m.ambient.as_dvec3()
        + m.diffuse.as_dvec3() * (0.6f32 as f64) * cos_theta * factor
}

/// The oracle's colour of `case` with the material's specular switched off.
fn without_specular(case: &Case) -> Expect {
    let mut f = case.fragment;
    f.material.specular = Vec3::ZERO;
    Expect::Close(oracle::shade(&case.lights, &f))
}

fn spot_above(cos_inner: f32, cos_outer: f32, offset_x: f32) -> Case {
    up_case(shiny(), |l| {
        l.spot.push(SpotLight {
            position: vec3(offset_x, 2.0, 0.0),
            direction: vec3(0.0, -1.0, 0.0),
            color: Vec3::splat(0.6),
            specular: Vec3::splat(0.6),
            attenuation: Vec3::X,
            cos_inner,
            cos_outer,
        })
    })
}

fn point_at(position: Vec3, color: Vec3) -> PointLight {
    PointLight {
        position,
        color,
        specular: color,
        attenuation: Vec3::X,
    }
}

/// The named edge cases, each with its expected behaviour.
///
/// ```
/// use phongkit::conformance::cases::{Expect, catalogue};
///
/// let cases = catalogue();
/// let erratum = cases.iter().find(|c| c.name == "lecture-erratum-overflow").unwrap();
/// // The lecture's overflow must clamp to exactly 1 in every channel.
/// assert_eq!(erratum.expect, Expect::Exact(glam::Vec3::ONE));
/// ```
pub fn catalogue() -> Vec<CatalogueCase> {
    let mut out = Vec::new();
    let mut add = |name, about, case: Case, expect: fn(&Case) -> Expect| {
        let expect = expect(&case);
        out.push(CatalogueCase {
            name,
            about,
            case,
            expect,
        });
    };
    add(
        "lecture-example-1",
        "ambient + diffuse of the lecture's worked example 1",
        lecture_case(vec3(0.0, 1.0, 0.0), 0.0, LECTURE_LIGHT),
        |_| Expect::Close(DVec3::new(0.06656854, 0.53254834, 0.13606602)),
    );
    add(
        "lecture-example-2",
        "example 1 plus the specular term of worked example 2 (exponent 20)",
        lecture_case(vec3(0.0, 1.0, 0.0), 1.0, LECTURE_LIGHT),
        |_| Expect::Close(DVec3::new(0.08680253, 0.55278233, 0.14871226)),
    );
    add(
        "lecture-erratum-overflow",
        "the erratum's overflow (I_s ~ 2.8e9 on the slide): a 1e6 specular light clamps to exactly 1",
        lecture_case(
            vec3(0.0, 1.0, 0.0),
            1.0,
            PointLight {
                specular: Vec3::splat(1e6),
                ..LECTURE_LIGHT
            },
        ),
        |_| Expect::Exact(Vec3::ONE),
    );
    add(
        "grazing-light",
        "the slide's normal (0,0,1): N.L = 0, neither diffuse nor specular",
        lecture_case(vec3(0.0, 0.0, 1.0), 1.0, LECTURE_LIGHT),
        ambient_only,
    );
    add(
        "light-behind-surface",
        "a point light below the surface: N.L < 0",
        up_case(shiny(), |l| {
            l.point
                .push(point_at(vec3(1.0, -3.0, 0.5), Vec3::splat(4.0)))
        }),
        ambient_only,
    );
    add(
        "reflection-beyond-90-degrees",
        "N.L > 0 but R.V < 0: diffuse only, the specular term is exactly 0",
        up_case(
            Material {
                shininess: 1.0,
                ..shiny()
            },
            |l| {
                l.camera = vec3(10.0, 2.0, 0.0);
                l.directional.push(DirectionalLight {
                    direction: vec3(-1.0, -1.0, 0.0),
                    color: Vec3::splat(0.5),
                    specular: Vec3::splat(4.0),
                });
            },
        ),
        without_specular,
    );
    add(
        "viewer-below-surface",
        "the camera below the surface plane: diffuse still lit, R.V < 0 so no specular",
        up_case(shiny(), |l| {
            l.camera = vec3(-3.0, -4.0, 0.0);
            l.directional.push(DirectionalLight {
                direction: vec3(-1.0, -2.0, 0.0),
                color: Vec3::splat(0.5),
                specular: Vec3::splat(2.0),
            });
        }),
        without_specular,
    );
    for (name, color, about) in [
        (
            "overflow-one-channel",
            vec3(4.0, 0.3, 0.2),
            "red overflows and clamps to exactly 1",
        ),
        (
            "overflow-two-channels",
            vec3(4.0, 4.0, 0.2),
            "red and green clamp to exactly 1",
        ),
        (
            "overflow-three-channels",
            vec3(4.0, 4.0, 4.0),
            "every channel clamps to exactly 1",
        ),
    ] {
        add(
            name,
            about,
            up_case(Material::diffuse(Vec3::splat(0.5)), |l| {
                l.ambient_light = Vec3::ZERO;
                l.point.push(point_at(vec3(0.0, 1.0, 0.0), color));
            }),
            |c| {
                let want = oracle::shade_unclamped(&c.lights, &c.fragment);
                Expect::Saturated(want.to_array().map(|x| x > 1.0))
            },
        );
    }
    add(
        "light-at-fragment",
        "a point light exactly at the fragment contributes nothing",
        up_case(shiny(), |l| {
            l.point.push(point_at(Vec3::ZERO, Vec3::splat(4.0)))
        }),
        ambient_only,
    );
    add(
        "camera-at-fragment",
        "V is the zero vector: no specular",
        up_case(shiny(), |l| {
            l.camera = Vec3::ZERO;
            l.point
                .push(point_at(vec3(1.0, 3.0, 0.0), Vec3::splat(0.7)));
        }),
        without_specular,
    );
    add(
        "zero-normal",
        "a zero normal: ambient only",
        {
            let mut c = up_case(shiny(), |l| {
                l.point
                    .push(point_at(vec3(1.0, 3.0, 0.0), Vec3::splat(4.0)))
            });
            c.fragment.normal = Vec3::ZERO;
            c
        },
        ambient_only,
    );
    add(
        "spot-on-hard-edge",
        "a 0-degree hard cone (cos = 1) with the fragment exactly on its axis: theta = 1 = cos_outer, lit (theta >= cos_outer)",
        spot_above(1.0, 1.0, 0.0),
        lit,
    );
    add(
        "spot-180-degree-cone-behind",
        "a 180-degree hard cone (cos = -1) pointing away, the fragment exactly behind it: theta = -1 = cos_outer, lit",
        up_case(shiny(), |l| {
            l.spot.push(SpotLight {
                position: vec3(0.0, 2.0, 0.0),
                direction: vec3(0.0, 1.0, 0.0),
                color: Vec3::splat(0.6),
                specular: Vec3::splat(0.6),
                attenuation: Vec3::X,
                cos_inner: -1.0,
                cos_outer: -1.0,
            })
        }),
        lit,
    );
    add(
        "point-attenuated",
        "a point light 2 above with attenuation (1, 0.5, 0.25): 1 / (1 + 0.5 * 2 + 0.25 * 4) = 1/3 of its diffuse light (expected by hand)",
        attenuated_case(),
        |_| Expect::Close(attenuated_by_hand()),
    );
    add(
        "spot-smooth-edge",
        "a smooth cone (10 to 20 degrees) seen at about 15 degrees: (theta - cos 20) / (cos 10 - cos 20) of its light (expected by hand)",
        smooth_spot_case(),
        |c| Expect::Close(smooth_spot_by_hand(c)),
    );
    add(
        "light-behind-surface-highlight-through",
        "N.L < 0 with R.V > 0: a shader without the N.L gate on specular draws a highlight through the back; ambient only",
        up_case(shiny(), |l| {
            l.camera = vec3(-3.0, -4.0, 0.0);
            l.directional.push(DirectionalLight {
                direction: vec3(-0.6, 0.8, 0.0),
                color: Vec3::splat(0.5),
                specular: Vec3::splat(4.0),
            });
        }),
        ambient_only,
    );
    add(
        "spot-just-inside-hard-edge",
        "theta = 0.99995 inside a hard edge at cos = 0.9999: lit",
        spot_above(0.9999, 0.9999, 0.02),
        |_| Expect::Oracle,
    );
    add(
        "spot-just-outside-hard-edge",
        "theta = 0.99995 outside a hard edge at cos = 0.99999: ambient only",
        spot_above(0.99999, 0.99999, 0.02),
        ambient_only,
    );
    add(
        "shininess-1000",
        "a huge exponent: a tiny, sharp highlight seen near the mirror direction",
        up_case(
            Material {
                shininess: 1000.0,
                ..shiny()
            },
            |l| {
                l.camera = vec3(3.0, 4.01, 0.0);
                l.directional.push(DirectionalLight {
                    direction: vec3(3.0, -4.0, 0.0),
                    color: Vec3::splat(0.3),
                    specular: Vec3::splat(0.3),
                });
            },
        ),
        |_| Expect::Oracle,
    );
    add(
        "shininess-0.01",
        "a tiny exponent: (R.V)^0.01 is nearly 1 wherever R.V > 0",
        up_case(
            Material {
                shininess: 0.01,
                ..shiny()
            },
            |l| {
                l.directional.push(DirectionalLight {
                    direction: vec3(1.0, -3.0, 0.5),
                    color: Vec3::splat(0.2),
                    specular: Vec3::splat(0.2),
                });
            },
        ),
        |_| Expect::Oracle,
    );
    add(
        "distant-point-light",
        "a point light 1e6 away: L is accurate although |position - p| is large",
        up_case(shiny(), |l| {
            l.point
                .push(point_at(vec3(3e5, 1e6, -2e5), Vec3::splat(0.5)))
        }),
        |_| Expect::Oracle,
    );
    add(
        "near-point-light",
        "a point light 1e-4 away: strong, unattenuated (attenuation (1,0,0))",
        up_case(shiny(), |l| {
            l.point
                .push(point_at(vec3(3e-5, 1e-4, 0.0), Vec3::splat(0.3)))
        }),
        |_| Expect::Oracle,
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_cases_are_reproducible_and_valid() {
        for i in 0..2000 {
            let a = random_case(7, i);
            assert_eq!(a, random_case(7, i));
            assert!(a.lights.count() <= MAX_RANDOM_LIGHTS as usize);
            let scene = crate::scene::Scene {
                lights: a.lights.clone(),
                fragments: vec![a.fragment],
                ..Default::default()
            };
            scene.validate().unwrap();
        }
        assert_ne!(random_case(7, 1), random_case(8, 1));
        assert_ne!(random_case(7, 1), random_case(7, 2));
    }

    #[test]
    fn random_cases_cover_every_light_count_and_type_and_overflow() {
        let mut counts = [0usize; MAX_RANDOM_LIGHTS as usize + 1];
        let (mut d, mut p, mut s, mut hard, mut overflow) = (0, 0, 0, 0, 0);
        for i in 0..4000 {
            let c = random_case(1, i);
            counts[c.lights.count()] += 1;
            d += c.lights.directional.len();
            p += c.lights.point.len();
            s += c.lights.spot.len();
            hard += c
                .lights
                .spot
                .iter()
                .filter(|l| l.cos_inner == l.cos_outer)
                .count();
            if oracle::shade_unclamped(&c.lights, &c.fragment).max_element() > 1.0 {
                overflow += 1;
            }
        }
        assert!(counts.iter().all(|&n| n > 300), "{counts:?}");
        assert!(
            d > 3000 && p > 3000 && s > 3000 && hard > 300,
            "{d} {p} {s} {hard}"
        );
        assert!(overflow > 1000, "overflow in {overflow} of 4000");
    }

    #[test]
    fn catalogue_cases_are_what_they_say() {
        let cat = catalogue();
        let get = |name: &str| cat.iter().find(|c| c.name == name).unwrap();
        let geometry = |name: &str| {
            let c = &get(name).case;
            let light = c.lights.iter().next().unwrap();
            Geometry::of(light, &c.fragment, c.lights.camera)
        };
        assert_eq!(geometry("grazing-light").n_dot_l, 0.0);
        assert!(geometry("light-behind-surface").n_dot_l < 0.0);
        let g = geometry("reflection-beyond-90-degrees");
        assert!(g.n_dot_l > 0.0 && g.r_dot_v < 0.0, "{g:?}");
        let g = geometry("viewer-below-surface");
        assert!(g.n_dot_l > 0.0 && g.r_dot_v < 0.0 && g.v.y < 0.0, "{g:?}");
        assert_eq!(geometry("spot-on-hard-edge").theta, 1.0);
        assert_eq!(geometry("spot-180-degree-cone-behind").theta, -1.0);
        let g = geometry("light-behind-surface-highlight-through");
        assert!(g.n_dot_l < 0.0 && g.r_dot_v > 0.0, "{g:?}");
        assert!(geometry("spot-just-inside-hard-edge").theta > 0.9999);
        assert!(geometry("spot-just-outside-hard-edge").theta < 0.99999);
        assert!(geometry("shininess-1000").r_dot_v > 0.999);
        for (name, channels) in [
            ("overflow-one-channel", 1),
            ("overflow-two-channels", 2),
            ("overflow-three-channels", 3),
        ] {
            let c = &get(name).case;
            let u = oracle::shade_unclamped(&c.lights, &c.fragment);
            assert_eq!(
                u.to_array().iter().filter(|&&x| x > 1.0).count(),
                channels,
                "{name}: {u}"
            );
        }
        let mut names: Vec<_> = cat.iter().map(|c| c.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), cat.len(), "names are unique");
        for c in &cat {
            let scene = crate::scene::Scene {
                lights: c.case.lights.clone(),
                fragments: vec![c.case.fragment],
                ..Default::default()
            };
            scene
                .validate()
                .unwrap_or_else(|e| panic!("{}: {e}", c.name));
        }
    }

    #[test]
    fn f32_reference_meets_every_catalogue_expectation() {
        for c in catalogue() {
            let got = crate::reference::f32::shade(&c.case.lights, &c.case.fragment);
            match c.expect {
                Expect::Exact(want) => assert_eq!(got, want, "{}", c.name),
                Expect::Close(want) => {
                    assert!(
                        (got.as_dvec3() - want).abs().max_element() < 1e-5,
                        "{}: {got} vs {want}",
                        c.name
                    )
                }
                Expect::Saturated(mask) => {
                    for ch in 0..3 {
                        assert_eq!(mask[ch], got[ch] == 1.0, "{} channel {ch}: {got}", c.name);
                    }
                }
                Expect::Oracle => {}
            }
        }
    }

    /// An independent check of the f64 oracle (which shares its macro body with the f32
    /// reference, so a bug in the body is in both): the hand-computed expectations of the
    /// attenuated and smooth-spot cases, written without the evaluator's code, agree
    /// with it. A mutated attenuation formula or cone sign fails here.
    #[test]
    fn hand_computed_expectations_check_the_oracle() {
        for c in catalogue() {
            if let ("point-attenuated" | "spot-smooth-edge", Expect::Close(hand)) =
                (c.name, c.expect)
            {
                let o = oracle::shade(&c.case.lights, &c.case.fragment);
                assert!(
                    (o - hand).abs().max_element() < 1e-6,
                    "{}: oracle {o} against {hand} by hand",
                    c.name
                );
            }
        }
    }
}
