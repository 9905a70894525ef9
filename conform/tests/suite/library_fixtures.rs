//! The library's evaluators on the harness's fixtures: the SIMD lanes and the interval
//! evaluator on the conformance cases (random and catalogue), the CPU batch evaluator and
//! the pipeline counts on the benchmark scenes. They live here, not in the library's unit
//! tests, because the fixtures are `phongkit-conform`'s.

use glam::Vec3;
use phongkit::reference::interval::{self, shade_unclamped};
use phongkit::reference::lanes::{Isa, LANES, Pow, shade_all_with};
use phongkit::scene::{Fragment, Lights};
use phongkit::specialise::{
    LightCount, PipelineCounts, SceneFeatures, SpecialiseError, shade_batch, shade_batch_on,
};
use phongkit_conform::bench::scenes as bench;
use phongkit_conform::bench::scenes::scenes;
use phongkit_conform::conformance::cases::{catalogue, random_case};

// --- the SIMD lanes (phongkit::reference::lanes)

/// Every lane's colour for `lights` and `group` with both instruction sets, which
/// must agree bit for bit.
fn both_isas(lights: &Lights, group: &[Fragment; LANES], pow: Pow) -> Vec<Vec3> {
    let mut base = vec![Vec3::NAN; LANES];
    let mut avx2 = vec![Vec3::NAN; LANES];
    shade_all_with(lights, group, &mut base, pow, Isa::Baseline);
    shade_all_with(lights, group, &mut avx2, pow, Isa::Avx2);
    for (a, b) in base.iter().zip(&avx2) {
        assert_eq!(
            a.to_array().map(f32::to_bits),
            b.to_array().map(f32::to_bits)
        );
    }
    base
}

/// Random cases share lights only within a group, so each group takes one case's
/// lights and `LANES` cases' fragments (72,000 in all); then the catalogue's degenerate
/// cases (zero vectors, grazing, edges, overflow), each in every lane.
fn groups() -> impl Iterator<Item = (Lights, [Fragment; LANES], String)> {
    let random = (0..3000u64).map(|g| {
        let lights = random_case(11, g * LANES as u64).lights;
        let group = std::array::from_fn(|i| random_case(11, g * LANES as u64 + i as u64).fragment);
        (lights, group, format!("random group {g}"))
    });
    let catalogue = catalogue()
        .into_iter()
        .map(|c| (c.case.lights, [c.case.fragment; LANES], c.name.to_string()));
    random.chain(catalogue)
}

#[test]
fn with_libm_pow_the_lanes_equal_the_scalar_reference_bit_for_bit() {
    for (lights, group, name) in groups() {
        let got = both_isas(&lights, &group, Pow::Libm);
        for (f, c) in group.iter().zip(got) {
            assert_eq!(
                c,
                phongkit::reference::f32::shade(&lights, f),
                "{name}: {f:?}"
            );
        }
    }
}

/// A specular power far below 2^-100 (R.V about 0.5, shininess 130: a subnormal) next to
/// a diffuse term it cannot change is given as 0 without computing it; next to a zero
/// diffuse term (a light whose colour is black) it is computed, down to the subnormals:
/// both as the lanes with libm's pow shade them.
#[test]
fn a_vanishing_specular_term_is_skipped_only_where_it_cannot_show() {
    use glam::vec3;
    use phongkit::scene::{DirectionalLight, Material};
    // L at 60 degrees from N, V along N: R.V = N.L = 0.5 (to rounding).
    let light = |color: Vec3| DirectionalLight {
        direction: -vec3(3f32.sqrt() / 2.0, 0.5, 0.0),
        color,
        specular: Vec3::ONE,
    };
    let fragment = Fragment {
        position: Vec3::ZERO,
        normal: Vec3::Y,
        material: Material {
            ambient: Vec3::ZERO,
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            shininess: 130.0,
        },
    };
    for (color, shows) in [(Vec3::ONE, false), (Vec3::ZERO, true)] {
        let lights = Lights {
            ambient_light: Vec3::ZERO,
            camera: vec3(0.0, 5.0, 0.0),
            directional: vec![light(color)],
            ..Lights::default()
        };
        let group = [fragment; LANES];
        let lanes = both_isas(&lights, &group, Pow::Lanes);
        let libm = both_isas(&lights, &group, Pow::Libm);
        let specular = 0.5f32.powf(130.0);
        assert!(specular > 0.0 && specular < f32::MIN_POSITIVE);
        for (a, b) in lanes.iter().zip(&libm) {
            if shows {
                // Only the specular term: subnormal, not flushed, within pow's accuracy.
                assert!(
                    a.x > 0.0 && (a.x - b.x).abs() <= 4.0 * f32::from_bits(1),
                    "{a} {b}"
                );
            } else {
                assert_eq!(
                    a.to_array().map(f32::to_bits),
                    b.to_array().map(f32::to_bits)
                );
            }
        }
    }
}

