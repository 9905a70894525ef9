//! The interval type and the rule of each WGSL operation.

/// A closed interval of reals, `lo <= hi`; `[-inf, inf]` is any value at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// The smallest normal f32, as f64.
pub(super) const MIN_NORMAL: f64 = f32::MIN_POSITIVE as f64;
/// The largest finite f32, as f64.
pub(super) const MAX_F32: f64 = f32::MAX as f64;

/// The f32 just below `f` (finite or +inf, not NaN); -inf below -f32::MAX.
#[inline]
pub(super) fn f32_below(f: f32) -> f32 {
    if f > 0.0 {
        f32::from_bits(f.to_bits() - 1)
    } else if f == 0.0 {
        -f32::from_bits(1)
    } else {
        f32::from_bits(f.to_bits() + 1)
    }
}

/// The largest f32 <= x (as f64); -inf below the f32 range. (`x as f32` rounds to
/// nearest and saturates to an infinity; one step down when it rounded up.)
#[inline]
pub(super) fn f32_floor(x: f64) -> f64 {
    let f = x as f32;
    let d = f64::from(f);
    if d > x { f64::from(f32_below(f)) } else { d }
}

/// The largest f32 strictly below x, as f64 (`f32_floor(x.next_down())`); not finite
/// for x not finite or beyond the f32 range.
#[inline]
pub(super) fn f32_floor_below(x: f64) -> f64 {
    let f = x as f32;
    if f64::from(f) >= x {
        f64::from(f32_below(f))
    } else {
        f64::from(f)
    }
}

/// The smallest f32 >= x (as f64); +inf above the f32 range.
#[inline]
pub(super) fn f32_ceil(x: f64) -> f64 {
    -f32_floor(-x)
}

/// The f32 spacing just above |x|: at least one WGSL ULP of any real of magnitude |x|
/// (infinite from f32::MAX up).
#[inline]
pub(super) fn ulp(x: f64) -> f64 {
    let m = f32_ceil(x.abs()).max(MIN_NORMAL);
    if m >= MAX_F32 {
        return f64::INFINITY;
    }
    // m is a normal f32: its spacing is 2^(exponent - 23), an f64 with m's exponent field
    // less 23.
    f64::from_bits((m.to_bits() & 0x7ff0_0000_0000_0000) - (23 << 52))
}

impl Interval {
    /// Any value: the result of an operation outside its domain.
    pub const ANY: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// Exactly zero.
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };

    /// Exactly `x`.
    pub const fn exact(x: f64) -> Interval {
        Interval { lo: x, hi: x }
    }

    /// An f32 input: exact, and also 0 when it is subnormal (flush-to-zero is allowed).
    pub fn input(x: f32) -> Interval {
        let i = Interval::exact(f64::from(x));
        if x != 0.0 && x.is_subnormal() {
            i.hull(Interval::ZERO)
        } else {
            i
        }
    }

    /// Whether every value is allowed.
    #[inline]
    pub fn is_any(self) -> bool {
        self.lo == f64::NEG_INFINITY && self.hi == f64::INFINITY
    }

    /// Whether both bounds are finite.
    #[inline]
    pub fn is_bounded(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// The smallest interval holding both.
    #[inline]
    pub fn hull(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Whether `x` lies inside (never for NaN).
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Half the width.
    pub fn half_width(self) -> f64 {
        0.5 * (self.hi - self.lo)
    }

    /// The f32 results a correctly rounded operation can give for exact results in
    /// `[lo, hi]` (already rounded outward in f64), with flush-to-zero and overflow.
    #[inline]
    pub(super) fn rounded(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ANY;
        }
        let r = Interval {
            lo: f32_floor(lo),
            hi: f32_ceil(hi),
        };
        if !r.is_bounded() {
            return Interval::ANY;
        }
        r.flushed()
    }

    /// `rounded(lo.next_down(), hi.next_up())` for `lo` and `hi` the round-to-nearest f64
    /// results of one operation, without the two f64 steps: the largest f32 below
    /// `lo.next_down()` is the f32 nearest `lo` when that lies below `lo`, else the one
    /// below it (f32 spacing is far coarser than f64's, so the step never crosses two).
    #[inline]
    pub(super) fn rounded_outward(lo: f64, hi: f64) -> Interval {
        let r = Interval {
            lo: f32_floor_below(lo),
            hi: -f32_floor_below(-hi),
        };
        // NaN and infinite bounds fail here.
        if !r.is_bounded() {
            return Interval::ANY;
        }
        r.flushed()
    }

    /// Holds 0 as well when any value lies in the subnormal range.
    #[inline]
    pub(super) fn flushed(self) -> Interval {
        if self.lo < MIN_NORMAL && self.hi > -MIN_NORMAL {
            self.hull(Interval::ZERO)
        } else {
            self
        }
    }

    /// Widens an f32 result interval by `n` ULP on each side.
    #[inline]
    pub(super) fn widen_ulp(self, n: f64) -> Interval {
        Interval::rounded(
            (self.lo - n * ulp(self.lo)).next_down(),
            (self.hi + n * ulp(self.hi)).next_up(),
        )
    }

    /// The part of the interval at or above `x` (a branch taken on `value >= x`).
    pub(super) fn at_least(self, x: f64) -> Interval {
        Interval {
            lo: self.lo.max(x),
            hi: self.hi,
        }
    }

    /// The part strictly above 0 (a branch taken on `value > 0`).
    pub(super) fn positive(self) -> Interval {
        self.at_least(f64::from(f32::from_bits(1)))
    }
}

