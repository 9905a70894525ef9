//! `phongkit stress`: numerical stability of every variant at extreme inputs.
//!
//! Five sweeps, each in buckets: whole scenes scaled by 10^k (k from -30 to 30) with
//! scale-invariant lighting (ambient, directional and unattenuated point lights); grazing
//! light to within 1e-7 rad of 90 degrees; shininess from 1e-3 to 1e4; R within 1e-7 rad
//! of V; a point light 1e-30 away. Each case is shaded by the variant's f32 mirror on
//! the CPU and by its WGSL on lavapipe, and compared with its oracle: the variant's own
//! formulas in f64 on the unscaled case (scale and distance sweeps; the lighting does not
//! depend on the scale) or on the same inputs (the angle and shininess sweeps). The error
//! is norm-wise relative, max|got - oracle| / max|oracle| over the unclamped channels.

use std::fmt::Write as _;

use glam::{Vec3, vec3};

use crate::backend::Backend;
use crate::conformance::cases::{Case, Rng};
use crate::gpu::Gpu;
use crate::runner::{RunError, Runner};
use phongkit::layout::Batch;
use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight};
use phongkit::variant::Variant;

/// One bucket of a sweep: the cases shaded and, for each, the case its oracle shades.
pub struct Bucket {
    /// The sweep it belongs to.
    pub sweep: &'static str,
    /// What varies, e.g. `k = -30`.
    pub label: String,
    /// (input, oracle input) pairs.
    pub cases: Vec<(Case, Case)>,
}

/// The worst a variant did in one bucket.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cell {
    /// Largest norm-wise relative error of the finite results.
    pub max_relative: f64,
    /// Results with a NaN or infinite channel.
    pub non_finite: usize,
}

impl Cell {
    fn add(&mut self, got: Vec3, oracle: glam::DVec3) {
        if !got.is_finite() {
            self.non_finite += 1;
            return;
        }
        let scale = oracle.abs().max_element();
        let diff = (got.as_dvec3() - oracle).abs().max_element();
        let rel = if scale > 0.0 {
            diff / scale
        } else if diff > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        self.max_relative = self.max_relative.max(rel);
    }
}

/// A bucket's results: per variant, the CPU mirror's and the GPU's cell.
pub struct Row {
    /// Sweep name.
    pub sweep: &'static str,
    /// Bucket label.
    pub label: String,
    /// (variant, CPU, GPU) in [`Variant::ALL`] order.
    pub cells: Vec<(Variant, Cell, Cell)>,
}

fn material(rng: &mut Rng, shininess: f32) -> Material {
    Material {
        ambient: rng.vec(0.0, 1.0),
        diffuse: rng.vec(0.0, 1.0),
        specular: rng.vec(0.0, 1.0),
        shininess,
    }
}

/// A scale-invariant scene around the origin: ambient, 1 to 2 directional and 1 to 3
/// unattenuated point lights, shininess log-uniform in [1, 16].
fn invariant_case(rng: &mut Rng) -> Case {
    let mut lights = Lights {
        ambient_light: rng.vec(0.0, 0.2),
        camera: rng.vec(-4.0, 4.0),
        ..Lights::default()
    };
    for _ in 0..1 + rng.next_u64() % 2 {
        lights.directional.push(DirectionalLight {
            direction: rng.direction(),
            color: rng.vec(0.0, 1.0),
            specular: rng.vec(0.0, 1.0),
        });
    }
    for _ in 0..1 + rng.next_u64() % 3 {
        lights.point.push(PointLight {
            position: rng.vec(-3.0, 3.0),
            color: rng.vec(0.0, 1.0),
            specular: rng.vec(0.0, 1.0),
            attenuation: Vec3::X,
        });
    }
    let shininess = rng.log_range(1.0, 16.0);
    Case {
        lights,
        fragment: Fragment {
            position: rng.vec(-1.0, 1.0),
            normal: rng.direction(),
            material: material(rng, shininess),
        },
    }
}

/// `case` with every position scaled by `s` (computed in f64, rounded once).
fn scaled(case: &Case, s: f64) -> Case {
    let sc = |v: Vec3| (v.as_dvec3() * s).as_vec3();
    let mut c = case.clone();
    c.lights.camera = sc(c.lights.camera);
    c.fragment.position = sc(c.fragment.position);
    for p in &mut c.lights.point {
        p.position = sc(p.position);
    }
    c
}

