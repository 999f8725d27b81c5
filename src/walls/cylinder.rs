//! Finite cylinder contacted on its inner surface (a drum shell), and the
//! flat circular disk used for its end caps.

use super::{Hit, Mesh};
use glam::DVec3;

/// Segments used to draw curved surfaces.
const SEGMENTS: usize = 64;

/// A cylindrical shell, contacted from inside; open at both ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Centre of the axis segment (m).
    pub center: DVec3,
    /// Unit axis.
    pub axis: DVec3,
    /// Inner radius (m).
    pub radius: f64,
    /// Half of the axial length (m).
    pub half_length: f64,
}

impl Cylinder {
    /// Contact of a sphere inside the shell: the closest point of the finite
    /// shell surface. Spheres outside the shell do not touch it.
    #[inline]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        let d = x - self.center;
        let a = d.dot(self.axis);
        if a.abs() > self.half_length + r + margin {
            return None;
        }
        let radial = d - a * self.axis;
        let rho = radial.length();
        if rho < self.radius - r - margin || rho >= self.radius || rho == 0.0 {
            return None;
        }
        let q = self.center
            + a.clamp(-self.half_length, self.half_length) * self.axis
            + radial * (self.radius / rho);
        let delta = q - x;
        let dist = delta.length();
        if dist >= r + margin || dist == 0.0 {
            return None;
        }
        Some(Hit {
            n: delta / dist,
            overlap: r - dist,
            p: q,
        })
    }

    /// The shell as quadrilaterals, for display.
    pub fn mesh(&self) -> Mesh {
        let (u, v) = self.axis.any_orthonormal_pair();
        let h = self.axis * self.half_length;
        let mut points = Vec::with_capacity(2 * SEGMENTS);
        for k in 0..SEGMENTS {
            let phi = 2.0 * std::f64::consts::PI * k as f64 / SEGMENTS as f64;
            let e = (u * phi.cos() + v * phi.sin()) * self.radius;
            points.push(self.center - h + e);
            points.push(self.center + h + e);
        }
        let polys = (0..SEGMENTS)
            .map(|k| {
                let k2 = (k + 1) % SEGMENTS;
                vec![
                    2 * k as u32,
                    2 * k2 as u32,
                    2 * k2 as u32 + 1,
                    2 * k as u32 + 1,
                ]
            })
            .collect();
        Mesh { points, polys }
    }
}

/// A flat circular disk of zero thickness, contacted on both faces and its rim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Centre (m).
    pub center: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Radius (m).
    pub radius: f64,
}

impl Disk {
    /// Contact of a sphere (centre `x`, radius `r`) within `r + margin` of the disk.
    #[inline]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        let d = x - self.center;
        let h = d.dot(self.normal);
        let reach = r + margin;
        if h.abs() >= reach {
            return None;
        }
        let radial = d - h * self.normal;
        let rho = radial.length();
        let q = if rho > self.radius {
            self.center + radial * (self.radius / rho)
        } else {
            self.center + radial
        };
        let delta = q - x;
        let dist2 = delta.length_squared();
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

    /// The disk as a polygon, for display.
    pub fn mesh(&self) -> Mesh {
        let (u, v) = self.normal.any_orthonormal_pair();
        let points = (0..SEGMENTS)
            .map(|k| {
                let phi = 2.0 * std::f64::consts::PI * k as f64 / SEGMENTS as f64;
                self.center + (u * phi.cos() + v * phi.sin()) * self.radius
            })
            .collect();
        Mesh {
            points,
            polys: vec![(0..SEGMENTS as u32).collect()],
        }
    }
}
