//! The lanes against the scalar evaluator, bound for bound, on cases built to reach every
//! branch: zero and subnormal inputs, lights on the surface, huge and tiny magnitudes,
//! hard and smooth cones, every light count up to eight.

use glam::{Vec3, vec3};

use super::super::{IVec3, shade_unclamped};
use super::shade_unclamped_all;
use crate::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

/// xorshift64*: a small deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    /// Mostly ordinary values, sometimes an edge: 0, -0, subnormal, tiny, huge.
    fn value(&mut self, scale: f32) -> f32 {
        match self.below(24) {
            0 => 0.0,
            1 => -0.0,
            2 => f32::from_bits(1 + self.below(0x7f_ffff) as u32),
            3 => 1e-20 * self.unit(),
            4 => 1e20 * (self.unit() - 0.5),
            5 => 1.0,
            _ => scale * (2.0 * self.unit() - 1.0),
        }
    }

    fn vec(&mut self, scale: f32) -> Vec3 {
        vec3(self.value(scale), self.value(scale), self.value(scale))
    }

    fn color(&mut self) -> Vec3 {
        self.vec(4.0).abs()
    }
}

fn random_case(rng: &mut Rng) -> (Lights, Fragment) {
    let mut lights = Lights {
        ambient_light: rng.color(),
        camera: rng.vec(20.0),
        ..Lights::default()
    };
    let position = rng.vec(10.0);
    for _ in 0..rng.below(9) {
        match rng.below(3) {
            0 => lights.directional.push(DirectionalLight {
                direction: rng.vec(1.0),
                color: rng.color(),
                specular: rng.color(),
            }),
            1 => lights.point.push(PointLight {
                position: if rng.below(16) == 0 {
                    position
                } else {
                    rng.vec(20.0)
                },
                color: rng.color(),
                specular: rng.color(),
                attenuation: rng.vec(1.0).abs(),
            }),
            _ => {
                let cos_outer = rng.value(1.0).clamp(-1.0, 1.0);
                let cos_inner = if rng.below(4) == 0 {
                    cos_outer
                } else {
                    rng.unit().max(cos_outer)
                };
                lights.spot.push(SpotLight {
                    position: rng.vec(20.0),
                    direction: rng.vec(1.0),
                    color: rng.color(),
                    specular: rng.color(),
                    attenuation: rng.vec(1.0).abs(),
                    cos_inner,
                    cos_outer,
                });
            }
        }
    }
    let fragment = Fragment {
        position,
        normal: rng.vec(1.0),
        material: Material {
            ambient: rng.color(),
            diffuse: rng.color(),
            specular: rng.color(),
            shininess: [0.5, 1.0, 32.0, 1000.0][rng.below(4) as usize] * (0.5 + rng.unit()),
        },
    };
    (lights, fragment)
}

fn assert_same(got: IVec3, want: IVec3, what: &str) {
    for (g, w) in got.to_array().iter().zip(want.to_array()) {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        assert!(
            same(g.lo, w.lo) && same(g.hi, w.hi),
            "{what}: lanes {g:?}, scalar {w:?}"
        );
    }
}

#[test]
fn lanes_give_the_scalar_intervals_bit_for_bit() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let cases: Vec<(Lights, Fragment)> = (0..20_000).map(|_| random_case(&mut rng)).collect();
    let refs: Vec<(&Lights, &Fragment)> = cases.iter().map(|(l, f)| (l, f)).collect();
    let (mut any, mut bounded) = (0, 0);
    // Every batch size around the lane count, and one large batch.
    for size in [1, 2, 3, 4, 5, 7, 9, refs.len()] {
        let part = &refs[..size];
        let mut runs = vec![("dispatched", shade_unclamped_all(part))];
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2.
            runs.push(("avx2 lanes", unsafe { super::phong::shade_all(part) }));
        }
        for (name, all) in runs {
            assert_eq!(all.len(), part.len());
            for (i, (got, (l, f))) in all.into_iter().zip(part).enumerate() {
                let want = shade_unclamped(l, f);
                assert_same(got, want, &format!("{name}, case {i} of {size}"));
                for c in want.to_array() {
                    if c.is_any() { any += 1 } else { bounded += 1 }
                }
            }
        }
    }
    // The cases reach both kinds of channel.
    assert!(
        any > 1_000 && bounded > 50_000,
        "{any} any, {bounded} bounded"
    );
}

#[test]
fn no_cases_give_no_intervals() {
    assert!(shade_unclamped_all(&[]).is_empty());
}
