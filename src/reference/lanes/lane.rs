//! f32 lanes: what the Phong mirror and `pow` need of them ([`Lane`]); the portable
//! implementation ([`Portable`]), an array of eight that LLVM vectorises for the build's
//! target (SSE2 on x86-64: two 128-bit halves per operation); and [`Triple`], three of
//! any lanes side by side.
//!
//! Every implementation gives the same bits (but the fused `mul_add` of
//! [`super::Isa::Avx2Fma`]): IEEE add, sub, mul, div and sqrt per lane;
//! `max` and `min` as x86's `maxps`/`minps` (`a > b ? a : b`, `a < b ? a : b`);
//! comparisons false on NaN.

use std::ops::{Add, Div, Mul, Sub};

/// The lanes of one `Portable` or `Avx2` value.
pub(super) const EIGHT: usize = 8;
/// The floats of one [`crate::scene::Fragment`], a row of [`Lane::transpose`].
pub(super) const ROW: usize = 16;

/// f32 lanes and their conditions.
pub(super) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// How many lanes.
    const WIDTH: usize;
    /// The lane conditions.
    type Mask: Copy;

    fn splat(x: f32) -> Self;
    /// The lanes from `a[..WIDTH]`.
    fn load(a: &[f32]) -> Self;
    /// The lanes into `out[..WIDTH]`.
    fn store(self, out: &mut [f32]);
    fn sqrt(self) -> Self;
    /// `x[0], y[0], z[0], x[1], ...` into `out[..3 * WIDTH]`.
    fn store_interleaved(x: Self, y: Self, z: Self, out: &mut [f32]);
    /// The columns of `rows[..WIDTH]`: lane i of the k-th is `rows[i][k]`.
    fn transpose(rows: &[[f32; ROW]]) -> [Self; ROW];
    /// `self > o ? self : o` per lane.
    fn max(self, o: Self) -> Self;
    /// `self < o ? self : o` per lane.
    fn min(self, o: Self) -> Self;
    /// `|self|` per lane: the sign bit cleared (a NaN stays a NaN).
    fn abs(self) -> Self;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    /// `a && b` per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `a && !b` per lane.
    fn and_not(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `a || b` per lane.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Bit i set where lane i's condition holds.
    fn bits(m: Self::Mask) -> u32;
    /// Lanes where `a`, `b` and `c` are all zero, of either sign.
    #[inline(always)]
    fn all_zero(a: Self, b: Self, c: Self) -> Self::Mask {
        let zero = Self::splat(0.0);
        Self::and(Self::and(a.eq(zero), b.eq(zero)), c.eq(zero))
    }
    /// Whether the condition holds in some lane (`bits(m) != 0`, without the bits).
    #[inline(always)]
    fn any(m: Self::Mask) -> bool {
        Self::bits(m) != 0
    }
    /// `a` where the condition holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `a` where the condition holds, +0 elsewhere: `select(m, a, 0)`. (Masks come only
    /// from comparisons and their ands, ors and and-nots, so an implementation may take a
    /// lane's mask as all set or all clear, as AVX2's and does.)
    #[inline(always)]
    fn keep(m: Self::Mask, a: Self) -> Self {
        Self::select(m, a, Self::splat(0.0))
    }
    /// +0 where the condition holds, `a` elsewhere: `select(m, 0, a)`.
    #[inline(always)]
    fn clear(m: Self::Mask, a: Self) -> Self {
        Self::select(m, Self::splat(0.0), a)
    }
    /// For normal positive lanes, `(e, m)` with `self = 2^e m`, e an integer as f32 and
    /// m in [SQRT_2 / 2, SQRT_2] (the f32 constants; above SQRT_2 it halves), as `pow`'s
    /// log2 wants it. Other lanes (zero, negative: `pow`'s inactive lanes) get unspecified
    /// values, never a panic: the integer arithmetic wraps, as AVX2's does.
    fn exponent_mantissa(self) -> (Self, Self);
    /// `self * 2^k` for lanes of `k` integers in [-252, 254]: two multiplications by
    /// normal powers of two, 2^(k >> 1) and then 2^(k - (k >> 1)), so that for `self`
    /// near 1 the first is exact and the result rounds once (into the subnormals, or to
    /// infinity).
    fn times_pow2(self, k: Self) -> Self;
    /// The nearest integer, ties to even, for |self| < 2^22: adding and subtracting
    /// 1.5 * 2^23 rounds so. AVX2 rounds in one instruction, to the same value but for
    /// the sign of a zero (-0.5 <= self <= -0.0 gives -0.0 there, +0.0 here), which
    /// exp2 does not see (it takes the integer, and 1 + r p is 1 for r = self - k = +-0).
    #[inline(always)]
    fn round(self) -> Self {
        let r = Self::splat(12_582_912.0);
        (self + r) - r
    }
    /// `self * b + c`: two roundings (the product, then the sum), except in lanes that
    /// fuse them (`Avx2<true>`, [`super::Isa::Avx2Fma`]), where it rounds once.
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
}

