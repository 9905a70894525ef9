//! The f32 reference 24 fragments at a time, for the CPU batch evaluator
//! ([`crate::specialise::shade_batch`]): structure of arrays in 24 lanes, mirroring
//! `wgsl/phong.wgsl` through [`super::f32`] operation by operation.
//!
//! Every lane runs the scalar reference's operations in its order: IEEE add, sub, mul,
//! div and sqrt round the same in a lane as in a scalar, and branches become masks. The
//! lanes come in two implementations of one trait (`lane.rs`): an array of eight that
//! LLVM vectorises for the build's target ([`Isa::Baseline`], SSE2 on x86-64), and one
//! AVX2 register (`avx2.rs`, [`Isa::Avx2`], chosen at run time where the CPU has it). Both
//! run as a `Triple`, three groups of eight side by side: every operation three times on
//! independent registers, so that a core overlaps three dependency chains (one light's
//! chain, from the vector to the light through its square root and divisions to `pow`,
//! is long enough that a core runs out of independent work on one group alone; three
//! measured faster than two or four, `docs/cpu.md`); each point or spot light's distance
//! is computed while the light before it is shaded, taking its square root off that
//! chain (`add_lights_ahead`). Nothing is fused (FMA
//! would change the bits between them), so both give the same bits; a third,
//! [`Isa::Avx2Fma`], fuses the multiply-adds, for measuring what FMA buys.
//!
//! The 24 fragments are read as rows of sixteen floats (a [`Fragment`] is
//! `repr(C)`) and transposed in registers (`Lane::transpose`).
//!
//! The one operation that is not the scalar reference's is `pow`. [`Pow::Lanes`] computes
//! `exp2(y * log2(x))` in the lanes (`pow.rs`), within WGSL's accuracy rule for pow, and
//! 0 where the power is below 2^-100 and cannot change the colour (`absorbs`: exp2's
//! subnormal results cost a microcode assist each, and the colour keeps its bits);
//! [`Pow::Libm`] calls libm's `powf` per lane as the scalar reference does, and then the
//! result equals [`super::f32::shade`] bit for bit (`tests`).

#[cfg(target_arch = "x86_64")]
mod avx2;
mod lane;
mod pow;

use glam::Vec3;

use crate::scene::{DirectionalLight, Fragment, Lights, PointLight, SpotLight};
use lane::{Lane, Portable, Triple};

/// How many fragments are shaded at once (a group; a last, partial group is padded).
pub const LANES: usize = 24;

/// How the lanes compute `pow`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pow {
    /// `exp2(y * log2(x))` in the lanes: the batch evaluator's choice.
    Lanes,
    /// libm's `powf` per lane, as the scalar reference: bit-identical to it, slower.
    Libm,
}

/// Which instructions the lanes run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// What the build targets (on x86-64 without `-C target-cpu`: SSE2, two 128-bit
    /// halves per lane operation).
    Baseline,
    /// AVX2 (x86-64), detected at run time: one 256-bit instruction per lane operation.
    Avx2,
    /// AVX2 with FMA: the multiply-adds of the dot products, the attenuation and `pow`'s
    /// polynomials fused, one rounding each. Not bit-identical to the others (which is
    /// why [`Isa::detected`] never picks it); its colours lie in the WGSL intervals too
    /// (`conform/tests/suite/library_fixtures.rs`). `phongkit bench cpu` times it.
    Avx2Fma,
}

impl Isa {
    /// The fastest bit-identical one this CPU runs: [`Isa::Avx2`] where it has AVX2, else
    /// the baseline.
    pub fn detected() -> Isa {
        if Isa::Avx2.runs_here() {
            Isa::Avx2
        } else {
            Isa::Baseline
        }
    }

    /// Whether this CPU has the instructions (the baseline: always; [`Isa::Avx2`]: AVX2;
    /// [`Isa::Avx2Fma`]: AVX2 and FMA).
    pub fn runs_here(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        return match self {
            Isa::Baseline => true,
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            Isa::Avx2Fma => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
        };
        #[cfg(not(target_arch = "x86_64"))]
        return self == Isa::Baseline;
    }

    /// Its name in tables: `baseline` or `avx2`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx2Fma => "avx2+fma",
        }
    }
}

/// Eight 3-vectors, one per lane.
#[derive(Clone, Copy)]
struct V3<L> {
    x: L,
    y: L,
    z: L,
}

impl<L: Lane> V3<L> {
    #[inline(always)]
    fn zero() -> V3<L> {
        V3::splat(Vec3::ZERO)
    }

