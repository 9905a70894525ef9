//! proptest properties of the reference evaluators (docs/model.md).

use glam::{Quat, Vec3};
use phongkit::reference::{f32 as r32, f64 as r64};
use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, Scene, SpotLight};
use proptest::prelude::*;

fn vec3_in(lo: f32, hi: f32) -> impl Strategy<Value = Vec3> {
    [lo..=hi, lo..=hi, lo..=hi].prop_map(Vec3::from_array)
}

/// A non-zero direction (not unit length).
fn direction() -> impl Strategy<Value = Vec3> {
    vec3_in(-3.0, 3.0).prop_filter("non-zero", |v| v.length() > 1e-3)
}

fn color() -> impl Strategy<Value = Vec3> {
    vec3_in(0.0, 4.0)
}

fn material() -> impl Strategy<Value = Material> {
    (
        vec3_in(0.0, 1.0),
        vec3_in(0.0, 1.0),
        vec3_in(0.0, 1.0),
        0.5f32..200.0,
    )
        .prop_map(|(ambient, diffuse, specular, shininess)| Material {
            ambient,
            diffuse,
            specular,
            shininess,
        })
}

fn attenuation() -> impl Strategy<Value = Vec3> {
    (0.05f32..2.0, 0.0f32..1.0, 0.0f32..0.5).prop_map(|(c, l, q)| Vec3::new(c, l, q))
}

fn directional() -> impl Strategy<Value = DirectionalLight> {
    (direction(), color(), color()).prop_map(|(direction, color, specular)| DirectionalLight {
        direction,
        color,
        specular,
    })
}

fn point() -> impl Strategy<Value = PointLight> {
    (vec3_in(-10.0, 10.0), color(), color(), attenuation()).prop_map(
        |(position, color, specular, attenuation)| PointLight {
            position,
            color,
            specular,
            attenuation,
        },
    )
}

/// A spot light with a smooth edge (inner at least 1 degree inside outer).
fn spot() -> impl Strategy<Value = SpotLight> {
    (point(), direction(), 0.0f64..89.0, 1.0f64..90.0).prop_map(|(p, direction, inner, widen)| {
        let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(inner, inner + widen);
        SpotLight {
            position: p.position,
            direction,
            color: p.color,
            specular: p.specular,
            attenuation: p.attenuation,
            cos_inner,
            cos_outer,
        }
    })
}

fn lights() -> impl Strategy<Value = Lights> {
    (
        color(),
        vec3_in(-10.0, 10.0),
        prop::collection::vec(directional(), 0..3),
        prop::collection::vec(point(), 0..3),
        prop::collection::vec(spot(), 0..3),
    )
        .prop_map(|(ambient_light, camera, directional, point, spot)| Lights {
            ambient_light,
            camera,
            directional,
            point,
            spot,
        })
}

fn fragment() -> impl Strategy<Value = Fragment> {
    (vec3_in(-5.0, 5.0), direction(), material()).prop_map(|(position, normal, material)| {
        Fragment {
            position,
            normal,
            material,
        }
    })
}

fn rotate(q: Quat, lights: &Lights, f: &Fragment) -> (Lights, Fragment) {
    let r = |v: Vec3| q * v;
    let lights = Lights {
        ambient_light: lights.ambient_light,
        camera: r(lights.camera),
        directional: lights
            .directional
            .iter()
            .map(|l| DirectionalLight {
                direction: r(l.direction),
                ..*l
            })
            .collect(),
        point: lights
            .point
            .iter()
            .map(|l| PointLight {
                position: r(l.position),
                ..*l
            })
            .collect(),
        spot: lights
            .spot
            .iter()
            .map(|l| SpotLight {
                position: r(l.position),
                direction: r(l.direction),
                ..*l
            })
            .collect(),
    };
    let f = Fragment {
        position: r(f.position),
        normal: r(f.normal),
        ..*f
    };
    (lights, f)
}

fn scale_light_colors(lights: &Lights, k: f32) -> Lights {
    Lights {
        ambient_light: lights.ambient_light * k,
        camera: lights.camera,
        directional: lights
            .directional
            .iter()
            .map(|l| DirectionalLight {
                color: l.color * k,
                specular: l.specular * k,
                ..*l
            })
            .collect(),
        point: lights
            .point
            .iter()
            .map(|l| PointLight {
                color: l.color * k,
                specular: l.specular * k,
                ..*l
            })
            .collect(),
        spot: lights
            .spot
            .iter()
            .map(|l| SpotLight {
                color: l.color * k,
                specular: l.specular * k,
                ..*l
            })
            .collect(),
    }
}

