//! CPU evaluators of `wgsl/phong.wgsl`.
//!
//! [`mod@f32`] mirrors the WGSL operation by operation (same formulas, same order), in the
//! precision the GPU shades in: it is the reference the GPU paths are compared with.
//! [`mod@f64`] runs the same operation sequence in double precision on the same f32 inputs
//! (widened exactly): it is the oracle that errors are measured against.
//!
//! Both are generated from one body by `phong_evaluator!`, so they cannot drift apart.
//! Results are documented for validated scenes ([`crate::scene::Scene::validate`]).

/// `safe_normalize` of `wgsl/phong.wgsl` in precision `$s`/`$v`.
macro_rules! precise_normalize {
    ($s:ty, $v:ty) => {
        /// The shortest vector `safe_normalize` treats as non-zero: sqrt of the
        /// smallest normal f32.
        const MIN_LENGTH: $s = 1.0842022e-19_f32 as $s;

        /// Mirrors `phong_safe_normalize`: v / |v|, or zero when |v| < `MIN_LENGTH` (a
        /// `select` there: the branch here gives the value of the side it chooses).
        pub fn safe_normalize(v: $v) -> $v {
            let len = v.length();
            if len >= MIN_LENGTH {
                v / len
            } else {
                <$v>::ZERO
            }
        }
    };
}

/// `length` of `wgsl/phong.wgsl`.
macro_rules! precise_length {
    ($s:ty, $v:ty) => {
        /// Mirrors `phong_length`: |v|.
        pub fn length(v: $v) -> $s {
            v.length()
        }
    };
}

/// `pow` of `wgsl/phong.wgsl`.
macro_rules! precise_pow {
    ($s:ty) => {
        /// Mirrors `phong_pow`: x^e.
        pub fn pow(x: $s, e: $s) -> $s {
            x.powf(e)
        }
    };
}

/// `attenuation` of `wgsl/phong.wgsl`.
macro_rules! precise_attenuation {
    ($s:ty, $v:ty) => {
        /// Mirrors `phong_attenuation`: 1 / max(c + l d + q d^2, smallest normal f32).
        pub fn attenuation(distance: $s, coefficients: $v) -> $s {
            let c = coefficients;
            let denominator = c.x + c.y * distance + c.z * distance * distance;
            1.0 / denominator.max(f32::MIN_POSITIVE as $s)
        }
    };
}

/// `diffuse` of `wgsl/phong.wgsl`.
macro_rules! precise_diffuse {
    ($v:ty) => {
        /// Mirrors `phong_diffuse`: k_d * i_d * max(N.L, 0), for unit (or zero) n, l.
        pub fn diffuse(n: $v, l: $v, kd: $v, light_color: $v) -> $v {
            let n_dot_l = n.dot(l).max(0.0);
            kd * light_color * n_dot_l
        }
    };
}

/// `specular` of `wgsl/phong.wgsl` (calls the module's `pow`).
macro_rules! phong_specular {
    ($s:ty, $v:ty) => {
        /// Mirrors `phong_specular`: k_s * i_s * (R.V)^shininess, 0 when N.L <= 0 or
        /// R.V <= 0, for unit (or zero) n, l, v.
        pub fn specular(n: $v, l: $v, v: $v, ks: $v, shininess: $s, light_specular: $v) -> $v {
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 {
                return <$v>::ZERO;
            }
            let r = 2.0 * n_dot_l * n - l;
            let r_dot_v = r.dot(v);
            if r_dot_v <= 0.0 {
                return <$v>::ZERO;
            }
            ks * light_specular * pow(r_dot_v, shininess)
        }
    };
}

/// The precise library's replaceable functions: `safe_normalize`, `length`, `pow`,
/// `attenuation`, `diffuse`, `specular`.
macro_rules! precise_primitives {
    ($s:ty, $v:ty) => {
        precise_diffuse!($v);
        precise_normalize!($s, $v);
        precise_length!($s, $v);
        precise_pow!($s);
        precise_attenuation!($s, $v);
        phong_specular!($s, $v);
    };
}