/// The portable lanes: an array the compiler vectorises.
#[derive(Clone, Copy)]
pub(super) struct Portable([f32; EIGHT]);

impl Portable {
    #[inline(always)]
    fn zip(self, o: Portable, f: impl Fn(f32, f32) -> f32) -> Portable {
        Portable(std::array::from_fn(|i| f(self.0[i], o.0[i])))
    }

    #[inline(always)]
    fn test(self, o: Portable, f: impl Fn(f32, f32) -> bool) -> [bool; EIGHT] {
        std::array::from_fn(|i| f(self.0[i], o.0[i]))
    }
}

macro_rules! portable_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for Portable {
            type Output = Portable;
            #[inline(always)]
            fn $f(self, o: Portable) -> Portable {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
portable_op!(Add, add, +);
portable_op!(Sub, sub, -);
portable_op!(Mul, mul, *);
portable_op!(Div, div, /);

/// The f32 `2^k` for an integer k in [-126, 127].
#[inline(always)]
fn two_to(k: i32) -> f32 {
    f32::from_bits(((k + 127) as u32) << 23)
}

/// The bits of the f32 after `SQRT_2 / 2`: subtracted from a positive normal float's
/// bits, it leaves in the exponent field the power of two that brings the float into
/// [SQRT_2 / 2, SQRT_2] ([`Lane::exponent_mantissa`]).
pub(super) const ABOVE_SQRT_HALF: i32 = 0x3f35_04f4;

impl Lane for Portable {
    const WIDTH: usize = EIGHT;
    type Mask = [bool; EIGHT];

    #[inline(always)]
    fn splat(x: f32) -> Self {
        Portable([x; EIGHT])
    }
    #[inline(always)]
    fn load(a: &[f32]) -> Self {
        Portable(std::array::from_fn(|i| a[i]))
    }
    #[inline(always)]
    fn store(self, out: &mut [f32]) {
        out[..EIGHT].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Portable(self.0.map(f32::sqrt))
    }
    #[inline(always)]
    fn store_interleaved(x: Self, y: Self, z: Self, out: &mut [f32]) {
        for (i, o) in out[..3 * EIGHT].chunks_exact_mut(3).enumerate() {
            o.copy_from_slice(&[x.0[i], y.0[i], z.0[i]]);
        }
    }
    #[inline(always)]
    fn transpose(rows: &[[f32; ROW]]) -> [Self; ROW] {
        std::array::from_fn(|k| Portable(std::array::from_fn(|i| rows[i][k])))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Portable(self.0.map(f32::abs))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a == b)
    }
    #[inline(always)]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        std::array::from_fn(|i| a[i] & b[i])
    }
    #[inline(always)]
    fn and_not(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        std::array::from_fn(|i| a[i] & !b[i])
    }
    #[inline(always)]
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        std::array::from_fn(|i| a[i] | b[i])
    }
    #[inline(always)]
    fn bits(m: Self::Mask) -> u32 {
        m.iter().rev().fold(0, |b, &m| (b << 1) | u32::from(m))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Portable(std::array::from_fn(|i| if m[i] { a.0[i] } else { b.0[i] }))
    }
    #[inline(always)]
    fn exponent_mantissa(self) -> (Self, Self) {
        let bits = self.0.map(|x| x.to_bits() as i32);
        let e = bits.map(|b| b.wrapping_sub(ABOVE_SQRT_HALF) >> 23);
        let m = std::array::from_fn(|i| f32::from_bits(bits[i].wrapping_sub(e[i] << 23) as u32));
        (Portable(e.map(|e| e as f32)), Portable(m))
    }
    #[inline(always)]
    fn times_pow2(self, k: Self) -> Self {
        self.zip(k, |x, k| {
            let k = k as i32;
            x * two_to(k >> 1) * two_to(k - (k >> 1))
        })
    }
}

/// Three lanes side by side: every operation three times, on independent registers, so
/// that a core overlaps three dependency chains where one alone would wait on latency
/// (measured faster than two or four: `docs/cpu.md`).
#[derive(Clone, Copy)]
pub(super) struct Triple<L>(L, L, L);

macro_rules! triple_op {
    ($trait:ident, $f:ident) => {
        impl<L: Lane> $trait for Triple<L> {
            type Output = Triple<L>;
            #[inline(always)]
            fn $f(self, o: Triple<L>) -> Triple<L> {
                Triple(self.0.$f(o.0), self.1.$f(o.1), self.2.$f(o.2))
            }
        }
    };
}
triple_op!(Add, add);
triple_op!(Sub, sub);
triple_op!(Mul, mul);
triple_op!(Div, div);

