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

use glam::Vec3;

use crate::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

/// A closed interval of reals, `lo <= hi`; `[-inf, inf]` is any value at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// The smallest normal f32, as f64.
const MIN_NORMAL: f64 = f32::MIN_POSITIVE as f64;
/// The largest finite f32, as f64.
const MAX_F32: f64 = f32::MAX as f64;

/// The f32 just below `f` (finite or +inf, not NaN); -inf below -f32::MAX.
#[inline]
fn f32_below(f: f32) -> f32 {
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
fn f32_floor(x: f64) -> f64 {
    let f = x as f32;
    let d = f64::from(f);
    if d > x { f64::from(f32_below(f)) } else { d }
}

/// The largest f32 strictly below x, as f64 (`f32_floor(x.next_down())`); not finite
/// for x not finite or beyond the f32 range.
#[inline]
fn f32_floor_below(x: f64) -> f64 {
    let f = x as f32;
    if f64::from(f) >= x {
        f64::from(f32_below(f))
    } else {
        f64::from(f)
    }
}

/// The smallest f32 >= x (as f64); +inf above the f32 range.
#[inline]
fn f32_ceil(x: f64) -> f64 {
    -f32_floor(-x)
}

/// The f32 spacing just above |x|: at least one WGSL ULP of any real of magnitude |x|
/// (infinite from f32::MAX up).
#[inline]
fn ulp(x: f64) -> f64 {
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
    fn rounded(lo: f64, hi: f64) -> Interval {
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
    fn rounded_outward(lo: f64, hi: f64) -> Interval {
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
    fn flushed(self) -> Interval {
        if self.lo < MIN_NORMAL && self.hi > -MIN_NORMAL {
            self.hull(Interval::ZERO)
        } else {
            self
        }
    }

    /// Widens an f32 result interval by `n` ULP on each side.
    #[inline]
    fn widen_ulp(self, n: f64) -> Interval {
        Interval::rounded(
            (self.lo - n * ulp(self.lo)).next_down(),
            (self.hi + n * ulp(self.hi)).next_up(),
        )
    }

    /// The part of the interval at or above `x` (a branch taken on `value >= x`).
    fn at_least(self, x: f64) -> Interval {
        Interval {
            lo: self.lo.max(x),
            hi: self.hi,
        }
    }

    /// The part strictly above 0 (a branch taken on `value > 0`).
    fn positive(self) -> Interval {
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

fn truth(always: bool, never: bool) -> Truth {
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

/// A vector of three intervals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IVec3 {
    /// x.
    pub x: Interval,
    /// y.
    pub y: Interval,
    /// z.
    pub z: Interval,
}

impl IVec3 {
    /// The exact zero vector.
    pub const ZERO: IVec3 = IVec3 {
        x: Interval::ZERO,
        y: Interval::ZERO,
        z: Interval::ZERO,
    };

    /// An f32 input vector.
    pub fn input(v: Vec3) -> IVec3 {
        IVec3 {
            x: Interval::input(v.x),
            y: Interval::input(v.y),
            z: Interval::input(v.z),
        }
    }

    /// The components as an array.
    pub fn to_array(self) -> [Interval; 3] {
        [self.x, self.y, self.z]
    }

    fn map2(self, o: IVec3, f: impl Fn(Interval, Interval) -> Interval) -> IVec3 {
        IVec3 {
            x: f(self.x, o.x),
            y: f(self.y, o.y),
            z: f(self.z, o.z),
        }
    }

    fn map(self, f: impl Fn(Interval) -> Interval) -> IVec3 {
        IVec3 {
            x: f(self.x),
            y: f(self.y),
            z: f(self.z),
        }
    }

    /// Componentwise hull.
    pub fn hull(self, o: IVec3) -> IVec3 {
        self.map2(o, Interval::hull)
    }

    fn add(self, o: IVec3) -> IVec3 {
        self.map2(o, add)
    }

    fn sub(self, o: IVec3) -> IVec3 {
        self.map2(o, sub)
    }

    fn mul(self, o: IVec3) -> IVec3 {
        self.map2(o, mul)
    }

    fn scale(self, s: Interval) -> IVec3 {
        self.map(|c| mul(c, s))
    }

    fn div_scalar(self, s: Interval) -> IVec3 {
        self.map(|c| div(c, s))
    }

    fn neg(self) -> IVec3 {
        self.map(neg)
    }

    /// dot: the products rounded (or fused), summed in any of the three orders.
    fn dot(self, o: IVec3) -> Interval {
        let [a, b, c] = [mul(self.x, o.x), mul(self.y, o.y), mul(self.z, o.z)];
        add(add(a, b), c)
            .hull(add(add(a, c), b))
            .hull(add(add(b, c), a))
    }

    /// length = sqrt(dot(v, v)).
    fn length(self) -> Interval {
        sqrt(self.dot(self))
    }
}

/// The hull of the branches a condition can take: `then()` alone when it is always true,
/// `otherwise()` alone when never, both when it depends on the value.
fn branch<T>(
    t: Truth,
    then: impl FnOnce() -> T,
    otherwise: impl FnOnce() -> T,
    hull: impl Fn(T, T) -> T,
) -> T {
    match t {
        Truth::True => then(),
        Truth::False => otherwise(),
        Truth::Both => hull(then(), otherwise()),
    }
}

/// The shortest vector `phong_safe_normalize` treats as non-zero.
const MIN_LENGTH: f64 = 1.0842022e-19_f32 as f64;

/// Mirrors `phong_safe_normalize`: `v / length(v)` when `length(v) >= 1.0842022e-19`.
/// The WGSL `select` is a branch here: only the chosen side's value reaches the result.
pub fn safe_normalize(v: IVec3) -> IVec3 {
    normalize_by(v, v.length())
}

/// `safe_normalize(v)` given `len`, the interval of `length(v)` (computed once where the
/// WGSL computes `length(v)` again: the same operations give the same interval).
fn normalize_by(v: IVec3, len: Interval) -> IVec3 {
    branch(
        ge(len, Interval::exact(MIN_LENGTH)),
        || v.div_scalar(len.at_least(MIN_LENGTH)),
        || IVec3::ZERO,
        IVec3::hull,
    )
}

/// Mirrors `phong_ambient`.
pub fn ambient(ambient_light: IVec3, m: &Material) -> IVec3 {
    ambient_light.mul(IVec3::input(m.ambient))
}

/// Mirrors `phong_diffuse`.
pub fn diffuse(n: IVec3, l: IVec3, kd: IVec3, light_color: IVec3) -> IVec3 {
    diffuse_by(n.dot(l), kd, light_color)
}

/// `diffuse` given the interval of `dot(n, l)` (shared with `specular_by`).
fn diffuse_by(n_dot_l: Interval, kd: IVec3, light_color: IVec3) -> IVec3 {
    kd.mul(light_color).scale(max(n_dot_l, Interval::ZERO))
}

/// Mirrors `phong_specular`.
pub fn specular(
    n: IVec3,
    l: IVec3,
    v: IVec3,
    ks: IVec3,
    shininess: Interval,
    light_specular: IVec3,
) -> IVec3 {
    specular_by(n, l, n.dot(l), v, ks, shininess, light_specular)
}

/// `specular` given the interval of `dot(n, l)` (shared with `diffuse_by`).
fn specular_by(
    n: IVec3,
    l: IVec3,
    n_dot_l: Interval,
    v: IVec3,
    ks: IVec3,
    shininess: Interval,
    light_specular: IVec3,
) -> IVec3 {
    let lit = || {
        let r = n
            .scale(mul(Interval::exact(2.0), n_dot_l.positive()))
            .sub(l);
        let r_dot_v = r.dot(v);
        let toward = || {
            let base = r_dot_v.positive();
            // pow(x, y) with x in the subnormal range may see x flushed to 0, and
            // log2(0) is outside the domain.
            let p = if base.lo < MIN_NORMAL {
                Interval::ANY
            } else {
                pow(base, shininess)
            };
            ks.mul(light_specular).scale(p)
        };
        branch(
            le(r_dot_v, Interval::ZERO),
            || IVec3::ZERO,
            toward,
            IVec3::hull,
        )
    };
    branch(
        le(n_dot_l, Interval::ZERO),
        || IVec3::ZERO,
        lit,
        IVec3::hull,
    )
}

/// Mirrors `phong_attenuation`.
pub fn attenuation(distance: Interval, c: IVec3) -> Interval {
    let denominator = add(
        add(c.x, mul(c.y, distance)),
        mul(mul(c.z, distance), distance),
    );
    div(
        Interval::exact(1.0),
        max(denominator, Interval::exact(MIN_NORMAL)),
    )
}

/// Mirrors `phong_spot_theta`.
pub fn spot_theta(light: &SpotLight, l: IVec3) -> Interval {
    l.neg().dot(safe_normalize(IVec3::input(light.direction)))
}

/// Mirrors `phong_spot_cone_hard`.
pub fn spot_cone_hard(theta: Interval, cos_outer: Interval) -> Interval {
    branch(
        ge(theta, cos_outer),
        || Interval::exact(1.0),
        || Interval::ZERO,
        Interval::hull,
    )
}

/// Mirrors `phong_spot_cone_smooth`.
pub fn spot_cone_smooth(theta: Interval, cos_inner: Interval, cos_outer: Interval) -> Interval {
    clamp(
        div(sub(theta, cos_outer), sub(cos_inner, cos_outer)),
        0.0,
        1.0,
    )
}

/// Mirrors `phong_spot_factor`.
pub fn spot_factor(light: &SpotLight, l: IVec3) -> Interval {
    let theta = spot_theta(light, l);
    let (ci, co) = (
        Interval::input(light.cos_inner),
        Interval::input(light.cos_outer),
    );
    branch(
        le(ci, co),
        || spot_cone_hard(theta, co),
        || spot_cone_smooth(theta, ci, co),
        Interval::hull,
    )
}

fn light_terms(
    n: IVec3,
    l: IVec3,
    v: IVec3,
    m: &Material,
    color: Vec3,
    specular_color: Vec3,
) -> IVec3 {
    let n_dot_l = n.dot(l);
    diffuse_by(n_dot_l, IVec3::input(m.diffuse), IVec3::input(color)).add(specular_by(
        n,
        l,
        n_dot_l,
        v,
        IVec3::input(m.specular),
        Interval::input(m.shininess),
        IVec3::input(specular_color),
    ))
}

/// Mirrors `phong_directional`.
pub fn directional(
    light: &DirectionalLight,
    m: &Material,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    directional_unit(light, m, safe_normalize(normal), safe_normalize(view_dir))
}

/// `phong_directional` after its first two lines (`n`, `v` already normalised).
fn directional_unit(light: &DirectionalLight, m: &Material, n: IVec3, v: IVec3) -> IVec3 {
    let l = safe_normalize(IVec3::input(light.direction).neg());
    light_terms(n, l, v, m, light.color, light.specular)
}

/// Mirrors `phong_point`.
pub fn point(
    light: &PointLight,
    m: &Material,
    position: IVec3,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    point_unit(
        light,
        m,
        position,
        safe_normalize(normal),
        safe_normalize(view_dir),
    )
}

/// `phong_point` after its first two lines.
fn point_unit(light: &PointLight, m: &Material, position: IVec3, n: IVec3, v: IVec3) -> IVec3 {
    let to_light = IVec3::input(light.position).sub(position);
    let distance = to_light.length();
    let l = normalize_by(to_light, distance);
    let a = attenuation(distance, IVec3::input(light.attenuation));
    light_terms(n, l, v, m, light.color, light.specular).scale(a)
}

/// Mirrors `phong_spot`.
pub fn spot(
    light: &SpotLight,
    m: &Material,
    position: IVec3,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    spot_unit(
        light,
        m,
        position,
        safe_normalize(normal),
        safe_normalize(view_dir),
    )
}

/// `phong_spot` after its first two lines.
fn spot_unit(light: &SpotLight, m: &Material, position: IVec3, n: IVec3, v: IVec3) -> IVec3 {
    let to_light = IVec3::input(light.position).sub(position);
    let distance = to_light.length();
    let l = normalize_by(to_light, distance);
    let factor = mul(
        spot_factor(light, l),
        attenuation(distance, IVec3::input(light.attenuation)),
    );
    light_terms(n, l, v, m, light.color, light.specular).scale(factor)
}

/// Mirrors `phong_saturate`.
pub fn saturate(color: IVec3) -> IVec3 {
    color.map(|c| clamp(c, 0.0, 1.0))
}

/// The interval of every legal unclamped colour of one fragment: mirrors the light loop
/// of `wgsl/conformance.wgsl` (and `reference::f32::shade_unclamped`). Every light
/// function normalises the same normal and view vector; their intervals are computed
/// once, which gives the same intervals faster.
///
/// ```
/// use phongkit::conformance::cases::random_case;
/// use phongkit::reference::{self, interval};
///
/// let case = random_case(1, 42);
/// let bounds = interval::shade_unclamped(&case.lights, &case.fragment).to_array();
/// let f32_result = reference::f32::shade_unclamped(&case.lights, &case.fragment);
/// // The f32 reference is one legal evaluation: it lies inside every channel's interval.
/// for ch in 0..3 {
///     assert!(bounds[ch].contains(f64::from(f32_result[ch])));
/// }
/// ```
pub fn shade_unclamped(lights: &Lights, fragment: &Fragment) -> IVec3 {
    let position = IVec3::input(fragment.position);
    let n = safe_normalize(IVec3::input(fragment.normal));
    let v = safe_normalize(IVec3::input(lights.camera).sub(position));
    let m = &fragment.material;
    let mut color = ambient(IVec3::input(lights.ambient_light), m);
    for light in &lights.directional {
        color = color.add(directional_unit(light, m, n, v));
    }
    for light in &lights.point {
        color = color.add(point_unit(light, m, position, n, v));
    }
    for light in &lights.spot {
        color = color.add(spot_unit(light, m, position, n, v));
    }
    color
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn every_evaluator_lies_inside_the_interval_of_random_cases() {
        for i in 0..3000 {
            let c = crate::conformance::cases::random_case(11, i);
            let bounds = shade_unclamped(&c.lights, &c.fragment).to_array();
            let f32_ref = crate::reference::f32::shade_unclamped(&c.lights, &c.fragment);
            let oracle = crate::reference::f64::shade_unclamped(&c.lights, &c.fragment);
            for ch in 0..3 {
                assert!(
                    bounds[ch].contains(f32_ref[ch].into()),
                    "case {i} ch {ch}: f32 {} not in {:?}",
                    f32_ref[ch],
                    bounds[ch]
                );
                assert!(
                    bounds[ch].contains(oracle[ch]),
                    "case {i} ch {ch}: oracle {} not in {:?}",
                    oracle[ch],
                    bounds[ch]
                );
            }
        }
    }
}
