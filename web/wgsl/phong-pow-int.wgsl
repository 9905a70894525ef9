// phongkit variant `pow-int`: wgsl/phong.wgsl with phong_pow_int_squaring, phong_pow replaced by wgsl/variants/pow_int.wgsl.
// Composed by phongkit (`phongkit export --variant pow-int --target wgsl`); do not edit.
// phongkit: Phong lighting, the single source of the lighting maths.
//
// The model is specified in docs/model.md. This file holds structs and pure
// functions only (no bindings, no entry point), so a renderer can prepend it to its own
// shader. Every library name starts with `phong_` or `Phong`.
//
// Every copy of these formulas mirrors this file operation by operation; change them
// together (the tests that hold each to this file are named):
// - src/reference/mod.rs: the f32 reference and the f64 oracle, one macro body
//   (conformance on lavapipe, tests/golden.rs, tests/properties.rs);
// - src/reference/lanes/: the f32 reference eight fragments at a time in SIMD lanes
//   (bit-identical to the scalar reference: conform/tests/suite/library_fixtures.rs);
// - src/reference/interval/: the interval evaluator, each operation under WGSL's
//   accuracy rules (the interval verdict; fuzz targets differential and interval_ops);
// - src/reference/variants.rs: the variants' replacement functions
//   (conform/tests/suite/variants.rs);
// - src/specialise/plan.rs: the CPU side of generated scene shaders
//   (conform/tests/suite/specialisation.rs).
// conform/src/bench/baseline.wgsl is not a copy: a hand-written measuring stick for benchmarks.
//
// Conventions: every colour is linear RGB; `*` between colours is per channel.
// Vectors passed to `phong_diffuse` and `phong_specular` must be unit length (or zero);
// the per-light functions normalise their inputs themselves, safely.

struct PhongMaterial {
    ambient: vec3f,
    diffuse: vec3f,
    specular: vec3f,
    shininess: f32,
}

struct PhongDirectionalLight {
    // The direction the light travels, from the light into the scene.
    direction: vec3f,
    color: vec3f,
    specular: vec3f,
}

struct PhongPointLight {
    position: vec3f,
    color: vec3f,
    specular: vec3f,
    // (constant, linear, quadratic): attenuation = 1 / (c + l d + q d^2).
    attenuation: vec3f,
}

struct PhongSpotLight {
    position: vec3f,
    // Where the spot points.
    direction: vec3f,
    color: vec3f,
    specular: vec3f,
    attenuation: vec3f,
    // Cosines of the inner and outer cut-off angles (cos_inner >= cos_outer).
    cos_inner: f32,
    cos_outer: f32,
}

// v / |v|, or the zero vector when v is zero, so that every term using it is 0.
// "Zero" includes |v| < sqrt(smallest normal f32) = 1.0842022e-19: there dot(v, v) is
// subnormal (or flushed to 0 by the GPU) and the direction it gives is not unit length.
// A `select`, not a branch: both sides are cheap, and a branch on a value that comes only
// from a uniform (a light's direction) makes drivers that inline such uniforms (Mesa's
// lavapipe) recompile the shader whenever it is bound (docs/specialisation.md).
fn phong_safe_normalize(v: vec3f) -> vec3f {
    let len = length(v);
    return select(vec3f(0.0), v / len, len >= 1.0842022e-19);
}

// |v|. Its own function so that a variant can replace it (wgsl/variants/stable.wgsl).
fn phong_length(v: vec3f) -> f32 {
    return length(v);
}


// I_a = i_a * k_a.
fn phong_ambient(ambient_light: vec3f, m: PhongMaterial) -> vec3f {
    return ambient_light * m.ambient;
}

// I_d = k_d * max(N.L, 0) * i_d, with unit (or zero) n and l.
fn phong_diffuse(n: vec3f, l: vec3f, kd: vec3f, light_color: vec3f) -> vec3f {
    let n_dot_l = max(dot(n, l), 0.0);
    return kd * light_color * n_dot_l;
}

// I_s = k_s * (R.V)^shininess * i_s with R = 2 (N.L) N - L, for unit (or zero) n, l, v.
// Exactly 0 when the light is behind the surface (N.L <= 0) or the reflection points
// away from the viewer (R.V <= 0): pow never sees 0 or a negative base.
fn phong_specular(n: vec3f, l: vec3f, v: vec3f, ks: vec3f, shininess: f32, light_specular: vec3f) -> vec3f {
    let n_dot_l = dot(n, l);
    if (n_dot_l <= 0.0) {
        return vec3f(0.0);
    }
    let r = 2.0 * n_dot_l * n - l;
    let r_dot_v = dot(r, v);
    if (r_dot_v <= 0.0) {
        return vec3f(0.0);
    }
    return ks * light_specular * phong_pow(r_dot_v, shininess);
}

// 1 / (c + l d + q d^2). The denominator is kept at or above the smallest normal f32, so
// the factor stays finite when d^2 underflows with c = 0.
fn phong_attenuation(distance: f32, coefficients: vec3f) -> f32 {
    let denominator = coefficients.x + coefficients.y * distance + coefficients.z * distance * distance;
    return 1.0 / max(denominator, 1.17549435e-38);
}

