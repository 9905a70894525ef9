//! The f64 geometry of one light at one fragment, and how near a branch it lies.

use glam::{DVec3, Vec3};

use phongkit::reference::f64 as oracle;
use phongkit::scene::{Fragment, LightRef};

/// How close a random case may come to a discontinuity of the model (N.L = 0, R.V = 0,
/// a spot's outer edge). Nearer than this, f32 rounding can flip the branch (or is
/// amplified without bound) and a fixed tolerance against the f64 oracle is no measure
/// of the f32 result; the catalogue tests those edges with exact geometry instead.
const BRANCH_MARGIN: f64 = 1e-3;

/// The f64 geometry of one light at one fragment, as `wgsl/phong.wgsl` computes it.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Unit normal.
    pub n: DVec3,
    /// Unit vector to the camera.
    pub v: DVec3,
    /// Unit vector to the light.
    pub l: DVec3,
    /// Distance to the light (0 for a directional light).
    pub distance: f64,
    /// N.L.
    pub n_dot_l: f64,
    /// R.V, with R = 2 (N.L) N - L.
    pub r_dot_v: f64,
    /// The spot cone's theta = -L.aim (1 for other lights).
    pub theta: f64,
}

/// A fragment's position, unit normal and unit view vector in f64.
#[derive(Clone, Copy, Debug)]
pub(super) struct Frame {
    p: DVec3,
    n: DVec3,
    v: DVec3,
}

impl Frame {
    /// `fragment` seen from `camera`.
    pub(super) fn of(fragment: &Fragment, camera: Vec3) -> Frame {
        let p = fragment.position.as_dvec3();
        Frame {
            p,
            n: oracle::safe_normalize(fragment.normal.as_dvec3()),
            v: oracle::safe_normalize(camera.as_dvec3() - p),
        }
    }
}

impl Geometry {
    /// The geometry of `light` at `fragment` seen from `camera`.
    pub fn of(light: LightRef<'_>, fragment: &Fragment, camera: Vec3) -> Geometry {
        Geometry::at(light, &Frame::of(fragment, camera))
    }

    /// The geometry of `light` in `frame` (the fragment's part, computed once for all
    /// its lights: the same values as [`Geometry::of`]).
    pub(super) fn at(light: LightRef<'_>, frame: &Frame) -> Geometry {
        let Frame { p, n, v } = *frame;
        let to_light = match light {
            LightRef::Directional(d) => -d.direction.as_dvec3(),
            LightRef::Point(l) => l.position.as_dvec3() - p,
            LightRef::Spot(s) => s.position.as_dvec3() - p,
        };
        let l = oracle::safe_normalize(to_light);
        let n_dot_l = n.dot(l);
        let r = 2.0 * n_dot_l * n - l;
        Geometry {
            n,
            v,
            l,
            distance: match light {
                LightRef::Directional(_) => 0.0,
                _ => to_light.length(),
            },
            n_dot_l,
            r_dot_v: r.dot(v),
            theta: match light {
                // The oracle's own theta, as the spot factor sees it.
                LightRef::Spot(s) => oracle::spot_theta(s, l),
                _ => 1.0,
            },
        }
    }

    /// Whether f32 rounding could flip one of the model's branches for this light, or
    /// the spot cone is ill-conditioned: just inside a smooth outer edge the spot factor
    /// (theta - cos_outer) / (cos_inner - cos_outer) has a relative condition number of
    /// about 1 / (theta - cos_outer), so f32's rounding of theta is amplified past any
    /// fixed relative tolerance. (A hard edge is a discontinuity there.)
    pub(super) fn near_a_branch(&self, light: LightRef<'_>) -> bool {
        let near_cone_edge = match light {
            LightRef::Spot(s) => (self.theta - f64::from(s.cos_outer)).abs() < BRANCH_MARGIN,
            _ => false,
        };
        self.n_dot_l.abs() < BRANCH_MARGIN
            || (self.n_dot_l > 0.0 && self.r_dot_v.abs() < BRANCH_MARGIN)
            || near_cone_edge
    }
}
