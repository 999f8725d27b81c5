//! Walls: rigid bodies with prescribed motion, made of contact surfaces.
//!
//! A [`Wall`] is one rigid body (a drum with its end caps, a ledge section)
//! made of one or more [`Shape`]s. Its motion is a rotation about a fixed axis
//! at a prescribed speed from a start time, with an optional linear ramp; it
//! can be removed at a given time. The wall-contact convention of the spec:
//! the wall is body j with `w_j = W_w` and `r_j = p - c_w`, so its surface
//! velocity at the contact point `p` is `W_w x (p - c_w)`.

pub mod cylinder;
pub mod plane;
pub mod plate;

pub use cylinder::{Cylinder, Disk};
pub use plane::Plane;
pub use plate::Plate;

use glam::{DQuat, DVec3};

/// A sphere-surface contact: unit normal from the sphere centre towards the
/// surface, overlap (m, positive in contact) and the surface point `p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub n: DVec3,
    pub overlap: f64,
    pub p: DVec3,
}

/// Polygons for display (points in m).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub points: Vec<DVec3>,
    pub polys: Vec<Vec<u32>>,
}

/// One contact surface of a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Plane(Plane),
    Plate(Plate),
    Cylinder(Cylinder),
    Disk(Disk),
}

impl Shape {
    #[inline(always)]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        match self {
            Shape::Plane(s) => s.hit(x, r, margin),
            Shape::Plate(s) => s.hit(x, r, margin),
            Shape::Cylinder(s) => s.hit(x, r, margin),
            Shape::Disk(s) => s.hit(x, r, margin),
        }
    }

    /// The shape rotated by `q` about the point `c`.
    pub fn rotated(&self, q: DQuat, c: DVec3) -> Shape {
        let p = |x: DVec3| c + q * (x - c);
        match *self {
            Shape::Plane(s) => Shape::Plane(Plane {
                point: p(s.point),
                normal: q * s.normal,
            }),
            Shape::Plate(s) => Shape::Plate(Plate {
                center: p(s.center),
                normal: q * s.normal,
                u: q * s.u,
                half: s.half,
            }),
            Shape::Cylinder(s) => Shape::Cylinder(Cylinder {
                center: p(s.center),
                axis: q * s.axis,
                ..s
            }),
            Shape::Disk(s) => Shape::Disk(Disk {
                center: p(s.center),
                normal: q * s.normal,
                ..s
            }),
        }
    }

    /// Reference point for a static wall's torque.
    pub fn center(&self) -> DVec3 {
        match self {
            Shape::Plane(s) => s.point,
            Shape::Plate(s) => s.center,
            Shape::Cylinder(s) => s.center,
            Shape::Disk(s) => s.center,
        }
    }

    /// True if rotating about (`c`, `axis`) leaves the surface in place.
    pub fn invariant_under(&self, c: DVec3, axis: DVec3) -> bool {
        let on_axis = |x: DVec3| {
            let d = x - c;
            (d - d.dot(axis) * axis).length() <= 1e-12 * (1.0 + d.length())
        };
        let parallel = |a: DVec3| a.cross(axis).length() <= 1e-12;
        match self {
            Shape::Plane(s) => parallel(s.normal),
            Shape::Plate(_) => false,
            Shape::Cylinder(s) => parallel(s.axis) && on_axis(s.center),
            Shape::Disk(s) => parallel(s.normal) && on_axis(s.center),
        }
    }

    /// Largest distance of any surface point from the axis (m); infinite for a plane.
    pub fn reach_from_axis(&self, c: DVec3, axis: DVec3) -> f64 {
        let off = |x: DVec3| {
            let d = x - c;
            (d - d.dot(axis) * axis).length()
        };
        match self {
            Shape::Plane(_) => f64::INFINITY,
            Shape::Plate(s) => off(s.center) + s.half[0].hypot(s.half[1]),
            Shape::Cylinder(s) => off(s.center) + s.half_length.hypot(s.radius),
            Shape::Disk(s) => off(s.center) + s.radius,
        }
    }

    pub fn mesh(&self, plane_half: f64) -> Mesh {
        match self {
            Shape::Plane(s) => s.mesh(plane_half),
            Shape::Plate(s) => s.mesh(),
            Shape::Cylinder(s) => s.mesh(),
            Shape::Disk(s) => s.mesh(),
        }
    }
}

/// Prescribed rotation about a fixed axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation {
    /// A point on the axis (m).
    pub point: DVec3,
    /// Unit axis; positive rotation is anticlockwise looking against it.
    pub axis: DVec3,
    /// Final angular speed (rad/s).
    pub omega: f64,
    /// Start time (s).
    pub start: f64,
    /// Duration of the linear ramp from 0 to `omega` (s); 0 for a step.
    pub ramp: f64,
}

impl Rotation {
    /// Angular speed (rad/s) at time `t`.
    pub fn speed(&self, t: f64) -> f64 {
        let s = t - self.start;
        if s <= 0.0 {
            0.0
        } else if s < self.ramp {
            self.omega * s / self.ramp
        } else {
            self.omega
        }
    }

