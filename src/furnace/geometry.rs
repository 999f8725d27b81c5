//! The chute trough and other generated furnace meshes.
//!
//! # Conventions
//!
//! The furnace axis is the z axis through the origin, up is +z, gravity is
//! `(0, 0, -g)`. The chute's reference pose (tilt 0) has its hinge (pivot)
//! at the origin, the hinge axis along y, and the chute hanging straight
//! down along -z. The trough's own axis passes through the pivot; the
//! trough opens towards +x and its floor is on the -x side. A tilt by
//! `alpha` is the rotation by `alpha` about the axis `[0, -1, 0]` through
//! the pivot ([`tilt`]): the tip swings out to +x and the floor becomes the
//! lower side. In the tilted pose the chute axis points along
//! [`axis_direction`] `= (sin a, 0, -cos a)` and the floor lies along
//! [`floor_direction`] `= (-cos a, 0, -sin a)` from the trough axis. In a
//! scenario the chute then turns about the furnace axis: the wall's motion
//! is a `spin` about +z through the pivot first (outermost), then the
//! `angles` motion about `[0, -1, 0]` through the pivot, and the pivot is
//! translated to its height (docs/scenario.md, "motion").

use crate::walls::trimesh::{MeshError, MeshOptions, TriMesh, from_triangles};
use glam::{DQuat, DVec3};
use std::f64::consts::PI;

/// Most facets across a trough's cross-section; `segments` is clamped to
/// `2..=MAX_SEGMENTS`.
pub const MAX_SEGMENTS: usize = 1024;

/// Most quadrilaterals (two triangles each) in one trough: the rows along
/// the chute are limited so that `segments * rows` stays below this.
pub const MAX_QUADS: usize = 1 << 20;

/// Cross-section of the chute's trough.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A half-pipe: the half of the circle of radius `width / 2` about the
    /// trough axis on the floor's side.
    Semicircle,
    /// A flat floor `width` wide, `depth` (m) below the trough axis, and two
    /// side walls `depth` high up to the axis's level.
    Rectangle {
        /// Height (m) of the side walls, and the floor's distance below the
        /// trough axis.
        depth: f64,
    },
}

/// The chute: an open trough pivoted on the furnace axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chute {
    /// Length (m) of the trough along its axis.
    pub length: f64,
    /// Width (m) across the trough (the half-pipe's diameter).
    pub width: f64,
    /// The cross-section.
    pub profile: Profile,
    /// Distance (m) along the chute axis from the pivot to the trough's
    /// upper end.
    pub offset: f64,
    /// Facets across the cross-section (at least 2; clamped to
    /// `2..=`[`MAX_SEGMENTS`]).
    pub segments: usize,
}

/// The rotation that tilts the chute by `alpha` (rad) from the vertical:
/// about `[0, -1, 0]`, so that the tip swings out to +x.
pub fn tilt(alpha: f64) -> DQuat {
    DQuat::from_axis_angle(DVec3::NEG_Y, alpha)
}

/// Unit vector along the chute axis, from the pivot towards the tip, at
/// tilt `alpha` (rad): `(sin a, 0, -cos a)`.
pub fn axis_direction(alpha: f64) -> DVec3 {
    DVec3::new(alpha.sin(), 0.0, -alpha.cos())
}

/// Unit vector from the trough axis towards its floor's lowest line, at
/// tilt `alpha` (rad): `(-cos a, 0, -sin a)`.
pub fn floor_direction(alpha: f64) -> DVec3 {
    DVec3::new(-alpha.cos(), 0.0, -alpha.sin())
}

