//! Four intervals at a time: each rule of `super::super::arith`, lane by lane, by the
//! same f64 operations in the same order, with every branch a select, in AVX2 registers
//! ([`super::simd`]). A lane's bounds are bit for bit the scalar rule's (the tests here
//! and in `super` compare them).

use super::simd::{D4, M4};
use crate::reference::interval::arith::{Interval, MAX_F32, MIN_NORMAL};

/// Lanes per operation: four f64, one AVX2 register.
pub(super) const N: usize = 4;

/// Mirrors `arith::ulp`.
#[inline]
#[target_feature(enable = "avx2")]
fn ulp(x: D4) -> D4 {
    let m = x.abs().f32_ceil().max(D4::splat(MIN_NORMAL));
    D4::select(
        m.ge(D4::splat(MAX_F32)),
        D4::splat(f64::INFINITY),
        m.f32_spacing(),
    )
}

/// Mirrors `Interval::flushed` on the lanes' bounds.
#[inline]
#[target_feature(enable = "avx2")]
fn flushed(lo: D4, hi: D4) -> (D4, D4) {
    let touches = lo
        .lt(D4::splat(MIN_NORMAL))
        .and(hi.gt(D4::splat(-MIN_NORMAL)));
    let zero = D4::splat(0.0);
    (
        D4::select(touches, lo.min(zero), lo),
        D4::select(touches, hi.max(zero), hi),
    )
}

/// Four intervals.
#[derive(Clone, Copy, Debug)]
pub(super) struct I4 {
    pub lo: D4,
    pub hi: D4,
}

/// What a comparison says in each lane: `always` true, `never` true, or (neither) both.
#[derive(Clone, Copy)]
pub(super) struct Truth4 {
    always: M4,
    never: M4,
}

impl I4 {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn splat(i: Interval) -> I4 {
        I4 {
            lo: D4::splat(i.lo),
            hi: D4::splat(i.hi),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn zero() -> I4 {
        I4::splat(Interval::ZERO)
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn exact(x: f64) -> I4 {
        I4::splat(Interval::exact(x))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn any() -> I4 {
        I4::splat(Interval::ANY)
    }

    /// Lane `i` is `all[i]`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn gather(all: [Interval; N]) -> I4 {
        I4 {
            lo: D4::from_array(all.map(|i| i.lo)),
            hi: D4::from_array(all.map(|i| i.hi)),
        }
    }

    /// Mirrors `Interval::input` (exact, and 0 too when subnormal).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn input(x: [f32; N]) -> I4 {
        let d = D4::from_f32(x);
        let zero = D4::splat(0.0);
        // Subnormal: 0 < |x| < f32::MIN_POSITIVE (false for NaN, as `is_subnormal`).
        let sub = d
            .abs()
            .lt(D4::splat(f64::from(f32::MIN_POSITIVE)))
            .and_not(d.eq(zero));
        I4 {
            lo: D4::select(sub, d.min(zero), d),
            hi: D4::select(sub, d.max(zero), d),
        }
    }

    /// The lanes as scalar intervals.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn to_array(self) -> [Interval; N] {
        let (lo, hi) = (self.lo.to_array(), self.hi.to_array());
        std::array::from_fn(|i| Interval {
            lo: lo[i],
            hi: hi[i],
        })
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn is_any(self) -> M4 {
        self.lo
            .eq(D4::splat(f64::NEG_INFINITY))
            .and(self.hi.eq(D4::splat(f64::INFINITY)))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn is_bounded(self) -> M4 {
        self.lo.is_finite().and(self.hi.is_finite())
    }

    /// Lanes where `any` holds become [`Interval::ANY`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn or_any(self, any: M4) -> I4 {
        I4::choose(any, I4::any(), self)
    }

    /// `then` in the lanes where `m`, else `otherwise`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn choose(m: M4, then: I4, otherwise: I4) -> I4 {
        I4 {
            lo: D4::select(m, then.lo, otherwise.lo),
            hi: D4::select(m, then.hi, otherwise.hi),
        }
    }

    /// Mirrors `Interval::hull`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn hull(self, o: I4) -> I4 {
        I4 {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// Mirrors `Interval::at_least`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn at_least(self, x: f64) -> I4 {
        I4 {
            lo: self.lo.max(D4::splat(x)),
            hi: self.hi,
        }
    }

    /// Mirrors `Interval::positive`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn positive(self) -> I4 {
        self.at_least(f64::from(f32::from_bits(1)))
    }

