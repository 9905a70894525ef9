//! Verdicts: is one implementation's colour for a case legal?
//!
//! Two rules, chosen by [`Kind`]:
//! - intervals (the default): every channel, before and after the clamp, lies in the
//!   interval of results that WGSL's accuracy rules allow for the case
//!   ([`phongkit::reference::interval`]);
//! - tolerance: per channel, before and after the clamp, `|got - oracle| <= atol + rtol *
//!   |oracle|`, and clamped outputs whose value the model fixes are exact (a channel whose
//!   oracle overflows must be exactly 1.0, one the oracle computes as exactly 0 must be 0).
//!
//! Either way a catalogue case's own [`Expect`]ation is checked too.

use glam::{DVec3, Vec3};

use super::cases::Expect;
use phongkit::reference::interval::{self, Interval};

/// The acceptance rule: per channel `|got - oracle| <= atol + rtol_s * |oracle|`, where
/// the relative part grows with the case's exponent, because pow multiplies the relative
/// rounding error of R.V by the exponent: `rtol_s = rtol + rtol_per_shininess *
/// shininess`. The constants are measured (docs/conformance.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// Absolute part.
    pub atol: f64,
    /// Relative part, independent of the exponent.
    pub rtol: f64,
    /// Relative part per unit of shininess.
    pub rtol_per_shininess: f64,
}

impl Rule {
    /// The default rule.
    pub const DEFAULT: Rule = Rule {
        atol: 1e-5,
        rtol: 4e-4,
        rtol_per_shininess: 6e-7,
    };

    /// The tolerance of a case whose material has `shininess`.
    pub fn tolerance(&self, shininess: f32) -> Tolerance {
        Tolerance {
            atol: self.atol,
            rtol: self.rtol + self.rtol_per_shininess * f64::from(shininess),
        }
    }
}

/// The tolerance of one case: `|got - oracle| <= atol + rtol * |oracle|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Absolute part.
    pub atol: f64,
    /// Relative part, times |oracle|.
    pub rtol: f64,
}

impl Tolerance {
    /// The error allowed around `oracle`.
    pub fn allowed(&self, oracle: f64) -> f64 {
        self.atol + self.rtol * oracle.abs()
    }
}

/// Which rule judges the results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Per-case intervals from WGSL's accuracy rules.
    Intervals,
    /// The fixed [`Rule`] against the f64 oracle.
    Tolerance,
}

impl Kind {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Intervals => "intervals",
            Kind::Tolerance => "tolerance",
        }
    }
}

/// What one implementation produced for one case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Before the clamp.
    pub unclamped: Vec3,
    /// After the clamp.
    pub clamped: Vec3,
}

impl Output {
    /// A CPU evaluator's output: `unclamped`, and it clamped to [0, 1] as
    /// `reference::f32::saturate` clamps.
    pub fn of_unclamped(unclamped: Vec3) -> Output {
        Output {
            unclamped,
            clamped: phongkit::reference::f32::saturate(unclamped),
        }
    }

    /// The CPU batch evaluator's lanes (`pow` in the lanes) on one case.
    pub fn of_cpu_batch(
        lights: &phongkit::scene::Lights,
        fragment: &phongkit::scene::Fragment,
    ) -> Output {
        let mut unclamped = [Vec3::ZERO];
        phongkit::reference::lanes::shade_all_unclamped(
            lights,
            std::slice::from_ref(fragment),
            &mut unclamped,
        );
        Output::of_unclamped(unclamped[0])
    }
}

/// The verdict on one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Largest |clamped - oracle clamped| over the channels.
    pub abs_error: f64,
    /// How close to its bound the result sits, the largest over every check: error /
    /// allowed error for the tolerance rule, |got - oracle| / interval half-width for
    /// intervals.
    pub ratio: f64,
    /// Whether some channel's interval was unbounded (any result legal there).
    pub unbounded: bool,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

impl Verdict {
    /// Whether the output was accepted.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// Whether `err` is within `allowed`; a NaN error never is.
fn within(err: f64, allowed: f64) -> bool {
    matches!(
        err.partial_cmp(&allowed),
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    )
}

/// err / allowed, with NaN counted as infinitely wrong.
fn ratio_of(err: f64, allowed: f64) -> f64 {
    let r = err / allowed;
    if r.is_nan() { f64::INFINITY } else { r }
}

fn channel_name(ch: usize) -> &'static str {
    ["r", "g", "b"][ch]
}

