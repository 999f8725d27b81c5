//! Walls: rigid bodies with programmed motion, made of contact surfaces.
//!
//! A [`Wall`] is one rigid body (a drum with its end caps, a ledge section,
//! a chute read from an STL file) made of one or more [`Shape`]s: planes,
//! plates, cylinders and disks, or a triangle mesh ([`trimesh`],
//! [`mesh_wall`]). Its motion is a list of spins, angle programs and
//! translations composed in order ([`motion`]); it can be removed at a
//! given time. The wall-contact convention of the spec: the wall is body j
//! with `w_j = W_w` and `r_j = p - c_w`, so its surface velocity at the
//! contact point `p` is `v_c + W_w x (p - c_w)` ([`WallMotion`]).

pub mod cylinder;
pub mod mesh_wall;
pub mod motion;
pub mod plane;
pub mod plate;
pub mod tessellate;
pub mod trimesh;

pub use cylinder::{Cylinder, Disk};
pub use mesh_wall::{MeshData, MeshShape};
pub use motion::{Kinematics, Motion, Pose, Program, Rotation};
pub use plane::Plane;
pub use plate::Plate;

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

/// One contact surface of a wall.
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
    /// A triangle mesh in a pose; its contacts
    /// come from [`trimesh::TriMesh::contacts`], not from [`Shape::hit`].
    Mesh(MeshShape),
}

impl Shape {
    /// The contact of a sphere at `x` (m) of radius `r` (m) with an
    /// analytic surface if its gap is below `margin` (m); `None` for a mesh,
    /// whose contacts come from its triangles.
    #[inline(always)]
    pub fn hit(&self, x: DVec3, r: f64, margin: f64) -> Option<Hit> {
        match self {
            Shape::Plane(s) => s.hit(x, r, margin),
            Shape::Plate(s) => s.hit(x, r, margin),
            Shape::Cylinder(s) => s.hit(x, r, margin),
            Shape::Disk(s) => s.hit(x, r, margin),
            Shape::Mesh(_) => None,
        }
    }

    /// The shape rotated by `q` about the point `c`.
    pub fn rotated(&self, q: DQuat, c: DVec3) -> Shape {
        let p = |x: DVec3| c + q * (x - c);
        match self {
            &Shape::Plane(s) => Shape::Plane(Plane {
                point: p(s.point),
                normal: q * s.normal,
            }),
            &Shape::Plate(s) => Shape::Plate(Plate {
                center: p(s.center),
                normal: q * s.normal,
                u: q * s.u,
                half: s.half,
            }),
            &Shape::Cylinder(s) => Shape::Cylinder(Cylinder {
                center: p(s.center),
                axis: q * s.axis,
                ..s
            }),
            &Shape::Disk(s) => Shape::Disk(Disk {
                center: p(s.center),
                normal: q * s.normal,
                ..s
            }),
            Shape::Mesh(s) => Shape::Mesh(MeshShape {
                q: q * s.q,
                t: p(s.t),
                ..s.clone()
            }),
        }
    }

    /// The shape carried by the rigid pose `p`.
    pub fn moved(&self, p: &Pose) -> Shape {
        let rotated = self.rotated(p.q, p.pivot);
        if p.shift == DVec3::ZERO {
            rotated
        } else {
            rotated.translated(p.shift)
        }
    }

    /// The shape shifted by `d` (m).
    pub fn translated(&self, d: DVec3) -> Shape {
        match self {
            &Shape::Plane(s) => Shape::Plane(Plane {
                point: s.point + d,
                ..s
            }),
            &Shape::Plate(s) => Shape::Plate(Plate {
                center: s.center + d,
                ..s
            }),
            &Shape::Cylinder(s) => Shape::Cylinder(Cylinder {
                center: s.center + d,
                ..s
            }),
            &Shape::Disk(s) => Shape::Disk(Disk {
                center: s.center + d,
                ..s
            }),
            Shape::Mesh(s) => Shape::Mesh(MeshShape {
                t: s.t + d,
                ..s.clone()
            }),
        }
    }

    /// A ball (centre, radius in m) holding the surface; infinite for a plane.
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        match self {
            Shape::Plane(s) => (s.point, f64::INFINITY),
            Shape::Plate(s) => (s.center, s.half[0].hypot(s.half[1])),
            Shape::Cylinder(s) => (s.center, s.half_length.hypot(s.radius)),
            Shape::Disk(s) => (s.center, s.radius),
            Shape::Mesh(s) => (s.to_world(s.center), s.radius),
        }
    }

    /// Reference point for a static wall's torque.
    pub fn center(&self) -> DVec3 {
        match self {
            Shape::Plane(s) => s.point,
            Shape::Plate(s) => s.center,
            Shape::Cylinder(s) => s.center,
            Shape::Disk(s) => s.center,
            Shape::Mesh(s) => s.to_world(s.center),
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
            // facets are never invariant under a rotation
            Shape::Mesh(_) => false,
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
            Shape::Mesh(s) => off(s.to_world(s.center)) + s.radius,
        }
    }

    /// Polygons to draw the surface, an infinite plane as a square of
    /// half-side `plane_half` (m); empty for a mesh ([`WallSet::meshes`]).
    pub fn mesh(&self, plane_half: f64) -> Mesh {
        match self {
            Shape::Plane(s) => s.mesh(plane_half),
            Shape::Plate(s) => s.mesh(),
            Shape::Cylinder(s) => s.mesh(),
            Shape::Disk(s) => s.mesh(),
            // drawn from the triangles by `WallSet::meshes`
            Shape::Mesh(_) => Mesh::default(),
        }
    }
}

