//! Conformance cases: seeded random scenes (one fragment each) and a named catalogue of
//! edge cases.
//!
//! Random case `i` of seed `s` depends on nothing but `(s, i)`, so any case can be
//! regenerated alone (`phongkit conform --seed S --case I`).
//!
//! | module | job |
//! |---|---|
//! | `rng` | the seeded generator (`Rng`, crate-internal) |
//! | `geometry` | the f64 geometry of a light at a fragment ([`Geometry`]), and the branch margin |
//! | `random` | random cases ([`random_case`]) |
//! | `catalogue` | the named edge cases and what each must give ([`catalogue`]) |

mod catalogue;
mod geometry;
mod random;
mod rng;

pub use catalogue::{CatalogueCase, Expect, catalogue};
pub use geometry::Geometry;
pub use random::{MAX_RANDOM_LIGHTS, random_case, random_case_into};
pub(crate) use rng::Rng;

use phongkit::scene::{Fragment, Lights};

/// One fragment and everything that lights it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Ambient light, camera and lights.
    pub lights: Lights,
    /// The fragment to shade.
    pub fragment: Fragment,
}

impl Case {
    /// The fragment and its lights, as [`phongkit::layout::Batch::from_cases`] takes them:
    /// `Batch::from_cases(cases.iter().map(Case::inputs))`.
    pub fn inputs(&self) -> (&Fragment, &Lights) {
        (&self.fragment, &self.lights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phongkit::reference::f64 as oracle;

    #[test]
    fn random_cases_are_reproducible_and_valid() {
        for i in 0..2000 {
            let a = random_case(7, i);
            assert_eq!(a, random_case(7, i));
            assert!(a.lights.count() <= MAX_RANDOM_LIGHTS as usize);
            let scene = phongkit::scene::Scene {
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
            let scene = phongkit::scene::Scene {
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
            let got = phongkit::reference::f32::shade(&c.case.lights, &c.case.fragment);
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
        const HAND: [&str; 2] = ["point-attenuated", "spot-smooth-edge"];
        let mut checked = Vec::new();
        for c in catalogue() {
            if let (true, Expect::Close(hand)) = (HAND.contains(&c.name), c.expect) {
                let o = oracle::shade(&c.case.lights, &c.case.fragment);
                assert!(
                    (o - hand).abs().max_element() < 1e-6,
                    "{}: oracle {o} against {hand} by hand",
                    c.name
                );
                checked.push(c.name);
            }
        }
        // A renamed case (or one no longer `Close`) must not pass having checked nothing.
        assert_eq!(checked, HAND, "the hand-computed cases of the catalogue");
    }
}
