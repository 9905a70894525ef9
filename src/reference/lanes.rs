//! The f32 reference eight fragments at a time: structure of arrays in `wide::f32x8`
//! (AVX where the build has it, two SSE halves otherwise), mirroring `wgsl/phong.wgsl`
//! through [`super::f32`] operation by operation. Every lane runs the scalar reference's
//! operations in its order: IEEE add, sub, mul, div and sqrt round the same in a lane as
//! in a scalar, and branches become masks. `pow` runs per lane (libm's `powf`, as in the
//! scalar reference) and only in lanes whose specular term survives its branches. The
//! result equals [`super::f32::shade`] bit for bit (`tests`, and `shade_batch`'s test).

use glam::Vec3;
use wide::f32x8;

use crate::scene::{DirectionalLight, Fragment, Lights, PointLight, SpotLight};

/// How many fragments one call shades.
pub const LANES: usize = 8;

/// Eight 3-vectors, one per lane.
#[derive(Clone, Copy)]
struct V3 {
    x: f32x8,
    y: f32x8,
    z: f32x8,
}

impl V3 {
    const ZERO: V3 = V3 {
        x: f32x8::ZERO,
        y: f32x8::ZERO,
        z: f32x8::ZERO,
    };

    fn splat(v: Vec3) -> V3 {
        V3 {
            x: f32x8::splat(v.x),
            y: f32x8::splat(v.y),
            z: f32x8::splat(v.z),
        }
    }

    fn gather(items: &[Fragment; LANES], f: impl Fn(&Fragment) -> Vec3) -> V3 {
        let v: [Vec3; LANES] = std::array::from_fn(|i| f(&items[i]));
        V3 {
            x: f32x8::new(v.map(|v| v.x)),
            y: f32x8::new(v.map(|v| v.y)),
            z: f32x8::new(v.map(|v| v.z)),
        }
    }

    fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }

    fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }

    fn mul(self, o: V3) -> V3 {
        V3 {
            x: self.x * o.x,
            y: self.y * o.y,
            z: self.z * o.z,
        }
    }

    /// `s * v` (glam's `f32 * Vec3`).
    fn scale(self, s: f32x8) -> V3 {
        V3 {
            x: s * self.x,
            y: s * self.y,
            z: s * self.z,
        }
    }

    /// glam's `Vec3::dot`: (x x') + (y y') + (z z'), left to right.
    fn dot(self, o: V3) -> f32x8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// The lanes of `self` where `mask` holds, zero elsewhere.
    fn keep(self, mask: f32x8) -> V3 {
        V3 {
            x: mask.select(self.x, f32x8::ZERO),
            y: mask.select(self.y, f32x8::ZERO),
            z: mask.select(self.z, f32x8::ZERO),
        }
    }

    fn lane(self, i: usize) -> Vec3 {
        Vec3::new(
            self.x.as_array()[i],
            self.y.as_array()[i],
            self.z.as_array()[i],
        )
    }
}

/// The materials of eight fragments.
struct Materials {
    ambient: V3,
    diffuse: V3,
    specular: V3,
    shininess: [f32; LANES],
}

/// Mirrors `phong_safe_normalize` ([`super::f32::safe_normalize`]).
fn safe_normalize(v: V3) -> V3 {
    let len = v.dot(v).sqrt();
    let ok = len.simd_ge(f32x8::splat(1.0842022e-19));
    V3 {
        x: v.x / len,
        y: v.y / len,
        z: v.z / len,
    }
    .keep(ok)
}

/// Mirrors `phong_diffuse`.
fn diffuse(n: V3, l: V3, kd: V3, light_color: V3) -> V3 {
    let n_dot_l = n.dot(l).max(f32x8::ZERO);
    kd.mul(light_color).scale(n_dot_l)
}

/// Mirrors `phong_specular`; `pow` per lane where both branches pass and the
/// coefficient is not zero (there it would multiply a finite power by 0).
fn specular(n: V3, l: V3, v: V3, m: &Materials, light_specular: V3) -> V3 {
    let n_dot_l = n.dot(l);
    let lit = n_dot_l.simd_gt(f32x8::ZERO);
    let r = n.scale(f32x8::splat(2.0) * n_dot_l).sub(l);
    let r_dot_v = r.dot(v);
    let coefficient = m.specular.mul(light_specular);
    let nonzero = !(coefficient.x.simd_le(f32x8::ZERO)
        & coefficient.y.simd_le(f32x8::ZERO)
        & coefficient.z.simd_le(f32x8::ZERO));
    let active = lit & r_dot_v.simd_gt(f32x8::ZERO) & nonzero;
    if !active.any() {
        return V3::ZERO;
    }
    let active_lanes = active.to_bitmask();
    let base = r_dot_v.to_array();
    let p = f32x8::new(std::array::from_fn(|i| {
        if active_lanes & (1 << i) != 0 {
            base[i].powf(m.shininess[i])
        } else {
            0.0
        }
    }));
    coefficient.scale(p).keep(active)
}