    /// Mirrors `Interval::rounded`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn rounded(lo: D4, hi: D4) -> I4 {
        let nan = lo.is_nan().or(hi.is_nan());
        let (l, h) = (lo.f32_floor(), hi.f32_ceil());
        let bounded = l.is_finite().and(h.is_finite()).and_not(nan);
        let (l, h) = flushed(l, h);
        I4 { lo: l, hi: h }.or_any(bounded.not())
    }

    /// Mirrors `Interval::rounded_outward`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn rounded_outward(lo: D4, hi: D4) -> I4 {
        let (l, h) = (lo.f32_floor_below(), hi.neg().f32_floor_below().neg());
        let bounded = l.is_finite().and(h.is_finite());
        let (l, h) = flushed(l, h);
        I4 { lo: l, hi: h }.or_any(bounded.not())
    }

    /// Mirrors `Interval::widen_ulp`, `n` ULP per lane.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn widen_ulp(self, n: D4) -> I4 {
        I4::rounded(
            self.lo.sub(n.mul(ulp(self.lo))).next_down(),
            self.hi.add(n.mul(ulp(self.hi))).next_up(),
        )
    }

    /// Lane by lane: `then` where `t` is always true, `otherwise` where never, their hull
    /// where it depends on the value (mirrors `phong::branch`; both sides are computed in
    /// every lane, and a lane keeps only the sides its condition can take).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn select(t: Truth4, then: I4, otherwise: I4) -> I4 {
        pick(t.always, t.never, then, otherwise, then.hull(otherwise))
    }
}

/// Lane by lane: `a` where `first`, else `b` where `second`, else `h`.
#[inline]
#[target_feature(enable = "avx2")]
fn pick(first: M4, second: M4, a: I4, b: I4, h: I4) -> I4 {
    I4::choose(first, a, I4::choose(second, b, h))
}

impl Truth4 {
    /// Whether the comparison is always true in every lane (so [`I4::select`] gives
    /// `then` in every lane, and `otherwise` need not be computed).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn always_in_every_lane(self) -> bool {
        self.always.all()
    }
}

/// Mirrors `arith::truth`.
#[inline]
#[target_feature(enable = "avx2")]
fn truth(always: M4, never: M4) -> Truth4 {
    Truth4 {
        always,
        never: never.and_not(always),
    }
}

/// Mirrors `arith::ge`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn ge(a: I4, b: I4) -> Truth4 {
    truth(a.lo.ge(b.hi), a.hi.lt(b.lo))
}

/// Mirrors `arith::le`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn le(a: I4, b: I4) -> Truth4 {
    truth(a.hi.le(b.lo), a.lo.gt(b.hi))
}

/// Mirrors `arith::add`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn add(a: I4, b: I4) -> I4 {
    I4::rounded_outward(a.lo.add(b.lo), a.hi.add(b.hi))
}

/// Mirrors `arith::neg`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn neg(a: I4) -> I4 {
    I4 {
        lo: a.hi.neg(),
        hi: a.lo.neg(),
    }
}

/// Mirrors `arith::sub`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn sub(a: I4, b: I4) -> I4 {
    add(a, neg(b))
}

/// The four products' (or quotients') least and greatest, folded as the scalar rules
/// fold them (a NaN product is skipped, as `f64::min` skips it).
#[inline]
#[target_feature(enable = "avx2")]
fn extremes(p: [D4; 4]) -> (D4, D4) {
    let lo = D4::splat(f64::INFINITY)
        .min(p[0])
        .min(p[1])
        .min(p[2])
        .min(p[3]);
    let hi = D4::splat(f64::NEG_INFINITY)
        .max(p[0])
        .max(p[1])
        .max(p[2])
        .max(p[3]);
    (lo, hi)
}

/// Mirrors `arith::mul`, its fast path for two non-negative intervals included (there
/// `0 * inf` gives NaN, hence any value, where the general fold would skip it).
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn mul(a: I4, b: I4) -> I4 {
    let any = a.is_any().or(b.is_any());
    let zero = D4::splat(0.0);
    let fast = a.lo.ge(zero).and(b.lo.ge(zero));
    let p = [
        a.lo.mul(b.lo),
        a.lo.mul(b.hi),
        a.hi.mul(b.lo),
        a.hi.mul(b.hi),
    ];
    let (lo, hi) = extremes(p);
    I4::rounded_outward(D4::select(fast, p[0], lo), D4::select(fast, p[3], hi)).or_any(any)
}

/// `MIN_NORMAL <= |x| <= 2^126`, `div`'s domain.
#[inline]
#[target_feature(enable = "avx2")]
fn in_domain(x: D4) -> M4 {
    let a = x.abs();
    D4::splat(MIN_NORMAL)
        .le(a)
        .and(a.le(D4::splat(2f64.powi(126))))
}

/// Mirrors `arith::div`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn div(a: I4, b: I4) -> I4 {
    let zero = D4::splat(0.0);
    let any = a
        .is_any()
        .or(in_domain(b.lo).and(in_domain(b.hi)).not())
        .or(b.lo.lt(zero).and(b.hi.gt(zero)));
    let q = [
        a.lo.div(b.lo),
        a.lo.div(b.hi),
        a.hi.div(b.lo),
        a.hi.div(b.hi),
    ];
    let (lo, hi) = extremes(q);
    I4::rounded_outward(lo, hi)
        .widen_ulp(D4::splat(2.5))
        .or_any(any)
}

