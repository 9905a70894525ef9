//! `wgsl/phong.wgsl` over intervals, function by function.

use glam::Vec3;

use super::arith::*;
use super::vec::IVec3;
use crate::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};

/// The hull of the branches a condition can take: `then()` alone when it is always true,
/// `otherwise()` alone when never, both when it depends on the value.
fn branch<T>(
    t: Truth,
    then: impl FnOnce() -> T,
    otherwise: impl FnOnce() -> T,
    hull: impl Fn(T, T) -> T,
) -> T {
    match t {
        Truth::True => then(),
        Truth::False => otherwise(),
        Truth::Both => hull(then(), otherwise()),
    }
}

/// The shortest vector `phong_safe_normalize` treats as non-zero.
const MIN_LENGTH: f64 = 1.0842022e-19_f32 as f64;

/// Mirrors `phong_safe_normalize`: `v / length(v)` when `length(v) >= 1.0842022e-19`.
/// The WGSL `select` is a branch here: only the chosen side's value reaches the result.
pub fn safe_normalize(v: IVec3) -> IVec3 {
    normalize_by(v, v.length())
}

/// `safe_normalize(v)` given `len`, the interval of `length(v)` (computed once where the
/// WGSL computes `length(v)` again: the same operations give the same interval).
fn normalize_by(v: IVec3, len: Interval) -> IVec3 {
    branch(
        ge(len, Interval::exact(MIN_LENGTH)),
        || v.div_scalar(len.at_least(MIN_LENGTH)),
        || IVec3::ZERO,
        IVec3::hull,
    )
}

/// Mirrors `phong_ambient`.
pub fn ambient(ambient_light: IVec3, m: &Material) -> IVec3 {
    ambient_light.mul(IVec3::input(m.ambient))
}

/// Mirrors `phong_diffuse`.
pub fn diffuse(n: IVec3, l: IVec3, kd: IVec3, light_color: IVec3) -> IVec3 {
    diffuse_by(n.dot(l), kd, light_color)
}

/// `diffuse` given the interval of `dot(n, l)` (shared with `specular_by`).
fn diffuse_by(n_dot_l: Interval, kd: IVec3, light_color: IVec3) -> IVec3 {
    kd.mul(light_color).scale(max(n_dot_l, Interval::ZERO))
}

/// Mirrors `phong_specular`.
pub fn specular(
    n: IVec3,
    l: IVec3,
    v: IVec3,
    ks: IVec3,
    shininess: Interval,
    light_specular: IVec3,
) -> IVec3 {
    specular_by(n, l, n.dot(l), v, ks, shininess, light_specular)
}

/// `specular` given the interval of `dot(n, l)` (shared with `diffuse_by`).
fn specular_by(
    n: IVec3,
    l: IVec3,
    n_dot_l: Interval,
    v: IVec3,
    ks: IVec3,
    shininess: Interval,
    light_specular: IVec3,
) -> IVec3 {
    let lit = || {
        let r = n
            .scale(mul(Interval::exact(2.0), n_dot_l.positive()))
            .sub(l);
        let r_dot_v = r.dot(v);
        let toward = || {
            let base = r_dot_v.positive();
            // pow(x, y) with x in the subnormal range may see x flushed to 0, and
            // log2(0) is outside the domain.
            let p = if base.lo < MIN_NORMAL {
                Interval::ANY
            } else {
                pow(base, shininess)
            };
            ks.mul(light_specular).scale(p)
        };
        branch(
            le(r_dot_v, Interval::ZERO),
            || IVec3::ZERO,
            toward,
            IVec3::hull,
        )
    };
    branch(
        le(n_dot_l, Interval::ZERO),
        || IVec3::ZERO,
        lit,
        IVec3::hull,
    )
}

/// Mirrors `phong_attenuation`.
pub fn attenuation(distance: Interval, c: IVec3) -> Interval {
    let denominator = add(
        add(c.x, mul(c.y, distance)),
        mul(mul(c.z, distance), distance),
    );
    div(
        Interval::exact(1.0),
        max(denominator, Interval::exact(MIN_NORMAL)),
    )
}

/// Mirrors `phong_spot_theta`.
pub fn spot_theta(light: &SpotLight, l: IVec3) -> Interval {
    l.neg().dot(safe_normalize(IVec3::input(light.direction)))
}

/// Mirrors `phong_spot_cone_hard`.
pub fn spot_cone_hard(theta: Interval, cos_outer: Interval) -> Interval {
    branch(
        ge(theta, cos_outer),
        || Interval::exact(1.0),
        || Interval::ZERO,
        Interval::hull,
    )
}

/// Mirrors `phong_spot_cone_smooth`.
pub fn spot_cone_smooth(theta: Interval, cos_inner: Interval, cos_outer: Interval) -> Interval {
    clamp(
        div(sub(theta, cos_outer), sub(cos_inner, cos_outer)),
        0.0,
        1.0,
    )
}

/// Mirrors `phong_spot_factor`.
pub fn spot_factor(light: &SpotLight, l: IVec3) -> Interval {
    let theta = spot_theta(light, l);
    let (ci, co) = (
        Interval::input(light.cos_inner),
        Interval::input(light.cos_outer),
    );
    branch(
        le(ci, co),
        || spot_cone_hard(theta, co),
        || spot_cone_smooth(theta, ci, co),
        Interval::hull,
    )
}

