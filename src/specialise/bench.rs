//! `phongkit bench specialisation`: specialised against generic scene shaders on the GPU
//! (timestamp queries) and the CPU plan against the generic reference, side by side.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use glam::{Vec3, vec3};

use super::{SceneFeatures, ScenePlan};
use crate::gpu::{GpuError, SceneKernel};
use crate::reference;
use crate::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

/// One benchmark scene.
pub struct BenchScene {
    /// Its name in the table.
    pub name: &'static str,
    /// Its lights.
    pub lights: Lights,
    /// The material of every fragment.
    pub material: Material,
}

fn shiny() -> Material {
    Material {
        specular: Vec3::splat(0.5),
        shininess: 32.0,
        ..Material::diffuse(vec3(0.7, 0.5, 0.3))
    }
}

fn point(i: usize) -> PointLight {
    let a = i as f32 * 2.399_963; // golden angle: lights spread around the scene
    PointLight {
        position: vec3(4.0 * a.cos(), 2.0 + (i % 3) as f32, 4.0 * a.sin()),
        color: Vec3::splat(0.6),
        specular: Vec3::splat(0.6),
        attenuation: vec3(1.0, 0.09, 0.032),
    }
}

/// Lights with strong attenuation (range about 28 with 64 of them) spread over a 256 x 256
/// area, so range culling has lights to skip.
fn short_range_point(i: usize) -> PointLight {
    let p = point(i);
    let spread = 16.0 + 8.0 * (i % 8) as f32;
    PointLight {
        position: vec3(p.position.x * spread, p.position.y, p.position.z * spread),
        attenuation: vec3(1.0, 0.0, 40.0),
        ..p
    }
}

fn directional(i: usize) -> DirectionalLight {
    DirectionalLight {
        direction: vec3(0.3 * i as f32 - 0.3, -1.0, -0.5),
        color: Vec3::splat(0.4),
        specular: Vec3::splat(0.4),
    }
}

fn spot(i: usize) -> SpotLight {
    let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(12.5, 17.5);
    SpotLight {
        position: vec3(i as f32 * 2.0 - 1.0, 4.0, 1.0),
        direction: vec3(0.0, -1.0, -0.2),
        color: Vec3::splat(0.8),
        specular: Vec3::splat(0.8),
        attenuation: vec3(1.0, 0.09, 0.032),
        cos_inner,
        cos_outer,
    }
}

/// The benchmark scenes: 1 directional; 1 directional without specular; 4 point; 8 mixed;
/// 64 point; 64 strongly attenuated point lights spread wide (for range culling).
pub fn scenes() -> Vec<BenchScene> {
    let lights =
        |directional: Vec<DirectionalLight>, point: Vec<PointLight>, spot: Vec<SpotLight>| Lights {
            ambient_light: Vec3::splat(0.05),
            camera: vec3(0.0, 3.0, 6.0),
            directional,
            point,
            spot,
        };
    vec![
        BenchScene {
            name: "1 directional",
            lights: lights(vec![directional(0)], vec![], vec![]),
            material: shiny(),
        },
        BenchScene {
            name: "1 directional, no specular",
            lights: lights(vec![directional(0)], vec![], vec![]),
            material: Material::diffuse(vec3(0.7, 0.5, 0.3)),
        },
        BenchScene {
            name: "4 point",
            lights: lights(vec![], (0..4).map(point).collect(), vec![]),
            material: shiny(),
        },
        BenchScene {
            name: "8 mixed",
            lights: lights(
                (0..3).map(directional).collect(),
                (0..3).map(point).collect(),
                (0..2).map(spot).collect(),
            ),
            material: shiny(),
        },
        BenchScene {
            name: "64 point",
            lights: lights(vec![], (0..64).map(point).collect(), vec![]),
            material: shiny(),
        },
        BenchScene {
            name: "64 short-range point",
            lights: lights(vec![], (0..64).map(short_range_point).collect(), vec![]),
            material: shiny(),
        },
    ]
}

/// `n` fragments on a bumpy `size` x `size` patch of ground, with the scene's material.
pub fn fragments(n: usize, size: f32, material: Material) -> Vec<Fragment> {
    let side = (n as f64).sqrt().ceil() as usize;
    (0..n)
        .map(|i| {
            let (x, z) = (
                (i % side) as f32 / side as f32,
                (i / side) as f32 / side as f32,
            );
            let (x, z) = (size * (x - 0.5), size * (z - 0.5));
            Fragment {
                position: vec3(x, 0.2 * (x * 1.3).sin() * (z * 0.7).cos(), z),
                normal: vec3(
                    -0.26 * (x * 1.3).cos() * (z * 0.7).cos(),
                    1.0,
                    0.14 * (x * 1.3).sin() * (z * 0.7).sin(),
                ),
                material,
            }
        })
        .collect()
}

/// The median of `v` (the upper one of an even count; zero when empty).
pub fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