    #[inline(always)]
    fn splat(v: Vec3) -> V3<L> {
        V3 {
            x: L::splat(v.x),
            y: L::splat(v.y),
            z: L::splat(v.z),
        }
    }

    #[inline(always)]
    fn add(self, o: V3<L>) -> V3<L> {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }

    #[inline(always)]
    fn sub(self, o: V3<L>) -> V3<L> {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }

    #[inline(always)]
    fn mul(self, o: V3<L>) -> V3<L> {
        V3 {
            x: self.x * o.x,
            y: self.y * o.y,
            z: self.z * o.z,
        }
    }

    /// `s * v` (glam's `f32 * Vec3`).
    #[inline(always)]
    fn scale(self, s: L) -> V3<L> {
        V3 {
            x: s * self.x,
            y: s * self.y,
            z: s * self.z,
        }
    }

    /// glam's `Vec3::dot`: (x x') + (y y') + (z z'), left to right (as multiply-adds,
    /// which give those bits unless fused).
    #[inline(always)]
    fn dot(self, o: V3<L>) -> L {
        self.z.mul_add(o.z, self.y.mul_add(o.y, self.x * o.x))
    }

    /// The lanes of `self` where `mask` holds, zero elsewhere.
    #[inline(always)]
    fn keep(self, mask: L::Mask) -> V3<L> {
        V3 {
            x: L::keep(mask, self.x),
            y: L::keep(mask, self.y),
            z: L::keep(mask, self.z),
        }
    }

    /// The first `out.len()` lanes into `out`, clamped to [0, 1] if `clamp` (as
    /// `Vec3::clamp`: NaN to 0).
    #[inline(always)]
    fn write(self, out: &mut [Vec3], clamp: bool) {
        let c = if clamp {
            let (zero, one) = (L::splat(0.0), L::splat(1.0));
            V3 {
                x: self.x.max(zero).min(one),
                y: self.y.max(zero).min(one),
                z: self.z.max(zero).min(one),
            }
        } else {
            self
        };
        let out: &mut [f32] = bytemuck::cast_slice_mut(out);
        if out.len() == 3 * L::WIDTH {
            L::store_interleaved(c.x, c.y, c.z, out);
        } else {
            // A last, partial group: through a full group's worth of floats.
            let mut interleaved = [0.0; 3 * LANES];
            L::store_interleaved(c.x, c.y, c.z, &mut interleaved);
            let n = out.len();
            out.copy_from_slice(&interleaved[..n]);
        }
    }
}

/// The materials of a group's fragments, and how `pow` is computed for them.
struct Materials<L> {
    ambient: V3<L>,
    diffuse: V3<L>,
    specular: V3<L>,
    shininess: L,
    pow: Pow,
}

/// Mirrors `phong_safe_normalize` ([`super::f32::safe_normalize`]).
#[inline(always)]
fn safe_normalize<L: Lane>(v: V3<L>) -> V3<L> {
    normalize_by(v, v.dot(v).sqrt())
}

/// `safe_normalize(v)` given `len = sqrt(v . v)` (computed once where the length is also
/// needed: the same operations, so the same bits).
#[inline(always)]
fn normalize_by<L: Lane>(v: V3<L>, len: L) -> V3<L> {
    let ok = len.ge(L::splat(1.0842022e-19));
    V3 {
        x: v.x / len,
        y: v.y / len,
        z: v.z / len,
    }
    .keep(ok)
}

/// Mirrors `phong_diffuse`.
#[inline(always)]
fn diffuse<L: Lane>(n: V3<L>, l: V3<L>, kd: V3<L>, light_color: V3<L>) -> V3<L> {
    let n_dot_l = n.dot(l).max(L::splat(0.0));
    kd.mul(light_color).scale(n_dot_l)
}

/// One light's diffuse and specular terms up to `pow` ([`lit`]); [`Lit::finish`] adds
/// them. The split lets [`PowCount`] count where `pow` runs by the lanes' own masks
/// without shading.
struct Lit<L: Lane> {
    diffuse: V3<L>,
    /// k_s i_s.
    coefficient: V3<L>,
    r_dot_v: L,
    /// Where `pow` is needed: both branches of `phong_specular` pass and the
    /// coefficient is not zero (elsewhere it would multiply a finite power by 0; a
    /// negative one, which scene files reject but the plain structs allow, is shaded as
    /// the scalar reference shades it).
    active: L::Mask,
    /// Attenuation (times the spot factor); `None` for directional lights.
    scale: Option<L>,
}