/// One rigid wall.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// The wall's name in the scenario (column prefix in `series.csv`).
    pub name: String,
    /// Surfaces in the reference (t <= start) configuration.
    pub shapes: Vec<Shape>,
    /// Programmed motion, composed in order ([`motion::compose`]); empty
    /// for a wall at rest.
    pub motion: Vec<Motion>,
    /// A mesh wall's digest and source file (its one shape is a
    /// [`Shape::Mesh`], which holds the same triangles).
    pub mesh: Option<MeshData>,
    /// Time (s) from which the wall no longer exists.
    pub remove_at: Option<f64>,
}

impl Wall {
    /// True while the wall exists at time `t` (s).
    pub fn active(&self, t: f64) -> bool {
        self.remove_at.is_none_or(|r| t < r)
    }

    /// The rotation if the wall's whole motion is one turn at a speed.
    pub fn spin(&self) -> Option<Rotation> {
        match self.motion.as_slice() {
            [Motion::Spin(r)] => Some(*r),
            _ => None,
        }
    }

    /// Point and axis if the whole motion is one rotation about a fixed
    /// axis (at a speed or by a program of angles).
    pub fn single_axis(&self) -> Option<(DVec3, DVec3)> {
        match self.motion.as_slice() {
            [m] => m.axis(),
            _ => None,
        }
    }

    /// The first motion that turns about an axis, with its index: the
    /// drive whose axis torque and speed the outputs report.
    pub fn drive(&self) -> Option<(usize, &Motion)> {
        self.motion
            .iter()
            .enumerate()
            .find(|(_, m)| m.axis().is_some())
    }

    /// The drive's axis in the world at time `t` (it moves with the
    /// translations before it, never turns) and its angular speed (rad/s).
    pub fn drive_axis(&self, t: f64) -> Option<(DVec3, f64)> {
        self.drive().map(|(_, m)| {
            let (_, axis) = m.axis().expect("a drive has an axis");
            (axis, m.speed(t))
        })
    }

    /// Angular velocity vector (rad/s) at time `t`.
    pub fn omega(&self, t: f64) -> DVec3 {
        match self.single_axis() {
            Some((_, axis)) => axis * self.motion[0].speed(t),
            None => motion::compose(&self.motion, t).omega,
        }
    }

    /// The point (m) about which this wall's torque is reported at time
    /// `t`: the drive's axis point (carried by the translations before
    /// it), else the first surface's reference centre carried by the
    /// motion.
    pub fn reference_point(&self, t: f64) -> DVec3 {
        let centre = self.shapes.first().map_or(DVec3::ZERO, |s| s.center());
        match (self.drive(), self.motion.is_empty()) {
            (_, true) => centre,
            (Some((k, m)), _) => {
                let (point, _) = m.axis().expect("a drive has an axis");
                if k == 0 {
                    point
                } else {
                    motion::compose(&self.motion[..k], t).pose.apply(point)
                }
            }
            (None, _) => motion::compose(&self.motion, t).pose.apply(centre),
        }
    }
}

/// A surface of the flattened wall list, in its current pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Index of the owning wall.
    pub wall: u32,
    /// The shape in its current pose.
    pub shape: Shape,
    /// The shape in the wall's reference configuration.
    pub reference: Shape,
    /// False once the wall is removed (`remove_at`).
    pub active: bool,
    /// Angle of a wall turning about one axis when this pose was computed
    /// (rad); 0 for other walls.
    pub angle: f64,
    /// The wall's pose when this surface's pose was computed.
    pub pose: Pose,
    /// True if the wall's motion leaves this surface in place.
    pub invariant: bool,
    /// Largest distance from the axis of a wall turning about one axis
    /// (m); 0 for other walls.
    pub reach: f64,
}

impl Surface {
    /// A bound (m) on how far this surface moved from the pose `then`
    /// (`angle_then` for a wall turning about one axis) to now.
    pub fn moved_since(&self, angle_then: f64, then: &Pose, single_axis: bool) -> f64 {
        if self.invariant {
            0.0
        } else if single_axis {
            (self.angle - angle_then).abs() * self.reach
        } else {
            let (c, r) = self.reference.bounding_sphere();
            self.pose.moved_since(then, c, r)
        }
    }
}

