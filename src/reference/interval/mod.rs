//! The interval evaluator: `wgsl/phong.wgsl` operation by operation, where each operation
//! maps input intervals to the interval of f32 results the WGSL specification allows.
//!
//! The rules (docs/model.md, "Accuracy"; docs/conformance.md):
//! correctly rounded `+ - *`; division 2.5 ULP; inverseSqrt 2 ULP; exp2 3 + 2|x| ULP;
//! log2 2^-21 absolute on [0.5, 2], 3 ULP elsewhere; sqrt = 1 / inverseSqrt(x);
//! length = sqrt(dot(x, x)); normalisation by `v / length(v)`; pow = exp2(y log2 x); dot in
//! any summation order; max, min, clamp, select exact. Fusing is covered because every
//! rounded interval contains the exact result; subnormal results may be flushed to 0, so
//! an interval touching the subnormal range also holds 0. Outside an operation's domain
//! (division by a magnitude outside [2^-126, 2^126], log2 or inverseSqrt of x <= 0, a
//! result beyond f32's range) the interval is [`Interval::ANY`]: every result is legal.
//!
//! Bounds are f64: every f64 operation is rounded outward by one f64 step, then each
//! result is widened to the enclosing f32 values, so an interval never excludes a legal
//! result. A branch whose condition the interval does not decide takes the hull of both
//! sides, restricting the tested value to the side taken.
//!
//! Its parts: `arith`, the interval type and WGSL's rule for each operation; `vec`,
//! vectors of intervals; `phong`, the library's functions over them; `lanes`, the same
//! rules and functions four lights at a time for many cases ([`shade_unclamped_all`],
//! the same intervals bit for bit).

mod arith;
mod lanes;
mod phong;
mod vec;

