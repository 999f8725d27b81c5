//! Infinite plane, contacted from the side its normal points to.

use super::{Hit, Mesh};
use glam::DVec3;

/// An infinite plane, contacted from the side its normal points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane (m).
    pub point: DVec3,
    /// Unit normal, pointing into the granular domain.
    pub normal: DVec3,
}

impl Plane {
    /// Contact of a sphere (centre `x`, radius `r`) within `r + margin`.
    #[inline]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        let dist = (x - self.point).dot(self.normal);
        if dist >= r + margin {
            return None;
        }
        Some(Hit {
            n: -self.normal,
            overlap: r - dist,
            p: x - dist * self.normal,
        })
    }

    /// A square patch for display, `half` (m) on a side around `point`.
    pub fn mesh(&self, half: f64) -> Mesh {
        let (u, v) = self.normal.any_orthonormal_pair();
        let c = self.point;
        Mesh {
            points: vec![
                c - half * u - half * v,
                c + half * u - half * v,
                c + half * u + half * v,
                c - half * u + half * v,
            ],
            polys: vec![vec![0, 1, 2, 3]],
        }
    }
}