/// Mirrors `phong_diffuse` and `phong_specular` up to its `pow`, for a light from
/// direction `l` (unit or zero).
#[inline(always)]
fn lit<L: Lane>(
    n: V3<L>,
    l: V3<L>,
    v: V3<L>,
    m: &Materials<L>,
    color: Vec3,
    specular_color: Vec3,
    scale: Option<L>,
) -> Lit<L> {
    let zero = L::splat(0.0);
    let diffuse = diffuse(n, l, m.diffuse, V3::splat(color));
    let n_dot_l = n.dot(l);
    let r = n.scale(L::splat(2.0) * n_dot_l).sub(l);
    let r_dot_v = r.dot(v);
    let coefficient = m.specular.mul(V3::splat(specular_color));
    let no_coefficient = L::all_zero(coefficient.x, coefficient.y, coefficient.z);
    let active = L::and_not(L::and(n_dot_l.gt(zero), r_dot_v.gt(zero)), no_coefficient);
    Lit {
        diffuse,
        coefficient,
        r_dot_v,
        active,
        scale,
    }
}

impl<L: Lane> Lit<L> {
    /// Diffuse plus specular, times the attenuation.
    #[inline(always)]
    fn finish(self, m: &Materials<L>) -> V3<L> {
        let terms = self.diffuse.add(self.specular(m));
        match self.scale {
            Some(a) => terms.scale(a),
            None => terms,
        }
    }

    /// Lanes where a specular term of at most 2^-100 (1 + 2^-22) |k_s i_s| cannot change
    /// the diffuse term it is added to ([`absorbs`]) in any channel: there `pow` may give 0
    /// for such a power and the colour keeps its bits ([`pow::pow`]).
    #[inline(always)]
    fn negligible(&self) -> L::Mask {
        let (d, c) = (self.diffuse, self.coefficient);
        L::and(
            L::and(absorbs(d.x, c.x), absorbs(d.y, c.y)),
            absorbs(d.z, c.z),
        )
    }

    /// Whether some lane needs `pow`: none, and the group skips it.
    #[inline(always)]
    fn needs_pow(&self) -> bool {
        L::any(self.active)
    }

    /// The rest of `phong_specular`: `pow` where some lane is active.
    #[inline(always)]
    fn specular(&self, m: &Materials<L>) -> V3<L> {
        if !self.needs_pow() {
            return V3::zero();
        }
        let p = match m.pow {
            Pow::Lanes => pow::pow(
                self.r_dot_v,
                m.shininess,
                self.active,
                #[inline(always)]
                || self.negligible(),
            ),
            Pow::Libm => {
                let lanes = L::bits(self.active);
                let (mut base, mut exponent) = ([0.0; LANES], [0.0; LANES]);
                self.r_dot_v.store(&mut base);
                m.shininess.store(&mut exponent);
                let p: [f32; LANES] = std::array::from_fn(|i| {
                    if lanes & (1 << i) != 0 {
                        base[i].powf(exponent[i])
                    } else {
                        0.0
                    }
                });
                L::load(&p)
            }
        };
        self.coefficient.scale(p).keep(self.active)
    }
}

/// `color` plus each light's terms, one light at a time, in order (as the scalar
/// reference sums them): with three groups side by side, measured faster than two
/// lights' [`lit`]s in one block (`docs/cpu.md`).
#[inline(always)]
fn add_lights<L: Lane, T>(
    mut color: V3<L>,
    m: &Materials<L>,
    lights: &[T],
    lit: impl Fn(&T) -> Lit<L>,
) -> V3<L> {
    for light in lights {
        color = color.add(lit(light).finish(m));
    }
    color
}

/// [`add_lights`] for lights with a position, `lit` taking each light's [`distance`],
/// which is computed while the light before it is shaded: its square root is then off
/// the chain of dependent operations that holds the core's window (`docs/cpu.md`, "The
/// distance one light ahead"). The same operations on the same values, so the same bits.
#[inline(always)]
fn add_lights_ahead<L: Lane, T: Positioned>(
    mut color: V3<L>,
    m: &Materials<L>,
    lights: &[T],
    position: V3<L>,
    lit: impl Fn(&T, L) -> Lit<L>,
) -> V3<L> {
    let Some(first) = lights.first() else {
        return color;
    };
    let mut d = distance(first, position);
    for (i, light) in lights.iter().enumerate() {
        let next = lights.get(i + 1).map(
            #[inline(always)]
            |next| distance(next, position),
        );
        color = color.add(lit(light, d).finish(m));
        if let Some(next) = next {
            d = next;
        }
    }
    color
}