/// A light with a negative specular colour (scene files reject it, but `Lights` is a
/// plain struct, and "negative lights" darken in some renderers): the lanes add its
/// specular term as the scalar reference does, rather than skipping it as if it were 0.
#[test]
fn a_negative_specular_light_is_shaded_as_the_scalar_reference_shades_it() {
    use phongkit::scene::{Material, PointLight};
    let light = PointLight {
        position: Vec3::new(0.0, 2.0, 0.0),
        color: Vec3::ONE,
        specular: Vec3::splat(-1.0),
        attenuation: Vec3::new(1.0, 0.0, 0.0),
    };
    let lights = Lights {
        camera: Vec3::new(0.0, 5.0, 0.0),
        point: vec![light],
        ..Lights::default()
    };
    // Facing the light and the camera: R.V = 1, so pow(1, 32) = 1 in the lanes too.
    let fragment = Fragment {
        position: Vec3::ZERO,
        normal: Vec3::Y,
        material: Material {
            specular: Vec3::ONE,
            ..Material::diffuse(Vec3::splat(0.25))
        },
    };
    let expected = phongkit::reference::f32::shade_unclamped(&lights, &fragment);
    assert_eq!(expected, Vec3::splat(-0.75));
    let mut got = [Vec3::NAN];
    phongkit::reference::lanes::shade_all_unclamped(&lights, &[fragment], &mut got);
    assert_eq!(got[0], expected);
}

/// A last, partial group is padded: any count of fragments shades as the scalar
/// reference does, every output written and nothing past it.
#[test]
fn partial_groups_equal_the_scalar_reference() {
    let lights = random_case(12, 0).lights;
    let frags: Vec<Fragment> = (0..3 * LANES as u64 + 5)
        .map(|i| random_case(12, i).fragment)
        .collect();
    for n in [1, 7, LANES - 1, LANES + 1, 2 * LANES + 3, frags.len()] {
        for isa in [Isa::Baseline, Isa::Avx2] {
            let mut out = vec![Vec3::NAN; n + 1];
            shade_all_with(&lights, &frags[..n], &mut out[..n], Pow::Libm, isa);
            for (f, c) in frags.iter().zip(&out[..n]) {
                assert_eq!(
                    *c,
                    phongkit::reference::f32::shade(&lights, f),
                    "{n} {isa:?}"
                );
            }
            assert!(out[n].is_nan(), "{n} {isa:?}: wrote past the end");
        }
    }
}

