//! The suite's oracle: docs/model.md's equations in f64, written from that page alone.
//!
//! phongkit's f32 reference (the `reference` row) and its f64 twin
//! (`phongkit::reference::f64`) come from one macro body, so a bug in that body is in
//! both: judged against the twin, the buggy reference would pass and every correct row
//! would fail. This oracle shares no code with them (nor with the interval evaluator, nor
//! with the CPU batch lanes): plain `[f64; 3]` arithmetic, no glam, inputs widened
//! exactly from f32. Both verdicts measure against it, and the tolerance verdict judges by
//! it ([`super::verdict::judge`]); `conform/tests/suite/oracle.rs` plants a bug in the
//! shared body and checks that only the reference row is blamed.

use glam::{DVec3, Vec3};
use phongkit::scene::{Fragment, Lights, Material};

type V = [f64; 3];

fn wide(x: Vec3) -> V {
    [x.x, x.y, x.z].map(f64::from)
}

fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn zip(a: V, b: V, f: impl Fn(f64, f64) -> f64) -> V {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
}

fn scaled(a: V, s: f64) -> V {
    a.map(|x| x * s)
}

/// The unit vector along `x`; a vector shorter than 1.0842022e-19 (the square root of the
/// smallest normal f32) counts as zero (docs/model.md, "Degenerate input").
fn unit(x: V) -> V {
    let length = dot(x, x).sqrt();
    if length >= f64::from(1.0842022e-19_f32) {
        x.map(|c| c / length)
    } else {
        [0.0; 3]
    }
}

/// `1 / (c + l d + q d^2)`, the denominator floored at the smallest normal f32.
fn attenuation(d: f64, coefficients: Vec3) -> f64 {
    let [c, l, q] = wide(coefficients);
    1.0 / (c + l * d + q * d * d).max(f64::from(f32::MIN_POSITIVE))
}

/// `I_d + I_s` of one light arriving along unit `l` (`color` i_d, `specular` i_s).
fn lit(m: &Material, n: V, l: V, v: V, color: Vec3, specular: Vec3) -> V {
    let n_dot_l = dot(n, l);
    let diffuse = scaled(
        zip(wide(m.diffuse), wide(color), |k, i| k * i),
        n_dot_l.max(0.0),
    );
    // Gated on N.L > 0 and R.V > 0: beyond 90 degrees the specular term is exactly 0.
    if n_dot_l <= 0.0 {
        return diffuse;
    }
    let r = zip(scaled(n, 2.0 * n_dot_l), l, |a, b| a - b);
    let r_dot_v = dot(r, v);
    if r_dot_v <= 0.0 {
        return diffuse;
    }
    let highlight = r_dot_v.powf(f64::from(m.shininess));
    let s = scaled(
        zip(wide(m.specular), wide(specular), |k, i| k * i),
        highlight,
    );
    zip(diffuse, s, |a, b| a + b)
}

/// The colour of `fragment` before the clamp, by docs/model.md.
pub fn shade_unclamped(lights: &Lights, fragment: &Fragment) -> DVec3 {
    let m = &fragment.material;
    let p = wide(fragment.position);
    let n = unit(wide(fragment.normal));
    let v = unit(zip(wide(lights.camera), p, |a, b| a - b));
    let mut colour = zip(wide(lights.ambient_light), wide(m.ambient), |i, k| i * k);
    let mut add = |term: V| colour = zip(colour, term, |a, b| a + b);
    for light in &lights.directional {
        let l = unit(wide(light.direction).map(|x| -x));
        add(lit(m, n, l, v, light.color, light.specular));
    }
    for light in &lights.point {
        let to_light = zip(wide(light.position), p, |a, b| a - b);
        let f = attenuation(dot(to_light, to_light).sqrt(), light.attenuation);
        add(scaled(
            lit(m, n, unit(to_light), v, light.color, light.specular),
            f,
        ));
    }
    for light in &lights.spot {
        let to_light = zip(wide(light.position), p, |a, b| a - b);
        let l = unit(to_light);
        let theta = dot(l.map(|x| -x), unit(wide(light.direction)));
        let (inner, outer) = (f64::from(light.cos_inner), f64::from(light.cos_outer));
        let spot = if inner <= outer {
            // A hard edge: a fragment exactly on it is lit.
            if theta >= outer { 1.0 } else { 0.0 }
        } else {
            ((theta - outer) / (inner - outer)).clamp(0.0, 1.0)
        };
        let f = spot * attenuation(dot(to_light, to_light).sqrt(), light.attenuation);
        add(scaled(lit(m, n, l, v, light.color, light.specular), f));
    }
    DVec3::from_array(colour)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lecture_examples() {
        let scene = phongkit::scene::file::read("../docs/scenes/lecture.json").unwrap();
        let got: Vec<DVec3> = scene
            .fragments
            .iter()
            .map(|f| shade_unclamped(&scene.lights, f))
            .collect();
        // docs/model.md: example 1, example 2, and example 2 with the slide's grazing
        // normal, to the page's 8 decimals (the inputs are f32: 0.1 is not exact).
        let want = [
            [0.06656854, 0.53254834, 0.13606602],
            [0.08680253, 0.55278233, 0.14871226],
            [0.01, 0.08, 0.03],
        ];
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            for ch in 0..3 {
                assert!((g[ch] - w[ch]).abs() < 1e-7, "{g} {w:?}");
            }
        }
    }
}