fn light_terms(
    n: IVec3,
    l: IVec3,
    v: IVec3,
    m: &Material,
    color: Vec3,
    specular_color: Vec3,
) -> IVec3 {
    let n_dot_l = n.dot(l);
    diffuse_by(n_dot_l, IVec3::input(m.diffuse), IVec3::input(color)).add(specular_by(
        n,
        l,
        n_dot_l,
        v,
        IVec3::input(m.specular),
        Interval::input(m.shininess),
        IVec3::input(specular_color),
    ))
}

/// Mirrors `phong_directional`.
pub fn directional(
    light: &DirectionalLight,
    m: &Material,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    directional_unit(light, m, safe_normalize(normal), safe_normalize(view_dir))
}

/// `phong_directional` after its first two lines (`n`, `v` already normalised).
fn directional_unit(light: &DirectionalLight, m: &Material, n: IVec3, v: IVec3) -> IVec3 {
    let l = safe_normalize(IVec3::input(light.direction).neg());
    light_terms(n, l, v, m, light.color, light.specular)
}

/// Mirrors `phong_point`.
pub fn point(
    light: &PointLight,
    m: &Material,
    position: IVec3,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    point_unit(
        light,
        m,
        position,
        safe_normalize(normal),
        safe_normalize(view_dir),
    )
}

/// `phong_point` after its first two lines.
fn point_unit(light: &PointLight, m: &Material, position: IVec3, n: IVec3, v: IVec3) -> IVec3 {
    let to_light = IVec3::input(light.position).sub(position);
    let distance = to_light.length();
    let l = normalize_by(to_light, distance);
    let a = attenuation(distance, IVec3::input(light.attenuation));
    light_terms(n, l, v, m, light.color, light.specular).scale(a)
}

/// Mirrors `phong_spot`.
pub fn spot(
    light: &SpotLight,
    m: &Material,
    position: IVec3,
    normal: IVec3,
    view_dir: IVec3,
) -> IVec3 {
    spot_unit(
        light,
        m,
        position,
        safe_normalize(normal),
        safe_normalize(view_dir),
    )
}

/// `phong_spot` after its first two lines.
fn spot_unit(light: &SpotLight, m: &Material, position: IVec3, n: IVec3, v: IVec3) -> IVec3 {
    let to_light = IVec3::input(light.position).sub(position);
    let distance = to_light.length();
    let l = normalize_by(to_light, distance);
    let factor = mul(
        spot_factor(light, l),
        attenuation(distance, IVec3::input(light.attenuation)),
    );
    light_terms(n, l, v, m, light.color, light.specular).scale(factor)
}

/// Mirrors `phong_saturate`.
pub fn saturate(color: IVec3) -> IVec3 {
    color.map(|c| clamp(c, 0.0, 1.0))
}

/// The interval of every legal unclamped colour of one fragment: mirrors the light loop
/// of `conform/src/gpu/conformance.wgsl` (and `reference::f32::shade_unclamped`). Every light
/// function normalises the same normal and view vector; their intervals are computed
/// once, which gives the same intervals faster.
///
/// ```
/// use glam::{Vec3, vec3};
/// use phongkit::reference::{self, interval};
/// use phongkit::scene::{Fragment, Lights, Material, PointLight};
///
/// let lights = Lights {
///     camera: vec3(0.0, 3.0, 6.0),
///     point: vec![PointLight {
///         position: vec3(1.0, 4.0, 2.0),
///         color: Vec3::splat(0.8),
///         specular: Vec3::ONE,
///         attenuation: vec3(1.0, 0.09, 0.032),
///     }],
///     ..Lights::default()
/// };
/// let fragment = Fragment {
///     position: Vec3::ZERO,
///     normal: vec3(0.2, 1.0, 0.1),
///     material: Material { shininess: 32.0, specular: Vec3::ONE, ..Material::diffuse(vec3(0.7, 0.5, 0.3)) },
/// };
/// let bounds = interval::shade_unclamped(&lights, &fragment).to_array();
/// let f32_result = reference::f32::shade_unclamped(&lights, &fragment);
/// // The f32 reference is one legal evaluation: it lies inside every channel's interval.
/// for ch in 0..3 {
///     assert!(bounds[ch].contains(f64::from(f32_result[ch])));
/// }
/// ```
pub fn shade_unclamped(lights: &Lights, fragment: &Fragment) -> IVec3 {
    let position = IVec3::input(fragment.position);
    let n = safe_normalize(IVec3::input(fragment.normal));
    let v = safe_normalize(IVec3::input(lights.camera).sub(position));
    let m = &fragment.material;
    let mut color = ambient(IVec3::input(lights.ambient_light), m);
    for light in &lights.directional {
        color = color.add(directional_unit(light, m, n, v));
    }
    for light in &lights.point {
        color = color.add(point_unit(light, m, position, n, v));
    }
    for light in &lights.spot {
        color = color.add(spot_unit(light, m, position, n, v));
    }
    color
}