/// `pow_runs` counts the (group, light) pairs in which some fragment's specular term is
/// not zero, by the scalar reference (with shininess 1, x^1 = x, so a term is zero only
/// where the reference skips pow).
#[test]
fn pow_runs_counts_the_groups_whose_specular_needs_pow() {
    use phongkit::reference::f32::{safe_normalize, specular};
    let (mut ran, mut skipped) = (0, 0);
    for scene in scenes() {
        let material = phongkit::scene::Material {
            shininess: 1.0,
            ..scene.material
        };
        let frags = bench::fragments(3 * LANES + 5, bench::patch_size(&scene), material);
        let lights = &scene.lights;
        let needs_pow = |f: &Fragment, l: Vec3, is: Vec3| {
            let n = safe_normalize(f.normal);
            let v = safe_normalize(lights.camera - f.position);
            specular(n, l, v, material.specular, 1.0, is) != Vec3::ZERO
        };
        let expected: usize = frags
            .chunks(LANES)
            .map(|group| {
                let any = |l: &dyn Fn(&Fragment) -> (Vec3, Vec3)| {
                    group.iter().any(|f| {
                        let (l, is) = l(f);
                        needs_pow(f, l, is)
                    }) as usize
                };
                let d = lights
                    .directional
                    .iter()
                    .map(|d| any(&|_: &Fragment| (safe_normalize(-d.direction), d.specular)));
                let p = lights.point.iter().map(|p| {
                    any(&|f: &Fragment| (safe_normalize(p.position - f.position), p.specular))
                });
                let s = lights.spot.iter().map(|s| {
                    any(&|f: &Fragment| (safe_normalize(s.position - f.position), s.specular))
                });
                d.chain(p).chain(s).sum::<usize>()
            })
            .sum();
        let runs = phongkit::reference::lanes::pow_runs(lights, &frags);
        assert_eq!(runs.of, 4 * lights.count(), "{}", scene.name);
        assert_eq!(runs.ran, expected, "{}", scene.name);
        skipped += runs.of - runs.ran;
        ran += runs.ran;
    }
    // Both kinds of pair occur, so the count can be wrong either way.
    assert!(ran > 0 && skipped > 0, "{ran} ran, {skipped} skipped");
}

/// Every clamped colour in `colors` (of `group`, lit by `lights`) lies in its WGSL
/// interval; `what` names the group in a failure.
fn assert_in_intervals(lights: &Lights, group: &[Fragment; LANES], colors: &[Vec3], what: &str) {
    for (f, c) in group.iter().zip(colors) {
        let bounds = interval::shade_unclamped(lights, f).to_array();
        for (ch, b) in bounds.into_iter().enumerate() {
            let b = interval::clamp(b, 0.0, 1.0);
            assert!(
                b.contains(f64::from(c[ch])),
                "{what}: {c} channel {ch} outside {b:?}, {f:?}"
            );
        }
    }
}

#[test]
fn with_lane_pow_every_colour_lies_in_its_wgsl_interval() {
    for (lights, group, name) in groups() {
        let got = both_isas(&lights, &group, Pow::Lanes);
        assert_in_intervals(&lights, &group, &got, &name);
    }
}

/// The fused lanes (`Isa::Avx2Fma`: one rounding per multiply-add, so not the others'
/// bits) are judged as any GPU is: every colour within its WGSL interval. Where the CPU
/// has no FMA they run the unfused AVX2 lanes, and the test checks those.
#[test]
fn with_fma_every_colour_lies_in_its_wgsl_interval() {
    let mut differs = 0;
    for (lights, group, name) in groups() {
        let mut fused = vec![Vec3::NAN; LANES];
        shade_all_with(&lights, &group, &mut fused, Pow::Lanes, Isa::Avx2Fma);
        let unfused = both_isas(&lights, &group, Pow::Lanes);
        differs += fused.iter().zip(&unfused).filter(|(a, b)| a != b).count();
        assert_in_intervals(&lights, &group, &fused, &format!("{name}, fused"));
    }
    let fma = Isa::Avx2Fma.runs_here();
    // Fusing rounds differently: on an FMA CPU many colours change in their last bits.
    assert_eq!(
        differs > 100,
        fma,
        "{differs} colours differ from the unfused lanes"
    );
}

// --- the interval evaluator (phongkit::reference::interval)

