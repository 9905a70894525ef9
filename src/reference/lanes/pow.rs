//! `pow` in the lanes: `exp2(y * log2(x))`, a polynomial for each, within WGSL's accuracy
//! rule for pow (that of `exp2(y * log2(x))`: log2 to 2^-21 absolute on [0.5, 2] and
//! 3 ULP elsewhere, then exp2 to 3 + 2|t| ULP). Here log2 is within about 2 ULP, the
//! product rounds once and exp2 is within about 2 ULP; `tests` check every result against
//! [`crate::reference::interval::pow`].

use super::lane::Lane;

/// Below this power of two, [`pow`] may give 0 for a result.
const NEGLIGIBLE_BELOW: f32 = -100.0;

/// `x^y` in the lanes where `active` holds, for x > 0 and finite y there; the other lanes
/// get unspecified values (callers mask them) and do not change the active lanes' bits.
/// Except in the active lanes whose `y log2(x)` is at most [`NEGLIGIBLE_BELOW`] (so x^y
/// <= 2^-100 (1 + 2^-22)), where `negligible` (called only where there are such lanes)
/// says the result cannot change what the caller does with it: those get 0, unless some
/// such lane is not negligible, and then every lane gets its power. The point is speed
/// with the same bits: a multiplication whose result is subnormal takes a microcode
/// assist on x86 cores (measured: `docs/cpu.md`), and exp2's 2^k scaling is one
/// where the result is this small.
#[inline(always)]
pub(super) fn pow<L: Lane>(x: L, y: L, active: L::Mask, negligible: impl FnOnce() -> L::Mask) -> L {
    let t = y * log2(x, active);
    let tiny = L::and(L::splat(NEGLIGIBLE_BELOW).ge(t), active);
    // Every tiny lane negligible: 0 there, and exp2 scales them by 2^0 instead.
    if L::any(tiny) && !L::any(L::and_not(tiny, negligible())) {
        return L::clear(tiny, exp2(L::clear(tiny, t)));
    }
    exp2(t)
}

/// log2 of a positive finite f32 in the `active` lanes, subnormals included: x = 2^e m with m in
/// [sqrt(1/2), sqrt(2)] ([`Lane::exponent_mantissa`]), and
/// log2(m) = (2 / ln 2) s (1 + s^2/3 + s^4/5 + s^6/7 + s^8/9)
/// with s = (m - 1) / (m + 1), |s| <= 0.172, the series truncated below 2^-27 relative.
/// m - 1 is exact, so the result is accurate relative to log2(m) near m = 1.
#[inline(always)]
fn log2<L: Lane>(x: L, active: L::Mask) -> L {
    let one = L::splat(1.0);
    // Subnormals times 2^23 are normal; the branch (rarely taken: R.V below 2^-126)
    // keeps the scaling out of the common case's instructions. Only active lanes count:
    // an inactive lane's R.V is often <= 0, and took the branch in 28% of the 4-point
    // scene's pows before they were left out (`docs/cpu.md`).
    let small = L::and(L::splat(f32::MIN_POSITIVE).gt(x), active);
    let (e, m) = if !L::any(small) {
        x.exponent_mantissa()
    } else {
        let (e, m) = L::select(small, x * L::splat(8_388_608.0), x).exponent_mantissa();
        (e - L::keep(small, L::splat(23.0)), m)
    };
    let f = m - one;
    let s = f / (L::splat(2.0) + f);
    let s2 = s * s;
    let c = |k: f32| L::splat(1.0 / k);
    // 1 + s2 (c3 + c5 s2 + s4 (c7 + c9 s2)): Estrin's scheme inside, as multiply-adds.
    let s4 = s2 * s2;
    let q = s4.mul_add(s2.mul_add(c(9.0), c(7.0)), s2.mul_add(c(5.0), c(3.0)));
    let p = s2.mul_add(q, one);
    (L::splat(2.0 * std::f32::consts::LOG2_E) * s).mul_add(p, e)
}

