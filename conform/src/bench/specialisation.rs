//! `phongkit bench specialisation`: every scene's specialised scene shader against the
//! generic one and against a hand-written baseline kernel (`baseline.wgsl`, a measuring
//! stick), on the GPU (timestamp queries) at several fragment counts, so that a fixed
//! per-dispatch cost (a driver compile, say) shows up by itself; and the CPU plan against
//! the generic reference.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use glam::Vec3;

use super::scenes::{BenchScene, fragments, patch_size};
use super::stats::{markdown_table, median, per_fragment_light_ns};
use crate::gpu::{Gpu, GpuError, SceneKernel};
use phongkit::reference;
use phongkit::specialise::{PipelineCounts, SceneFeatures, ScenePlan};

/// The hand-written baseline kernel's WGSL, without its constants.
const BASELINE_WGSL: &str = include_str!("baseline.wgsl");

/// The default fragment counts: the fixed cost (1,024), 65,536, and 1M and 4M (the
/// largest dispatch) for the slope.
pub const DEFAULT_SIZES: [usize; 4] = [1024, 65_536, 1 << 20, 4_194_240];

/// The baseline kernel for `scene`: its light counts and specular switch as constants.
pub(crate) fn baseline(gpu: &Gpu, scene: &BenchScene) -> Result<SceneKernel, GpuError> {
    let l = &scene.lights;
    let wgsl = format!(
        "const DIRECTIONAL_COUNT: u32 = {}u;\nconst POINT_COUNT: u32 = {}u;\nconst SPOT_COUNT: u32 = {}u;\nconst SPECULAR: bool = {};\n{BASELINE_WGSL}",
        l.directional.len(),
        l.point.len(),
        l.spot.len(),
        scene.material.specular != Vec3::ZERO
    );
    SceneKernel::from_wgsl(gpu, &SceneFeatures::GENERIC, wgsl, "baseline_main")
}

/// The kernels of one row group, in table order.
pub const KERNELS: [&str; 6] = [
    "baseline",
    "specialised",
    "generic",
    "generic, counts fixed",
    "generic, light types fixed",
    "range-culled",
];

/// One kernel on one scene.
pub struct KernelRow {
    /// Which kernel ([`KERNELS`]).
    pub kernel: &'static str,
    /// Median GPU time of one dispatch at each size.
    pub times: Vec<Duration>,
    /// At each size, the median of each round (the kernels took turns in every round).
    pub rounds: Vec<Vec<Duration>>,
    /// Largest |this - specialised| over the GPU colours at the largest size.
    pub difference: f32,
}

/// One scene's measurements.
pub struct SceneRow {
    /// Scene name.
    pub name: &'static str,
    /// Number of lights.
    pub lights: usize,
    /// The GPU kernels, in [`KERNELS`] order.
    pub kernels: Vec<KernelRow>,
    /// Median CPU time of the plan and of the generic reference.
    pub cpu: (Duration, Duration),
}

/// What `phongkit bench specialisation` measured.
pub struct Measured {
    /// Fragment counts, ascending.
    pub sizes: Vec<usize>,
    /// Fragments shaded on the CPU per run.
    pub cpu_fragments: usize,
    /// Alternating rounds.
    pub rounds: usize,
    /// Dispatches per kernel in each round.
    pub repetitions: usize,
    /// One row group per scene.
    pub scenes: Vec<SceneRow>,
}

fn max_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| (0..3).map(move |i| (a[i] - b[i]).abs()))
        .fold(0.0, f32::max)
}

fn cpu_times(
    scene: &BenchScene,
    n: usize,
    repetitions: usize,
) -> Result<(Duration, Duration), GpuError> {
    let features = SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
    let plan = ScenePlan::new(&scene.lights, features, &scene.material)?;
    let frags = fragments(n, patch_size(scene), scene.material);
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
    Ok((median(cs), median(cg)))
}