/// Lanes where `d + c p` has the bits of `d + c 0` for every `0 <= p <= 2^-100 (1 +
/// 2^-22)`, so that [`pow::pow`] may give 0 for such a p: `c` is zero
/// (then `c p` is a zero of `c`'s sign, as `c 0` is), or `|d| >= 2^-100` and `|c| <
/// 2^73 |d|`, so that `|c p| < 2^-27 (1 + 2^-22) |d|` (plus at most 2^-150 where `c p`
/// is subnormal) stays below half an ulp of `d` (at least `2^-25 |d|`), and `d + c p`
/// rounds to `d`. NaNs fail both tests. `docs/cpu.md` has what this buys.
#[inline(always)]
fn absorbs<L: Lane>(d: L, c: L) -> L::Mask {
    let zero = L::splat(0.0);
    let (d, c) = (d.abs(), c.abs());
    let large = L::and(
        d.ge(L::splat(2f32.powi(-100))),
        (d * L::splat(2f32.powi(73))).gt(c),
    );
    L::or(c.eq(zero), large)
}

/// Mirrors `phong_attenuation`.
#[inline(always)]
fn attenuation<L: Lane>(distance: L, c: Vec3) -> L {
    let (cx, cy, cz) = (L::splat(c.x), L::splat(c.y), L::splat(c.z));
    // cx + cy d + (cz d) d, as multiply-adds.
    let denominator = (cz * distance).mul_add(distance, cy.mul_add(distance, cx));
    L::splat(1.0) / denominator.max(L::splat(f32::MIN_POSITIVE))
}

/// Mirrors `phong_spot_factor` for the unit vectors `l` towards the light.
#[inline(always)]
fn spot_factor<L: Lane>(light: &SpotLight, l: V3<L>) -> L {
    let aim = V3::splat(super::f32::safe_normalize(light.direction));
    let theta = V3::zero().sub(l).dot(aim);
    let cos_outer = L::splat(light.cos_outer);
    if light.cos_inner <= light.cos_outer {
        return L::keep(theta.ge(cos_outer), L::splat(1.0));
    }
    ((theta - cos_outer) / (L::splat(light.cos_inner) - cos_outer))
        .max(L::splat(0.0))
        .min(L::splat(1.0))
}

#[inline(always)]
fn directional<L: Lane>(light: &DirectionalLight, m: &Materials<L>, n: V3<L>, v: V3<L>) -> Lit<L> {
    let l = V3::splat(super::f32::safe_normalize(-light.direction));
    lit(n, l, v, m, light.color, light.specular, None)
}

/// A point or spot light: one with a position, whose distance from the fragments
/// [`add_lights_ahead`] computes while the light before it is shaded.
trait Positioned {
    fn position(&self) -> Vec3;
}

impl Positioned for PointLight {
    fn position(&self) -> Vec3 {
        self.position
    }
}

impl Positioned for SpotLight {
    fn position(&self) -> Vec3 {
        self.position
    }
}

/// The distance from `position` to `light`: `phong_point`'s and `phong_spot`'s
/// `phong_length(to_light)`.
#[inline(always)]
fn distance<L: Lane, T: Positioned>(light: &T, position: V3<L>) -> L {
    let to_light = V3::splat(light.position()).sub(position);
    to_light.dot(to_light).sqrt()
}

/// The unit vector from `position` to `light`, given their [`distance`]: `phong_point`'s
/// and `phong_spot`'s `phong_safe_normalize(to_light)`, sharing the square root (the
/// vector is computed again: the same operations, so the same bits).
#[inline(always)]
fn towards<L: Lane, T: Positioned>(light: &T, position: V3<L>, distance: L) -> V3<L> {
    normalize_by(V3::splat(light.position()).sub(position), distance)
}

#[inline(always)]
fn point<L: Lane>(
    light: &PointLight,
    m: &Materials<L>,
    position: V3<L>,
    n: V3<L>,
    v: V3<L>,
    distance: L,
) -> Lit<L> {
    let l = towards(light, position, distance);
    let a = attenuation(distance, light.attenuation);
    lit(n, l, v, m, light.color, light.specular, Some(a))
}

#[inline(always)]
fn spot<L: Lane>(
    light: &SpotLight,
    m: &Materials<L>,
    position: V3<L>,
    n: V3<L>,
    v: V3<L>,
    distance: L,
) -> Lit<L> {
    let l = towards(light, position, distance);
    let factor = spot_factor(light, l) * attenuation(distance, light.attenuation);
    lit(n, l, v, m, light.color, light.specular, Some(factor))
}

/// A group's fragments as lanes: what every light of [`shade_unclamped`] reads.
struct Group<L: Lane> {
    position: V3<L>,
    /// The unit normals.
    n: V3<L>,
    /// The unit vectors to the camera.
    v: V3<L>,
    m: Materials<L>,
}

