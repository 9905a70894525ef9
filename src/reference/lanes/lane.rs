//! Eight f32 lanes: what the Phong mirror and `pow` need of them ([`Lane`]), and the
//! portable implementation ([`Portable`]), an array of eight that LLVM vectorises for
//! the build's target (SSE2 on x86-64: two 128-bit halves per operation).
//!
//! Every implementation gives the same bits (but the fused `mul_add` of
//! [`super::Isa::Avx2Fma`]): IEEE add, sub, mul, div and sqrt per lane;
//! `max` and `min` as x86's `maxps`/`minps` (`a > b ? a : b`, `a < b ? a : b`);
//! comparisons false on NaN.

use std::ops::{Add, Div, Mul, Sub};

use super::LANES;

/// Eight f32 lanes and their conditions.
pub(super) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// Eight lane conditions.
    type Mask: Copy;

    fn splat(x: f32) -> Self;
    fn from_array(a: [f32; LANES]) -> Self;
    fn to_array(self) -> [f32; LANES];
    fn sqrt(self) -> Self;
    /// `self > o ? self : o` per lane.
    fn max(self, o: Self) -> Self;
    /// `self < o ? self : o` per lane.
    fn min(self, o: Self) -> Self;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    /// `a && b` per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `a && !b` per lane.
    fn and_not(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Bit i set where lane i's condition holds.
    fn bits(m: Self::Mask) -> u8;
    /// `a` where the condition holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// For normal positive lanes, `(e, m)` with `self = 2^e m`, m in [1, 2), e as f32.
    fn exponent_mantissa(self) -> (Self, Self);
    /// `self * 2^k` for lanes of `k` integers in [-126, 127].
    fn times_pow2(self, k: Self) -> Self;
    /// `self * b + c`: two roundings (the product, then the sum), except in lanes that
    /// fuse them (`Avx2<true>`, [`super::Isa::Avx2Fma`]), where it rounds once.
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
}

/// The portable lanes: an array the compiler vectorises.
#[derive(Clone, Copy)]
pub(super) struct Portable([f32; LANES]);

impl Portable {
    #[inline(always)]
    fn zip(self, o: Portable, f: impl Fn(f32, f32) -> f32) -> Portable {
        Portable(std::array::from_fn(|i| f(self.0[i], o.0[i])))
    }

    #[inline(always)]
    fn test(self, o: Portable, f: impl Fn(f32, f32) -> bool) -> [bool; LANES] {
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
fn two_to(k: f32) -> f32 {
    f32::from_bits(((k as i32 + 127) as u32) << 23)
}

impl Lane for Portable {
    type Mask = [bool; LANES];

    #[inline(always)]
    fn splat(x: f32) -> Self {
        Portable([x; LANES])
    }
    #[inline(always)]
    fn from_array(a: [f32; LANES]) -> Self {
        Portable(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f32; LANES] {
        self.0
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Portable(self.0.map(f32::sqrt))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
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
    fn le(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a <= b)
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
    fn bits(m: Self::Mask) -> u8 {
        m.iter().rev().fold(0, |b, &m| (b << 1) | u8::from(m))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Portable(std::array::from_fn(|i| if m[i] { a.0[i] } else { b.0[i] }))
    }
    #[inline(always)]
    fn exponent_mantissa(self) -> (Self, Self) {
        let e = self.0.map(|x| ((x.to_bits() >> 23) & 0xff) as i32 - 127);
        let m = self
            .0
            .map(|x| f32::from_bits((x.to_bits() & 0x007f_ffff) | 0x3f80_0000));
        (Portable(e.map(|e| e as f32)), Portable(m))
    }
    #[inline(always)]
    fn times_pow2(self, k: Self) -> Self {
        self.zip(k, |x, k| x * two_to(k))
    }
}