/// Runs `scenes` (every one of [`super::scenes::scenes`], or some): at each of `sizes`
/// (ascending) fragments, `rounds` rounds in which the kernels take turns, one dispatch
/// each, `repetitions` times over; a kernel's time at a size is the median of its round
/// medians, on `gpu`. The CPU side shades `cpu_fragments` fragments.
pub fn run(
    gpu: &Gpu,
    scenes: &[BenchScene],
    sizes: &[usize],
    cpu_fragments: usize,
    rounds: usize,
    repetitions: usize,
) -> Result<Measured, GpuError> {
    // The CPU side first: lavapipe's worker threads keep the other core busy for a while
    // after GPU work, which would slow whichever CPU measurement followed it.
    let cpu = scenes
        .iter()
        .map(|s| cpu_times(s, cpu_fragments, rounds * repetitions))
        .collect::<Result<Vec<_>, _>>()?;
    let generic = SceneKernel::new(gpu, &SceneFeatures::GENERIC)?;
    let mut rows = Vec::new();
    for (scene, cpu) in scenes.iter().zip(cpu) {
        let features =
            SceneFeatures::of_lights(&scene.lights, scene.material.specular != Vec3::ZERO);
        let special = SceneKernel::new(gpu, &features)?;
        let ranged = SceneKernel::new(
            gpu,
            &SceneFeatures {
                light_range: true,
                ..features
            },
        )?;
        let base = baseline(gpu, scene)?;
        // The generic shader's text with the scene's light counts as pipeline constants.
        let counts = PipelineCounts::of_lights(&SceneFeatures::GENERIC, &scene.lights)?;
        let fixed = SceneKernel::with_counts(gpu, &SceneFeatures::GENERIC, &counts)?;
        // ... and with only its absent light types fixed (at 0), the counts at run time.
        let types = PipelineCounts::light_types_of(&SceneFeatures::GENERIC, &scene.lights)?;
        let typed = SceneKernel::with_counts(gpu, &SceneFeatures::GENERIC, &types)?;
        let kernels = [&base, &special, &generic, &fixed, &typed, &ranged];
        // llvmpipe compiles a pipeline's shader at its first dispatch: a one-time cost,
        // paid here, untimed.
        let warm_up = fragments(1024, patch_size(scene), scene.material);
        for kernel in kernels {
            kernel.run(&scene.lights, &scene.material, &warm_up, 1)?;
        }
        let mut times = vec![Vec::new(); kernels.len()];
        let mut per_round = vec![Vec::new(); kernels.len()];
        let mut colors = vec![Vec::new(); kernels.len()];
        for &n in sizes {
            let frags = fragments(n, patch_size(scene), scene.material);
            let mut round_medians = vec![Vec::new(); kernels.len()];
            for _ in 0..rounds {
                // One dispatch of each kernel in turn, so that a spell of load from
                // elsewhere on the machine falls on every kernel alike.
                let mut round = vec![Vec::new(); kernels.len()];
                for _ in 0..repetitions {
                    for (k, kernel) in kernels.iter().enumerate() {
                        let run = kernel.run(&scene.lights, &scene.material, &frags, 1)?;
                        round[k].extend(run.times);
                        colors[k] = run.colors;
                    }
                }
                for (k, times) in round.into_iter().enumerate() {
                    round_medians[k].push(median(times));
                }
            }
            for (k, m) in round_medians.into_iter().enumerate() {
                times[k].push(median(m.clone()));
                per_round[k].push(m);
            }
        }
        rows.push(SceneRow {
            name: scene.name,
            lights: scene.lights.count(),
            kernels: KERNELS
                .iter()
                .zip(times)
                .zip(per_round)
                .zip(&colors)
                .map(|(((&kernel, times), rounds), c)| KernelRow {
                    kernel,
                    times,
                    rounds,
                    difference: max_difference(c, &colors[1]),
                })
                .collect(),
            cpu,
        });
    }
    Ok(Measured {
        sizes: sizes.to_vec(),
        cpu_fragments,
        rounds,
        repetitions,
        scenes: rows,
    })
}

/// The Markdown tables of `m`: the GPU kernels, then the CPU plan.
pub fn table(m: &Measured, adapter: &str) -> String {
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}\n\nGPU: {adapter}; compute pass timed with timestamp queries; per size, {} rounds of {} dispatches of each kernel, the kernels taking turns dispatch by dispatch; the median of the round medians. The fixed cost of a dispatch is the intercept of the least-squares line of time against fragments over the sizes (weighted by 1 / time^2: relative residuals); ns per fragment-light is the slope between the two largest sizes; the ratios are to the hand-written baseline kernel (conform/src/bench/baseline.wgsl) at each size, measured round by round side by side: the median ratio and, in brackets, its spread over the rounds (min..max). Absolute times hold for this machine only.\n",
        super::stats::machine(),
        m.rounds,
        m.repetitions
    );
    let sizes: Vec<String> = m.sizes.iter().map(|n| n.to_string()).collect();
    let mut header = vec!["scene".to_string(), "kernel".to_string()];
    header.extend(sizes.iter().map(|s| format!("ms at {s}")));
    header.push("fixed cost (intercept), ms".into());
    header.push("ns per fragment-light".into());
    header.push(format!("ratio to baseline ({})", sizes.join(" / ")));
    header.push("max abs difference to specialised".into());
    let mut rows = Vec::new();
    for s in &m.scenes {
        let base = &s.kernels[0].rounds;
        for k in &s.kernels {
            let ratios: Vec<String> = k
                .rounds
                .iter()
                .zip(base)
                .map(|(rounds, base)| {
                    let r: Vec<f64> = rounds
                        .iter()
                        .zip(base)
                        .map(|(a, b)| a.as_secs_f64() / b.as_secs_f64().max(1e-12))
                        .collect();
                    super::stats::ratio_spread(&r)
                })
                .collect();
            let mut row = vec![
                format!("{} ({} lights)", s.name, s.lights),
                k.kernel.to_string(),
            ];
            row.extend(k.times.iter().map(|&d| format!("{:.3}", ms(d))));
            row.push(format!(
                "{:.3}",
                super::stats::intercept(&m.sizes, &k.times) * 1e3
            ));
            row.push(format!(
                "{:.2}",
                per_fragment_light_ns(&m.sizes, &k.times, s.lights)
            ));
            row.push(ratios.join(" / "));
            row.push(format!("{:.1e}", k.difference));
            rows.push(row);
        }
    }
    t.push_str(&markdown_table(&header, &rows));
    let _ = writeln!(
        t,
        "\nCPU: one thread, {} fragments, median of {} alternating runs.\n",
        m.cpu_fragments,
        m.rounds * m.repetitions
    );
    let header = ["scene", "CPU plan ms", "CPU generic ms", "CPU speed-up"].map(String::from);
    let rows: Vec<Vec<String>> = m
        .scenes
        .iter()
        .map(|s| {
            let (a, b) = s.cpu;
            vec![
                s.name.to_string(),
                format!("{:.3}", ms(a)),
                format!("{:.3}", ms(b)),
                format!("{:.2}x", b.as_secs_f64() / a.as_secs_f64().max(1e-12)),
            ]
        })
        .collect();
    t.push_str(&markdown_table(&header, &rows));
    t
}
