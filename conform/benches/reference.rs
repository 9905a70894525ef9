//! CPU micro-benchmarks of the reference evaluators: one fragment with four attenuated
//! point lights, f32 reference against the f64 oracle, a whole random conformance case,
//! the specialisation scenes' CPU plans against the generic reference, and the interval
//! evaluator scalar against four lights at a time. Run with
//! `cargo bench --bench reference`.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Vec3, vec3};
use phongkit::reference;
use phongkit::scene::{Fragment, Lights, Material, PointLight};
use phongkit_conform::conformance::cases::random_case;

fn four_point_lights() -> (Lights, Fragment) {
    let light = |x: f32| PointLight {
        position: vec3(x, 3.0, 1.0),
        color: Vec3::splat(0.8),
        specular: Vec3::splat(0.8),
        attenuation: vec3(1.0, 0.09, 0.032),
    };
    let lights = Lights {
        ambient_light: Vec3::splat(0.1),
        camera: vec3(0.0, 2.0, 5.0),
        point: vec![light(-2.0), light(-1.0), light(1.0), light(2.0)],
        ..Lights::default()
    };
    let fragment = Fragment {
        position: Vec3::ZERO,
        normal: vec3(0.1, 1.0, 0.2),
        material: Material {
            specular: Vec3::splat(0.5),
            ..Material::diffuse(vec3(0.6, 0.4, 0.2))
        },
    };
    (lights, fragment)
}

fn bench(c: &mut Criterion) {
    let (lights, fragment) = four_point_lights();
    c.bench_function("f32 reference, 4 point lights", |b| {
        b.iter(|| {
            reference::f32::shade(
                std::hint::black_box(&lights),
                std::hint::black_box(&fragment),
            )
        })
    });
    c.bench_function("f64 oracle, 4 point lights", |b| {
        b.iter(|| {
            reference::f64::shade(
                std::hint::black_box(&lights),
                std::hint::black_box(&fragment),
            )
        })
    });
    let cases: Vec<_> = (0..1024).map(|i| random_case(1, i)).collect();
    c.bench_function("f32 reference, 1024 random conformance cases", |b| {
        b.iter(|| {
            cases
                .iter()
                .map(|c| reference::f32::shade(&c.lights, &c.fragment).x)
                .sum::<f32>()
        })
    });
    c.bench_function("generate 1024 random conformance cases", |b| {
        b.iter(|| {
            (0..1024)
                .map(|i| random_case(1, std::hint::black_box(i)).lights.count())
                .sum::<usize>()
        })
    });
}

/// The CPU plan of each specialisation benchmark scene against the generic reference.
fn plans(c: &mut Criterion) {
    use phongkit::specialise::{SceneFeatures, ScenePlan};
    use phongkit_conform::bench::scenes;
    for scene in scenes::scenes() {
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let plan = ScenePlan::new(&scene.lights, features, &scene.material).unwrap();
        let frags = scenes::fragments(4096, scenes::patch_size(&scene), scene.material);
        c.bench_function(&format!("plan, {}, 4096 fragments", scene.name), |b| {
            b.iter(|| frags.iter().map(|f| plan.shade(f).x).sum::<f32>())
        });
        c.bench_function(
            &format!("generic reference, {}, 4096 fragments", scene.name),
            |b| {
                b.iter(|| {
                    frags
                        .iter()
                        .map(|f| reference::f32::shade(&scene.lights, f).x)
                        .sum::<f32>()
                })
            },
        );
    }
}

/// Each variant's f32 mirror on the 8-mixed scene, and the batch evaluator.
fn variants(c: &mut Criterion) {
    use phongkit::specialise::shade_batch;
    use phongkit::variant::Variant;
    use phongkit_conform::bench::scenes;
    let scene = &scenes::scenes()[3];
    let frags = scenes::fragments(4096, 8.0, scene.material);
    for v in Variant::ALL {
        c.bench_function(
            &format!("variant {}, 8 mixed, 4096 fragments", v.name()),
            |b| {
                b.iter(|| {
                    frags
                        .iter()
                        .map(|f| v.shade_unclamped(&scene.lights, f).x)
                        .sum::<f32>()
                })
            },
        );
    }
    // One thread: the scalar reference against eight SIMD lanes, the same fragments.
    let mut out = vec![Vec3::ZERO; frags.len()];
    c.bench_function("scalar reference, 8 mixed, 4096 fragments", |b| {
        b.iter(|| {
            for (f, o) in frags.iter().zip(out.iter_mut()) {
                *o = phongkit::reference::f32::shade(&scene.lights, f);
            }
        })
    });
    c.bench_function("reference lanes (f32x8), 8 mixed, 4096 fragments", |b| {
        b.iter(|| phongkit::reference::lanes::shade_all(&scene.lights, &frags, &mut out))
    });
    let big = scenes::fragments(65_536, 8.0, scene.material);
    let mut out = vec![Vec3::ZERO; big.len()];
    c.bench_function("shade_batch, 8 mixed, 65536 fragments", |b| {
        b.iter(|| shade_batch(&scene.lights, &big, &mut out).unwrap())
    });
}

/// The interval evaluator, scalar case by case against four lights at a time, on the same
/// random conformance cases (the conformance run's largest CPU cost), at two sizes.
fn intervals(c: &mut Criterion) {
    use phongkit::reference::interval;
    for n in [1024, 16_384] {
        let cases: Vec<_> = (0..n).map(|i| random_case(1, i)).collect();
        let inputs: Vec<_> = cases.iter().map(|c| (&c.lights, &c.fragment)).collect();
        c.bench_function(&format!("intervals, scalar, {n} random cases"), |b| {
            b.iter(|| {
                inputs
                    .iter()
                    .map(|(l, f)| interval::shade_unclamped(l, f).x.hi)
                    .sum::<f64>()
            })
        });
        c.bench_function(&format!("intervals, lanes, {n} random cases"), |b| {
            b.iter(|| {
                interval::shade_unclamped_all(std::hint::black_box(&inputs))
                    .iter()
                    .map(|b| b.x.hi)
                    .sum::<f64>()
            })
        });
    }
}

criterion_group!(benches, bench, plans, variants, intervals);
criterion_main!(benches);