impl<L: Lane> Group<L> {
    /// Transposes the group's rows into lanes and normalises its normals and view vectors.
    #[inline(always)]
    fn new(lights: &Lights, group: &[Fragment; LANES], pow: Pow) -> Group<L> {
        // Column k of the rows: the fragments' k-th floats (position 0..3, normal 3..6,
        // ambient 6..9, diffuse 9..12, specular 12..15, shininess 15).
        let c = L::transpose(bytemuck::cast_slice(group));
        let v3 = |k: usize| V3 {
            x: c[k],
            y: c[k + 1],
            z: c[k + 2],
        };
        let position = v3(0);
        // The scalar reference normalises these once per light; the result is the same.
        Group {
            position,
            n: safe_normalize(v3(3)),
            v: safe_normalize(V3::splat(lights.camera).sub(position)),
            m: Materials {
                ambient: v3(6),
                diffuse: v3(9),
                specular: v3(12),
                shininess: c[15],
                pow,
            },
        }
    }

    /// `start` folded over every light's [`Lit`], directional, point then spot lights:
    /// the group's colour ([`Colour`]) or how many lights run `pow` ([`PowCount`]).
    #[inline(always)]
    fn fold<F: Fold<L>>(&self, lights: &Lights, start: F) -> F {
        let Group {
            position,
            n,
            v,
            ref m,
        } = *self;
        // The closures are inlined into the instruction set's function (a closure does
        // not inherit its `target_feature`s, and called out of line it would not
        // vectorise).
        let f = start.fold(
            m,
            &lights.directional,
            #[inline(always)]
            |l| directional(l, m, n, v),
        );
        let f = f.fold_positioned(
            m,
            &lights.point,
            position,
            #[inline(always)]
            |l, d| point(l, m, position, n, v, d),
        );
        f.fold_positioned(
            m,
            &lights.spot,
            position,
            #[inline(always)]
            |l, d| spot(l, m, position, n, v, d),
        )
    }
}

/// What [`Group::fold`] does with each kind of light's [`Lit`]s.
trait Fold<L: Lane>: Sized {
    fn fold<T>(self, m: &Materials<L>, lights: &[T], lit: impl Fn(&T) -> Lit<L>) -> Self;

    /// [`Fold::fold`] for lights with a position: `lit` takes a light and its
    /// [`distance`] from the group's fragments at `position`.
    #[inline(always)]
    fn fold_positioned<T: Positioned>(
        self,
        m: &Materials<L>,
        lights: &[T],
        position: V3<L>,
        lit: impl Fn(&T, L) -> Lit<L>,
    ) -> Self {
        self.fold(
            m,
            lights,
            #[inline(always)]
            |l| lit(l, distance(l, position)),
        )
    }
}

/// The colour so far: the lights' terms added in order ([`add_lights`]).
struct Colour<L>(V3<L>);

impl<L: Lane> Fold<L> for Colour<L> {
    #[inline(always)]
    fn fold<T>(self, m: &Materials<L>, lights: &[T], lit: impl Fn(&T) -> Lit<L>) -> Self {
        Colour(add_lights(self.0, m, lights, lit))
    }

    /// Each light's distance computed one light ahead ([`add_lights_ahead`]).
    #[inline(always)]
    fn fold_positioned<T: Positioned>(
        self,
        m: &Materials<L>,
        lights: &[T],
        position: V3<L>,
        lit: impl Fn(&T, L) -> Lit<L>,
    ) -> Self {
        Colour(add_lights_ahead(self.0, m, lights, position, lit))
    }
}

/// How many lights so far run `pow` for the group (some lane is active).
struct PowCount(usize);

impl<L: Lane> Fold<L> for PowCount {
    #[inline(always)]
    fn fold<T>(self, _: &Materials<L>, lights: &[T], lit: impl Fn(&T) -> Lit<L>) -> Self {
        PowCount(self.0 + lights.iter().filter(|l| lit(l).needs_pow()).count())
    }
}

/// The unclamped colours of a group (mirrors [`super::f32::shade_unclamped`]).
#[inline(always)]
fn shade_unclamped<L: Lane>(lights: &Lights, group: &[Fragment; LANES], pow: Pow) -> V3<L> {
    let group = Group::<L>::new(lights, group, pow);
    let ambient = V3::splat(lights.ambient_light).mul(group.m.ambient);
    group.fold(lights, Colour(ambient)).0
}

