//! CPU evaluators of the library's variants (`wgsl/variants/*.wgsl`), each in f32 (the
//! reference its GPU results are compared with) and f64 (the same operations in double
//! precision). Every variant shares the library's evaluator body (`phong_evaluator!`)
//! and replaces the functions its WGSL file replaces, mirrored operation by operation.
//!
//! The accuracy of a variant is measured against the f64 oracle of the library itself
//! ([`super::f64`]) by `phongkit bench variants`; at extreme scales against
//! [`stable::f64`], which has no scale limit inside the f64 range.

/// Mirrors of `wgsl/variants/stable.wgsl` in precision `$s`/`$v`.
macro_rules! stable_primitives {
    ($s:ty, $v:ty) => {
        /// The smallest normal f32: below it a component counts as zero.
        const MIN_COMPONENT: $s = f32::MIN_POSITIVE as $s;

        /// Mirrors `phong_stable_max_abs`: the largest absolute component.
        fn max_abs(v: $v) -> $s {
            v.abs().max_element()
        }

        /// Mirrors `phong_length` of the stable variant: m |v / m|.
        pub fn length(v: $v) -> $s {
            let m = max_abs(v);
            if m >= MIN_COMPONENT {
                m * (v / m).length()
            } else {
                0.0
            }
        }

        /// Mirrors `phong_safe_normalize` of the stable variant: (v / m) / |v / m|.
        pub fn safe_normalize(v: $v) -> $v {
            let m = max_abs(v);
            if m >= MIN_COMPONENT {
                let s = v / m;
                s / s.length()
            } else {
                <$v>::ZERO
            }
        }

        /// Mirrors `phong_attenuation` of the stable variant: no d^2 past d = 1.
        pub fn attenuation(distance: $s, coefficients: $v) -> $s {
            let c = coefficients;
            if distance <= 1.0 {
                return 1.0 / (c.x + (c.y + c.z * distance) * distance).max(MIN_COMPONENT);
            }
            (1.0 / distance) / (c.x / distance + c.y + c.z * distance).max(MIN_COMPONENT)
        }
    };
}

/// Mirrors of `wgsl/variants/fast.wgsl`.
macro_rules! fast_primitives {
    ($s:ty, $v:ty) => {
        /// Mirrors `phong_safe_normalize` of the fast variant: v * inverseSqrt(v.v), no
        /// guard (NaN for a zero vector: the variant's precondition excludes it).
        pub fn safe_normalize(v: $v) -> $v {
            v * (1.0 / v.dot(v).sqrt())
        }
    };
}

/// Mirrors of `wgsl/variants/blinn_phong.wgsl`.
macro_rules! blinn_phong_primitives {
    ($s:ty, $v:ty) => {
        /// Mirrors `phong_specular` of the Blinn-Phong variant: k_s i_s (N.H)^(4 a).
        pub fn specular(n: $v, l: $v, v: $v, ks: $v, shininess: $s, light_specular: $v) -> $v {
            if n.dot(l) <= 0.0 {
                return <$v>::ZERO;
            }
            let h = safe_normalize(l + v);
            let n_dot_h = n.dot(h);
            if n_dot_h <= 0.0 {
                return <$v>::ZERO;
            }
            ks * light_specular * pow(n_dot_h, 4.0 * shininess)
        }
    };
}

/// Mirrors of `wgsl/variants/pow_int.wgsl`.
macro_rules! pow_int_primitives {
    ($s:ty) => {
        /// Mirrors `phong_pow_int_squaring`: x^n by repeated squaring. The WGSL runs a
        /// fixed 16 rounds of `select`s; the rounds past n's top bit multiply nothing
        /// in, so stopping when no bit is left gives the same value.
        pub fn pow_int_squaring(x: $s, n: u32) -> $s {
            let (mut result, mut base, mut e) = (1.0, x, n);
            while e != 0 {
                if e & 1 == 1 {
                    result *= base;
                }
                base *= base;
                e >>= 1;
            }
            result
        }

        /// Mirrors `phong_pow` of the pow-int variant: squaring for an integer exponent
        /// in [1, 65535], Schlick's x / (e - e x + x) otherwise.
        pub fn pow(x: $s, e: $s) -> $s {
            if (1.0..=65535.0).contains(&e) && e == e.floor() {
                return pow_int_squaring(x, e as u32);
            }
            x / (e - e * x + x)
        }
    };
}

/// The variant in f32 and f64: the shared body, the variant's own functions (`$own`),
/// and the library's for the rest (`$($precise)*`).
macro_rules! variant_evaluators {
    ($own:ident, [$($precise:ident),*]) => {
        /// f32, mirroring the variant's WGSL.
        pub mod f32 {
            phong_evaluator!(f32, glam::Vec3, |v: glam::Vec3| v);
            $own!(f32, glam::Vec3);
            $( variant_evaluators!(@precise $precise, f32, glam::Vec3); )*
        }
        /// f64: the same operations in double precision.
        pub mod f64 {
            phong_evaluator!(f64, glam::DVec3, |v: glam::Vec3| v.as_dvec3());
            $own!(f64, glam::DVec3);
            $( variant_evaluators!(@precise $precise, f64, glam::DVec3); )*
        }
    };
    (@precise normalize, $s:ty, $v:ty) => { precise_normalize!($s, $v); };
    (@precise length, $s:ty, $v:ty) => { precise_length!($s, $v); };
    (@precise pow, $s:ty, $v:ty) => { precise_pow!($s); };
    (@precise attenuation, $s:ty, $v:ty) => { precise_attenuation!($s, $v); };
    (@precise specular, $s:ty, $v:ty) => { phong_specular!($s, $v); };
    (@precise diffuse, $s:ty, $v:ty) => { precise_diffuse!($v); };
}

