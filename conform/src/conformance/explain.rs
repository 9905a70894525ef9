//! `phongkit conform --case`: one case, every input, every intermediate, every backend.

use std::fmt::Write as _;

use glam::Vec3;

use super::cases::{self, Case, Expect, Geometry};
use super::report::{CPU_BATCH, CaseId, REFERENCE};
use super::run::to_output;
use super::verdict::{self, Kind, Output, Rule};
use crate::backend::Backend;
use crate::gpu::Gpu;
use crate::runner::{RunError, Runner};
use phongkit::layout::Batch;
use phongkit::reference::interval;
use phongkit::reference::{f32 as r32, f64 as r64};
use phongkit::scene::LightRef;

/// Finds a case by `--case` text: a catalogue name or a random case index.
pub fn find(seed: u64, text: &str) -> Option<(CaseId, Case, Expect)> {
    if let Ok(i) = text.parse::<u64>() {
        return Some((
            CaseId::Random(i),
            cases::random_case(seed, i),
            Expect::Oracle,
        ));
    }
    cases::catalogue()
        .into_iter()
        .find(|c| c.name == text)
        .map(|c| (CaseId::Catalogue(c.name), c.case, c.expect))
}

fn light_contribution(light: LightRef<'_>, case: &Case) -> (Vec3, glam::DVec3) {
    let f = &case.fragment;
    let m = &f.material;
    let view = case.lights.camera - f.position;
    let view64 = case.lights.camera.as_dvec3() - f.position.as_dvec3();
    let (p, n) = (f.position, f.normal);
    let (p64, n64) = (p.as_dvec3(), n.as_dvec3());
    match light {
        LightRef::Directional(l) => (
            r32::directional(l, m, n, view),
            r64::directional(l, m, n64, view64),
        ),
        LightRef::Point(l) => (
            r32::point(l, m, p, n, view),
            r64::point(l, m, p64, n64, view64),
        ),
        LightRef::Spot(l) => (
            r32::spot(l, m, p, n, view),
            r64::spot(l, m, p64, n64, view64),
        ),
    }
}

/// Describes one case: its inputs, per-light intermediates, its intervals, and the result
/// and verdict of the f32 reference and of each backend (on `gpu`).
#[allow(clippy::too_many_arguments)]
pub fn explain(
    gpu: &Gpu,
    seed: u64,
    id: CaseId,
    case: &Case,
    expect: Expect,
    backends: &[Backend],
    kind: Kind,
    rule: Rule,
) -> Result<Explained, RunError> {
    let mut t = String::new();
    let mut failing = Vec::new();
    let f = &case.fragment;
    let l = &case.lights;
    let _ = writeln!(t, "case {id} (seed {seed})");
    let _ = writeln!(t, "fragment: position {} normal {}", f.position, f.normal);
    let _ = writeln!(t, "material: {:?}", f.material);
    let _ = writeln!(t, "camera {} ambient light {}", l.camera, l.ambient_light);
    let _ = writeln!(
        t,
        "ambient term: {}",
        r32::ambient(l.ambient_light, &f.material)
    );
    for (k, light) in l.iter().enumerate() {
        let g = Geometry::of(light, f, l.camera);
        let (c32, c64) = light_contribution(light, case);
        let _ = writeln!(t, "light {k}: {light:?}");
        let _ = writeln!(
            t,
            "  L {:.9} N {:.9} V {:.9} distance {:e}\n  N.L {:.9} R.V {:.9} theta {:.9}",
            g.l, g.n, g.v, g.distance, g.n_dot_l, g.r_dot_v, g.theta
        );
        if let LightRef::Point(p) = light {
            let _ = writeln!(
                t,
                "  attenuation {:e}",
                r64::attenuation(g.distance, p.attenuation.as_dvec3())
            );
        }
        if let LightRef::Spot(s) = light {
            let _ = writeln!(
                t,
                "  spot factor {:.9} attenuation {:e}",
                r64::spot_factor(s, g.l),
                r64::attenuation(g.distance, s.attenuation.as_dvec3())
            );
        }
        let _ = writeln!(t, "  contribution f32 {c32} f64 {c64}");
    }
    let tol = rule.tolerance(f.material.shininess);
    let bounds = interval::shade_unclamped(l, f).to_array();
    let twin = r64::shade_unclamped(l, f);
    let oracle = super::oracle::shade_unclamped(l, f);
    for (ch, b) in bounds.iter().enumerate() {
        let _ = writeln!(
            t,
            "interval {}: [{:.9e}, {:.9e}] (half-width {:.3e})",
            ["r", "g", "b"][ch],
            b.lo,
            b.hi,
            b.half_width()
        );
    }
    let reference = Output::of_unclamped(r32::shade_unclamped(l, f));
    let _ = writeln!(
        t,
        "expected: {expect:?}; verdict {}; tolerance {tol:?}",
        kind.name()
    );
    let _ = writeln!(
        t,
        "oracle    unclamped {oracle} clamped {} (docs/model.md in f64: conformance::oracle)",
        r64::saturate(oracle)
    );
    let _ = writeln!(
        t,
        "f64 twin  unclamped {twin} (the reference's body in f64)"
    );
    let mut outputs = vec![
        (REFERENCE.to_string(), reference),
        (CPU_BATCH.to_string(), Output::of_cpu_batch(l, f)),
    ];
    if !backends.is_empty() {
        let mut runner = Runner::new(gpu, backends)?;
        for crate::runner::BackendResults {
            backend: b,
            results,
            ..
        } in runner.run(&Batch::from_cases([case.inputs()]))?
        {
            outputs.push((b.name().to_string(), to_output(&results[0])));
        }
    }
    for (name, out) in outputs {
        let v = match kind {
            Kind::Intervals => verdict::judge_intervals(out, bounds, oracle, expect, tol),
            Kind::Tolerance => verdict::judge(out, oracle, expect, tol),
        };
        if v.failure.is_some() {
            failing.push(name.clone());
        }
        let _ = writeln!(
            t,
            "{name:<9} unclamped {} clamped {}: {} (ratio {:.3})",
            out.unclamped,
            out.clamped,
            v.failure.as_deref().unwrap_or("pass"),
            v.ratio
        );
    }
    Ok(Explained { text: t, failing })
}

/// What [`explain`] found: the description, and the rows whose verdict failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Explained {
    /// The description, one line per fact, ending with one line per row.
    pub text: String,
    /// The rows (`reference`, `cpu-batch`, backend names) that failed, in table order.
    pub failing: Vec<String>,
}
