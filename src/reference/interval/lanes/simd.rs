//! Four f64 lanes in one AVX2 register, with the scalar semantics `arith` needs: IEEE
//! `+ - * / sqrt` (the same bits as scalar f64), `f64::min`/`max` as Rust lowers them
//! (a NaN operand is skipped), comparisons that are false for NaN, `as f32` rounding, and
//! the bit steps of `next_up`/`next_down`. Every function needs AVX2; the module is
//! compiled only for x86_64 and entered only where the CPU has AVX2.

use std::arch::x86_64::*;

/// Four f64.
#[derive(Clone, Copy, Debug)]
pub(super) struct D4(__m256d);

/// Four lane flags (all bits set or clear, as AVX comparisons give them).
#[derive(Clone, Copy)]
pub(super) struct M4(__m256d);

/// Four f32 (the `as f32` of four f64).
#[derive(Clone, Copy)]
struct S4(__m128);

impl D4 {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn splat(x: f64) -> D4 {
        D4(_mm256_set1_pd(x))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn from_array(a: [f64; 4]) -> D4 {
        D4(_mm256_setr_pd(a[0], a[1], a[2], a[3]))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn to_array(self) -> [f64; 4] {
        let mut a = [0.0; 4];
        // SAFETY: `a` holds four f64; the store is unaligned.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }

    /// Exactly widened f32 lanes.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn from_f32(a: [f32; 4]) -> D4 {
        D4(_mm256_cvtps_pd(_mm_setr_ps(a[0], a[1], a[2], a[3])))
    }

    /// `f(lane)` for each lane (a library call such as `f64::log2`).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn map(self, f: impl Fn(f64) -> f64) -> D4 {
        D4::from_array(self.to_array().map(f))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn add(self, o: D4) -> D4 {
        D4(_mm256_add_pd(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn sub(self, o: D4) -> D4 {
        D4(_mm256_sub_pd(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn mul(self, o: D4) -> D4 {
        D4(_mm256_mul_pd(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn div(self, o: D4) -> D4 {
        D4(_mm256_div_pd(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn sqrt(self) -> D4 {
        D4(_mm256_sqrt_pd(self.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn neg(self) -> D4 {
        D4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn abs(self) -> D4 {
        D4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0))
    }

    /// `self.min(o)` as Rust's `f64::min` compiles on x86 (`minnum`): `o` where `self` is
    /// NaN, else `minpd(o, self)`, which gives `self` where `o` is NaN or the two are equal.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn min(self, o: D4) -> D4 {
        let m = _mm256_min_pd(o.0, self.0);
        D4(_mm256_blendv_pd(m, o.0, self.is_nan().0))
    }

    /// `self.max(o)`, as [`D4::min`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn max(self, o: D4) -> D4 {
        let m = _mm256_max_pd(o.0, self.0);
        D4(_mm256_blendv_pd(m, o.0, self.is_nan().0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn is_nan(self) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_UNORD_Q>(self.0, self.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn is_finite(self) -> M4 {
        self.abs().lt(D4::splat(f64::INFINITY))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn lt(self, o: D4) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn le(self, o: D4) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn gt(self, o: D4) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn ge(self, o: D4) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_GE_OQ>(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn eq(self, o: D4) -> M4 {
        M4(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0))
    }

    /// `as f32`: round to nearest, overflow to an infinity.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn to_f32(self) -> S4 {
        S4(_mm256_cvtpd_ps(self.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn bits(self) -> __m256i {
        _mm256_castpd_si256(self.0)
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn from_bits(b: __m256i) -> D4 {
        D4(_mm256_castsi256_pd(b))
    }

    /// `f64::next_up`: +1 bit step for x >= +0 (as bits), -1 below, the smallest
    /// subnormal from either zero; NaN and +inf stay.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn next_up(self) -> D4 {
        self.step(1, f64::INFINITY)
    }

    /// `f64::next_down`, as [`D4::next_up`] the other way.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn next_down(self) -> D4 {
        self.step(-1, f64::NEG_INFINITY)
    }

    /// One step of `dir` (+1 up, -1 down), `end` the infinity that stays.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn step(self, dir: i64, end: f64) -> D4 {
        let bits = self.bits();
        let abs = _mm256_and_si256(bits, _mm256_set1_epi64x(0x7fff_ffff_ffff_ffff));
        let non_negative = _mm256_cmpeq_epi64(bits, abs);
        // Up: +1 where non-negative, -1 where negative; down the other way.
        let one = _mm256_set1_epi64x(1);
        let plus = _mm256_add_epi64(bits, one);
        let minus = _mm256_sub_epi64(bits, one);
        let (when_non_negative, when_negative) = if dir > 0 {
            (plus, minus)
        } else {
            (minus, plus)
        };
        let stepped = _mm256_blendv_epi8(when_negative, when_non_negative, non_negative);
        let zero = _mm256_cmpeq_epi64(abs, _mm256_setzero_si256());
        let tiny = if dir > 0 {
            _mm256_set1_epi64x(1)
        } else {
            _mm256_set1_epi64x(0x8000_0000_0000_0001_u64 as i64)
        };
        let next = D4::from_bits(_mm256_blendv_epi8(stepped, tiny, zero));
        let keep = self.is_nan().or(self.eq(D4::splat(end)));
        D4::select(keep, self, next)
    }

    /// `then` where `m`, else `otherwise`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn select(m: M4, then: D4, otherwise: D4) -> D4 {
        D4(_mm256_blendv_pd(otherwise.0, then.0, m.0))
    }

    /// The f64 bits of `self` with only the exponent field, less 23 (`arith::ulp`'s
    /// spacing of a normal f32 `self`).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn f32_spacing(self) -> D4 {
        let e = _mm256_and_si256(self.bits(), _mm256_set1_epi64x(0x7ff0_0000_0000_0000));
        D4::from_bits(_mm256_sub_epi64(e, _mm256_set1_epi64x(23 << 52)))
    }

    /// Mirrors `arith::f32_floor`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn f32_floor(self) -> D4 {
        let f = self.to_f32();
        let d = f.to_f64();
        D4::select(d.gt(self), f.below().to_f64(), d)
    }

    /// Mirrors `arith::f32_floor_below`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn f32_floor_below(self) -> D4 {
        let f = self.to_f32();
        let d = f.to_f64();
        D4::select(d.ge(self), f.below().to_f64(), d)
    }

    /// Mirrors `arith::f32_ceil`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn f32_ceil(self) -> D4 {
        self.neg().f32_floor().neg()
    }
}

impl S4 {
    #[inline]
    #[target_feature(enable = "avx2")]
    fn to_f64(self) -> D4 {
        D4(_mm256_cvtps_pd(self.0))
    }

    /// Mirrors `arith::f32_below`: one bit step down for f > 0, one up (in magnitude)
    /// otherwise, the negative smallest subnormal from either zero.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn below(self) -> S4 {
        let b = _mm_castps_si128(self.0);
        let one = _mm_set1_epi32(1);
        let positive = _mm_castps_si128(_mm_cmp_ps::<_CMP_GT_OQ>(self.0, _mm_setzero_ps()));
        let stepped = _mm_blendv_epi8(_mm_add_epi32(b, one), _mm_sub_epi32(b, one), positive);
        let zero = _mm_castps_si128(_mm_cmp_ps::<_CMP_EQ_OQ>(self.0, _mm_setzero_ps()));
        let r = _mm_blendv_epi8(stepped, _mm_set1_epi32(0x8000_0001_u32 as i32), zero);
        S4(_mm_castsi128_ps(r))
    }
}

impl M4 {
    /// Whether every lane is set.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn all(self) -> bool {
        _mm256_movemask_pd(self.0) == 0b1111
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn and(self, o: M4) -> M4 {
        M4(_mm256_and_pd(self.0, o.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn or(self, o: M4) -> M4 {
        M4(_mm256_or_pd(self.0, o.0))
    }

    /// `self & !o`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn and_not(self, o: M4) -> M4 {
        M4(_mm256_andnot_pd(o.0, self.0))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn not(self) -> M4 {
        M4(_mm256_xor_pd(
            self.0,
            _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
        ))
    }
}