/// 2^t: t = k + r with k = round(t) and |r| <= 1/2 (exact), 2^r by its Taylor polynomial
/// of degree 7 (truncated below 2^-27 relative), times 2^k ([`Lane::times_pow2`], which
/// rounds once), so results overflow to infinity and underflow through the subnormals
/// to 0.
#[inline(always)]
fn exp2<L: Lane>(t: L) -> L {
    // ln(2)^n / n!, n = 1..=7.
    const C: [f32; 7] = [
        std::f32::consts::LN_2,
        0.240_226_5,
        0.055_504_11,
        0.009_618_129,
        0.001_333_355_8,
        0.000_154_035_3,
        0.000_015_252_734,
    ];
    let c = |i: usize| L::splat(C[i]);
    let t = t.max(L::splat(-152.0)).min(L::splat(130.0));
    let k = t.round();
    let r = t - k;
    // 1 + r (C0 + C1 r + ... + C6 r^6): Estrin's scheme inside (a shorter chain than
    // Horner's rule), as multiply-adds.
    let r2 = r * r;
    let r4 = r2 * r2;
    let lo = c(3).mul_add(r, c(2)).mul_add(r2, c(1).mul_add(r, c(0)));
    let hi = c(6).mul_add(r2, c(5).mul_add(r, c(4)));
    let p = hi.mul_add(r4, lo).mul_add(r, L::splat(1.0));
    p.times_pow2(k)
}

#[cfg(test)]
mod tests {
    use super::super::lane::{EIGHT as LANES, Portable};
    use super::*;
    use crate::reference::interval::{self, Interval};

    /// `pow(x, y)` on lanes `L`, in the lanes where `active` holds.
    fn on<L: Lane>(x: [f32; LANES], y: [f32; LANES], active: [bool; LANES]) -> [f32; LANES] {
        let mut p = [0.0; LANES];
        let active = L::load(&active.map(|a| if a { 1.0 } else { 0.0 })).gt(L::splat(0.0));
        // No lane negligible: every power computed, down to the subnormals.
        let none = || L::splat(0.0).gt(L::splat(0.0));
        pow(L::load(&x), L::load(&y), active, none).store(&mut p);
        p
    }

