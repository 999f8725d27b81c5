//! A wall's contact surfaces by kind: the analytic ones ([`Analytic`]:
//! planes, plates, cylinders, disks), whose contact with a sphere is
//! computed in closed form, and triangle meshes ([`MeshShape`]), whose
//! contacts come from their triangles. [`Shape`] is either, as a scenario
//! names it; [`crate::walls::WallSet`] keeps the two kinds in separate
//! typed lists, so each sweep gets the type it needs.

use super::{Cylinder, Disk, MeshShape, Plane, Plate, Pose};
use glam::{DQuat, DVec3};

/// A sphere-surface contact: unit normal from the sphere centre towards the
/// surface, overlap (m, positive in contact) and the surface point `p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Unit normal from the sphere centre towards the surface.
    pub n: DVec3,
    /// Overlap (m), positive in contact.
    pub overlap: f64,
    /// The surface point nearest the sphere centre (m).
    pub p: DVec3,
}

/// Polygons for display (points in m).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertices (m).
    pub points: Vec<DVec3>,
    /// Polygons as indices into `points`.
    pub polys: Vec<Vec<u32>>,
}

/// One contact surface of a wall, as a scenario names it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An infinite plane.
    Plane(Plane),
    /// A rectangle of zero thickness, contacted on both faces and its edges.
    Plate(Plate),
    /// A cylindrical shell, contacted from inside, open at both ends.
    Cylinder(Cylinder),
    /// A flat circular disk of zero thickness, contacted on both faces and its rim.
    Disk(Disk),
    /// A triangle mesh in a pose.
    Mesh(MeshShape),
}

/// A surface whose contact with a sphere is computed in closed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Analytic {
    /// An infinite plane.
    Plane(Plane),
    /// A rectangle of zero thickness.
    Plate(Plate),
    /// A cylindrical shell, contacted from inside.
    Cylinder(Cylinder),
    /// A flat circular disk of zero thickness.
    Disk(Disk),
}

/// A [`Shape`] by how its contacts are found.
#[derive(Clone, Copy, Debug)]
pub enum Kind<'a> {
    /// In closed form.
    Analytic(Analytic),
    /// From the triangles.
    Mesh(&'a MeshShape),
}

impl Shape {
    /// The shape by how its contacts are found.
    pub fn kind(&self) -> Kind<'_> {
        match self {
            Shape::Plane(s) => Kind::Analytic(Analytic::Plane(*s)),
            Shape::Plate(s) => Kind::Analytic(Analytic::Plate(*s)),
            Shape::Cylinder(s) => Kind::Analytic(Analytic::Cylinder(*s)),
            Shape::Disk(s) => Kind::Analytic(Analytic::Disk(*s)),
            Shape::Mesh(m) => Kind::Mesh(m),
        }
    }

    /// Reference point for a static wall's torque (m).
    pub fn center(&self) -> DVec3 {
        match self.kind() {
            Kind::Analytic(a) => a.center(),
            Kind::Mesh(m) => m.center(),
        }
    }
}

impl From<Analytic> for Shape {
    fn from(a: Analytic) -> Shape {
        match a {
            Analytic::Plane(s) => Shape::Plane(s),
            Analytic::Plate(s) => Shape::Plate(s),
            Analytic::Cylinder(s) => Shape::Cylinder(s),
            Analytic::Disk(s) => Shape::Disk(s),
        }
    }
}

/// What a wall's motion needs of a surface: to be carried by a rigid
/// pose, and bounds on where it is.
pub trait Placed: Clone {
    /// The surface rotated by `q` about the point `c` (m).
    fn rotated(&self, q: DQuat, c: DVec3) -> Self;

    /// The surface shifted by `d` (m).
    fn translated(&self, d: DVec3) -> Self;

    /// The surface carried by the rigid pose `p`.
    fn moved(&self, p: &Pose) -> Self {
        let rotated = self.rotated(p.q, p.pivot);
        if p.shift == DVec3::ZERO {
            rotated
        } else {
            rotated.translated(p.shift)
        }
    }

    /// A ball (centre, radius in m) holding the surface; infinite for a plane.
    fn bounding_sphere(&self) -> (DVec3, f64);

    /// Reference point for a static wall's torque (m).
    fn center(&self) -> DVec3;

    /// True if rotating about (`c`, `axis`) leaves the surface in place.
    fn invariant_under(&self, c: DVec3, axis: DVec3) -> bool;

    /// Largest distance of any surface point from the axis (`c`, `axis`)
    /// (m); infinite for a plane.
    fn reach_from_axis(&self, c: DVec3, axis: DVec3) -> f64 {
        let (centre, r) = self.bounding_sphere();
        let d = centre - c;
        (d - d.dot(axis) * axis).length() + r
    }