/// What the force pass needs of each wall's motion at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallMotion {
    /// Angular velocity (rad/s).
    pub omega: DVec3,
    /// The point about which the wall's torque is reported (m).
    pub reference: DVec3,
    /// Velocity of the wall's body at `reference` (m/s); zero for a wall
    /// at rest or turning about one fixed axis.
    pub v_reference: DVec3,
    /// Point and unit axis if the wall turns about one fixed axis: its
    /// surface velocity is then `omega x (p - c)` about the axis point `c`
    /// nearest `p`.
    pub axis: Option<(DVec3, DVec3)>,
}

impl WallMotion {
    /// The wall's branch origin `c_w` for a contact at `p` (the spec's `r_j
    /// = p - c_w`) and the velocity of the wall's body there (m/s).
    #[inline]
    pub fn lever_origin(&self, p: DVec3) -> (DVec3, DVec3) {
        match self.axis {
            Some((c, a)) => (c + (p - c).dot(a) * a, DVec3::ZERO),
            None => (self.reference, self.v_reference),
        }
    }
}

/// All walls and their surfaces at the current time.
#[derive(Clone, Debug, Default)]
pub struct WallSet {
    /// The walls, in scenario order.
    pub walls: Vec<Wall>,
    /// Every wall's surfaces, flattened, in their current pose.
    pub surfaces: Vec<Surface>,
    /// Each wall's motion at the current time.
    pub motion: Vec<WallMotion>,
}

impl WallSet {
    /// The set of `walls` in their reference configuration.
    pub fn new(walls: Vec<Wall>) -> Self {
        let mut surfaces = Vec::new();
        for (k, w) in walls.iter().enumerate() {
            for s in &w.shapes {
                let (invariant, reach) = match (w.single_axis(), w.motion.is_empty()) {
                    (_, true) => (true, 0.0),
                    (Some((point, axis)), _) => (
                        s.invariant_under(point, axis),
                        s.reach_from_axis(point, axis),
                    ),
                    (None, _) => (false, 0.0),
                };
                surfaces.push(Surface {
                    wall: k as u32,
                    shape: s.clone(),
                    reference: s.clone(),
                    active: true,
                    angle: 0.0,
                    pose: Pose::default(),
                    invariant,
                    reach,
                });
            }
        }
        let mut set = WallSet {
            motion: vec![WallMotion::default(); walls.len()],
            walls,
            surfaces,
        };
        set.update(0.0);
        set
    }

    /// Poses, activity and velocities at time `t` (s).
    pub fn update(&mut self, t: f64) {
        let mut idx = 0;
        for (k, w) in self.walls.iter().enumerate() {
            let single = w.single_axis();
            let kin = match single {
                Some(_) => None,
                None if w.motion.is_empty() => None,
                None => Some(motion::compose(&w.motion, t)),
            };
            let reference = w.reference_point(t);
            self.motion[k] = WallMotion {
                omega: kin.map_or_else(|| w.omega(t), |k| k.omega),
                reference,
                v_reference: kin.map_or(DVec3::ZERO, |k| k.velocity_at(reference)),
                axis: single,
            };
            let active = w.active(t);
            let angle = single.map_or(0.0, |_| w.motion[0].angle(t));
            // one turn about one axis: the pose about its point
            let turned = single.map(|(point, axis)| Pose {
                q: DQuat::from_axis_angle(axis, angle),
                pivot: point,
                shift: DVec3::ZERO,
            });
            for _ in &w.shapes {
                let surf = &mut self.surfaces[idx];
                surf.active = active;
                if let Some(pose) = turned {
                    if !surf.invariant && surf.angle != angle {
                        surf.shape = surf.reference.rotated(pose.q, pose.pivot);
                    }
                    surf.pose = pose;
                } else if let Some(kin) = kin {
                    if surf.pose != kin.pose {
                        surf.shape = surf.reference.moved(&kin.pose);
                    }
                    surf.pose = kin.pose;
                }
                surf.angle = angle;
                idx += 1;
            }
        }
    }

    /// True if a sphere (centre `x`, radius `r`, m) overlaps an active
    /// surface; `scratch` holds a mesh query's triangles.
    pub fn overlaps(&self, x: DVec3, r: f64, scratch: &mut Vec<u32>) -> bool {
        self.surfaces
            .iter()
            .filter(|s| s.active)
            .any(|s| match &s.shape {
                Shape::Mesh(m) => {
                    scratch.clear();
                    m.mesh.near(m.to_mesh(x), r, scratch);
                    !scratch.is_empty()
                }
                shape => shape.hit(x, r, 0.0).is_some(),
            })
    }

    /// Meshes of the active walls in their current pose, with wall index.
    pub fn meshes(&self, plane_half: f64) -> Vec<(u32, Mesh)> {
        // invariant surfaces are drawn in their true pose so the motion shows
        let mut out = Vec::new();
        for s in &self.surfaces {
            if !s.active {
                continue;
            }
            let shape = if s.invariant && s.pose != Pose::default() {
                s.reference.moved(&s.pose)
            } else {
                s.shape.clone()
            };
            let mesh = match &shape {
                Shape::Mesh(m) => m.triangles(),
                _ => shape.mesh(plane_half),
            };
            out.push((s.wall, mesh));
        }
        out
    }
}