// theta = -L . aim, the cosine between the spot's aim and the direction from the light
// to the fragment, for the unit vector l from the fragment to the light.
fn phong_spot_theta(light: PhongSpotLight, l: vec3f) -> f32 {
    return dot(-l, phong_safe_normalize(light.direction));
}

// A hard-edged cone: 1 when theta >= cos_outer, else 0.
fn phong_spot_cone_hard(theta: f32, cos_outer: f32) -> f32 {
    return select(0.0, 1.0, theta >= cos_outer);
}

// A smooth cone: 1 inside the inner cone, 0 outside the outer cone, linear in the cosine
// between them. Needs cos_inner > cos_outer.
fn phong_spot_cone_smooth(theta: f32, cos_inner: f32, cos_outer: f32) -> f32 {
    return clamp((theta - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
}

// The spot cone for the unit vector l from the fragment to the light: smooth between the
// cut-offs, or a hard edge when the two cut-offs are equal. A `select` of both cones
// (the smooth one's division by zero on a hard edge is discarded), not a branch on the
// light's uniform cut-offs: see `phong_safe_normalize`.
fn phong_spot_factor(light: PhongSpotLight, l: vec3f) -> f32 {
    let theta = phong_spot_theta(light, l);
    let hard = phong_spot_cone_hard(theta, light.cos_outer);
    let soft = phong_spot_cone_smooth(theta, light.cos_inner, light.cos_outer);
    return select(soft, hard, light.cos_inner <= light.cos_outer);
}

// Diffuse + specular of one directional light, unclamped.
fn phong_directional(light: PhongDirectionalLight, m: PhongMaterial, normal: vec3f, view_dir: vec3f) -> vec3f {
    let n = phong_safe_normalize(normal);
    let v = phong_safe_normalize(view_dir);
    let l = phong_safe_normalize(-light.direction);
    return phong_diffuse(n, l, m.diffuse, light.color) + phong_specular(n, l, v, m.specular, m.shininess, light.specular);
}

// Diffuse + specular of one point light at `position`, attenuated, unclamped.
// A light exactly at the fragment contributes nothing.
fn phong_point(light: PhongPointLight, m: PhongMaterial, position: vec3f, normal: vec3f, view_dir: vec3f) -> vec3f {
    let n = phong_safe_normalize(normal);
    let v = phong_safe_normalize(view_dir);
    let to_light = light.position - position;
    let l = phong_safe_normalize(to_light);
    let attenuation = phong_attenuation(phong_length(to_light), light.attenuation);
    return attenuation * (phong_diffuse(n, l, m.diffuse, light.color) + phong_specular(n, l, v, m.specular, m.shininess, light.specular));
}

// Diffuse + specular of one spot light at `position`, attenuated and shaped by its cone,
// unclamped.
fn phong_spot(light: PhongSpotLight, m: PhongMaterial, position: vec3f, normal: vec3f, view_dir: vec3f) -> vec3f {
    let n = phong_safe_normalize(normal);
    let v = phong_safe_normalize(view_dir);
    let to_light = light.position - position;
    let l = phong_safe_normalize(to_light);
    let factor = phong_spot_factor(light, l) * phong_attenuation(phong_length(to_light), light.attenuation);
    return factor * (phong_diffuse(n, l, m.diffuse, light.color) + phong_specular(n, l, v, m.specular, m.shininess, light.specular));
}

// The final colour, clamped to [0, 1] per channel.
fn phong_saturate(color: vec3f) -> vec3f {
    return clamp(color, vec3f(0.0), vec3f(1.0));
}

// phongkit variant `pow-int`: no pow for the specular exponent.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`pow_int`).
//
// An integer shininess (1 to 65535, the usual case: 8, 32, 128) takes repeated squaring,
// at most 16 squarings and 16 multiplications, accurate to a few ULP per multiplication.
// Any other shininess takes Schlick's rational approximation (Schlick 1994,
// "A Customizable Reflectance Model for Everyday Rendering"):
// x^e ~ x / (e - e x + x), exact at x = 0 and x = 1, with a wider highlight tail.

// x^n by repeated squaring, n < 2^16: a fixed 16 rounds, each multiplying in the base
// where n has a bit (the rounds past n's top bit change nothing). Fixed, and `select`s
// rather than branches, because n comes from the material, a uniform: a loop or branch
// on a uniform makes drivers that inline uniforms (Mesa's lavapipe) recompile the
// shader whenever it is bound.
fn phong_pow_int_squaring(x: f32, n: u32) -> f32 {
    var result = 1.0;
    var base = x;
    for (var k = 0u; k < 16u; k++) {
        result = select(result, result * base, ((n >> k) & 1u) == 1u);
        base = base * base;
    }
    return result;
}

fn phong_pow(x: f32, e: f32) -> f32 {
    let integer = e >= 1.0 && e <= 65535.0 && e == floor(e);
    return select(x / (e - e * x + x), phong_pow_int_squaring(x, u32(e)), integer);
}