    /// Rotation angle (rad) at time `t`, the exact integral of [`Self::speed`].
    pub fn angle(&self, t: f64) -> f64 {
        let s = t - self.start;
        if s <= 0.0 {
            0.0
        } else if s < self.ramp {
            0.5 * self.omega * s * s / self.ramp
        } else {
            self.omega * (s - 0.5 * self.ramp)
        }
    }
}

/// One rigid wall.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    pub name: String,
    /// Surfaces in the reference (t <= start) configuration.
    pub shapes: Vec<Shape>,
    pub rotation: Option<Rotation>,
    /// Time (s) from which the wall no longer exists.
    pub remove_at: Option<f64>,
}

impl Wall {
    pub fn active(&self, t: f64) -> bool {
        self.remove_at.is_none_or(|r| t < r)
    }

    /// Angular velocity vector (rad/s) at time `t`.
    pub fn omega(&self, t: f64) -> DVec3 {
        self.rotation.map_or(DVec3::ZERO, |r| r.axis * r.speed(t))
    }

    /// Point about which this wall's torque is reported, and from which the
    /// wall branch vector `r_j = p - c_w` is measured: the axis point nearest
    /// `p` for a rotating wall, the first surface's centre for a static one.
    #[inline]
    pub fn lever_origin(&self, p: DVec3) -> DVec3 {
        match self.rotation {
            Some(r) => r.point + (p - r.point).dot(r.axis) * r.axis,
            None => self.shapes.first().map_or(DVec3::ZERO, |s| s.center()),
        }
    }
}

/// A surface of the flattened wall list, in its current pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Index of the owning wall.
    pub wall: u32,
    pub shape: Shape,
    pub active: bool,
    /// Angle of the wall when this pose was computed (rad).
    pub angle: f64,
    /// True if the wall's motion leaves this surface in place.
    pub invariant: bool,
    /// Largest distance from the rotation axis (m).
    pub reach: f64,
}

/// All walls and their surfaces at the current time.
#[derive(Clone, Debug, Default)]
pub struct WallSet {
    pub walls: Vec<Wall>,
    pub surfaces: Vec<Surface>,
    /// Angular velocity of each wall at the current time (rad/s).
    pub omega: Vec<DVec3>,
}

impl WallSet {
    pub fn new(walls: Vec<Wall>) -> Self {
        let mut surfaces = Vec::new();
        for (k, w) in walls.iter().enumerate() {
            for s in &w.shapes {
                let (invariant, reach) = match w.rotation {
                    Some(r) => (
                        s.invariant_under(r.point, r.axis),
                        s.reach_from_axis(r.point, r.axis),
                    ),
                    None => (true, 0.0),
                };
                surfaces.push(Surface {
                    wall: k as u32,
                    shape: *s,
                    active: true,
                    angle: 0.0,
                    invariant,
                    reach,
                });
            }
        }
        let mut set = WallSet {
            omega: vec![DVec3::ZERO; walls.len()],
            walls,
            surfaces,
        };
        set.update(0.0);
        set
    }

    /// Poses, activity and angular velocities at time `t` (s).
    pub fn update(&mut self, t: f64) {
        for (k, w) in self.walls.iter().enumerate() {
            self.omega[k] = w.omega(t);
        }
        let mut idx = 0;
        for w in &self.walls {
            let active = w.active(t);
            let angle = w.rotation.map_or(0.0, |r| r.angle(t));
            for s in &w.shapes {
                let surf = &mut self.surfaces[idx];
                surf.active = active;
                if !surf.invariant && surf.angle != angle {
                    let r = w
                        .rotation
                        .expect("non-invariant surfaces belong to rotating walls");
                    surf.shape = s.rotated(DQuat::from_axis_angle(r.axis, angle), r.point);
                }
                surf.angle = angle;
                idx += 1;
            }
        }
    }

    /// Meshes of the active walls in their current pose, with wall index.
    pub fn meshes(&self, plane_half: f64) -> Vec<(u32, Mesh)> {
        // invariant surfaces are drawn in their true rotated pose so the motion shows
        let mut out = Vec::new();
        for (idx, s) in self.surfaces.iter().enumerate() {
            if !s.active {
                continue;
            }
            let w = &self.walls[s.wall as usize];
            let shape = match (w.rotation, s.invariant) {
                (Some(r), true) => self
                    .reference_shape(idx)
                    .rotated(DQuat::from_axis_angle(r.axis, s.angle), r.point),
                _ => s.shape,
            };
            out.push((s.wall, shape.mesh(plane_half)));
        }
        out
    }

    fn reference_shape(&self, idx: usize) -> Shape {
        let mut k = 0;
        for w in &self.walls {
            for s in &w.shapes {
                if k == idx {
                    return *s;
                }
                k += 1;
            }
        }
        unreachable!("surface index out of range")
    }
}
