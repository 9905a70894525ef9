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