impl<L: Lane> Lane for Triple<L> {
    const WIDTH: usize = 3 * L::WIDTH;
    type Mask = (L::Mask, L::Mask, L::Mask);

    #[inline(always)]
    fn splat(x: f32) -> Self {
        Triple(L::splat(x), L::splat(x), L::splat(x))
    }
    #[inline(always)]
    fn load(a: &[f32]) -> Self {
        Triple(
            L::load(a),
            L::load(&a[L::WIDTH..]),
            L::load(&a[2 * L::WIDTH..]),
        )
    }
    #[inline(always)]
    fn store(self, out: &mut [f32]) {
        self.0.store(out);
        self.1.store(&mut out[L::WIDTH..]);
        self.2.store(&mut out[2 * L::WIDTH..]);
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Triple(self.0.sqrt(), self.1.sqrt(), self.2.sqrt())
    }
    #[inline(always)]
    fn round(self) -> Self {
        Triple(self.0.round(), self.1.round(), self.2.round())
    }
    #[inline(always)]
    fn store_interleaved(x: Self, y: Self, z: Self, out: &mut [f32]) {
        L::store_interleaved(x.0, y.0, z.0, out);
        L::store_interleaved(x.1, y.1, z.1, &mut out[3 * L::WIDTH..]);
        L::store_interleaved(x.2, y.2, z.2, &mut out[6 * L::WIDTH..]);
    }
    #[inline(always)]
    fn transpose(rows: &[[f32; ROW]]) -> [Self; ROW] {
        let (a, b, c) = (
            L::transpose(rows),
            L::transpose(&rows[L::WIDTH..]),
            L::transpose(&rows[2 * L::WIDTH..]),
        );
        std::array::from_fn(|k| Triple(a[k], b[k], c[k]))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Triple(self.0.max(o.0), self.1.max(o.1), self.2.max(o.2))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Triple(self.0.abs(), self.1.abs(), self.2.abs())
    }
    #[inline(always)]
    fn all_zero(a: Self, b: Self, c: Self) -> Self::Mask {
        (
            L::all_zero(a.0, b.0, c.0),
            L::all_zero(a.1, b.1, c.1),
            L::all_zero(a.2, b.2, c.2),
        )
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Triple(self.0.min(o.0), self.1.min(o.1), self.2.min(o.2))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        (self.0.gt(o.0), self.1.gt(o.1), self.2.gt(o.2))
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        (self.0.ge(o.0), self.1.ge(o.1), self.2.ge(o.2))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        (self.0.eq(o.0), self.1.eq(o.1), self.2.eq(o.2))
    }
    #[inline(always)]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (L::and(a.0, b.0), L::and(a.1, b.1), L::and(a.2, b.2))
    }
    #[inline(always)]
    fn and_not(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (
            L::and_not(a.0, b.0),
            L::and_not(a.1, b.1),
            L::and_not(a.2, b.2),
        )
    }
    #[inline(always)]
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (L::or(a.0, b.0), L::or(a.1, b.1), L::or(a.2, b.2))
    }
    #[inline(always)]
    fn bits(m: Self::Mask) -> u32 {
        L::bits(m.0) | L::bits(m.1) << L::WIDTH | L::bits(m.2) << (2 * L::WIDTH)
    }
    /// One test of the three masks or-ed together (a whole group's bits take packing
    /// instructions that a branch on "some lane" does not need).
    #[inline(always)]
    fn any(m: Self::Mask) -> bool {
        L::any(L::or(L::or(m.0, m.1), m.2))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Triple(
            L::select(m.0, a.0, b.0),
            L::select(m.1, a.1, b.1),
            L::select(m.2, a.2, b.2),
        )
    }
    #[inline(always)]
    fn keep(m: Self::Mask, a: Self) -> Self {
        Triple(L::keep(m.0, a.0), L::keep(m.1, a.1), L::keep(m.2, a.2))
    }
    #[inline(always)]
    fn clear(m: Self::Mask, a: Self) -> Self {
        Triple(L::clear(m.0, a.0), L::clear(m.1, a.1), L::clear(m.2, a.2))
    }
    #[inline(always)]
    fn exponent_mantissa(self) -> (Self, Self) {
        let ((e0, m0), (e1, m1), (e2, m2)) = (
            self.0.exponent_mantissa(),
            self.1.exponent_mantissa(),
            self.2.exponent_mantissa(),
        );
        (Triple(e0, e1, e2), Triple(m0, m1, m2))
    }
    #[inline(always)]
    fn times_pow2(self, k: Self) -> Self {
        Triple(
            self.0.times_pow2(k.0),
            self.1.times_pow2(k.1),
            self.2.times_pow2(k.2),
        )
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Triple(
            self.0.mul_add(b.0, c.0),
            self.1.mul_add(b.1, c.1),
            self.2.mul_add(b.2, c.2),
        )
    }
}
