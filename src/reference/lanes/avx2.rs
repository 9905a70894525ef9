//! The lanes as one AVX2 register ([`Avx2`]), for CPUs that have it (detected at run
//! time). Each operation is the instruction that gives [`super::lane::Portable`]'s bits,
//! but `mul_add` in `Avx2<true>`, which is one fused multiply-add.
//!
//! Safety: an `Avx2<false>` value is made only inside `shade_all_avx2`, which runs only
//! after `is_x86_feature_detected!("avx2")`, and an `Avx2<true>` only inside
//! `shade_all_avx2_fma`, after the same check for AVX2 and FMA; so every intrinsic here
//! runs on a CPU with them.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Sub};

use super::lane::{ABOVE_SQRT_HALF, EIGHT, Lane, ROW};

/// Eight lanes in one 256-bit register; `FMA`: `mul_add` fused.
#[derive(Clone, Copy)]
pub(super) struct Avx2<const FMA: bool>(__m256);

/// Runs AVX or AVX2 intrinsics (see the module's safety note).
macro_rules! avx {
    ($e:expr) => {
        // SAFETY: Avx2 values exist only on CPUs with AVX2 (module docs).
        unsafe { $e }
    };
}

macro_rules! avx_op {
    ($trait:ident, $f:ident, $intrinsic:ident) => {
        impl<const FMA: bool> $trait for Avx2<FMA> {
            type Output = Avx2<FMA>;
            #[inline(always)]
            fn $f(self, o: Avx2<FMA>) -> Avx2<FMA> {
                Avx2(avx!($intrinsic(self.0, o.0)))
            }
        }
    };
}
avx_op!(Add, add, _mm256_add_ps);
avx_op!(Sub, sub, _mm256_sub_ps);
avx_op!(Mul, mul, _mm256_mul_ps);
avx_op!(Div, div, _mm256_div_ps);

impl<const FMA: bool> Lane for Avx2<FMA> {
    const WIDTH: usize = EIGHT;
    type Mask = __m256;