/// The stated bound of the f32 reference against the f64 oracle, per channel of the
/// unclamped colour, for scenes in the generators' range: absolute 1e-5 plus a relative
/// part that grows with the exponent, because pow amplifies the relative error of R.V by
/// the shininess.
pub fn f32_bound(oracle: f64, shininess: f32) -> f64 {
    1e-5 + (1e-6 + 2e-7 * shininess as f64) * oracle.abs()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn saturated_colour_is_in_unit_range(lights in lights(), f in fragment()) {
        let c = r32::shade(&lights, &f);
        prop_assert!(c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::ONE).all(), "{c}");
        let c = r64::shade(&lights, &f);
        prop_assert!(c.min_element() >= 0.0 && c.max_element() <= 1.0, "{c}");
    }

    #[test]
    fn light_behind_the_surface_gives_exactly_zero(
        normal in direction(), d in directional(), m in material(), view in direction()
    ) {
        let n = r32::safe_normalize(normal);
        let l = r32::safe_normalize(-d.direction);
        prop_assume!(n.dot(l) <= 0.0);
        prop_assert_eq!(r32::directional(&d, &m, normal, view), Vec3::ZERO);
        prop_assert_eq!(r32::diffuse(n, l, m.diffuse, d.color), Vec3::ZERO);
        prop_assert_eq!(r32::specular(n, l, r32::safe_normalize(view), m.specular, m.shininess, d.specular), Vec3::ZERO);
    }

    #[test]
    fn specular_is_zero_when_reflection_points_away(
        normal in direction(), light in direction(), view in direction(), m in material()
    ) {
        let (n, l) = (r32::safe_normalize(normal), r32::safe_normalize(light));
        let r = 2.0 * n.dot(l) * n - l;
        // Turn the viewer away from the reflection: R.V <= 0.
        let v = r32::safe_normalize(view);
        let v = if r.dot(v) > 0.0 { -v } else { v };
        prop_assume!(n.dot(l) > 0.0);
        prop_assert!(r.dot(v) <= 0.0);
        prop_assert_eq!(r32::specular(n, l, v, Vec3::ONE, m.shininess, Vec3::ONE), Vec3::ZERO);
        let (n, l, v) = (n.as_dvec3(), l.as_dvec3(), v.as_dvec3());
        let r = 2.0 * n.dot(l) * n - l;
        if n.dot(l) > 0.0 && r.dot(v) <= 0.0 {
            prop_assert_eq!(r64::specular(n, l, v, glam::DVec3::ONE, m.shininess.into(), glam::DVec3::ONE), glam::DVec3::ZERO);
        }
    }

    #[test]
    fn rigid_rotation_leaves_the_colour_unchanged(
        lights in lights(), f in fragment(), axis in direction(), angle in -std::f32::consts::PI..std::f32::consts::PI
    ) {
        let q = Quat::from_axis_angle(axis.normalize(), angle);
        let (rl, rf) = rotate(q, &lights, &f);
        let before = r64::shade_unclamped(&lights, &f);
        let after = r32::shade_unclamped(&rl, &rf).as_dvec3();
        for ch in 0..3 {
            // Rotating moves every input by a few f32 ULP; the bound is the f32 one, doubled.
            let bound = 2.0 * f32_bound(before[ch], f.material.shininess);
            prop_assert!((after[ch] - before[ch]).abs() <= bound,
                "channel {ch}: {} vs {} (bound {bound:e})", after[ch], before[ch]);
        }
    }

    #[test]
    fn pre_clamp_colour_is_linear_in_light_colour(lights in lights(), f in fragment(), k in 0.0f32..4.0) {
        // Doubling every light is exact in binary floating point.
        let c = r32::shade_unclamped(&lights, &f);
        prop_assert_eq!(r32::shade_unclamped(&scale_light_colors(&lights, 2.0), &f), 2.0 * c);
        // Any other factor: within the rounding of k * colour to f32.
        let scaled = r64::shade_unclamped(&scale_light_colors(&lights, k), &f);
        let want = k as f64 * r64::shade_unclamped(&lights, &f);
        prop_assert!((scaled - want).abs().max_element() <= 1e-6 * (1.0 + want.abs().max_element()),
            "{scaled} vs {want}");
    }

    #[test]
    fn spot_with_a_180_degree_cone_is_a_point_light(p in point(), aim in direction(), f in fragment(), camera in vec3_in(-10.0, 10.0)) {
        let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(180.0, 180.0);
        let spot = SpotLight {
            position: p.position,
            direction: aim,
            color: p.color,
            specular: p.specular,
            attenuation: p.attenuation,
            cos_inner,
            cos_outer,
        };
        let view = camera - f.position;
        prop_assert_eq!(
            r32::spot(&spot, &f.material, f.position, f.normal, view),
            r32::point(&p, &f.material, f.position, f.normal, view)
        );
    }

    #[test]
    fn f32_reference_is_within_its_bound_of_the_oracle(lights in lights(), f in fragment()) {
        let got = r32::shade_unclamped(&lights, &f).as_dvec3();
        let want = r64::shade_unclamped(&lights, &f);
        for ch in 0..3 {
            let bound = f32_bound(want[ch], f.material.shininess);
            prop_assert!((got[ch] - want[ch]).abs() <= bound,
                "channel {ch}: f32 {} vs f64 {} (bound {bound:e})", got[ch], want[ch]);
        }
    }
}

