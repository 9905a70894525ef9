// phongkit variant `stable`: formulations that stay accurate at extreme scales.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`stable`).
//
// Goal: for any finite input (|v| up to f32::MAX, down to the smallest normal f32),
// directions and distances carry f32 relative accuracy, so scenes scaled by 10^k,
// k in [-30, 30], shade like the unscaled scene.

// The largest absolute component of v.
fn phong_stable_max_abs(v: vec3f) -> f32 {
    let a = abs(v);
    return max(max(a.x, a.y), a.z);
}

// |v| as m |v / m| with m the largest component: v / m has components in [-1, 1], so
// neither dot(v, v) overflowing (|v| > 1.8e19) nor underflowing (|v| < 1.1e-19) loses it.
// (`select`s, not branches, here and below: see `phong_safe_normalize` in phong.wgsl.)
fn phong_length(v: vec3f) -> f32 {
    let m = phong_stable_max_abs(v);
    return select(0.0, m * length(v / m), m >= 1.17549435e-38);
}

// v / |v| computed on v / m, or zero when every component is below the smallest normal
// f32 (subnormal inputs are flushed by some GPUs and give no direction).
fn phong_safe_normalize(v: vec3f) -> vec3f {
    let m = phong_stable_max_abs(v);
    let s = v / m;
    return select(vec3f(0.0), s / length(s), m >= 1.17549435e-38);
}

// 1 / (c + l d + q d^2) without forming d^2: past d = 1 it is (1/d) / (c/d + l + q d),
// which overflows only where the true factor is below the smallest f32.
fn phong_attenuation(distance: f32, coefficients: vec3f) -> f32 {
    let c = coefficients;
    if (distance <= 1.0) {
        return 1.0 / max(c.x + (c.y + c.z * distance) * distance, 1.17549435e-38);
    }
    return (1.0 / distance) / max(c.x / distance + c.y + c.z * distance, 1.17549435e-38);
}
