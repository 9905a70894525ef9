//! The benchmark workloads: six scenes from one directional light to 64 point lights, and
//! a bumpy patch of ground as fragments. Shared by `phongkit bench`, the criterion
//! benchmarks and the tests that check the CPU batch evaluator.

use glam::{Vec3, vec3};

use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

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

/// The benchmark scene called `name` (as in [`scenes`]' table: `"4 point"`, `"8 mixed"`,
/// ...), or `None`.
///
/// ```
/// let scene = phongkit_conform::bench::scenes::named("4 point").unwrap();
/// assert_eq!(scene.lights.point.len(), 4);
/// assert!(phongkit_conform::bench::scenes::named("5 point").is_none());
/// ```
pub fn named(name: &str) -> Option<BenchScene> {
    scenes().into_iter().find(|s| s.name == name)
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

/// The patch of ground a scene's fragments cover.
pub fn patch_size(scene: &BenchScene) -> f32 {
    if scene.name.contains("short-range") {
        256.0
    } else {
        8.0
    }
}
