//! Vectors of three intervals.

use glam::Vec3;

use super::arith::*;

/// A vector of three intervals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IVec3 {
    /// x.
    pub x: Interval,
    /// y.
    pub y: Interval,
    /// z.
    pub z: Interval,
}

impl IVec3 {
    /// The exact zero vector.
    pub const ZERO: IVec3 = IVec3 {
        x: Interval::ZERO,
        y: Interval::ZERO,
        z: Interval::ZERO,
    };

    /// An f32 input vector.
    pub fn input(v: Vec3) -> IVec3 {
        IVec3 {
            x: Interval::input(v.x),
            y: Interval::input(v.y),
            z: Interval::input(v.z),
        }
    }

    /// The components as an array.
    pub fn to_array(self) -> [Interval; 3] {
        [self.x, self.y, self.z]
    }

    pub(super) fn map2(self, o: IVec3, f: impl Fn(Interval, Interval) -> Interval) -> IVec3 {
        IVec3 {
            x: f(self.x, o.x),
            y: f(self.y, o.y),
            z: f(self.z, o.z),
        }
    }

    pub(super) fn map(self, f: impl Fn(Interval) -> Interval) -> IVec3 {
        IVec3 {
            x: f(self.x),
            y: f(self.y),
            z: f(self.z),
        }
    }

    /// Componentwise hull.
    pub fn hull(self, o: IVec3) -> IVec3 {
        self.map2(o, Interval::hull)
    }

    pub(super) fn add(self, o: IVec3) -> IVec3 {
        self.map2(o, add)
    }

    pub(super) fn sub(self, o: IVec3) -> IVec3 {
        self.map2(o, sub)
    }

    pub(super) fn mul(self, o: IVec3) -> IVec3 {
        self.map2(o, mul)
    }

    pub(super) fn scale(self, s: Interval) -> IVec3 {
        self.map(|c| mul(c, s))
    }

    pub(super) fn div_scalar(self, s: Interval) -> IVec3 {
        self.map(|c| div(c, s))
    }

    pub(super) fn neg(self) -> IVec3 {
        self.map(neg)
    }

    /// dot: the products rounded (or fused), summed in any of the three orders.
    pub(super) fn dot(self, o: IVec3) -> Interval {
        let [a, b, c] = [mul(self.x, o.x), mul(self.y, o.y), mul(self.z, o.z)];
        add(add(a, b), c)
            .hull(add(add(a, c), b))
            .hull(add(add(b, c), a))
    }

    /// length = sqrt(dot(v, v)).
    pub(super) fn length(self) -> Interval {
        sqrt(self.dot(self))
    }
}