/// Mirrors `phong_attenuation`.
fn attenuation(distance: f32x8, c: Vec3) -> f32x8 {
    let (cx, cy, cz) = (f32x8::splat(c.x), f32x8::splat(c.y), f32x8::splat(c.z));
    let denominator = cx + cy * distance + cz * distance * distance;
    f32x8::ONE / denominator.max(f32x8::splat(f32::MIN_POSITIVE))
}

/// Mirrors `phong_spot_factor` for the unit vectors `l` towards the light.
fn spot_factor(light: &SpotLight, l: V3) -> f32x8 {
    let aim = V3::splat(super::f32::safe_normalize(light.direction));
    let theta = V3::ZERO.sub(l).dot(aim);
    let cos_outer = f32x8::splat(light.cos_outer);
    if light.cos_inner <= light.cos_outer {
        return theta.simd_ge(cos_outer).select(f32x8::ONE, f32x8::ZERO);
    }
    ((theta - cos_outer) / (f32x8::splat(light.cos_inner) - cos_outer))
        .max(f32x8::ZERO)
        .min(f32x8::ONE)
}

/// Diffuse plus specular of one light from direction `l` (unit or zero).
fn terms(n: V3, l: V3, v: V3, m: &Materials, color: Vec3, specular_color: Vec3) -> V3 {
    diffuse(n, l, m.diffuse, V3::splat(color)).add(specular(n, l, v, m, V3::splat(specular_color)))
}

fn directional(light: &DirectionalLight, m: &Materials, n: V3, v: V3) -> V3 {
    let l = V3::splat(super::f32::safe_normalize(-light.direction));
    terms(n, l, v, m, light.color, light.specular)
}

fn point(light: &PointLight, m: &Materials, position: V3, n: V3, v: V3) -> V3 {
    let to_light = V3::splat(light.position).sub(position);
    let l = safe_normalize(to_light);
    let a = attenuation(to_light.dot(to_light).sqrt(), light.attenuation);
    terms(n, l, v, m, light.color, light.specular).scale(a)
}

fn spot(light: &SpotLight, m: &Materials, position: V3, n: V3, v: V3) -> V3 {
    let to_light = V3::splat(light.position).sub(position);
    let l = safe_normalize(to_light);
    let factor =
        spot_factor(light, l) * attenuation(to_light.dot(to_light).sqrt(), light.attenuation);
    terms(n, l, v, m, light.color, light.specular).scale(factor)
}

/// The clamped colours of eight fragments, as [`super::f32::shade`] gives them.
pub fn shade(lights: &Lights, fragments: &[Fragment; LANES]) -> [Vec3; LANES] {
    let position = V3::gather(fragments, |f| f.position);
    let m = Materials {
        ambient: V3::gather(fragments, |f| f.material.ambient),
        diffuse: V3::gather(fragments, |f| f.material.diffuse),
        specular: V3::gather(fragments, |f| f.material.specular),
        shininess: std::array::from_fn(|i| fragments[i].material.shininess),
    };
    // The scalar reference normalises these once per light; the result is the same.
    let n = safe_normalize(V3::gather(fragments, |f| f.normal));
    let v = safe_normalize(V3::splat(lights.camera).sub(position));
    let mut color = V3::splat(lights.ambient_light).mul(m.ambient);
    for light in &lights.directional {
        color = color.add(directional(light, &m, n, v));
    }
    for light in &lights.point {
        color = color.add(point(light, &m, position, n, v));
    }
    for light in &lights.spot {
        color = color.add(spot(light, &m, position, n, v));
    }
    std::array::from_fn(|i| color.lane(i).clamp(Vec3::ZERO, Vec3::ONE))
}

/// Shades any number of fragments, eight at a time (the last group padded with copies of
/// its last fragment), into `out`. Precondition: `out.len() == fragments.len()`.
pub fn shade_all(lights: &Lights, fragments: &[Fragment], out: &mut [Vec3]) {
    for (f, o) in fragments.chunks(LANES).zip(out.chunks_mut(LANES)) {
        let group: [Fragment; LANES] = std::array::from_fn(|i| f[i.min(f.len() - 1)]);
        let colors = shade(lights, &group);
        o.copy_from_slice(&colors[..o.len()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conformance::cases::{catalogue, random_case};

    #[test]
    fn eight_lanes_equal_the_scalar_reference_bit_for_bit() {
        // Random cases share lights only within a group, so each group takes one case's
        // lights and eight cases' fragments.
        for g in 0..3000u64 {
            let lights = random_case(11, g * LANES as u64).lights;
            let group: [Fragment; LANES] =
                std::array::from_fn(|i| random_case(11, g * LANES as u64 + i as u64).fragment);
            let got = shade(&lights, &group);
            for (f, c) in group.iter().zip(got) {
                assert_eq!(c, super::super::f32::shade(&lights, f), "{lights:?} {f:?}");
            }
        }
        // The catalogue's degenerate cases: zero vectors, grazing, edges, overflow.
        for c in catalogue() {
            let group = [c.case.fragment; LANES];
            let got = shade(&c.case.lights, &group)[0];
            assert_eq!(
                got,
                super::super::f32::shade(&c.case.lights, &c.case.fragment),
                "{}",
                c.name
            );
        }
    }
}
