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
