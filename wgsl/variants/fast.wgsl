// phongkit variant `fast`: inverseSqrt normalisation without the zero guard.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`fast`).
//
// Precondition (the caller's promise): every vector normalised (normal, view direction,
// light direction, the vector to each point and spot light, spot aim) is non-zero and
// shorter than 1.8e19 (dot(v, v) finite). A zero vector gives NaN.

// v * inverseSqrt(dot(v, v)): one reciprocal square root, no length, no branch.
fn phong_safe_normalize(v: vec3f) -> vec3f {
    return v * inverseSqrt(dot(v, v));
}