    /// Polygons to draw the surface, an infinite plane as a square of
    /// half-side `plane_half` (m).
    fn polygons(&self, plane_half: f64) -> Mesh;
}

impl Analytic {
    /// The contact of a sphere at `x` (m) of radius `r` (m) if its gap is
    /// below `margin` (m).
    #[inline(always)]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        match self {
            Analytic::Plane(s) => s.hit(x, r, margin),
            Analytic::Plate(s) => s.hit(x, r, margin),
            Analytic::Cylinder(s) => s.hit(x, r, margin),
            Analytic::Disk(s) => s.hit(x, r, margin),
        }
    }
}

impl Placed for Analytic {
    fn rotated(&self, q: DQuat, c: DVec3) -> Analytic {
        let p = |x: DVec3| c + q * (x - c);
        match *self {
            Analytic::Plane(s) => Analytic::Plane(Plane {
                point: p(s.point),
                normal: q * s.normal,
            }),
            Analytic::Plate(s) => Analytic::Plate(Plate {
                center: p(s.center),
                normal: q * s.normal,
                u: q * s.u,
                half: s.half,
            }),
            Analytic::Cylinder(s) => Analytic::Cylinder(Cylinder {
                center: p(s.center),
                axis: q * s.axis,
                ..s
            }),
            Analytic::Disk(s) => Analytic::Disk(Disk {
                center: p(s.center),
                normal: q * s.normal,
                ..s
            }),
        }
    }

    fn translated(&self, d: DVec3) -> Analytic {
        match *self {
            Analytic::Plane(s) => Analytic::Plane(Plane {
                point: s.point + d,
                ..s
            }),
            Analytic::Plate(s) => Analytic::Plate(Plate {
                center: s.center + d,
                ..s
            }),
            Analytic::Cylinder(s) => Analytic::Cylinder(Cylinder {
                center: s.center + d,
                ..s
            }),
            Analytic::Disk(s) => Analytic::Disk(Disk {
                center: s.center + d,
                ..s
            }),
        }
    }

    fn bounding_sphere(&self) -> (DVec3, f64) {
        match self {
            Analytic::Plane(s) => (s.point, f64::INFINITY),
            Analytic::Plate(s) => (s.center, s.half[0].hypot(s.half[1])),
            Analytic::Cylinder(s) => (s.center, s.half_length.hypot(s.radius)),
            Analytic::Disk(s) => (s.center, s.radius),
        }
    }

    fn center(&self) -> DVec3 {
        match self {
            Analytic::Plane(s) => s.point,
            Analytic::Plate(s) => s.center,
            Analytic::Cylinder(s) => s.center,
            Analytic::Disk(s) => s.center,
        }
    }

    fn invariant_under(&self, c: DVec3, axis: DVec3) -> bool {
        let on_axis = |x: DVec3| {
            let d = x - c;
            (d - d.dot(axis) * axis).length() <= 1e-12 * (1.0 + d.length())
        };
        let parallel = |a: DVec3| a.cross(axis).length() <= 1e-12;
        match self {
            Analytic::Plane(s) => parallel(s.normal),
            Analytic::Plate(_) => false,
            Analytic::Cylinder(s) => parallel(s.axis) && on_axis(s.center),
            Analytic::Disk(s) => parallel(s.normal) && on_axis(s.center),
        }
    }

    fn polygons(&self, plane_half: f64) -> Mesh {
        match self {
            Analytic::Plane(s) => s.mesh(plane_half),
            Analytic::Plate(s) => s.mesh(),
            Analytic::Cylinder(s) => s.mesh(),
            Analytic::Disk(s) => s.mesh(),
        }
    }
}

impl Placed for MeshShape {
    fn rotated(&self, q: DQuat, c: DVec3) -> MeshShape {
        MeshShape {
            q: q * self.q,
            t: c + q * (self.t - c),
            ..self.clone()
        }
    }

    fn translated(&self, d: DVec3) -> MeshShape {
        MeshShape {
            t: self.t + d,
            ..self.clone()
        }
    }

    fn bounding_sphere(&self) -> (DVec3, f64) {
        (self.to_world(self.center), self.radius)
    }

    fn center(&self) -> DVec3 {
        self.to_world(self.center)
    }

    /// Never: facets are not invariant under a rotation.
    fn invariant_under(&self, _: DVec3, _: DVec3) -> bool {
        false
    }

    fn polygons(&self, _: f64) -> Mesh {
        self.triangles()
    }
}
