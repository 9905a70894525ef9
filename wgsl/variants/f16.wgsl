// phongkit variant `f16`: half-precision lighting terms.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`f16`).
// Needs `enable f16;` (phongkit puts it first in the composed module) and a device with
// f16 shaders (wgpu `Features::SHADER_F16`; lavapipe has it).
//
// Geometry stays in f32: normalisation, distances and attenuation (so scene coordinates
// need not fit f16's range of +-65504). The diffuse and specular terms, dot products,
// the reflection vector and pow, are computed in f16 and widened back to f32, where
// lights are summed. Colours and intensities convert with min(x, 65504) and each term
// saturates at 65504, so overflow gives a large finite value (1 after the clamp), never
// inf or NaN. Precision: f16 carries 11 significant bits, about 3 decimal digits; with a
// shininess of s, pow multiplies the relative error of R.V (up to 2^-10) by s.
enable f16;

// A colour or intensity in f16, saturated at f16's largest finite value.
fn phong_f16_from(v: vec3f) -> vec3h {
    return vec3h(min(v, vec3f(65504.0)));
}

fn phong_diffuse(n: vec3f, l: vec3f, kd: vec3f, light_color: vec3f) -> vec3f {
    let n_dot_l = max(dot(vec3h(n), vec3h(l)), 0.0h);
    return vec3f(min(n_dot_l * phong_f16_from(kd) * phong_f16_from(light_color), vec3h(65504.0h)));
}

fn phong_specular(n: vec3f, l: vec3f, v: vec3f, ks: vec3f, shininess: f32, light_specular: vec3f) -> vec3f {
    let nh = vec3h(n);
    let lh = vec3h(l);
    let n_dot_l = dot(nh, lh);
    if (n_dot_l <= 0.0h) {
        return vec3f(0.0);
    }
    let r = 2.0h * n_dot_l * nh - lh;
    let r_dot_v = dot(r, vec3h(v));
    if (r_dot_v <= 0.0h) {
        return vec3f(0.0);
    }
    let p = pow(r_dot_v, f16(min(shininess, 65504.0)));
    return vec3f(min(p * phong_f16_from(ks) * phong_f16_from(light_specular), vec3h(65504.0h)));
}