#[test]
fn every_evaluator_lies_inside_the_interval_of_random_cases() {
    for i in 0..3000 {
        let c = random_case(11, i);
        let bounds = shade_unclamped(&c.lights, &c.fragment).to_array();
        let f32_ref = phongkit::reference::f32::shade_unclamped(&c.lights, &c.fragment);
        let oracle = phongkit::reference::f64::shade_unclamped(&c.lights, &c.fragment);
        for ch in 0..3 {
            assert!(
                bounds[ch].contains(f32_ref[ch].into()),
                "case {i} ch {ch}: f32 {} not in {:?}",
                f32_ref[ch],
                bounds[ch]
            );
            assert!(
                bounds[ch].contains(oracle[ch]),
                "case {i} ch {ch}: oracle {} not in {:?}",
                oracle[ch],
                bounds[ch]
            );
        }
    }
}

// --- the CPU batch evaluator (phongkit::specialise::shade_batch)

/// The batch's colours: those of one thread's lanes, bit for bit, and within 1e-5
/// of the scalar reference (they differ through `pow` only).
fn check(scene: &bench::BenchScene, frags: &[Fragment], out: &[Vec3]) {
    let mut one_thread = vec![Vec3::NAN; frags.len()];
    phongkit::reference::lanes::shade_all(&scene.lights, frags, &mut one_thread);
    for ((f, o), t) in frags.iter().zip(out).zip(&one_thread) {
        assert_eq!(
            o.to_array().map(f32::to_bits),
            t.to_array().map(f32::to_bits)
        );
        let reference = phongkit::reference::f32::shade(&scene.lights, f);
        assert!(
            (*o - reference).abs().max_element() < 1e-5,
            "{}: {o} against {reference}",
            scene.name
        );
    }
}

#[test]
fn a_batch_is_its_lanes_on_every_thread() {
    for scene in bench::scenes() {
        let frags = bench::fragments(10_000, bench::patch_size(&scene), scene.material);
        let mut out = vec![Vec3::NAN; frags.len()];
        shade_batch(&scene.lights, &frags, &mut out).unwrap();
        check(&scene, &frags, &out);
    }
    // Lengths that are not multiples of the lanes or of the threads.
    let scene = &bench::scenes()[3];
    for (n, threads) in [(1, 1), (13, 2), (8195, 3)] {
        let frags = bench::fragments(n, 8.0, scene.material);
        let mut out = vec![Vec3::NAN; n];
        shade_batch_on(&scene.lights, &frags, &mut out, threads).unwrap();
        check(scene, &frags, &out);
    }
    let scene = &bench::scenes()[0];
    let frags = bench::fragments(10, 8.0, scene.material);
    let err = shade_batch(&scene.lights, &frags, &mut [Vec3::ZERO; 3]).unwrap_err();
    assert_eq!(
        err,
        SpecialiseError::OutputLength {
            colours: 3,
            fragments: 10
        }
    );
    assert_eq!(err.to_string(), "out: 3 colours for 10 fragments");
}

// --- pipeline counts (phongkit::specialise::PipelineCounts)

#[test]
fn exact_counts_have_no_constants() {
    let lights = &scenes()[3].lights;
    let features = SceneFeatures::of_lights(lights, true);
    let counts = PipelineCounts::of_lights(&features, lights).unwrap();
    assert!(counts.constants.is_empty());
    assert_eq!(counts.admits, features);
}

#[test]
fn light_types_fix_only_the_absent_types() {
    let lights = &scenes()[3].lights; // 3 directional, 3 point, 2 spot
    let types = PipelineCounts::light_types_of(&SceneFeatures::GENERIC, lights).unwrap();
    assert!(types.constants.is_empty());
    assert_eq!(types.admits, SceneFeatures::GENERIC);
}

#[test]
fn lights_beyond_the_maximum_are_refused() {
    let lights = &scenes()[4].lights; // 64 point lights
    let features = SceneFeatures {
        point: LightCount::UpTo(8),
        ..SceneFeatures::GENERIC
    };
    let e = PipelineCounts::of_lights(&features, lights).unwrap_err();
    assert_eq!(e.to_string(), "64 point lights, the shader takes UpTo(8)");
}