pub use arith::*;
pub use lanes::shade_unclamped_all;
pub use phong::*;
pub use vec::IVec3;

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Deterministic f32 samples: every `stride`-th f32 bit pattern in [lo, hi).
    fn every(lo: f32, hi: f32, stride: u32) -> impl Iterator<Item = f32> {
        (lo.to_bits()..hi.to_bits())
            .step_by(stride as usize)
            .map(f32::from_bits)
    }

    fn ulps_away(x: f32, n: i32) -> f32 {
        let mut y = x;
        for _ in 0..n.abs() {
            y = if n > 0 { y.next_up() } else { y.next_down() };
        }
        y
    }

    fn assert_holds_neighbours(i: Interval, x: f32, n: i32, what: &str) {
        for k in -n..=n {
            let y = ulps_away(x, k);
            assert!(
                i.contains(f64::from(y)),
                "{what}: {y:e} ({k} ULP from {x:e}) not in {i:?}"
            );
        }
    }

    #[test]
    fn correctly_rounded_ops_hold_the_f32_result_and_are_tight() {
        let xs: Vec<f32> = every(0.001, 1000.0, 9_999_991).collect();
        for &a in &xs {
            for &b in &xs {
                for (name, i, r) in [
                    (
                        "add",
                        add(Interval::exact(a.into()), Interval::exact(b.into())),
                        a + b,
                    ),
                    (
                        "sub",
                        sub(Interval::exact(a.into()), Interval::exact((-b).into())),
                        a + b,
                    ),
                    (
                        "mul",
                        mul(Interval::exact(a.into()), Interval::exact(b.into())),
                        a * b,
                    ),
                ] {
                    assert!(i.contains(r.into()), "{name} {a} {b}: {r} not in {i:?}");
                    // At most the two f32 neighbours of the exact result.
                    assert!(
                        i.hi - i.lo <= 2.0 * ulp(r.into()),
                        "{name} {a} {b}: {i:?} too wide"
                    );
                }
            }
        }
    }

    #[test]
    fn division_holds_two_and_a_half_ulp_and_no_more_than_four() {
        for a in every(0.01, 100.0, 4_999_999) {
            for b in every(0.01, 100.0, 7_000_001) {
                let i = div(Interval::exact(a.into()), Interval::exact(b.into()));
                assert_holds_neighbours(i, a / b, 2, "div");
                assert!(
                    !i.contains(ulps_away(a / b, 5).into()),
                    "div {a}/{b} too wide: {i:?}"
                );
            }
        }
        assert!(div(Interval::exact(1.0), Interval::exact(1e-39)).is_any());
        assert!(div(Interval::exact(1.0), Interval { lo: -1.0, hi: 1.0 }).is_any());
    }

    #[test]
    fn inverse_sqrt_holds_two_ulp() {
        for x in every(1e-30, 1e30, 1_000_003) {
            let want = (1.0 / f64::from(x).sqrt()) as f32;
            assert_holds_neighbours(
                inverse_sqrt(Interval::exact(x.into())),
                want,
                2,
                "inverseSqrt",
            );
        }
        assert!(inverse_sqrt(Interval::ZERO).is_any());
    }

    #[test]
    fn log2_holds_its_absolute_and_ulp_bounds() {
        // A dense sweep of [0.5, 2): every 97th f32, about 170,000 values.
        for x in every(0.5, 2.0, 97) {
            let i = log2(Interval::exact(x.into()));
            let exact = f64::from(x).log2();
            let e = 2f64.powi(-21);
            assert!(
                i.contains(exact - e) && i.contains(exact + e),
                "log2 {x}: {i:?}"
            );
            assert!(
                i.hi - i.lo <= 2.0 * e + 4.0 * ulp(exact),
                "log2 {x} too wide: {i:?}"
            );
        }
        for x in every(2.0, 1e30, 1_000_003).chain(every(1e-30, 0.5, 1_000_003)) {
            let want = f64::from(x).log2() as f32;
            assert_holds_neighbours(log2(Interval::exact(x.into())), want, 3, "log2");
        }
        assert!(log2(Interval::ZERO).is_any());
    }

    #[test]
    fn exp2_holds_three_plus_two_x_ulp() {
        for x in every(-120.0, -0.001, 99_991).chain(every(0.001, 120.0, 99_991)) {
            let want = f64::from(x).exp2() as f32;
            let n = 3 + 2 * x.abs().floor() as i32;
            assert_holds_neighbours(exp2(Interval::exact(x.into())), want, n, "exp2");
        }
        assert!(
            exp2(Interval::exact(200.0)).is_any(),
            "overflow is outside the domain"
        );
        assert!(
            exp2(Interval::exact(-140.0)).contains(0.0),
            "a subnormal result may flush"
        );
    }

    #[test]
    fn pow_holds_the_libm_result_for_phong_bases() {
        for x in every(0.01, 1.0, 1_000_003) {
            for s in [0.01f32, 0.5, 1.0, 20.0, 256.0, 1000.0] {
                let i = pow(Interval::exact(x.into()), Interval::exact(s.into()));
                assert!(
                    i.contains(x.powf(s).into()),
                    "pow({x}, {s}) = {} not in {i:?}",
                    x.powf(s)
                );
            }
        }
    }

    #[test]
    fn inputs_and_flushing() {
        assert_eq!(Interval::input(0.5), Interval::exact(0.5));
        let tiny = f32::from_bits(5);
        assert!(Interval::input(tiny).contains(0.0) && Interval::input(tiny).contains(tiny.into()));
        let sub = mul(Interval::exact(1e-20), Interval::exact(1e-20));
        assert!(
            sub.contains(0.0),
            "a subnormal product may be flushed: {sub:?}"
        );
    }

    #[test]
    fn normalize_and_branches() {
        let v = safe_normalize(IVec3::input(Vec3::new(3.0, 4.0, 0.0)));
        assert!(
            v.x.contains(0.6) && v.y.contains(0.8) && v.z.contains(0.0),
            "{v:?}"
        );
        // sqrt (1 / inverseSqrt: 2 + 2.5 ULP) then the division (2.5 ULP): about 7 ULP of
        // 0.6 either side; 0 / length may be any subnormal within 2.5 ULP of 0.
        assert!(v.x.hi - v.x.lo < 24.0 * ulp(0.6), "{v:?}");
        assert!(v.z.hi <= 1e-44, "{v:?}");
        let z = safe_normalize(IVec3::ZERO);
        // length(0) is outside inverseSqrt's domain: the spec allows any length, so
        // either branch.
        assert!(z.x.is_any());
        assert_eq!(
            ge(Interval { lo: 0.0, hi: 1.0 }, Interval::exact(0.5)),
            Truth::Both
        );
        assert_eq!(
            le(Interval { lo: -2.0, hi: -1.0 }, Interval::ZERO),
            Truth::True
        );
    }
}
