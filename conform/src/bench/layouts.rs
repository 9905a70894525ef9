//! `phongkit bench layouts`: candidate baselines for `bench specialisation`, each a plain
//! hand-written kernel doing the bench's work, timed side by side with the specialised
//! scene shader and `baseline.wgsl` (which reads the scene shaders' bindings):
//!
//! | kernel | lights | workgroup |
//! |---|---|---|
//! | `baseline.wgsl` | the compute scene shader's bindings (arrays of structs at the generic sizes in one uniform block) | 64 |
//! | packed uniform | one uniform block of vec4s, exactly the scene's lights, constant bounds | 64 |
//! | packed storage | the same vec4s in a read-only storage buffer | 64 |
//! | packed uniform, 256 | as packed uniform | 256 |
//!
//! and the fastest of them with the library's safeties added one at a time (the safe
//! normalisation of N, V and L in every light, the attenuation floor, the spot cone's
//! hard-edge `select`) and together: what each costs against the specialised shader.
//!
//! The packed kernels normalise the normal too: the bench's normals are not unit length
//! (`bench::scenes::fragments`: up to 4.3% longer), so skipping it would be other work.

use std::fmt::Write as _;
use std::time::Duration;

use glam::Vec3;

use super::scenes::{BenchScene, fragments, named, patch_size};
use super::stats::{markdown_table, median, ratio_spread};
use crate::gpu::scene::SceneKernel;
use crate::gpu::{Gpu, GpuError};
use phongkit::scene::{Fragment, Lights, Material};
use phongkit::specialise::SceneFeatures;

/// The packed kernels' shared body: `LIGHTS` (vec4s), the scene's counts, the workgroup
/// size, and whether lights come from a uniform or a storage buffer are prepended.
const PACKED: &str = r#"
struct Fragment { position: vec4f, normal: vec4f }
@group(0) @binding(1) var<storage, read> fragments: array<Fragment>;
@group(0) @binding(2) var<storage, read_write> colors: array<vec4f>;

// The library's safe normalisation (`phong_safe_normalize`) where SAFE, else normalize.
fn unit(x: vec3f) -> vec3f {
    if (SAFE) {
        let len = length(x);
        return select(vec3f(0.0), x / len, len >= 1.0842022e-19);
    }
    return normalize(x);
}

// 1 / the attenuation denominator, floored at the smallest normal f32 where FLOOR.
fn attenuate(a: vec3f, dist: f32) -> f32 {
    let d = a.x + a.y * dist + a.z * dist * dist;
    return 1.0 / select(d, max(d, 1.17549435e-38), FLOOR);
}

fn light(n: vec3f, v: vec3f, l: vec3f, color: vec3f, specular: vec3f) -> vec3f {
    let kd = lights[2].xyz;
    let ks = lights[3].xyz;
    let n_dot_l = dot(n, l);
    var c = kd * color * max(n_dot_l, 0.0);
    let r = 2.0 * n_dot_l * n - l;
    let r_dot_v = dot(r, v);
    let s = ks * specular * pow(max(r_dot_v, 0.0), lights[3].w);
    c += select(vec3f(0.0), s, n_dot_l > 0.0 && r_dot_v > 0.0);
    return c;
}