impl Chute {
    /// Triangles of the trough in the reference pose (m): from
    /// `s = offset` to `s = offset + length` along the chute axis from the
    /// pivot; a semicircle of radius `width / 2` about the trough axis, or a
    /// rectangle `width` wide with side walls `depth` high above the flat
    /// floor, whose floor is `depth` below the trough axis (the open top on
    /// the axis's level). The ends are open.
    ///
    /// The semicircle is `segments` flat facets whose corners lie on the
    /// radius (a facet's middle is `(width / 2)(1 - cos(pi / (2 segments)))`
    /// nearer the axis); the rectangle's perimeter `width + 2 depth` is cut
    /// into about `segments` strips, at least one on each face. Along the
    /// chute the trough is cut into rows about as long as a strip is wide
    /// (at most [`MAX_QUADS`]` / segments` rows), so that the mesh's search
    /// grid stays fine. Every triangle's normal (right-hand rule) points
    /// into the trough, towards its open side; contacts are two-sided, so
    /// this orientation only keeps the mesh consistent.
    pub fn triangles(&self) -> Vec<[DVec3; 3]> {
        let segments = self.segments.clamp(2, MAX_SEGMENTS);
        let half = 0.5 * self.width;
        // the cross-section as a polyline in (floor-ward, y) coordinates,
        // running from -y to +y
        let section: Vec<(f64, f64)> = match self.profile {
            Profile::Semicircle => (0..=segments)
                .map(|k| {
                    let phi = -0.5 * PI + PI * k as f64 / segments as f64;
                    (half * phi.cos(), half * phi.sin())
                })
                .collect(),
            Profile::Rectangle { depth } => {
                let cell = (self.width + 2.0 * depth) / segments as f64;
                let pieces = |l: f64| ((l / cell).round() as usize).clamp(1, segments);
                let (nw, nf) = (pieces(depth), pieces(self.width));
                let mut p = Vec::with_capacity(2 * nw + nf + 1);
                p.extend((0..nw).map(|j| (depth * j as f64 / nw as f64, -half)));
                p.extend((0..nf).map(|j| (depth, -half + self.width * j as f64 / nf as f64)));
                p.extend((0..=nw).map(|j| (depth * (1.0 - j as f64 / nw as f64), half)));
                p
            }
        };
        let strip = section
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .fold(0.0, f64::max);
        let max_rows = (MAX_QUADS / section.len().max(1)).max(1);
        let rows = if strip > 0.0 {
            let r = (self.length / strip).ceil();
            if r.is_finite() && r >= 1.0 {
                (r as usize).min(max_rows)
            } else {
                1
            }
        } else {
            1
        };
        let at = |(a, y): (f64, f64), i: usize| {
            let s = self.offset + self.length * i as f64 / rows as f64;
            // reference pose: floor towards -x, chute axis along -z
            DVec3::new(-a, y, -s)
        };
        let mut out = Vec::with_capacity(2 * rows * (section.len() - 1));
        for w in section.windows(2) {
            for i in 0..rows {
                let (p0, q0, p1, q1) = (at(w[0], i), at(w[1], i), at(w[0], i + 1), at(w[1], i + 1));
                out.push([p0, q1, q0]);
                out.push([p0, p1, q1]);
            }
        }
        out
    }

    /// Distance (m) from the trough axis to the floor's lowest line
    /// (`width / 2` for the semicircle, `depth` for the rectangle).
    pub fn floor_depth(&self) -> f64 {
        match self.profile {
            Profile::Semicircle => 0.5 * self.width,
            Profile::Rectangle { depth } => depth,
        }
    }