/// What a comparison of an interval can say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truth {
    /// True for every value.
    True,
    /// False for every value.
    False,
    /// Either, depending on the value.
    Both,
}

pub(super) fn truth(always: bool, never: bool) -> Truth {
    match (always, never) {
        (true, _) => Truth::True,
        (_, true) => Truth::False,
        _ => Truth::Both,
    }
}

/// `a >= b`.
pub fn ge(a: Interval, b: Interval) -> Truth {
    truth(a.lo >= b.hi, a.hi < b.lo)
}

/// `a <= b`.
pub fn le(a: Interval, b: Interval) -> Truth {
    truth(a.hi <= b.lo, a.lo > b.hi)
}

/// Correctly rounded `a + b`.
#[inline]
pub fn add(a: Interval, b: Interval) -> Interval {
    Interval::rounded_outward(a.lo + b.lo, a.hi + b.hi)
}

/// Exact `-a`.
#[inline]
pub fn neg(a: Interval) -> Interval {
    Interval {
        lo: -a.hi,
        hi: -a.lo,
    }
}

/// Correctly rounded `a - b`.
#[inline]
pub fn sub(a: Interval, b: Interval) -> Interval {
    add(a, neg(b))
}

/// Correctly rounded `a * b`.
#[inline]
pub fn mul(a: Interval, b: Interval) -> Interval {
    if a.is_any() || b.is_any() {
        return Interval::ANY;
    }
    // Both non-negative (most products here): the bounds' products are the extremes.
    if a.lo >= 0.0 && b.lo >= 0.0 {
        return Interval::rounded_outward(a.lo * b.lo, a.hi * b.hi);
    }
    let p = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi];
    let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Interval::rounded_outward(lo, hi)
}

/// `a / b` within 2.5 ULP; any value when |b| may lie outside [2^-126, 2^126].
#[inline]
pub fn div(a: Interval, b: Interval) -> Interval {
    let in_domain = |x: f64| (MIN_NORMAL..=2f64.powi(126)).contains(&x.abs());
    if a.is_any() || !(in_domain(b.lo) && in_domain(b.hi)) || (b.lo < 0.0 && b.hi > 0.0) {
        return Interval::ANY;
    }
    let q = [a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi];
    let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Interval::rounded_outward(lo, hi).widen_ulp(2.5)
}

/// `1 / sqrt(a)` within 2 ULP; any value unless a > 0.
pub fn inverse_sqrt(a: Interval) -> Interval {
    if a.lo <= 0.0 || !a.is_bounded() {
        return Interval::ANY;
    }
    let lo = (1.0 / a.hi.sqrt()).next_down().next_down();
    let hi = (1.0 / a.lo.sqrt()).next_up().next_up();
    Interval::rounded(lo, hi).widen_ulp(2.0)
}

/// sqrt, inherited from `1 / inverseSqrt(a)`.
pub fn sqrt(a: Interval) -> Interval {
    div(Interval::exact(1.0), inverse_sqrt(a))
}

/// log2 within 2^-21 absolute on [0.5, 2] and 3 ULP elsewhere; any value unless a > 0.
pub fn log2(a: Interval) -> Interval {
    if a.lo <= 0.0 || !a.is_bounded() {
        return Interval::ANY;
    }
    // f64's log2 is within an f64 ULP or two; two outward steps cover it.
    let lo = a.lo.log2().next_down().next_down();
    let hi = a.hi.log2().next_up().next_up();
    let inside = (0.5..=2.0).contains(&a.lo) && (0.5..=2.0).contains(&a.hi);
    let outside = a.hi < 0.5 || a.lo > 2.0;
    let absolute = 2f64.powi(-21);
    let exact = Interval::rounded(lo, hi);
    let by_absolute = Interval::rounded(lo - absolute, hi + absolute);
    match (inside, outside) {
        (true, _) => by_absolute,
        (_, true) => exact.widen_ulp(3.0),
        _ => by_absolute.hull(exact.widen_ulp(3.0)),
    }
}

/// exp2 within 3 + 2|x| ULP; any value when the result leaves f32's range.
pub fn exp2(a: Interval) -> Interval {
    if !a.is_bounded() {
        return Interval::ANY;
    }
    let lo = a.lo.exp2().next_down().next_down();
    let hi = a.hi.exp2().next_up().next_up();
    Interval::rounded(lo, hi).widen_ulp(3.0 + 2.0 * a.lo.abs().max(a.hi.abs()))
}

/// pow, inherited from `exp2(y * log2(x))`.
pub fn pow(x: Interval, y: Interval) -> Interval {
    exp2(mul(y, log2(x)))
}

/// Exact max.
#[inline]
pub fn max(a: Interval, b: Interval) -> Interval {
    Interval {
        lo: a.lo.max(b.lo),
        hi: a.hi.max(b.hi),
    }
}

/// Exact min.
#[inline]
pub fn min(a: Interval, b: Interval) -> Interval {
    Interval {
        lo: a.lo.min(b.lo),
        hi: a.hi.min(b.hi),
    }
}

/// Exact clamp (min(max()) and median-of-3 agree when lo <= hi).
pub fn clamp(a: Interval, lo: f64, hi: f64) -> Interval {
    min(max(a, Interval::exact(lo)), Interval::exact(hi))
}