/// One light at angle `angle` (radians) from `axis`, in a plane with a random azimuth.
fn tilted(rng: &mut Rng, axis: glam::DVec3, angle: f64) -> glam::DVec3 {
    let helper = if axis.x.abs() < 0.9 {
        glam::DVec3::X
    } else {
        glam::DVec3::Y
    };
    let u = axis.cross(helper).normalize();
    let w = axis.cross(u);
    let phi = rng.unit() * std::f64::consts::TAU;
    axis * angle.cos() + (u * phi.cos() + w * phi.sin()) * angle.sin()
}

/// A single directional light on a fragment at the origin with normal `n`.
fn one_light(rng: &mut Rng, l: glam::DVec3, camera: Vec3, n: Vec3, shininess: f32) -> Case {
    Case {
        lights: Lights {
            camera,
            directional: vec![DirectionalLight {
                direction: (-l).as_vec3(),
                color: rng.vec(0.2, 1.0),
                specular: rng.vec(0.2, 1.0),
            }],
            ..Lights::default()
        },
        fragment: Fragment {
            position: Vec3::ZERO,
            normal: n,
            material: material(rng, shininess),
        },
    }
}

/// Every bucket of every sweep, `n` cases per bucket.
pub fn buckets(n: usize) -> Vec<Bucket> {
    let mut out = Vec::new();
    let mut rng = Rng::for_case(77, 0);
    let base: Vec<Case> = (0..n).map(|_| invariant_case(&mut rng)).collect();
    for k in -30..=30 {
        out.push(Bucket {
            sweep: "scale 10^k",
            label: format!("k = {k}"),
            cases: base
                .iter()
                .map(|c| (scaled(c, 10f64.powi(k)), c.clone()))
                .collect(),
        });
    }
    for j in 1..=7 {
        let delta = 10f64.powi(-j);
        let cases = (0..n)
            .map(|_| {
                let n_axis = glam::DVec3::Y;
                let l = tilted(&mut rng, n_axis, std::f64::consts::FRAC_PI_2 - delta);
                let c = one_light(&mut rng, l, vec3(0.3, 2.0, 1.0), Vec3::Y, 8.0);
                (c.clone(), c)
            })
            .collect();
        out.push(Bucket {
            sweep: "grazing light",
            label: format!("90 deg - 1e-{j} rad"),
            cases,
        });
    }
    for j in -3..=4 {
        let shininess = 10f32.powi(j);
        let cases = (0..n)
            .map(|_| {
                let angle = rng.unit() * 1.2;
                let l = tilted(&mut rng, glam::DVec3::Y, angle);
                let camera = rng.vec(-3.0, 3.0) + Vec3::Y * 4.0;
                let c = one_light(&mut rng, l, camera, Vec3::Y, shininess);
                (c.clone(), c)
            })
            .collect();
        out.push(Bucket {
            sweep: "shininess",
            label: format!("1e{j}"),
            cases,
        });
    }
    for j in 1..=7 {
        let eps = 10f64.powi(-j);
        let cases = (0..n)
            .map(|_| {
                let angle = 0.3 + rng.unit();
                let l = tilted(&mut rng, glam::DVec3::Y, angle);
                let r = 2.0 * l.y * glam::DVec3::Y - l;
                let v = tilted(&mut rng, r, eps);
                let c = one_light(&mut rng, l, (v * 3.0).as_vec3(), Vec3::Y, 32.0);
                (c.clone(), c)
            })
            .collect();
        out.push(Bucket {
            sweep: "R near V",
            label: format!("1e-{j} rad"),
            cases,
        });
    }
    for j in [0, 10, 20, 30] {
        let cases = (0..n)
            .map(|_| {
                let mut c = invariant_case(&mut rng);
                c.fragment.position = Vec3::ZERO;
                c.lights.directional.clear();
                c.lights.point.truncate(1);
                let unit = c.lights.point[0].position.normalize_or(Vec3::Y);
                c.lights.point[0].position = unit;
                let mut near = c.clone();
                near.lights.point[0].position = (unit.as_dvec3() * 10f64.powi(-j)).as_vec3();
                (near, c)
            })
            .collect();
        out.push(Bucket {
            sweep: "light distance",
            label: format!("1e-{j}"),
            cases,
        });
    }
    out
}