/// Defines the evaluator functions for one precision that every variant shares: `$s` the
/// scalar, `$v` the glam vector, `$w` how an f32 vector is widened into `$v`. They call
/// the replaceable functions (`safe_normalize`, `length`, `pow`, `attenuation`,
/// `specular`), which the invoking module defines: `precise_primitives!` for the library,
/// a variant's own for [`variants`].
macro_rules! phong_evaluator {
    ($s:ty, $v:ty, $w:expr) => {
        use crate::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

        /// Widens a host (f32) vector exactly.
        #[inline(always)]
        fn w(v: glam::Vec3) -> $v {
            $w(v)
        }

        /// Mirrors `phong_ambient`: i_a * k_a.
        pub fn ambient(ambient_light: $v, m: &Material) -> $v {
            ambient_light * w(m.ambient)
        }

        /// Mirrors `phong_spot_theta`: -L . normalize(aim).
        pub fn spot_theta(light: &SpotLight, l: $v) -> $s {
            (-l).dot(safe_normalize(w(light.direction)))
        }

        /// Mirrors `phong_spot_cone_hard`.
        pub fn spot_cone_hard(theta: $s, cos_outer: $s) -> $s {
            if theta >= cos_outer { 1.0 } else { 0.0 }
        }

        /// Mirrors `phong_spot_cone_smooth`.
        pub fn spot_cone_smooth(theta: $s, cos_inner: $s, cos_outer: $s) -> $s {
            ((theta - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0)
        }

        /// Mirrors `phong_spot_factor` for the unit vector l towards the light (a `select`
        /// of both cones there; the branch here gives the value of the side it chooses).
        pub fn spot_factor(light: &SpotLight, l: $v) -> $s {
            let theta = spot_theta(light, l);
            let cos_inner = <$s>::from(light.cos_inner);
            let cos_outer = <$s>::from(light.cos_outer);
            if cos_inner <= cos_outer {
                return spot_cone_hard(theta, cos_outer);
            }
            spot_cone_smooth(theta, cos_inner, cos_outer)
        }

        /// Mirrors `phong_directional`: diffuse + specular of one light, unclamped.
        pub fn directional(light: &DirectionalLight, m: &Material, normal: $v, view_dir: $v) -> $v {
            let n = safe_normalize(normal);
            let v = safe_normalize(view_dir);
            let l = safe_normalize(-w(light.direction));
            diffuse(n, l, w(m.diffuse), w(light.color))
                + specular(
                    n,
                    l,
                    v,
                    w(m.specular),
                    m.shininess.into(),
                    w(light.specular),
                )
        }

        /// Mirrors `phong_point`: attenuated diffuse + specular, unclamped.
        pub fn point(
            light: &PointLight,
            m: &Material,
            position: $v,
            normal: $v,
            view_dir: $v,
        ) -> $v {
            let n = safe_normalize(normal);
            let v = safe_normalize(view_dir);
            let to_light = w(light.position) - position;
            let l = safe_normalize(to_light);
            let attenuation = attenuation(length(to_light), w(light.attenuation));
            attenuation
                * (diffuse(n, l, w(m.diffuse), w(light.color))
                    + specular(
                        n,
                        l,
                        v,
                        w(m.specular),
                        m.shininess.into(),
                        w(light.specular),
                    ))
        }

        /// Mirrors `phong_spot`: diffuse + specular shaped by the cone and attenuated.
        pub fn spot(light: &SpotLight, m: &Material, position: $v, normal: $v, view_dir: $v) -> $v {
            let n = safe_normalize(normal);
            let v = safe_normalize(view_dir);
            let to_light = w(light.position) - position;
            let l = safe_normalize(to_light);
            let factor =
                spot_factor(light, l) * attenuation(length(to_light), w(light.attenuation));
            factor
                * (diffuse(n, l, w(m.diffuse), w(light.color))
                    + specular(
                        n,
                        l,
                        v,
                        w(m.specular),
                        m.shininess.into(),
                        w(light.specular),
                    ))
        }

        /// Mirrors `phong_saturate`: clamps every channel to [0, 1].
        pub fn saturate(color: $v) -> $v {
            color.clamp(<$v>::ZERO, <$v>::ONE)
        }

        /// The unclamped colour of one fragment: ambient, then every directional, point
        /// and spot light in order, summed left to right. Mirrors the light loop of
        /// `conform/src/gpu/conformance.wgsl`.
        pub fn shade_unclamped(lights: &Lights, fragment: &Fragment) -> $v {
            let position = w(fragment.position);
            let normal = w(fragment.normal);
            let view_dir = w(lights.camera) - position;
            let m = &fragment.material;
            let mut color = ambient(w(lights.ambient_light), m);
            for light in &lights.directional {
                color += directional(light, m, normal, view_dir);
            }
            for light in &lights.point {
                color += point(light, m, position, normal, view_dir);
            }
            for light in &lights.spot {
                color += spot(light, m, position, normal, view_dir);
            }
            color
        }

        /// The final colour of one fragment, clamped to [0, 1].
        pub fn shade(lights: &Lights, fragment: &Fragment) -> $v {
            saturate(shade_unclamped(lights, fragment))
        }
    };
}

pub mod interval;
pub mod lanes;
pub mod variants;

/// The f32 reference evaluator, mirroring `wgsl/phong.wgsl` operation by operation.
///
/// The lecture's worked example 2 (docs/model.md): a point light at (4, 5, 0), the
/// camera at (-4, 3, 0), exponent 20.
///
/// ```
/// use glam::vec3;
/// use phongkit::reference;
/// use phongkit::scene::{Fragment, Lights, Material, PointLight};
///
/// let lights = Lights {
///     ambient_light: vec3(0.1, 0.1, 0.1),
///     camera: vec3(-4.0, 3.0, 0.0),
///     point: vec![PointLight {
///         position: vec3(4.0, 5.0, 0.0),
///         color: vec3(0.8, 0.8, 0.5),
///         specular: vec3(0.8, 0.8, 0.5),
///         attenuation: vec3(1.0, 0.0, 0.0),
///     }],
///     ..Lights::default()
/// };
/// let fragment = Fragment {
///     position: vec3(1.0, 2.0, 0.0),
///     normal: vec3(0.0, 1.0, 0.0),
///     material: Material {
///         specular: vec3(1.0, 1.0, 1.0),
///         shininess: 20.0,
///         ..Material::diffuse(vec3(0.1, 0.8, 0.3))
///     },
/// };
/// let c = reference::f32::shade(&lights, &fragment);
/// assert!((c - vec3(0.08680253, 0.55278233, 0.14871226)).abs().max_element() < 1e-6);
/// // The f64 oracle agrees to the lecture's 8 decimals.
/// let o = reference::f64::shade(&lights, &fragment);
/// assert!((o.x - 0.08680253).abs() < 5e-8);
/// ```
pub mod f32 {
    phong_evaluator!(f32, glam::Vec3, |v: glam::Vec3| v);
    precise_primitives!(f32, glam::Vec3);
}

/// The f64 oracle: the same operations in double precision, on exactly widened inputs.
pub mod f64 {
    phong_evaluator!(f64, glam::DVec3, |v: glam::Vec3| v.as_dvec3());
    precise_primitives!(f64, glam::DVec3);
}
