// phongkit variant `blinn-phong`: wgsl/phong.wgsl with phong_specular replaced by wgsl/variants/blinn_phong.wgsl.
// Composed by phongkit (`phongkit export --variant blinn-phong --target wgsl`); do not edit.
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

// x^e for the specular term, 0 < x <= 1, e > 0. Its own function so that a variant can
// replace it (wgsl/variants/pow_int.wgsl).
fn phong_pow(x: f32, e: f32) -> f32 {
    return pow(x, e);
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

// phongkit variant `blinn-phong`: the half-vector specular term.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`blinn_phong`).
//
// I_s = k_s * (N.H)^(4 shininess) * i_s with H = normalize(L + V). The angle between N
// and H is about half the angle between R and V, and cos(t/2)^(4a) ~ cos(t)^a near the
// highlight (both ~ 1 - a t^2 / 2), so the exponent 4 * shininess keeps the highlight's
// size. There is no cut-off at R.V = 0: the highlight fades smoothly past 90 degrees
// between R and V. It is 0 when the light is behind the surface (N.L <= 0).
fn phong_specular(n: vec3f, l: vec3f, v: vec3f, ks: vec3f, shininess: f32, light_specular: vec3f) -> vec3f {
    if (dot(n, l) <= 0.0) {
        return vec3f(0.0);
    }
    let h = phong_safe_normalize(l + v);
    let n_dot_h = dot(n, h);
    if (n_dot_h <= 0.0) {
        return vec3f(0.0);
    }
    return ks * light_specular * phong_pow(n_dot_h, 4.0 * shininess);
}