/// `pow_int_primitives` takes only the scalar type.
macro_rules! pow_int_own {
    ($s:ty, $v:ty) => {
        pow_int_primitives!($s);
    };
}

/// `stable`: scale-safe length, normalisation and attenuation.
pub mod stable {
    variant_evaluators!(stable_primitives, [pow, diffuse, specular]);
}

/// `fast`: inverseSqrt normalisation without the zero guard.
pub mod fast {
    variant_evaluators!(
        fast_primitives,
        [length, pow, attenuation, diffuse, specular]
    );
}

/// `blinn-phong`: the half-vector specular term with exponent 4 * shininess.
pub mod blinn_phong {
    variant_evaluators!(
        blinn_phong_primitives,
        [normalize, length, pow, attenuation, diffuse]
    );
}

/// `pow-int`: repeated squaring for integer shininess, Schlick's approximation otherwise.
pub mod pow_int {
    variant_evaluators!(
        pow_int_own,
        [normalize, length, attenuation, diffuse, specular]
    );
}

/// Mirrors of `wgsl/variants/f16.wgsl`: every f16 operation is done in f32 and rounded
/// to f16 (round to nearest even, `half`), which is exact for +, -, * (f32 holds the
/// product of two f16 exactly) and how LLVM promotes f16 arithmetic on a CPU without
/// native f16. The GPU may contract or order a dot product differently, so the GPU is
/// compared with this mirror within a few f16 steps, not bit for bit.
macro_rules! f16_primitives {
    () => {
        /// f16's largest finite value.
        const F16_MAX: f32 = 65504.0;

        /// f32 rounded to the nearest f16 (overflow to inf), as f32.
        fn h(x: f32) -> f32 {
            half::f16::from_f32(x).to_f32()
        }

        /// `vec3h(v)`: each component rounded to f16.
        fn h3(v: glam::Vec3) -> glam::Vec3 {
            glam::Vec3::new(h(v.x), h(v.y), h(v.z))
        }

        /// `dot` of two f16 vectors, each product and sum rounded, left to right.
        fn hdot(a: glam::Vec3, b: glam::Vec3) -> f32 {
            h(h(h(a.x * b.x) + h(a.y * b.y)) + h(a.z * b.z))
        }

        /// Mirrors `phong_f16_from`: min(v, 65504) in f16.
        fn from(v: glam::Vec3) -> glam::Vec3 {
            h3(v.min(glam::Vec3::splat(F16_MAX)))
        }

        /// `s * a * b` in f16 (left to right), saturated at 65504.
        fn scaled(s: f32, a: glam::Vec3, b: glam::Vec3) -> glam::Vec3 {
            let p = |x: f32, y: f32| h(h(s * x) * y).min(F16_MAX);
            glam::Vec3::new(p(a.x, b.x), p(a.y, b.y), p(a.z, b.z))
        }

        /// Mirrors `phong_diffuse` of the f16 variant.
        pub fn diffuse(
            n: glam::Vec3,
            l: glam::Vec3,
            kd: glam::Vec3,
            light_color: glam::Vec3,
        ) -> glam::Vec3 {
            let n_dot_l = hdot(h3(n), h3(l)).max(0.0);
            scaled(n_dot_l, from(kd), from(light_color))
        }

        /// Mirrors `phong_specular` of the f16 variant (pow in f32, rounded once).
        pub fn specular(
            n: glam::Vec3,
            l: glam::Vec3,
            v: glam::Vec3,
            ks: glam::Vec3,
            shininess: f32,
            light_specular: glam::Vec3,
        ) -> glam::Vec3 {
            let (nh, lh) = (h3(n), h3(l));
            let n_dot_l = hdot(nh, lh);
            if n_dot_l <= 0.0 {
                return glam::Vec3::ZERO;
            }
            let two_n_dot_l = h(2.0 * n_dot_l);
            let r = glam::Vec3::new(
                h(h(two_n_dot_l * nh.x) - lh.x),
                h(h(two_n_dot_l * nh.y) - lh.y),
                h(h(two_n_dot_l * nh.z) - lh.z),
            );
            let r_dot_v = hdot(r, h3(v));
            if r_dot_v <= 0.0 {
                return glam::Vec3::ZERO;
            }
            let p = h(r_dot_v.powf(h(shininess.min(F16_MAX))));
            scaled(p, from(ks), from(light_specular))
        }
    };
}

/// `f16`: the diffuse and specular terms in half precision. Its formulas are the
/// library's, so its f64 evaluator is the library's oracle ([`super::f64`]).
pub mod f16 {
    /// f32 with every f16 operation rounded to f16, mirroring the variant's WGSL.
    pub mod f32 {
        phong_evaluator!(f32, glam::Vec3, |v: glam::Vec3| v);
        f16_primitives!();
        precise_normalize!(f32, glam::Vec3);
        precise_length!(f32, glam::Vec3);
        precise_pow!(f32);
        precise_attenuation!(f32, glam::Vec3);
    }
    pub use super::super::f64;
}
