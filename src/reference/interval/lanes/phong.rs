//! `wgsl/phong.wgsl` over four lanes of intervals, mirroring `super::super::phong`
//! function by function, and the batch driver: the pairs of every light type four at a
//! time, then each case's sum in the shading order.

use glam::{DVec3, Vec3};

use super::arith::{I4, N, Truth4, add, clamp, div, ge, le, max, mul, neg, pow, sqrt, sub};
use super::simd::D4;
use crate::reference::interval::arith::MIN_NORMAL;
use crate::reference::interval::vec::IVec3;
use crate::scene::{DirectionalLight, Fragment, Lights, PointLight, SpotLight};

/// Four vectors of intervals.
#[derive(Clone, Copy)]
struct V4 {
    x: I4,
    y: I4,
    z: I4,
}

impl V4 {
    #[inline]
    #[target_feature(enable = "avx2")]
    fn zero() -> V4 {
        V4 {
            x: I4::zero(),
            y: I4::zero(),
            z: I4::zero(),
        }
    }

    /// Mirrors `IVec3::input`, lane `i` from `v(i)`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn input(v: impl Fn(usize) -> Vec3) -> V4 {
        let v: [Vec3; N] = std::array::from_fn(v);
        V4 {
            x: I4::input(v.map(|v| v.x)),
            y: I4::input(v.map(|v| v.y)),
            z: I4::input(v.map(|v| v.z)),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn gather(v: impl Fn(usize) -> IVec3) -> V4 {
        let v: [IVec3; N] = std::array::from_fn(v);
        V4 {
            x: I4::gather(v.map(|v| v.x)),
            y: I4::gather(v.map(|v| v.y)),
            z: I4::gather(v.map(|v| v.z)),
        }
    }

    /// The lanes as scalar vectors.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn to_array(self) -> [IVec3; N] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|i| IVec3 {
            x: x[i],
            y: y[i],
            z: z[i],
        })
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn add(self, o: V4) -> V4 {
        V4 {
            x: add(self.x, o.x),
            y: add(self.y, o.y),
            z: add(self.z, o.z),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn sub(self, o: V4) -> V4 {
        V4 {
            x: sub(self.x, o.x),
            y: sub(self.y, o.y),
            z: sub(self.z, o.z),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn mul(self, o: V4) -> V4 {
        V4 {
            x: mul(self.x, o.x),
            y: mul(self.y, o.y),
            z: mul(self.z, o.z),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn scale(self, s: I4) -> V4 {
        V4 {
            x: mul(self.x, s),
            y: mul(self.y, s),
            z: mul(self.z, s),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn div_scalar(self, s: I4) -> V4 {
        V4 {
            x: div(self.x, s),
            y: div(self.y, s),
            z: div(self.z, s),
        }
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn neg(self) -> V4 {
        V4 {
            x: neg(self.x),
            y: neg(self.y),
            z: neg(self.z),
        }
    }

    /// Mirrors `IVec3::dot` (the three summation orders).
    #[inline]
    #[target_feature(enable = "avx2")]
    fn dot(self, o: V4) -> I4 {
        let [a, b, c] = [mul(self.x, o.x), mul(self.y, o.y), mul(self.z, o.z)];
        add(add(a, b), c)
            .hull(add(add(a, c), b))
            .hull(add(add(b, c), a))
    }

    /// Mirrors `IVec3::length`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn length(self) -> I4 {
        sqrt(self.dot(self))
    }

    /// [`I4::select`] on each component.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn select(t: Truth4, then: V4, otherwise: V4) -> V4 {
        V4 {
            x: I4::select(t, then.x, otherwise.x),
            y: I4::select(t, then.y, otherwise.y),
            z: I4::select(t, then.z, otherwise.z),
        }
    }
}

/// The shortest vector `phong_safe_normalize` treats as non-zero (as in `super::phong`).
const MIN_LENGTH: f64 = 1.0842022e-19_f32 as f64;

/// Mirrors `phong::safe_normalize`.
#[inline]
#[target_feature(enable = "avx2")]
fn safe_normalize(v: V4) -> V4 {
    normalize_by(v, v.length())
}

/// Mirrors `phong::normalize_by`.
#[inline]
#[target_feature(enable = "avx2")]
fn normalize_by(v: V4, len: I4) -> V4 {
    V4::select(
        ge(len, I4::exact(MIN_LENGTH)),
        v.div_scalar(len.at_least(MIN_LENGTH)),
        V4::zero(),
    )
}

/// A material's inputs, per lane.
#[derive(Clone, Copy)]
struct Material4 {
    diffuse: V4,
    specular: V4,
    shininess: I4,
}

/// The fragment side of a lane: where it is, its unit normal and view vector (as
/// `super::phong::shade_unclamped` computes them once per fragment), and its material.
#[derive(Clone, Copy)]
struct Frame4 {
    position: V4,
    n: V4,
    v: V4,
    m: Material4,
}

/// Mirrors `phong::specular_by`.
#[inline]
#[target_feature(enable = "avx2")]
fn specular_by(f: &Frame4, l: V4, n_dot_l: I4, light_specular: V4) -> V4 {
    // Where every lane's light is behind the surface, or every lane's reflection points
    // away from the camera, the selects below give zero in every lane: the other side
    // (pow among it) is not computed, as `super::super::phong` skips it.
    let faces_away = le(n_dot_l, I4::zero());
    if faces_away.always_in_every_lane() {
        return V4::zero();
    }
    let r = f.n.scale(mul(I4::exact(2.0), n_dot_l.positive())).sub(l);
    let r_dot_v = r.dot(f.v);
    if le(r_dot_v, I4::zero()).always_in_every_lane() {
        return V4::zero();
    }
    let base = r_dot_v.positive();
    let p = pow(base, f.m.shininess).or_any(base.lo.lt(D4::splat(MIN_NORMAL)));
    let toward = f.m.specular.mul(light_specular).scale(p);
    let lit = V4::select(le(r_dot_v, I4::zero()), V4::zero(), toward);
    V4::select(faces_away, V4::zero(), lit)
}

/// Mirrors `phong::light_terms`.
#[inline]
#[target_feature(enable = "avx2")]
fn light_terms(f: &Frame4, l: V4, color: V4, specular: V4) -> V4 {
    let n_dot_l = f.n.dot(l);
    // Mirrors `phong::diffuse_by`.
    let diffuse = f.m.diffuse.mul(color).scale(max(n_dot_l, I4::zero()));
    diffuse.add(specular_by(f, l, n_dot_l, specular))
}

/// Mirrors `phong::attenuation`.
#[inline]
#[target_feature(enable = "avx2")]
fn attenuation(distance: I4, c: V4) -> I4 {
    let denominator = add(
        add(c.x, mul(c.y, distance)),
        mul(mul(c.z, distance), distance),
    );
    div(I4::exact(1.0), max(denominator, I4::exact(MIN_NORMAL)))
}

/// Mirrors `phong::spot_factor` (with `spot_theta` and both cones).
#[inline]
#[target_feature(enable = "avx2")]
fn spot_factor(direction: V4, cos_inner: I4, cos_outer: I4, l: V4) -> I4 {
    let theta = l.neg().dot(safe_normalize(direction));
    let hard = I4::select(ge(theta, cos_outer), I4::exact(1.0), I4::zero());
    let smooth = clamp(
        div(sub(theta, cos_outer), sub(cos_inner, cos_outer)),
        0.0,
        1.0,
    );
    I4::select(le(cos_inner, cos_outer), hard, smooth)
}

/// A light type's term, four pairs at a time. (A trait, not a closure: the call is
/// static, so it is inlined into the AVX2 function.)
trait Term: Sized {
    /// # Safety
    /// The CPU has AVX2.
    unsafe fn term(f: &Frame4, lights: &[&Self; N]) -> V4;

    /// The direction to the light from `position` (not unit), in f64.
    fn to_light(&self, position: DVec3) -> DVec3;
}

/// Which side of `specular_by`'s branches `light` takes at `frame`, guessed in plain f64
/// from the intervals' lower bounds: 0 behind the surface, 1 in front with its reflection
/// away from the camera, 2 lit. [`terms`] puts the pairs of each guess side by side, so
/// whole groups of four skip the specular term ([`specular_by`]); a wrong guess costs
/// time, never bits.
fn guessed_side<L: Term>(frame: &Frame, light: &L) -> u8 {
    let lo = |v: &IVec3| DVec3::new(v.x.lo, v.y.lo, v.z.lo);
    let (n, v) = (lo(&frame.n), lo(&frame.v));
    let to_light = light.to_light(lo(&frame.position));
    let n_dot_l = n.dot(to_light);
    // R.V for R = 2 (N.L) N - L, times |L| (N is about unit).
    if n_dot_l <= 0.0 {
        0
    } else if 2.0 * n_dot_l * n.dot(v) - to_light.dot(v) <= 0.0 {
        1
    } else {
        2
    }
}

impl Term for DirectionalLight {
    /// Mirrors `phong::directional_unit`.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn term(f: &Frame4, lights: &[&DirectionalLight; N]) -> V4 {
        let l = safe_normalize(V4::input(|i| lights[i].direction).neg());
        light_terms(
            f,
            l,
            V4::input(|i| lights[i].color),
            V4::input(|i| lights[i].specular),
        )
    }

    fn to_light(&self, _: DVec3) -> DVec3 {
        -self.direction.as_dvec3()
    }
}

impl Term for PointLight {
    /// Mirrors `phong::point_unit`.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn term(f: &Frame4, lights: &[&PointLight; N]) -> V4 {
        let to_light = V4::input(|i| lights[i].position).sub(f.position);
        let distance = to_light.length();
        let l = normalize_by(to_light, distance);
        let a = attenuation(distance, V4::input(|i| lights[i].attenuation));
        light_terms(
            f,
            l,
            V4::input(|i| lights[i].color),
            V4::input(|i| lights[i].specular),
        )
        .scale(a)
    }

    fn to_light(&self, position: DVec3) -> DVec3 {
        self.position.as_dvec3() - position
    }
}

impl Term for SpotLight {
    /// Mirrors `phong::spot_unit`.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn term(f: &Frame4, lights: &[&SpotLight; N]) -> V4 {
        let to_light = V4::input(|i| lights[i].position).sub(f.position);
        let distance = to_light.length();
        let l = normalize_by(to_light, distance);
        let factor = mul(
            spot_factor(
                V4::input(|i| lights[i].direction),
                I4::input(lights.map(|l| l.cos_inner)),
                I4::input(lights.map(|l| l.cos_outer)),
                l,
            ),
            attenuation(distance, V4::input(|i| lights[i].attenuation)),
        );
        light_terms(
            f,
            l,
            V4::input(|i| lights[i].color),
            V4::input(|i| lights[i].specular),
        )
        .scale(factor)
    }

    fn to_light(&self, position: DVec3) -> DVec3 {
        self.position.as_dvec3() - position
    }
}

/// One fragment's shared intervals, computed four fragments at a time.
#[derive(Clone, Copy)]
struct Frame {
    position: IVec3,
    n: IVec3,
    v: IVec3,
    ambient: IVec3,
}

/// The frames of `cases`, in order.
#[inline]
#[target_feature(enable = "avx2")]
fn frames(cases: &[(&Lights, &Fragment)]) -> Vec<Frame> {
    let mut out = Vec::with_capacity(cases.len());
    for group in cases.chunks(N) {
        let c = |i: usize| group[i.min(group.len() - 1)];
        let position = V4::input(|i| c(i).1.position);
        let n = safe_normalize(V4::input(|i| c(i).1.normal));
        let v = safe_normalize(V4::input(|i| c(i).0.camera).sub(position));
        // Mirrors `phong::ambient`.
        let ambient =
            V4::input(|i| c(i).0.ambient_light).mul(V4::input(|i| c(i).1.material.ambient));
        let (position, n, v, ambient) = (
            position.to_array(),
            n.to_array(),
            v.to_array(),
            ambient.to_array(),
        );
        out.extend((0..group.len()).map(|i| Frame {
            position: position[i],
            n: n[i],
            v: v[i],
            ambient: ambient[i],
        }));
    }
    out
}

/// The terms of `pairs` (case index, light), four at a time, in order. The pairs are
/// grouped by [`guessed_side`], each result written back to its pair's place.
#[inline]
#[target_feature(enable = "avx2")]
fn terms<L: Term>(
    pairs: &[(usize, &L)],
    frames: &[Frame],
    cases: &[(&Lights, &Fragment)],
) -> Vec<IVec3> {
    let sides: Vec<u8> = pairs
        .iter()
        .map(|&(c, light)| guessed_side(&frames[c], light))
        .collect();
    // Each side's pairs in case order, so the cases are still read front to back.
    let sides = &sides;
    let slots: Vec<usize> = (0..3)
        .flat_map(|side| (0..pairs.len()).filter(move |&k| sides[k] == side))
        .collect();
    let ordered: Vec<(usize, &L)> = slots.iter().map(|&k| pairs[k]).collect();
    let mut out = vec![IVec3::ZERO; pairs.len()];
    for (group, slots) in ordered.chunks(N).zip(slots.chunks(N)) {
        let pair = |i: usize| group[i.min(group.len() - 1)];
        let frame = |i: usize| &frames[pair(i).0];
        let material = |i: usize| &cases[pair(i).0].1.material;
        let f = Frame4 {
            position: V4::gather(|i| frame(i).position),
            n: V4::gather(|i| frame(i).n),
            v: V4::gather(|i| frame(i).v),
            m: Material4 {
                diffuse: V4::input(|i| material(i).diffuse),
                specular: V4::input(|i| material(i).specular),
                shininess: I4::input(std::array::from_fn(|i| material(i).shininess)),
            },
        };
        let lights: [&L; N] = std::array::from_fn(|i| pair(i).1);
        // SAFETY: `terms` runs only where the CPU has AVX2.
        let t = unsafe { L::term(&f, &lights) }.to_array();
        for (&k, t) in slots.iter().zip(t) {
            out[k] = t;
        }
    }
    out
}

/// The (case index, light) pairs of one light type, in case order.
fn pairs<'a, L>(
    cases: &[(&'a Lights, &Fragment)],
    of: impl Fn(&'a Lights) -> &'a [L],
) -> Vec<(usize, &'a L)> {
    cases
        .iter()
        .enumerate()
        .flat_map(|(c, (lights, _))| of(lights).iter().map(move |l| (c, l)))
        .collect()
}

/// The intervals of every case, in order.
#[target_feature(enable = "avx2")]
pub(super) fn shade_all(cases: &[(&Lights, &Fragment)]) -> Vec<IVec3> {
    let frames = frames(cases);
    let directional = terms(&pairs(cases, |l| &l.directional), &frames, cases);
    let point = terms(&pairs(cases, |l| &l.point), &frames, cases);
    let spot = terms(&pairs(cases, |l| &l.spot), &frames, cases);
    let (mut d, mut p, mut s) = (directional.iter(), point.iter(), spot.iter());
    cases
        .iter()
        .zip(&frames)
        .map(|((lights, _), frame)| {
            // The light loop of `super::shade_unclamped`: directional, point, spot.
            let mut color = frame.ambient;
            for t in d.by_ref().take(lights.directional.len()) {
                color = color.add(*t);
            }
            for t in p.by_ref().take(lights.point.len()) {
                color = color.add(*t);
            }
            for t in s.by_ref().take(lights.spot.len()) {
                color = color.add(*t);
            }
            color
        })
        .collect()
}