@compute @workgroup_size(WORKGROUP)
fn packed_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if (i >= arrayLength(&fragments)) {
        return;
    }
    let p = fragments[i].position.xyz;
    let normal = fragments[i].normal.xyz;
    let view = lights[1].xyz - p;
    // The library normalises N and V in every light function (SAFE); once otherwise.
    var n = unit(normal);
    var v = unit(view);
    var c = lights[0].xyz * lights[4].xyz;
    var o = 5u;
    for (var k = 0u; k < DIRECTIONAL; k++) {
        if (SAFE) { n = unit(normal); v = unit(view); }
        c += light(n, v, unit(-lights[o].xyz), lights[o + 1u].xyz, lights[o + 2u].xyz);
        o += 3u;
    }
    for (var k = 0u; k < POINT; k++) {
        if (SAFE) { n = unit(normal); v = unit(view); }
        let to_light = lights[o].xyz - p;
        let dist = length(to_light);
        let l = select(to_light / dist, unit(to_light), SAFE);
        c += light(n, v, l, lights[o + 1u].xyz, lights[o + 2u].xyz) * attenuate(lights[o + 3u].xyz, dist);
        o += 4u;
    }
    for (var k = 0u; k < SPOT; k++) {
        if (SAFE) { n = unit(normal); v = unit(view); }
        let to_light = spots[o].xyz - p;
        let dist = length(to_light);
        let l = select(to_light / dist, unit(to_light), SAFE);
        let cos_inner = spots[o + 4u].w;
        let cos_outer = spots[o].w;
        let theta = dot(-l, unit(spots[o + 1u].xyz));
        let smooth_edge = clamp((theta - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
        let cone = select(smooth_edge, select(smooth_edge, select(0.0, 1.0, theta >= cos_outer), cos_inner <= cos_outer), HARD_EDGE);
        c += cone * light(n, v, l, spots[o + 2u].xyz, spots[o + 3u].xyz) * attenuate(spots[o + 4u].xyz, dist);
        o += 5u;
    }
    colors[i] = vec4f(clamp(c, vec3f(0.0), vec3f(1.0)), 1.0);
}
"#;

/// The scene and material as vec4s, in the packed kernels' order: ambient light, camera,
/// kd, ks (w: shininess), ka; then per directional light direction, colour, specular; per
/// point light position, colour, specular, attenuation; per spot light position (w: cos
/// outer), direction, colour, specular, attenuation (w: cos inner).
fn pack(lights: &Lights, m: &Material) -> Vec<[f32; 4]> {
    let v = |x: Vec3, w: f32| [x.x, x.y, x.z, w];
    let mut out = vec![
        v(lights.ambient_light, 0.0),
        v(lights.camera, 0.0),
        v(m.diffuse, 0.0),
        v(m.specular, m.shininess),
        v(m.ambient, 0.0),
    ];
    for l in &lights.directional {
        out.extend([v(l.direction, 0.0), v(l.color, 0.0), v(l.specular, 0.0)]);
    }
    for l in &lights.point {
        out.extend([
            v(l.position, 0.0),
            v(l.color, 0.0),
            v(l.specular, 0.0),
            v(l.attenuation, 0.0),
        ]);
    }
    for l in &lights.spot {
        out.extend([
            v(l.position, l.cos_outer),
            v(l.direction, 0.0),
            v(l.color, 0.0),
            v(l.specular, 0.0),
            v(l.attenuation, l.cos_inner),
        ]);
    }
    out
}

/// Which of the library's safeties a packed kernel adds (the specialised shader has all).
#[derive(Clone, Copy)]
struct Safety {
    /// `phong_safe_normalize` for N, V and L, N and V again in every light.
    safe: bool,
    /// The attenuation denominator floored at the smallest normal f32.
    floor: bool,
    /// The spot cone's hard-edge case as a `select`.
    hard_edge: bool,
    /// The spot lights read from a storage buffer (as the specialised compute shader did
    /// before its lights moved into one uniform block), the others from the uniform.
    spot_storage: bool,
}

/// A packed kernel, built for one scene.
struct Packed {
    pipeline: wgpu::ComputePipeline,
    lights: wgpu::Buffer,
    /// The same vec4s as a storage buffer, for `Safety::spot_storage`.
    spots: Option<wgpu::Buffer>,
    workgroup: u32,
}

impl Packed {
    fn new(gpu: &Gpu, scene: &BenchScene, storage: bool, workgroup: u32, safety: Safety) -> Packed {
        let l = &scene.lights;
        let packed = pack(l, &scene.material);
        let space = if storage { "storage, read" } else { "uniform" };
        let wgsl = format!(
            "const DIRECTIONAL: u32 = {}u;\nconst POINT: u32 = {}u;\nconst SPOT: u32 = {}u;\nconst SAFE: bool = {};\nconst FLOOR: bool = {};\nconst HARD_EDGE: bool = {};\n@group(0) @binding(0) var<{space}> lights: array<vec4f, {}>;\n{}",
            l.directional.len(),
            l.point.len(),
            l.spot.len(),
            safety.safe,
            safety.floor,
            safety.hard_edge,
            packed.len(),
            PACKED.replace("WORKGROUP", &workgroup.to_string())
        );
        let wgsl = if safety.spot_storage {
            format!(
                "@group(0) @binding(3) var<storage, read> spots: array<vec4f, {}>;\n{wgsl}",
                packed.len()
            )
        } else {
            wgsl.replace("spots[", "lights[")
        };
        let device = &gpu.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("packed"),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("packed"),
            layout: None,
            module: &module,
            entry_point: Some("packed_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let usage = if storage {
            wgpu::BufferUsages::STORAGE
        } else {
            wgpu::BufferUsages::UNIFORM
        };
        let lights = gpu.buffer_with("packed lights", bytemuck::cast_slice(&packed), usage);
        let spots = safety.spot_storage.then(|| {
            gpu.buffer_with(
                "packed spots",
                bytemuck::cast_slice(&packed),
                wgpu::BufferUsages::STORAGE,
            )
        });
        Packed {
            pipeline,
            lights,
            spots,
            workgroup,
        }
    }

    /// The GPU time of one dispatch over `fragments` (timestamp queries).
    fn time(
        &self,
        gpu: &Gpu,
        fragments: &wgpu::Buffer,
        colors: &wgpu::Buffer,
        n: usize,
    ) -> Result<Duration, GpuError> {
        let device = &gpu.device;
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("packed"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[(0, &self.lights), (1, fragments), (2, colors)]
                .into_iter()
                .chain(self.spots.as_ref().map(|s| (3, s)))
                .map(|(binding, b)| wgpu::BindGroupEntry {
                    binding,
                    resource: b.as_entire_binding(),
                })
                .collect::<Vec<_>>(),
        });
        let workgroups = (n as u32).div_ceil(self.workgroup);
        crate::gpu::timed_dispatch(gpu, "packed", &self.pipeline, &bind_group, workgroups)?
            .ok_or_else(|| GpuError::Limit("bench layouts needs TIMESTAMP_QUERY".into()))
    }
}