/// How often the lanes run `pow` in shading `fragments` lit by `lights`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PowRuns {
    /// Pairs of a group of [`LANES`] fragments (the last one padded) and a light.
    pub of: usize,
    /// Those in which some fragment's specular term needs `pow` (N.L > 0, R.V > 0 and
    /// k_s i_s not zero): the lanes run `pow` for the whole group there and skip it in
    /// the others.
    pub ran: usize,
}

/// [`PowRuns`] for `fragments` lit by `lights`, by the lanes' own conditions (the same
/// on every instruction set), without shading them: how `phongkit bench cpu` counts the
/// flop the lanes run.
///
/// ```
/// use glam::{Vec3, vec3};
/// use phongkit::reference::lanes::{LANES, pow_runs};
/// use phongkit::scene::{Fragment, Lights, Material, PointLight};
///
/// let light = PointLight {
///     position: vec3(0.0, 2.0, 0.0),
///     color: Vec3::ONE,
///     specular: Vec3::ONE,
///     attenuation: vec3(1.0, 0.0, 0.0),
/// };
/// let lights = Lights { camera: vec3(0.0, 5.0, 0.0), point: vec![light], ..Lights::default() };
/// let shiny = Material { specular: Vec3::ONE, ..Material::diffuse(Vec3::ONE) };
/// let facing = |y: f32| Fragment { position: Vec3::ZERO, normal: vec3(0.0, y, 0.0), material: shiny };
/// // A group facing the light and camera, then one facing away from both.
/// let fragments: Vec<Fragment> = (0..2 * LANES).map(|i| facing(if i < LANES { 1.0 } else { -1.0 })).collect();
/// let runs = pow_runs(&lights, &fragments);
/// assert_eq!((runs.ran, runs.of), (1, 2));
/// ```
pub fn pow_runs(lights: &Lights, fragments: &[Fragment]) -> PowRuns {
    let ran = fragments
        .chunks(LANES)
        .map(|f| {
            Group::<Triple<Portable>>::new(lights, &padded(f), Pow::Lanes)
                .fold(lights, PowCount(0))
                .0
        })
        .sum();
    PowRuns {
        of: fragments.len().div_ceil(LANES) * lights.count(),
        ran,
    }
}

/// A group of up to [`LANES`] fragments, padded with copies of its last one.
fn padded(f: &[Fragment]) -> [Fragment; LANES] {
    std::array::from_fn(|i| f[i.min(f.len() - 1)])
}

/// Shades any number of fragments, [`LANES`] at a time (the last group padded with copies
/// of its last fragment), into `out`, with [`Pow::Lanes`] on [`Isa::detected`]: the clamped
/// colours, each within its WGSL interval. Precondition: `out.len() ==
/// fragments.len()`.
pub fn shade_all(lights: &Lights, fragments: &[Fragment], out: &mut [Vec3]) {
    shade_all_with(lights, fragments, out, Pow::Lanes, Isa::detected());
}

/// [`shade_all`] without the clamp: the unclamped colours, as
/// [`super::f32::shade_unclamped`] gives them but for `pow`.
pub fn shade_all_unclamped(lights: &Lights, fragments: &[Fragment], out: &mut [Vec3]) {
    dispatch(lights, fragments, out, Pow::Lanes, Isa::detected(), false);
}

/// [`shade_all`] with a chosen `pow` and instruction set. [`Isa::Avx2`] runs the baseline
/// where the CPU lacks AVX2, [`Isa::Avx2Fma`] AVX2 without FMA where it lacks FMA; all but
/// the fused one give the same bits.
pub fn shade_all_with(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    pow: Pow,
    isa: Isa,
) {
    dispatch(lights, fragments, out, pow, isa, true);
}

/// [`shade_groups`] on `isa` where the CPU has it, else on the baseline.
fn dispatch(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    pow: Pow,
    isa: Isa,
    clamp: bool,
) {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2Fma && isa.runs_here() {
        // SAFETY: the CPU has AVX2 and FMA, the features the function enables.
        unsafe { shade_all_avx2_fma(lights, fragments, out, pow, clamp) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if matches!(isa, Isa::Avx2 | Isa::Avx2Fma) && Isa::Avx2.runs_here() {
        // SAFETY: the CPU has AVX2, the only feature the function enables.
        unsafe { shade_all_avx2(lights, fragments, out, pow, clamp) };
        return;
    }
    let _ = isa;
    shade_groups::<Triple<Portable>>(lights, fragments, out, pow, clamp);
}

/// [`shade_groups`] on AVX2 registers, compiled for AVX2: call it only where the CPU
/// has AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn shade_all_avx2(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    pow: Pow,
    clamp: bool,
) {
    shade_groups::<Triple<avx2::Avx2<false>>>(lights, fragments, out, pow, clamp);
}

/// [`shade_groups`] on AVX2 registers with fused multiply-adds, compiled for AVX2 and
/// FMA: call it only where the CPU has both.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn shade_all_avx2_fma(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    pow: Pow,
    clamp: bool,
) {
    shade_groups::<Triple<avx2::Avx2<true>>>(lights, fragments, out, pow, clamp);
}