/// Mirrors `arith::inverse_sqrt`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn inverse_sqrt(a: I4) -> I4 {
    let one = D4::splat(1.0);
    let any = a.lo.le(D4::splat(0.0)).or(a.is_bounded().not());
    let lo = one.div(a.hi.sqrt()).next_down().next_down();
    let hi = one.div(a.lo.sqrt()).next_up().next_up();
    I4::rounded(lo, hi).widen_ulp(D4::splat(2.0)).or_any(any)
}

/// Mirrors `arith::sqrt`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn sqrt(a: I4) -> I4 {
    div(I4::exact(1.0), inverse_sqrt(a))
}

/// `x` in [0.5, 2], where `log2`'s bound is absolute.
#[inline]
#[target_feature(enable = "avx2")]
fn near_one(x: D4) -> M4 {
    D4::splat(0.5).le(x).and(x.le(D4::splat(2.0)))
}

/// Mirrors `arith::log2` (f64's `log2` lane by lane: the same library call).
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn log2(a: I4) -> I4 {
    let any = a.lo.le(D4::splat(0.0)).or(a.is_bounded().not());
    let lo = a.lo.map(f64::log2).next_down().next_down();
    let hi = a.hi.map(f64::log2).next_up().next_up();
    let inside = near_one(a.lo).and(near_one(a.hi));
    let outside = a.hi.lt(D4::splat(0.5)).or(a.lo.gt(D4::splat(2.0)));
    let absolute = D4::splat(2f64.powi(-21));
    let exact = I4::rounded(lo, hi);
    let by_absolute = I4::rounded(lo.sub(absolute), hi.add(absolute));
    let ulps = exact.widen_ulp(D4::splat(3.0));
    pick(inside, outside, by_absolute, ulps, by_absolute.hull(ulps)).or_any(any)
}

/// Mirrors `arith::exp2` (f64's `exp2` lane by lane).
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn exp2(a: I4) -> I4 {
    let any = a.is_bounded().not();
    let lo = a.lo.map(f64::exp2).next_down().next_down();
    let hi = a.hi.map(f64::exp2).next_up().next_up();
    let n = D4::splat(3.0).add(D4::splat(2.0).mul(a.lo.abs().max(a.hi.abs())));
    I4::rounded(lo, hi).widen_ulp(n).or_any(any)
}

/// Mirrors `arith::pow`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn pow(x: I4, y: I4) -> I4 {
    exp2(mul(y, log2(x)))
}

/// Mirrors `arith::max`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn max(a: I4, b: I4) -> I4 {
    I4 {
        lo: a.lo.max(b.lo),
        hi: a.hi.max(b.hi),
    }
}

/// Mirrors `arith::min`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn min(a: I4, b: I4) -> I4 {
    I4 {
        lo: a.lo.min(b.lo),
        hi: a.hi.min(b.hi),
    }
}

/// Mirrors `arith::clamp`.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn clamp(a: I4, lo: f64, hi: f64) -> I4 {
    min(max(a, I4::exact(lo)), I4::exact(hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::interval::arith as scalar;

    /// Values where the branches of the scalar helpers part.
    fn specials() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::MAX,
            f64::MIN,
            MIN_NORMAL,
            -MIN_NORMAL,
            MAX_F32,
            -MAX_F32,
            f64::from(f32::from_bits(1)),
            f64::from(f32::MAX) * 1.0000001,
            1e-40,
            -1e-40,
            0.1,
            -0.1,
            1e300,
        ];
        let more: Vec<f64> = v
            .iter()
            .flat_map(|&x| [x.next_up(), x.next_down()])
            .collect();
        v.extend(more);
        v
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// The lane helpers on every special value (four at a time) against the scalar ones.
    #[target_feature(enable = "avx2")]
    fn check_helpers(x: [f64; 4]) {
        let d = D4::from_array(x);
        let lanes = [
            ("next_up", d.next_up(), x.map(f64::next_up)),
            ("next_down", d.next_down(), x.map(f64::next_down)),
            ("f32_floor", d.f32_floor(), x.map(scalar::f32_floor)),
            ("f32_ceil", d.f32_ceil(), x.map(scalar::f32_ceil)),
            (
                "f32_floor_below",
                d.f32_floor_below(),
                x.map(scalar::f32_floor_below),
            ),
            ("ulp", ulp(d), x.map(scalar::ulp)),
        ];
        for (name, got, want) in lanes {
            for (g, w) in got.to_array().into_iter().zip(want) {
                assert!(same(g, w), "{name} {x:?}: {g:e} against {w:e}");
            }
        }
        let y = D4::from_array([x[1], x[2], x[3], x[0]]).to_array();
        let (mn, mx) = (
            d.min(D4::from_array(y)).to_array(),
            d.max(D4::from_array(y)).to_array(),
        );
        for i in 0..4 {
            assert!(same(mn[i], x[i].min(y[i])), "min {} {}", x[i], y[i]);
            assert!(same(mx[i], x[i].max(y[i])), "max {} {}", x[i], y[i]);
        }
    }

    #[test]
    fn lane_helpers_equal_the_scalar_ones() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let v = specials();
        for w in v.windows(4) {
            // SAFETY: the CPU has AVX2.
            unsafe { check_helpers([w[0], w[1], w[2], w[3]]) };
        }
    }
}
