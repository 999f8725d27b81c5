//! Finite rectangular plate of zero thickness, contacted on both faces, its
//! edges and its corners (the closest point of the rectangle).

use super::{Hit, Mesh};
use glam::DVec3;

/// A rectangle of zero thickness, contacted on both faces, its edges and corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plate {
    /// Centre (m).
    pub center: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Unit in-plane axis `u`; `v = normal x u`.
    pub u: DVec3,
    /// Half extents along `u` and `v` (m).
    pub half: [f64; 2],
}

impl Plate {
    /// The second in-plane unit axis, `normal x u`.
    pub fn v(&self) -> DVec3 {
        self.normal.cross(self.u)
    }

    /// Closest point of the rectangle to `x`.
    #[inline]
    pub fn closest(&self, x: DVec3) -> DVec3 {
        let d = x - self.center;
        let a = d.dot(self.u).clamp(-self.half[0], self.half[0]);
        let b = d.dot(self.v()).clamp(-self.half[1], self.half[1]);
        self.center + a * self.u + b * self.v()
    }

    /// Contact of a sphere (centre `x`, radius `r`) within `r + margin` of the rectangle.
    #[inline]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        let q = self.closest(x);
        let delta = q - x;
        let dist2 = delta.length_squared();
        let reach = r + margin;
        if dist2 >= reach * reach {
            return None;
        }
        let dist = dist2.sqrt();
        let n = if dist > 0.0 {
            delta / dist
        } else {
            -self.normal
        };
        Some(Hit {
            n,
            overlap: r - dist,
            p: q,
        })
    }

    /// The rectangle, for display.
    pub fn mesh(&self) -> Mesh {
        let (u, v) = (self.u * self.half[0], self.v() * self.half[1]);
        let c = self.center;
        Mesh {
            points: vec![c - u - v, c + u - v, c + u + v, c - u + v],
            polys: vec![vec![0, 1, 2, 3]],
        }
    }
}