    /// [`on`] on the portable lanes, and on AVX2 where the CPU has it (the same bits).
    fn pow_in(x: [f32; LANES], y: [f32; LANES], active: [bool; LANES]) -> [f32; LANES] {
        let p = on::<Portable>(x, y, active);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            #[target_feature(enable = "avx2")]
            fn on_avx2(x: [f32; LANES], y: [f32; LANES], a: [bool; LANES]) -> [f32; LANES] {
                on::<super::super::avx2::Avx2<false>>(x, y, a)
            }
            // SAFETY: the CPU has AVX2.
            let q = unsafe { on_avx2(x, y, active) };
            assert_eq!(
                p.map(f32::to_bits),
                q.map(f32::to_bits),
                "pow({x:?}, {y:?})"
            );
        }
        p
    }

    /// `pow(x, y)` in every lane, on every instruction set.
    fn pow8(x: f32, y: [f32; LANES]) -> [f32; LANES] {
        pow_in([x; LANES], y, [true; LANES])
    }

    #[test]
    fn inactive_lanes_leave_the_active_ones_alone() {
        // Inactive lanes hold what R.V holds there (zero, negative); the active ones
        // normal and subnormal bases, which must come out as when every lane is active.
        let tiny = 2f32.powi(-140);
        let x = [0.5, -0.25, tiny, 0.0, 0.9, -1.0, 3.0e-39, -0.0];
        let y = [2.0, 3.0, 0.5, 1.0, 32.0, 2.0, 0.25, 5.0];
        let active = x.map(|x| x > 0.0);
        let got = pow_in(x, y, active);
        for i in (0..LANES).filter(|&i| active[i]) {
            let alone = pow8(x[i], [y[i]; LANES])[0];
            assert_eq!(
                got[i].to_bits(),
                alone.to_bits(),
                "lane {i}: pow({}, {})",
                x[i],
                y[i]
            );
        }
        assert_eq!(got[2], 2f32.powi(-70));
    }

    #[test]
    fn lane_pow_lies_in_the_wgsl_interval_and_near_libm() {
        // Bases over (0, 1.0001]: every 4099th f32, dense near 1 where R.V usually lies;
        // exponents from 2^-10 to the input domain's 1e6.
        let bases = (1u32..1.0001f32.to_bits())
            .step_by(4099)
            .map(f32::from_bits);
        let exponents: Vec<f32> = (0..=80)
            .map(|k| 2f32.powf(k as f32 / 4.0 - 10.0))
            .chain([1.0e6])
            .collect();
        // ULP from libm, against 1 + |y log2 x|: f32's rounding of y log2 x is multiplied
        // by that in the result.
        let mut worst = 0f64;
        for x in bases {
            for chunk in exponents.chunks(LANES) {
                let y = std::array::from_fn(|i| chunk[i.min(chunk.len() - 1)]);
                for (&y, p) in chunk.iter().zip(pow8(x, y)) {
                    let allowed =
                        interval::pow(Interval::exact(x.into()), Interval::exact(y.into()));
                    assert!(
                        x < f32::MIN_POSITIVE || allowed.contains(p.into()),
                        "pow({x:e}, {y:e}) = {p:e} outside {allowed:?}"
                    );
                    let libm = x.powf(y);
                    if libm >= f32::MIN_POSITIVE {
                        let t = (f64::from(y) * f64::from(x).log2()).abs();
                        let ulp = f64::from(p.to_bits().abs_diff(libm.to_bits()));
                        worst = worst.max(ulp / (1.0 + t));
                    }
                }
            }
        }
        assert!(worst <= 3.0, "{worst} ULP per 1 + |y log2 x| from libm");
        println!("lane pow: at most {worst:.2} (1 + |y log2 x|) ULP from libm's powf");
    }

    /// exp2's rounding: ties to even, on the portable lanes (adding and subtracting
    /// 1.5 * 2^23) as in AVX2's one instruction, over exp2's range. They differ only in
    /// the sign of a zero (for -0.5 <= t <= -0.0), which exp2 does not see: its results
    /// are the same bits.
    #[test]
    fn round_takes_ties_to_even_and_exp2_agrees_on_every_isa() {
        let ts: Vec<f32> = (-152 * 8..=130 * 8)
            .map(|i| i as f32 / 8.0)
            .chain([0.49999997, -0.49999997, 2.5000002, 1e-30, -0.0])
            .collect();
        for chunk in ts.chunks(LANES) {
            let t: [f32; LANES] = std::array::from_fn(|i| chunk[i.min(chunk.len() - 1)]);
            let (mut k, mut p) = ([0.0; LANES], [0.0; LANES]);
            Portable::load(&t).round().store(&mut k);
            exp2(Portable::load(&t)).store(&mut p);
            for (t, k) in t.iter().zip(k) {
                assert_eq!(k, t.round_ties_even(), "{t}");
            }
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                #[target_feature(enable = "avx2")]
                fn on_avx2(t: [f32; LANES]) -> ([f32; LANES], [f32; LANES]) {
                    let (mut k, mut p) = ([0.0; LANES], [0.0; LANES]);
                    let t = super::super::avx2::Avx2::<false>::load(&t);
                    t.round().store(&mut k);
                    exp2(t).store(&mut p);
                    (k, p)
                }
                // SAFETY: the CPU has AVX2.
                let (k2, p2) = unsafe { on_avx2(t) };
                assert_eq!(k, k2, "{t:?}");
                assert_eq!(p.map(f32::to_bits), p2.map(f32::to_bits), "{t:?}");
            }
        }
    }

    #[test]
    fn lane_pow_overflows_underflows_and_keeps_exact_powers() {
        let got = pow8(0.5, [1.0, 2.0, 10.0, 126.0, 149.0, 151.0, 1000.0, 0.0]);
        assert_eq!(
            got,
            [
                0.5,
                0.25,
                1.0 / 1024.0,
                2f32.powi(-126),
                2f32.powi(-149),
                0.0,
                0.0,
                1.0
            ]
        );
        assert_eq!(pow8(2.0, [127.0; LANES])[0], 2f32.powi(127));
        assert_eq!(pow8(2.0, [128.0; LANES])[0], f32::INFINITY);
        // A subnormal base: 2^-140 squared underflows, its square root does not.
        let tiny = 2f32.powi(-140);
        assert_eq!(pow8(tiny, [0.5; LANES])[0], 2f32.powi(-70));
        assert_eq!(pow8(tiny, [2.0; LANES])[0], 0.0);
    }
}