/// Runs every bucket for every variant, on the CPU and (when `gpu` is given) on it.
pub fn run(n: usize, gpu: Option<&Gpu>) -> Result<Vec<Row>, RunError> {
    let buckets = buckets(n);
    let mut runners = Vec::new();
    if let Some(gpu) = gpu {
        for v in Variant::ALL {
            runners.push(Runner::with_library(gpu, &[Backend::Wgsl], &v.wgsl())?);
        }
    }
    let mut rows = Vec::new();
    for b in &buckets {
        let inputs: Vec<Case> = b.cases.iter().map(|(c, _)| c.clone()).collect();
        let batch = Batch::from_cases(inputs.iter().map(Case::inputs));
        let mut cells = Vec::new();
        for (i, v) in Variant::ALL.into_iter().enumerate() {
            let (mut cpu, mut gpu_cell) = (Cell::default(), Cell::default());
            let gpu_results = match runners.get_mut(i) {
                Some(r) => Some(r.run(&batch)?.remove(0).results),
                None => None,
            };
            for (k, (c, o)) in b.cases.iter().enumerate() {
                let oracle = v.shade_unclamped_f64(&o.lights, &o.fragment);
                cpu.add(v.shade_unclamped(&c.lights, &c.fragment), oracle);
                if let Some(g) = &gpu_results {
                    let u = g[k].unclamped;
                    gpu_cell.add(vec3(u[0], u[1], u[2]), oracle);
                }
            }
            cells.push((v, cpu, gpu_cell));
        }
        rows.push(Row {
            sweep: b.sweep,
            label: b.label.clone(),
            cells,
        });
    }
    Ok(rows)
}

fn cell_text(c: &Cell) -> String {
    let mut s = format!("{:.1e}", c.max_relative);
    if c.non_finite > 0 {
        let _ = write!(s, " ({} NaN/inf)", c.non_finite);
    }
    s
}

/// The Markdown table of `rows`: per bucket, each variant's largest relative error on the
/// CPU and on the GPU (`cpu / gpu`), NaN/inf counts where there are any.
pub fn table(rows: &[Row], n: usize, gpu: bool) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{n} cases per bucket; each cell: the largest norm-wise relative error against the oracle, CPU f32 mirror{}.\n",
        if gpu { " / lavapipe" } else { "" }
    );
    let _ = write!(t, "| sweep | bucket |");
    for v in Variant::ALL {
        let _ = write!(t, " {} |", v.name());
    }
    let _ = write!(t, "\n|---|---|");
    for _ in Variant::ALL {
        let _ = write!(t, "---|");
    }
    t.push('\n');
    for r in rows {
        let _ = write!(t, "| {} | {} |", r.sweep, r.label);
        for (_, cpu, g) in &r.cells {
            if gpu {
                let _ = write!(t, " {} / {} |", cell_text(cpu), cell_text(g));
            } else {
                let _ = write!(t, " {} |", cell_text(cpu));
            }
        }
        t.push('\n');
    }
    t
}

/// The range of k (scale 10^k) over which `variant` keeps the relative error under
/// `limit` with no NaN/inf on both the CPU and the GPU, as (lowest, highest) of the
/// contiguous run around k = 0.
pub fn safe_scale_range(rows: &[Row], variant: Variant, limit: f64) -> Option<(i32, i32)> {
    let ok = |k: i32| {
        rows.iter()
            .find(|r| r.sweep == "scale 10^k" && r.label == format!("k = {k}"))
            .and_then(|r| r.cells.iter().find(|c| c.0 == variant))
            .is_some_and(|(_, c, g)| {
                c.max_relative < limit
                    && g.max_relative < limit
                    && c.non_finite == 0
                    && g.non_finite == 0
            })
    };
    if !ok(0) {
        return None;
    }
    let (mut lo, mut hi) = (0, 0);
    while lo > -30 && ok(lo - 1) {
        lo -= 1;
    }
    while hi < 30 && ok(hi + 1) {
        hi += 1;
    }
    Some((lo, hi))
}