/// The loop over groups, inlined into each instruction set's function.
#[inline(always)]
fn shade_groups<L: Lane>(
    lights: &Lights,
    fragments: &[Fragment],
    out: &mut [Vec3],
    pow: Pow,
    clamp: bool,
) {
    // A group is as wide as the lanes (`transpose` reads `L::WIDTH` rows).
    const { assert!(L::WIDTH == LANES) };
    /// The padded last group, on a 64-byte line. Its alignment, above the stack's 16
    /// bytes, is what makes LLVM realign the function's frame before it allocates
    /// registers, so that the 256-bit spill slots are 32-byte aligned: without it they are
    /// where the caller's stack puts them, and 17-37% of the AVX2 loop's stack accesses
    /// straddle two cache lines, depending on the caller (`docs/cpu.md`).
    #[repr(C, align(64))]
    struct Padded([Fragment; LANES]);
    for (f, o) in fragments.chunks(LANES).zip(out.chunks_mut(LANES)) {
        let last: Padded;
        let group = match f.try_into() {
            Ok(group) => group,
            Err(_) => {
                last = Padded(padded(f));
                &last.0
            }
        };
        shade_unclamped::<L>(lights, group, pow).write(o, clamp);
    }
}

#[cfg(test)]
mod tests {
    use super::lane::{EIGHT, Lane, Portable};
    use super::*;
    use proptest::prelude::*;

    /// Lane 0 of `absorbs(d, c)` on the portable lanes.
    fn absorbs_one(d: f32, c: f32) -> bool {
        let (d, c) = (Portable::load(&[d; EIGHT]), Portable::load(&[c; EIGHT]));
        Portable::bits(absorbs(d, c)) & 1 == 1
    }

    /// Any f32, NaNs, infinities, zeros and subnormals included, half of them near 1.
    fn any_f32() -> impl Strategy<Value = f32> {
        prop_oneof![any::<u32>().prop_map(f32::from_bits), -4.0f32..4.0]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// Where `absorbs` holds, adding `c p` for any p the flush may replace by 0 gives
        /// the bits that adding `c 0` gives: `pow`'s 0 cannot show.
        #[test]
        fn where_absorbs_holds_a_negligible_power_leaves_the_sum_as_with_zero(
            d in any_f32(),
            c in any_f32(),
            p_bits in 0u32..=(2f32.powi(-100) * (1.0 + 2f32.powi(-22))).to_bits(),
        ) {
            let p = f32::from_bits(p_bits);
            if absorbs_one(d, c) {
                prop_assert_eq!((d + c * p).to_bits(), (d + c * 0.0).to_bits(), "d {:e} c {:e} p {:e}", d, c, p);
            }
        }
    }

    /// `all_zero(a, b, c)`'s bits and `abs(a)` on lanes `L`.
    fn all_zero_and_abs<L: Lane>(
        a: [f32; EIGHT],
        b: [f32; EIGHT],
        c: [f32; EIGHT],
    ) -> (u32, [f32; EIGHT]) {
        let (a, b, c) = (L::load(&a), L::load(&b), L::load(&c));
        let mut abs = [0.0; EIGHT];
        a.abs().store(&mut abs);
        (L::bits(L::all_zero(a, b, c)), abs)
    }

    /// Zeros, subnormals, normals, infinities and NaNs (quiet, signalling, negative).
    fn special_values() -> [f32; 12] {
        [
            0x0000_0000,
            0x8000_0000,
            0x0000_0001,
            0x8000_0001,
            0x0080_0000,
            0x3f80_0000,
            0xbf80_0000,
            0x7f80_0000,
            0xff80_0000,
            0x7fc0_0000,
            0xffc0_0000,
            0x7f80_0001,
        ]
        .map(f32::from_bits)
    }

    /// `keep(m, a)` and `clear(m, a)` on lanes `L`, for the masks `a > b`, `a >= b and
    /// not b == 0` and `a == b or b > a`: the bits of each.
    fn keep_and_clear<L: Lane>(a: [f32; EIGHT], b: [f32; EIGHT]) -> [[u32; EIGHT]; 6] {
        let (a, b) = (L::load(&a), L::load(&b));
        let masks = [
            a.gt(b),
            L::and_not(a.ge(b), b.eq(L::splat(0.0))),
            L::or(a.eq(b), b.gt(a)),
        ];
        let mut out = [[0; EIGHT]; 6];
        for (k, m) in masks.into_iter().enumerate() {
            for (j, x) in [L::keep(m, a), L::clear(m, a)].into_iter().enumerate() {
                let mut lanes = [0.0; EIGHT];
                x.store(&mut lanes);
                out[2 * k + j] = lanes.map(f32::to_bits);
            }
        }
        out
    }