/// Judges `got` against the oracle's unclamped colour and the case's own expectation.
pub fn judge(got: Output, oracle: DVec3, expect: Expect, tol: Tolerance) -> Verdict {
    let mut ratio: f64 = 0.0;
    let mut abs_error: f64 = 0.0;
    let mut failure = None;
    let mut fail = |msg: String| {
        if failure.is_none() {
            failure = Some(msg);
        }
    };
    for ch in 0..3 {
        let name = channel_name(ch);
        let o = oracle[ch];
        let (u, c) = (f64::from(got.unclamped[ch]), f64::from(got.clamped[ch]));
        // Before the clamp. A result beyond f32's range may legitimately be +inf.
        let overflowed = o >= f64::from(f32::MAX) && (u.is_infinite() || u >= f64::from(f32::MAX));
        let err_u = (u - o).abs();
        if !overflowed {
            ratio = ratio.max(ratio_of(err_u, tol.allowed(o)));
            if !within(err_u, tol.allowed(o)) {
                fail(format!(
                    "unclamped {name} = {u:e}, oracle {o:e}, error {err_u:e} > {:e}",
                    tol.allowed(o)
                ));
            }
        }
        // After the clamp.
        let oc = o.clamp(0.0, 1.0);
        let err_c = (c - oc).abs();
        abs_error = abs_error.max(ratio_of(err_c, 1.0));
        if o - 1.0 > tol.allowed(o) {
            if c != 1.0 {
                fail(format!(
                    "clamped {name} = {c:e}, must be exactly 1 (oracle {o:e})"
                ));
            }
        } else if o == 0.0 {
            if c != 0.0 || u != 0.0 {
                fail(format!("{name} = {u:e} / {c:e}, must be exactly 0"));
            }
        } else {
            ratio = ratio.max(ratio_of(err_c, tol.allowed(oc)));
            if !within(err_c, tol.allowed(oc)) {
                fail(format!(
                    "clamped {name} = {c:e}, oracle {oc:e}, error {err_c:e} > {:e}",
                    tol.allowed(oc)
                ));
            }
        }
    }
    check_expectation(got, expect, tol, &mut fail);
    Verdict {
        abs_error,
        ratio,
        unbounded: false,
        failure,
    }
}

/// A catalogue case's own expectation. `Close` values (the lecture's printed numbers) are
/// compared with the tolerance `tol`.
fn check_expectation(got: Output, expect: Expect, tol: Tolerance, fail: &mut impl FnMut(String)) {
    match expect {
        Expect::Oracle => {}
        Expect::Close(want) => {
            for ch in 0..3 {
                let err = (f64::from(got.clamped[ch]) - want[ch]).abs();
                if !within(err, tol.allowed(want[ch])) {
                    fail(format!(
                        "{} = {}, expected {} (catalogue)",
                        channel_name(ch),
                        got.clamped[ch],
                        want[ch]
                    ));
                }
            }
        }
        Expect::Exact(want) => {
            if got.clamped != want {
                fail(format!(
                    "colour {}, expected exactly {want} (catalogue)",
                    got.clamped
                ));
            }
        }
        Expect::Saturated(mask) => {
            for ch in (0..3).filter(|&ch| mask[ch]) {
                if got.clamped[ch] != 1.0 {
                    fail(format!(
                        "{} = {}, expected exactly 1 (catalogue)",
                        channel_name(ch),
                        got.clamped[ch]
                    ));
                }
            }
        }
    }
}