    #[inline(always)]
    fn splat(x: f32) -> Self {
        Avx2(avx!(_mm256_set1_ps(x)))
    }
    #[inline(always)]
    fn load(a: &[f32]) -> Self {
        Avx2(avx!(_mm256_loadu_ps(a[..EIGHT].as_ptr())))
    }
    #[inline(always)]
    fn store(self, out: &mut [f32]) {
        avx!(_mm256_storeu_ps(out[..EIGHT].as_mut_ptr(), self.0));
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Avx2(avx!(_mm256_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn round(self) -> Self {
        Avx2(avx!(_mm256_round_ps::<
            { _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC },
        >(self.0)))
    }
    #[inline(always)]
    fn store_interleaved(x: Self, y: Self, z: Self, out: &mut [f32]) {
        let out = &mut out[..3 * EIGHT];
        avx!({
            // Each of the three registers written: x, y and z each permuted by the same
            // indices (so that their lanes land where the register wants them), then
            // blended (bit i of the mask: lane i from the second operand).
            let permuted = |i: [i32; 8]| {
                let i = _mm256_setr_epi32(i[0], i[1], i[2], i[3], i[4], i[5], i[6], i[7]);
                (
                    _mm256_permutevar8x32_ps(x.0, i),
                    _mm256_permutevar8x32_ps(y.0, i),
                    _mm256_permutevar8x32_ps(z.0, i),
                )
            };
            // x0 y0 z0 x1 y1 z1 x2 y2
            let (x0, y0, z0) = permuted([0, 0, 0, 1, 1, 1, 2, 2]);
            let o0 = _mm256_blend_ps::<0b0010_0100>(_mm256_blend_ps::<0b1001_0010>(x0, y0), z0);
            // z2 x3 y3 z3 x4 y4 z4 x5
            let (x1, y1, z1) = permuted([2, 3, 3, 3, 4, 4, 4, 5]);
            let o1 = _mm256_blend_ps::<0b0100_1001>(_mm256_blend_ps::<0b0010_0100>(x1, y1), z1);
            // y5 z5 x6 y6 z6 x7 y7 z7
            let (x2, y2, z2) = permuted([5, 5, 6, 6, 6, 7, 7, 7]);
            let o2 = _mm256_blend_ps::<0b1001_0010>(_mm256_blend_ps::<0b0100_1001>(x2, y2), z2);
            _mm256_storeu_ps(out.as_mut_ptr(), o0);
            _mm256_storeu_ps(out[8..].as_mut_ptr(), o1);
            _mm256_storeu_ps(out[16..].as_mut_ptr(), o2);
        });
    }
    #[inline(always)]
    fn transpose(rows: &[[f32; ROW]]) -> [Self; ROW] {
        let rows = &rows[..EIGHT];
        let mut out = [Avx2(avx!(_mm256_setzero_ps())); ROW];
        // Four columns at a time: row i's in the low half and row i + 4's in the high
        // half of one register, then a 4 x 4 transpose within each half.
        for c in (0..ROW).step_by(4) {
            let x: [__m256; 4] = std::array::from_fn(|i| {
                avx!(_mm256_loadu2_m128(
                    rows[i + 4][c..c + 4].as_ptr(),
                    rows[i][c..c + 4].as_ptr()
                ))
            });
            avx!({
                let t0 = _mm256_unpacklo_ps(x[0], x[1]);
                let t1 = _mm256_unpackhi_ps(x[0], x[1]);
                let t2 = _mm256_unpacklo_ps(x[2], x[3]);
                let t3 = _mm256_unpackhi_ps(x[2], x[3]);
                out[c] = Avx2(_mm256_shuffle_ps::<0x44>(t0, t2));
                out[c + 1] = Avx2(_mm256_shuffle_ps::<0xee>(t0, t2));
                out[c + 2] = Avx2(_mm256_shuffle_ps::<0x44>(t1, t3));
                out[c + 3] = Avx2(_mm256_shuffle_ps::<0xee>(t1, t3));
            });
        }
        out
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Avx2(avx!(_mm256_max_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Avx2(avx!(_mm256_min_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Avx2(avx!(_mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0)))
    }
    /// One comparison of the three or-ed together: their magnitude bits are all zero
    /// exactly where the or's are, and then it is a zero, never a NaN.
    #[inline(always)]
    fn all_zero(a: Self, b: Self, c: Self) -> Self::Mask {
        avx!(_mm256_cmp_ps::<_CMP_EQ_OQ>(
            _mm256_or_ps(_mm256_or_ps(a.0, b.0), c.0),
            _mm256_setzero_ps()
        ))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        avx!(_mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0))
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        avx!(_mm256_cmp_ps::<_CMP_GE_OQ>(self.0, o.0))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        avx!(_mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0))
    }
    #[inline(always)]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        avx!(_mm256_and_ps(a, b))
    }
    #[inline(always)]
    fn and_not(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        avx!(_mm256_andnot_ps(b, a))
    }
    #[inline(always)]
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        avx!(_mm256_or_ps(a, b))
    }
    #[inline(always)]
    fn bits(m: Self::Mask) -> u32 {
        avx!(_mm256_movemask_ps(m)) as u32
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Avx2(avx!(_mm256_blendv_ps(b.0, a.0, m)))
    }
    // A mask is a comparison's (every bit of a lane set or clear) or an and, and-not or
    // or of such: and-ing with it is the select, and LLVM, which cannot always tell (a
    // mask kept across a branch), would otherwise select by the sign bit alone, with an
    // integer compare and an integer and, each a cycle between the domains (docs/cpu.md).
    #[inline(always)]
    fn keep(m: Self::Mask, a: Self) -> Self {
        Avx2(avx!(_mm256_and_ps(m, a.0)))
    }
    #[inline(always)]
    fn clear(m: Self::Mask, a: Self) -> Self {
        Avx2(avx!(_mm256_andnot_ps(m, a.0)))
    }
    #[inline(always)]
    fn exponent_mantissa(self) -> (Self, Self) {
        avx!({
            let bits = _mm256_castps_si256(self.0);
            let e =
                _mm256_srai_epi32::<23>(_mm256_sub_epi32(bits, _mm256_set1_epi32(ABOVE_SQRT_HALF)));
            let m = _mm256_sub_epi32(bits, _mm256_slli_epi32::<23>(e));
            (Avx2(_mm256_cvtepi32_ps(e)), Avx2(_mm256_castsi256_ps(m)))
        })
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        if FMA {
            Avx2(avx!(_mm256_fmadd_ps(self.0, b.0, c.0)))
        } else {
            self * b + c
        }
    }
    #[inline(always)]
    fn times_pow2(self, k: Self) -> Self {
        avx!({
            let k = _mm256_cvttps_epi32(k.0);
            let half = _mm256_srai_epi32::<1>(k);
            let two_to = |k| {
                _mm256_castsi256_ps(_mm256_slli_epi32::<23>(_mm256_add_epi32(
                    k,
                    _mm256_set1_epi32(127),
                )))
            };
            let first = _mm256_mul_ps(self.0, two_to(half));
            Avx2(_mm256_mul_ps(first, two_to(_mm256_sub_epi32(k, half))))
        })
    }
}