/// One row of the table.
pub struct Row {
    /// Scene name.
    pub name: &'static str,
    /// Median GPU time of the specialised and the generic shader.
    pub gpu: (Duration, Duration),
    /// Median CPU time of the plan and the generic reference.
    pub cpu: (Duration, Duration),
    /// Largest |specialised - generic| over the GPU colours.
    pub max_difference: f32,
    /// Median GPU time of the specialised shader with range culling.
    pub gpu_ranged: Duration,
    /// Largest |range-culled - specialised| over the GPU colours: the culling's error.
    pub range_error: f32,
}

/// The patch of ground a scene's fragments cover.
pub fn patch_size(scene: &BenchScene) -> f32 {
    if scene.name.contains("short-range") {
        256.0
    } else {
        8.0
    }
}

fn max_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| (0..3).map(move |i| (a[i] - b[i]).abs()))
        .fold(0.0, f32::max)
}

/// Runs every scene: `fragments` fragments on the GPU and `cpu_fragments` on the CPU,
/// `repetitions` alternating runs of each side, medians.
pub fn run(
    fragments_n: usize,
    cpu_fragments: usize,
    repetitions: usize,
) -> Result<Vec<Row>, GpuError> {
    // The CPU side first: lavapipe's worker threads keep the other core busy for a while
    // after GPU work, which would slow whichever CPU measurement followed it.
    let mut cpu = Vec::new();
    for scene in scenes() {
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let plan =
            ScenePlan::new(&scene.lights, features, &scene.material).map_err(GpuError::Limit)?;
        let frags = fragments(cpu_fragments, patch_size(&scene), scene.material);
        let (mut cs, mut cg) = (Vec::new(), Vec::new());
        for _ in 0..repetitions {
            let t = Instant::now();
            std::hint::black_box(frags.iter().map(|f| plan.shade(f).x).sum::<f32>());
            cs.push(t.elapsed());
            let t = Instant::now();
            std::hint::black_box(
                frags
                    .iter()
                    .map(|f| reference::f32::shade(&scene.lights, f).x)
                    .sum::<f32>(),
            );
            cg.push(t.elapsed());
        }
        cpu.push((median(cs), median(cg)));
    }
    let generic = SceneKernel::new(&SceneFeatures::GENERIC)?;
    let mut rows = Vec::new();
    for (scene, cpu) in scenes().into_iter().zip(cpu) {
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let special = SceneKernel::new(&features)?;
        let ranged = SceneKernel::new(&SceneFeatures {
            light_range: true,
            ..features
        })?;
        let frags = fragments(fragments_n, patch_size(&scene), scene.material);
        let (mut gs, mut gg, mut gr) = (Vec::new(), Vec::new(), Vec::new());
        let (mut colors_s, mut colors_g, mut colors_r) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..repetitions {
            let (c, t) = special.run(&scene.lights, &scene.material, &frags, 1)?;
            gs.extend(t);
            colors_s = c;
            let (c, t) = generic.run(&scene.lights, &scene.material, &frags, 1)?;
            gg.extend(t);
            colors_g = c;
            let (c, t) = ranged.run(&scene.lights, &scene.material, &frags, 1)?;
            gr.extend(t);
            colors_r = c;
        }
        rows.push(Row {
            name: scene.name,
            gpu: (median(gs), median(gg)),
            cpu,
            max_difference: max_difference(&colors_s, &colors_g),
            gpu_ranged: median(gr),
            range_error: max_difference(&colors_r, &colors_s),
        });
    }
    Ok(rows)
}

/// The Markdown table of `rows`.
pub fn table(
    rows: &[Row],
    adapter: &str,
    fragments: usize,
    cpu_fragments: usize,
    repetitions: usize,
) -> String {
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let ratio = |(a, b): (Duration, Duration)| b.as_secs_f64() / a.as_secs_f64().max(1e-12);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "GPU: {adapter}, {fragments} fragments, compute pass timed with timestamp queries; CPU: one thread, {cpu_fragments} fragments; median of {repetitions} alternating runs.\n"
    );
    let _ = writeln!(
        t,
        "| scene | GPU specialised ms | GPU generic ms | GPU speed-up | CPU plan ms | CPU generic ms | CPU speed-up | max abs GPU difference | GPU range-culled ms | range culling max error (8-bit steps) |"
    );
    let _ = writeln!(t, "|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            t,
            "| {} | {:.3} | {:.3} | {:.2}x | {:.3} | {:.3} | {:.2}x | {:.1e} | {:.3} | {:.3} |",
            r.name,
            ms(r.gpu.0),
            ms(r.gpu.1),
            ratio(r.gpu),
            ms(r.cpu.0),
            ms(r.cpu.1),
            ratio(r.cpu),
            r.max_difference,
            ms(r.gpu_ranged),
            r.range_error * 255.0
        );
    }
    t
}