/// Judges `got` against the per-channel intervals of the unclamped colour (`bounds`); the
/// clamped colour must lie in the clamped intervals. `oracle` is only measured against
/// (tightness and error); `tol` serves the catalogue's `Close` values.
pub fn judge_intervals(
    got: Output,
    bounds: [Interval; 3],
    oracle: DVec3,
    expect: Expect,
    tol: Tolerance,
) -> Verdict {
    let mut ratio: f64 = 0.0;
    let mut abs_error: f64 = 0.0;
    let mut unbounded = false;
    let mut failure = None;
    let mut fail = |msg: String| {
        if failure.is_none() {
            failure = Some(msg);
        }
    };
    for (ch, b) in bounds.into_iter().enumerate() {
        let name = channel_name(ch);
        let (u, c) = (f64::from(got.unclamped[ch]), f64::from(got.clamped[ch]));
        let bc = interval::clamp(b, 0.0, 1.0);
        abs_error = abs_error.max(ratio_of((c - oracle[ch].clamp(0.0, 1.0)).abs(), 1.0));
        if !b.is_bounded() {
            unbounded = true;
        } else {
            ratio = ratio.max(ratio_of((u - oracle[ch]).abs(), b.half_width()));
        }
        if !b.contains(u) {
            fail(format!(
                "unclamped {name} = {u:e} outside [{:e}, {:e}]",
                b.lo, b.hi
            ));
        }
        if !bc.contains(c) {
            fail(format!(
                "clamped {name} = {c:e} outside [{:e}, {:e}]",
                bc.lo, bc.hi
            ));
        }
    }
    check_expectation(got, expect, tol, &mut fail);
    Verdict {
        abs_error,
        ratio,
        unbounded,
        failure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn out(u: [f32; 3]) -> Output {
        let u = Vec3::from_array(u);
        Output {
            unclamped: u,
            clamped: u.clamp(Vec3::ZERO, Vec3::ONE),
        }
    }

    const TOL: Tolerance = Tolerance {
        atol: 1e-5,
        rtol: 1e-4,
    };

    #[test]
    fn accepts_rounding_and_rejects_a_few_ulp_beyond_the_tolerance() {
        let o = DVec3::new(0.25, 0.5, 0.75);
        assert!(judge(out([0.25, 0.5, 0.75]), o, Expect::Oracle, TOL).passed());
        let just_in = (0.5 + 0.9 * TOL.allowed(0.5)) as f32;
        assert!(judge(out([0.25, just_in, 0.75]), o, Expect::Oracle, TOL).passed());
        let out_by = (0.5 + 1.01 * TOL.allowed(0.5)) as f32;
        let v = judge(out([0.25, out_by, 0.75]), o, Expect::Oracle, TOL);
        assert!(!v.passed() && v.ratio > 1.0, "{v:?}");
        assert!(v.failure.unwrap().contains("g"));
    }

    #[test]
    fn overflow_must_clamp_to_exactly_one() {
        let o = DVec3::new(3.0, 0.5, 0.5);
        assert!(judge(out([3.0, 0.5, 0.5]), o, Expect::Oracle, TOL).passed());
        let mut g = out([3.0, 0.5, 0.5]);
        g.clamped.x = 0.99999994;
        assert!(!judge(g, o, Expect::Oracle, TOL).passed());
    }

    #[test]
    fn exact_zero_must_be_exactly_zero() {
        let o = DVec3::new(0.0, 0.5, 0.5);
        assert!(judge(out([0.0, 0.5, 0.5]), o, Expect::Oracle, TOL).passed());
        assert!(!judge(out([1e-30, 0.5, 0.5]), o, Expect::Oracle, TOL).passed());
    }

    #[test]
    fn nan_and_infinity_fail() {
        let o = DVec3::new(0.5, 0.5, 0.5);
        assert!(!judge(out([f32::NAN, 0.5, 0.5]), o, Expect::Oracle, TOL).passed());
        assert!(!judge(out([f32::INFINITY, 0.5, 0.5]), o, Expect::Oracle, TOL).passed());
        let huge = DVec3::new(1e40, 0.5, 0.5);
        assert!(judge(out([f32::INFINITY, 0.5, 0.5]), huge, Expect::Oracle, TOL).passed());
    }

    #[test]
    fn catalogue_expectations_are_checked() {
        let o = DVec3::splat(0.5);
        let g = out([0.5, 0.5, 0.5]);
        assert!(judge(g, o, Expect::Exact(Vec3::splat(0.5)), TOL).passed());
        assert!(!judge(g, o, Expect::Exact(Vec3::new(0.5, 0.5, 0.50000006)), TOL).passed());
        assert!(!judge(g, o, Expect::Close(DVec3::splat(0.6)), TOL).passed());
        assert!(!judge(g, o, Expect::Saturated([true, false, false]), TOL).passed());
    }
}

#[cfg(test)]
mod interval_tests {
    use super::*;

    const TOL: Tolerance = Tolerance {
        atol: 1e-5,
        rtol: 1e-4,
    };

    fn out(u: [f32; 3]) -> Output {
        let u = Vec3::from_array(u);
        Output {
            unclamped: u,
            clamped: u.clamp(Vec3::ZERO, Vec3::ONE),
        }
    }

    #[test]
    fn a_few_ulp_beyond_the_interval_fails() {
        let b = Interval {
            lo: 0.25,
            hi: f64::from(0.5f32.next_up().next_up()),
        };
        let bounds = [b, b, b];
        let o = DVec3::splat(0.5);
        let v = judge_intervals(
            out([0.5, 0.5f32.next_up(), 0.25]),
            bounds,
            o,
            Expect::Oracle,
            TOL,
        );
        assert!(v.passed() && !v.unbounded, "{v:?}");
        let beyond = 0.5f32.next_up().next_up().next_up();
        let v = judge_intervals(out([0.5, beyond, 0.5]), bounds, o, Expect::Oracle, TOL);
        assert!(
            !v.passed() && v.failure.as_deref().unwrap().contains("unclamped g"),
            "{v:?}"
        );
    }

    #[test]
    fn clamped_overflow_must_be_one() {
        let b = Interval { lo: 2.0, hi: 3.0 };
        let mut g = out([2.5, 2.5, 2.5]);
        assert!(judge_intervals(g, [b; 3], DVec3::splat(2.5), Expect::Oracle, TOL).passed());
        g.clamped.y = 0.99999994;
        assert!(!judge_intervals(g, [b; 3], DVec3::splat(2.5), Expect::Oracle, TOL).passed());
    }

    #[test]
    fn unbounded_accepts_anything_but_says_so() {
        let v = judge_intervals(
            out([123.0, 0.0, 0.0]),
            [Interval::ANY; 3],
            DVec3::ZERO,
            Expect::Oracle,
            TOL,
        );
        assert!(v.passed() && v.unbounded);
        let v = judge_intervals(
            out([f32::NAN, 0.0, 0.0]),
            [Interval::ANY; 3],
            DVec3::ZERO,
            Expect::Oracle,
            TOL,
        );
        assert!(!v.passed(), "NaN is in no interval");
    }

    /// Soundness of the verdict as a whole: on real cases, with the evaluator's full
    /// intervals, the f32 reference passes, and the same output moved one f32 ULP outside
    /// a bounded interval (above or below) fails.
    #[test]
    fn one_ulp_outside_the_full_interval_of_real_cases_fails() {
        use crate::conformance::cases::random_case;
        use phongkit::reference;
        let mut moved = 0;
        for i in 0..3_000 {
            let c = random_case(11, i);
            let bounds = interval::shade_unclamped(&c.lights, &c.fragment).to_array();
            let oracle = reference::f64::shade_unclamped(&c.lights, &c.fragment);
            let unclamped = reference::f32::shade_unclamped(&c.lights, &c.fragment);
            let got = |u: Vec3| Output {
                unclamped: u,
                clamped: u.clamp(Vec3::ZERO, Vec3::ONE),
            };
            let v = judge_intervals(got(unclamped), bounds, oracle, Expect::Oracle, TOL);
            assert!(v.passed(), "case {i}: the reference fails: {v:?}");
            for (ch, b) in bounds.iter().enumerate() {
                if !b.is_bounded() {
                    continue;
                }
                for outside in [(b.hi as f32).next_up(), (b.lo as f32).next_down()] {
                    let mut u = unclamped;
                    u[ch] = outside;
                    let v = judge_intervals(got(u), bounds, oracle, Expect::Oracle, TOL);
                    assert!(
                        !v.passed(),
                        "case {i}, channel {ch}: {outside:e} passed {b:?}"
                    );
                    moved += 1;
                }
            }
        }
        assert!(moved > 10_000, "only {moved} outputs moved outside");
    }
}