/// Any finite value across the whole validated domain, with zeros and tiny and huge
/// magnitudes over-represented.
fn wild(limit: f32) -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        (-30i32..=18, -1.0f32..1.0)
            .prop_map(move |(e, m)| (m * 10f32.powi(e)).clamp(-limit, limit)),
    ]
}

fn wild_vec(limit: f32) -> impl Strategy<Value = Vec3> {
    [wild(limit), wild(limit), wild(limit)].prop_map(Vec3::from_array)
}

fn wild_color() -> impl Strategy<Value = Vec3> {
    wild_vec(1e6).prop_map(Vec3::abs)
}

fn wild_scene() -> impl Strategy<Value = Scene> {
    use phongkit::scene::limits::MAX_COORDINATE as C;
    let point = || {
        (wild_vec(C), wild_color(), wild_color(), wild_color()).prop_map(
            |(position, color, specular, a)| PointLight {
                position,
                color,
                specular,
                attenuation: if a == Vec3::ZERO { Vec3::X } else { a },
            },
        )
    };
    let spot =
        (point(), wild_vec(C), 0.0f64..=180.0, 0.0f64..=180.0).prop_map(|(p, direction, a, b)| {
            let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(a.min(b), a.max(b));
            SpotLight {
                position: p.position,
                direction,
                color: p.color,
                specular: p.specular,
                attenuation: p.attenuation,
                cos_inner,
                cos_outer,
            }
        });
    let directional =
        (wild_vec(C), wild_color(), wild_color()).prop_map(|(direction, color, specular)| {
            DirectionalLight {
                direction,
                color,
                specular,
            }
        });
    let material = (wild_color(), wild_color(), wild_color(), wild(1e6)).prop_map(
        |(ambient, diffuse, specular, s)| Material {
            ambient,
            diffuse,
            specular,
            shininess: if s == 0.0 { 1.0 } else { s.abs() },
        },
    );
    let fragment =
        (wild_vec(C), wild_vec(C), material).prop_map(|(position, normal, material)| Fragment {
            position,
            normal,
            material,
        });
    (
        wild_color(),
        wild_vec(C),
        prop::collection::vec(directional, 0..3),
        prop::collection::vec(point(), 0..3),
        prop::collection::vec(spot, 0..3),
        prop::collection::vec(fragment, 1..4),
    )
        .prop_map(
            |(ambient_light, camera, directional, point, spot, fragments)| Scene {
                lights: Lights {
                    ambient_light,
                    camera,
                    directional,
                    point,
                    spot,
                },
                fragments,
                ..Default::default()
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn nothing_is_nan_for_any_valid_input(scene in wild_scene()) {
        prop_assert!(scene.validate().is_ok(), "{:?}", scene.validate());
        for f in &scene.fragments {
            let c = r32::shade(&scene.lights, f);
            prop_assert!(!c.is_nan() && c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::ONE).all(), "f32 {c} for {f:?}");
            prop_assert!(!r32::shade_unclamped(&scene.lights, f).is_nan());
            let c = r64::shade(&scene.lights, f);
            prop_assert!(!c.is_nan() && c.min_element() >= 0.0 && c.max_element() <= 1.0, "f64 {c} for {f:?}");
        }
    }
}
