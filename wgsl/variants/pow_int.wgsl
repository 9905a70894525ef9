// phongkit variant `pow-int`: no pow for the specular exponent.
// Each function below replaces the function of the same name in wgsl/phong.wgsl; the
// rest of the library is unchanged. Mirrored by src/reference/variants.rs (`pow_int`).
//
// An integer shininess (1 to 65535, the usual case: 8, 32, 128) takes repeated squaring,
// at most 16 squarings and 16 multiplications, accurate to a few ULP per multiplication.
// Any other shininess takes Schlick's rational approximation (Schlick 1994,
// "A Customizable Reflectance Model for Everyday Rendering"):
// x^e ~ x / (e - e x + x), exact at x = 0 and x = 1, with a wider highlight tail.

// x^n by repeated squaring.
fn phong_pow_int_squaring(x: f32, n: u32) -> f32 {
    var result = 1.0;
    var base = x;
    var e = n;
    loop {
        if (e == 0u) {
            break;
        }
        if ((e & 1u) == 1u) {
            result = result * base;
        }
        base = base * base;
        e = e >> 1u;
    }
    return result;
}

fn phong_pow(x: f32, e: f32) -> f32 {
    if (e >= 1.0 && e <= 65535.0 && e == floor(e)) {
        return phong_pow_int_squaring(x, u32(e));
    }
    return x / (e - e * x + x);
}
