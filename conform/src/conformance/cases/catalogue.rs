//! The named edge cases, each with its expected behaviour.

use glam::{DVec3, Vec3, vec3};

use phongkit::reference::f64 as oracle;
use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

use super::Case;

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
    Expect::Exact(phongkit::reference::f32::saturate(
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
/// use phongkit_conform::conformance::cases::{Expect, catalogue};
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