/// The packed kernels, in table order: name, lights in a storage buffer (else a uniform),
/// workgroup size, the safeties added. The first three are the plain candidates the
/// ratios are to; then the fastest layout with the library's safeties one at a time and
/// together.
const PACKED_KERNELS: [(&str, bool, u32, Safety); 8] = {
    const PLAIN: Safety = Safety {
        safe: false,
        floor: false,
        hard_edge: false,
        spot_storage: false,
    };
    const ALL: Safety = Safety {
        safe: true,
        floor: true,
        hard_edge: true,
        spot_storage: false,
    };
    [
        ("packed uniform, workgroup 64", false, 64, PLAIN),
        ("packed storage, workgroup 64", true, 64, PLAIN),
        ("packed uniform, workgroup 256", false, 256, PLAIN),
        (
            "packed uniform 256 + safe normalisation per light",
            false,
            256,
            Safety {
                safe: true,
                ..PLAIN
            },
        ),
        (
            "packed uniform 256 + attenuation floor",
            false,
            256,
            Safety {
                floor: true,
                ..PLAIN
            },
        ),
        (
            "packed uniform 256 + hard-edge select",
            false,
            256,
            Safety {
                hard_edge: true,
                ..PLAIN
            },
        ),
        ("packed uniform 256 + all three", false, 256, ALL),
        (
            "packed uniform 256 + all three + spot lights in storage",
            false,
            256,
            Safety {
                spot_storage: true,
                ..ALL
            },
        ),
    ]
};

/// The kernels in table order: the baseline, the packed kernels, the specialised shader.
pub const KERNELS: [&str; PACKED_KERNELS.len() + 2] = {
    let mut names = ["baseline.wgsl (scene bindings)"; PACKED_KERNELS.len() + 2];
    let mut k = 0;
    while k < PACKED_KERNELS.len() {
        names[k + 1] = PACKED_KERNELS[k].0;
        k += 1;
    }
    names[PACKED_KERNELS.len() + 1] = "specialised scene shader";
    names
};