    #[test]
    fn keep_and_clear_are_a_select_with_zero_on_every_isa() {
        let values = special_values();
        let pairs: Vec<(f32, f32)> = values
            .iter()
            .flat_map(|&a| values.map(|b| (a, b)))
            .collect();
        for chunk in pairs.chunks(EIGHT) {
            let a: [f32; EIGHT] = std::array::from_fn(|i| chunk[i].0);
            let b: [f32; EIGHT] = std::array::from_fn(|i| chunk[i].1);
            let conditions: [fn(f32, f32) -> bool; 3] = [
                |a, b| a > b,
                |a, b| a >= b && b != 0.0,
                |a, b| a == b || b > a,
            ];
            let mut wanted = [[0; EIGHT]; 6];
            for (k, holds) in conditions.iter().enumerate() {
                wanted[2 * k] =
                    std::array::from_fn(|i| if holds(a[i], b[i]) { a[i] } else { 0.0 }.to_bits());
                wanted[2 * k + 1] =
                    std::array::from_fn(|i| if holds(a[i], b[i]) { 0.0 } else { a[i] }.to_bits());
            }
            assert_eq!(keep_and_clear::<Portable>(a, b), wanted, "{a:?} {b:?}");
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                #[target_feature(enable = "avx2")]
                fn on_avx2(a: [f32; EIGHT], b: [f32; EIGHT]) -> [[u32; EIGHT]; 6] {
                    keep_and_clear::<super::avx2::Avx2<false>>(a, b)
                }
                // SAFETY: the CPU has AVX2.
                assert_eq!(unsafe { on_avx2(a, b) }, wanted, "avx2: {a:?} {b:?}");
            }
        }
    }

    #[test]
    fn all_zero_and_abs_are_the_scalar_tests_on_every_isa() {
        let values = special_values();
        let mut triples = Vec::new();
        for a in values {
            for b in values {
                triples.extend(values.map(|c| [a, b, c]));
            }
        }
        for chunk in triples.chunks(EIGHT) {
            let column = |k: usize| -> [f32; EIGHT] {
                std::array::from_fn(|i| chunk[i.min(chunk.len() - 1)][k])
            };
            let (a, b, c) = (column(0), column(1), column(2));
            let zero: u32 = (0..EIGHT)
                .filter(|&i| a[i] == 0.0 && b[i] == 0.0 && c[i] == 0.0)
                .map(|i| 1 << i)
                .sum();
            let abs = a.map(|a| a.abs().to_bits());
            let (bits, got) = all_zero_and_abs::<Portable>(a, b, c);
            assert_eq!(
                (bits, got.map(f32::to_bits)),
                (zero, abs),
                "{a:?} {b:?} {c:?}"
            );
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                #[target_feature(enable = "avx2")]
                fn on_avx2(
                    a: [f32; EIGHT],
                    b: [f32; EIGHT],
                    c: [f32; EIGHT],
                ) -> (u32, [f32; EIGHT]) {
                    all_zero_and_abs::<super::avx2::Avx2<false>>(a, b, c)
                }
                // SAFETY: the CPU has AVX2.
                let (bits, got) = unsafe { on_avx2(a, b, c) };
                assert_eq!(
                    (bits, got.map(f32::to_bits)),
                    (zero, abs),
                    "avx2: {a:?} {b:?} {c:?}"
                );
            }
        }
    }

    #[test]
    fn absorbs_holds_for_a_large_sum_and_a_zero_coefficient_only() {
        assert!(absorbs_one(0.5, 1.0));
        assert!(absorbs_one(-0.5, -3.0e20));
        assert!(absorbs_one(0.0, 0.0) && absorbs_one(-0.0, -0.0));
        // The largest p times c could round the sum up, or the sum is too small.
        assert!(!absorbs_one(1.0, 2f32.powi(73)));
        assert!(!absorbs_one(2f32.powi(-101), 1e-30));
        assert!(!absorbs_one(0.0, 1.0));
        assert!(!absorbs_one(f32::NAN, 1.0) && !absorbs_one(1.0, f32::NAN));
        assert!(absorbs_one(f32::INFINITY, 1.0));
    }
}