    /// The trough as a mesh in the reference pose ([`Chute::triangles`]
    /// through [`from_triangles`] with default options).
    pub fn mesh(&self) -> Result<TriMesh, MeshError> {
        from_triangles(&self.triangles(), &MeshOptions::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walls::trimesh::Scratch;

    fn chute(profile: Profile, segments: usize) -> Chute {
        Chute {
            length: 0.6,
            width: 0.15,
            profile,
            offset: 0.1,
            segments,
        }
    }

    /// Every corner lies on the profile between the two ends, and every
    /// normal points into the trough (towards the axis side of its facet).
    #[test]
    fn corners_lie_on_the_profile_and_normals_point_inwards() {
        for profile in [Profile::Semicircle, Profile::Rectangle { depth: 0.06 }] {
            let c = chute(profile, 24);
            let t = c.triangles();
            assert!(!t.is_empty());
            for tri in &t {
                for p in tri {
                    let s = -p.z;
                    assert!(s >= c.offset - 1e-12 && s <= c.offset + c.length + 1e-12);
                    assert!(p.x <= 1e-12, "{p}: on the open side");
                    match profile {
                        Profile::Semicircle => {
                            assert!((p.x.hypot(p.y) - 0.075).abs() < 1e-12, "{p}")
                        }
                        Profile::Rectangle { depth } => {
                            let on_floor = (p.x + depth).abs() < 1e-12;
                            let on_side = (p.y.abs() - 0.075).abs() < 1e-12;
                            assert!(on_floor || on_side, "{p}");
                        }
                    }
                }
                let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                let mid = (tri[0] + tri[1] + tri[2]) / 3.0;
                let to_axis = DVec3::new(-mid.x, -mid.y, 0.0);
                assert!(n.dot(to_axis) > 0.0, "{profile:?}: normal {n} at {mid}");
            }
        }
    }

    /// The half-pipe's facets cover the half-cylinder's area to the
    /// polygon's ratio; the rectangle's faces cover theirs exactly.
    #[test]
    fn area_is_the_profile_perimeter_times_the_length() {
        let n = 32;
        let area = |c: &Chute| c.mesh().unwrap().area();
        let semi = chute(Profile::Semicircle, n);
        let polygon = 2.0 * n as f64 * 0.075 * (PI / (2.0 * n as f64)).sin();
        assert!((area(&semi) - polygon * 0.6).abs() < 1e-12);
        let rect = chute(Profile::Rectangle { depth: 0.05 }, n);
        assert!((area(&rect) - (0.15 + 0.1) * 0.6).abs() < 1e-12);
    }

    /// A sphere resting on the floor inside the trough touches one face
    /// and is pushed towards the trough axis, away from the floor; tilted,
    /// that push has an upward component.
    #[test]
    fn a_sphere_on_the_floor_is_pushed_off_it() {
        let r = 0.004;
        for profile in [Profile::Semicircle, Profile::Rectangle { depth: 0.05 }] {
            let c = chute(profile, 31);
            let m = c.mesh().unwrap();
            let x = DVec3::new(-(c.floor_depth() - r + 1e-5), 0.0, -0.4);
            let (mut near, mut scratch, mut hits) = (Vec::new(), Scratch::default(), Vec::new());
            m.near(x, r, &mut near);
            m.contacts(&near, x, r, &mut scratch, &mut hits);
            assert_eq!(hits.len(), 1, "{profile:?}: {hits:?}");
            // the force on the sphere is along -n
            let push = -hits[0].n;
            assert!((push - DVec3::X).length() < 1e-9, "{profile:?}: {push}");
            for deg in [10.0f64, 30.0, 60.0] {
                let a = deg.to_radians();
                let world = tilt(a) * push;
                assert!((world + floor_direction(a)).length() < 1e-9);
                assert!(world.z > 0.0, "{deg} degrees: {world}");
                assert!((tilt(a) * DVec3::NEG_Z - axis_direction(a)).length() < 1e-15);
            }
        }
    }

    /// Out-of-range counts and odd proportions give a mesh, not a panic.
    #[test]
    fn odd_inputs_are_clamped() {
        for (segments, length, width) in [
            (0, 1.0, 0.1),
            (1, 1.0, 0.1),
            (usize::MAX, 0.05, 0.1),
            (4, 1e9, 1e-9),
            (4, 1e-9, 1e9),
        ] {
            let c = Chute {
                length,
                width,
                profile: Profile::Rectangle { depth: 1e-3 },
                offset: 1e-3,
                segments,
            };
            let t = c.triangles();
            assert!(!t.is_empty() && t.len() <= 2 * MAX_QUADS + 2 * MAX_SEGMENTS);
            let s = Chute {
                profile: Profile::Semicircle,
                ..c
            };
            assert!(!s.triangles().is_empty());
        }
    }
}