/// Per scene and size, per kernel, the dispatch times of every round (the kernels take
/// turns dispatch by dispatch).
pub struct Measured {
    /// (scene, fragments, per kernel the times).
    pub rows: Vec<(&'static str, usize, Vec<Vec<Duration>>)>,
}

/// Runs the 4-point and 8-mixed scenes at each of `sizes`, `repetitions` turns of every
/// kernel, on `gpu` (which needs timestamp queries).
pub fn run(gpu: &Gpu, sizes: &[usize], repetitions: usize) -> Result<Measured, GpuError> {
    if !gpu
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY)
    {
        return Err(GpuError::Limit(
            "bench layouts needs TIMESTAMP_QUERY".into(),
        ));
    }
    let mut rows = Vec::new();
    for name in ["4 point", "8 mixed"] {
        let scene = named(name).expect("a bench scene");
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let special = SceneKernel::new(gpu, &features)?;
        let baseline = super::specialisation::baseline(gpu, &scene)?;
        let packed: Vec<Packed> = PACKED_KERNELS
            .iter()
            .map(|&(_, storage, workgroup, safety)| {
                Packed::new(gpu, &scene, storage, workgroup, safety)
            })
            .collect();
        for &n in sizes {
            let frags: Vec<Fragment> = fragments(n, patch_size(&scene), scene.material);
            let gpu_frags: Vec<phongkit::layout::GpuFragment> =
                frags.iter().map(Into::into).collect();
            let fragment_buffer = gpu.buffer_with(
                "fragments",
                bytemuck::cast_slice(&gpu_frags),
                wgpu::BufferUsages::STORAGE,
            );
            let colors = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("colors"),
                size: (n * 16) as u64,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            // Warm-up: llvmpipe compiles each pipeline's shader at its first dispatch.
            for p in &packed {
                p.time(gpu, &fragment_buffer, &colors, n)?;
            }
            baseline.run(&scene.lights, &scene.material, &frags, 1)?;
            special.run(&scene.lights, &scene.material, &frags, 1)?;
            let mut times = vec![Vec::new(); KERNELS.len()];
            for _ in 0..repetitions {
                times[0].extend(
                    baseline
                        .run(&scene.lights, &scene.material, &frags, 1)?
                        .times,
                );
                for (k, p) in packed.iter().enumerate() {
                    times[k + 1].push(p.time(gpu, &fragment_buffer, &colors, n)?);
                }
                times[KERNELS.len() - 1].extend(
                    special
                        .run(&scene.lights, &scene.material, &frags, 1)?
                        .times,
                );
            }
            rows.push((scene.name, n, times));
        }
    }
    Ok(Measured { rows })
}

/// The table: each kernel's median time, and its ratio to the fastest packed kernel (by
/// median) turn by turn, median (min..max).
pub fn table(m: &Measured, adapter: &str) -> String {
    // The candidates the ratios are to: the plain layouts.
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}\n\nGPU: {adapter}; timestamp queries; the kernels take turns dispatch by dispatch; ratios are to the fastest packed kernel of the row group, turn by turn: median (min..max). Absolute times hold for this machine only.\n",
        super::stats::machine()
    );
    let header = [
        "scene",
        "fragments",
        "kernel",
        "median ms",
        "ratio to the fastest packed kernel",
    ]
    .map(String::from);
    let mut rows = Vec::new();
    for (scene, n, times) in &m.rows {
        let medians: Vec<Duration> = times.iter().map(|t| median(t.clone())).collect();
        let fastest = (1..4).min_by_key(|&k| medians[k]).unwrap_or(1);
        for (k, name) in KERNELS.iter().enumerate() {
            let ratios: Vec<f64> = times[k]
                .iter()
                .zip(&times[fastest])
                .map(|(a, b)| a.as_secs_f64() / b.as_secs_f64().max(1e-12))
                .collect();
            rows.push(vec![
                scene.to_string(),
                n.to_string(),
                name.to_string(),
                format!("{:.3}", medians[k].as_secs_f64() * 1e3),
                ratio_spread(&ratios),
            ]);
        }
    }
    t.push_str(&markdown_table(&header, &rows));
    t
}
