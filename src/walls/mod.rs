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
pub mod shape;
pub mod tessellate;
pub mod trimesh;

pub use cylinder::{Cylinder, Disk};
pub use mesh_wall::{MeshData, MeshShape};
pub use motion::{Kinematics, Motion, Pose, Program, Rotation};
pub use plane::Plane;
pub use plate::Plate;
pub use shape::{Analytic, Hit, Kind, Mesh, Placed, Shape};

use glam::{DQuat, DVec3};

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

/// A wall surface of one kind (`S`: [`Analytic`] or [`MeshShape`]), in
/// its current pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface<S> {
    /// Index of the owning wall.
    pub wall: u32,
    /// The shape in its current pose.
    pub shape: S,
    /// The shape in the wall's reference configuration.
    pub reference: S,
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

impl<S: Placed> Surface<S> {
    /// The surface `shape` of wall `k` (`w`) at rest.
    fn new(k: usize, w: &Wall, shape: S) -> Self {
        let (invariant, reach) = match (w.single_axis(), w.motion.is_empty()) {
            (_, true) => (true, 0.0),
            (Some((point, axis)), _) => (
                shape.invariant_under(point, axis),
                shape.reach_from_axis(point, axis),
            ),
            (None, _) => (false, 0.0),
        };
        Surface {
            wall: k as u32,
            shape: shape.clone(),
            reference: shape,
            active: true,
            angle: 0.0,
            pose: Pose::default(),
            invariant,
            reach,
        }
    }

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

    /// Poses the surface as its wall is `now`.
    fn pose_at(&mut self, now: &WallNow) {
        self.active = now.active;
        if let Some(pose) = now.turned {
            if !self.invariant && self.angle != now.angle {
                self.shape = self.reference.rotated(pose.q, pose.pivot);
            }
            self.pose = pose;
        } else if let Some(pose) = now.moved {
            if self.pose != pose {
                self.shape = self.reference.moved(&pose);
            }
            self.pose = pose;
        }
        self.angle = now.angle;
    }

    /// The polygons to draw it; an invariant surface in its true pose, so
    /// the motion shows.
    fn drawn(&self, plane_half: f64) -> Mesh {
        if self.invariant && self.pose != Pose::default() {
            self.reference.moved(&self.pose).polygons(plane_half)
        } else {
            self.shape.polygons(plane_half)
        }
    }
}

/// A wall's state at the current time, as its surfaces take it.
struct WallNow {
    active: bool,
    /// The turn's angle (rad) of a wall turning about one axis.
    angle: f64,
    /// The pose of a wall turning about one axis.
    turned: Option<Pose>,
    /// The pose of a wall with any other motion.
    moved: Option<Pose>,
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
///
/// The surfaces are kept by kind, each list in scenario order (wall by
/// wall, shape by shape): a wall contact's surface
/// ([`crate::neighbor::ContactKey::Wall`]) indexes `analytic`, a mesh
/// contact's ([`crate::neighbor::ContactKey::Mesh`]) indexes `meshes`.
#[derive(Clone, Debug, Default)]
pub struct WallSet {
    /// The walls, in scenario order.
    pub walls: Vec<Wall>,
    /// The analytic surfaces (planes, plates, cylinders, disks), in their
    /// current pose.
    pub analytic: Vec<Surface<Analytic>>,
    /// The mesh surfaces, in their current pose.
    pub meshes: Vec<Surface<MeshShape>>,
    /// Each wall's motion at the current time.
    pub motion: Vec<WallMotion>,
}

impl WallSet {
    /// The set of `walls` in their reference configuration.
    pub fn new(walls: Vec<Wall>) -> Self {
        let (mut analytic, mut meshes) = (Vec::new(), Vec::new());
        for (k, w) in walls.iter().enumerate() {
            for s in &w.shapes {
                match s.kind() {
                    Kind::Analytic(a) => analytic.push(Surface::new(k, w, a)),
                    Kind::Mesh(m) => meshes.push(Surface::new(k, w, m.clone())),
                }
            }
        }
        let mut set = WallSet {
            motion: vec![WallMotion::default(); walls.len()],
            walls,
            analytic,
            meshes,
        };
        set.update(0.0);
        set
    }

    /// Poses, activity and velocities at time `t` (s).
    pub fn update(&mut self, t: f64) {
        let (mut ia, mut im) = (0, 0);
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
            let angle = single.map_or(0.0, |_| w.motion[0].angle(t));
            let now = WallNow {
                active: w.active(t),
                angle,
                // one turn about one axis: the pose about its point
                turned: single.map(|(point, axis)| Pose {
                    q: DQuat::from_axis_angle(axis, angle),
                    pivot: point,
                    shift: DVec3::ZERO,
                }),
                moved: kin.map(|k| k.pose),
            };
            // each list holds the walls' surfaces in wall order
            while let Some(s) = self.analytic.get_mut(ia).filter(|s| s.wall as usize == k) {
                s.pose_at(&now);
                ia += 1;
            }
            while let Some(s) = self.meshes.get_mut(im).filter(|s| s.wall as usize == k) {
                s.pose_at(&now);
                im += 1;
            }
        }
    }

    /// Every surface's angle and pose, analytic then mesh, for a
    /// neighbour list to measure the surfaces' motion against.
    pub fn poses(&self) -> Vec<(f64, Pose)> {
        let a = self.analytic.iter().map(|s| (s.angle, s.pose));
        a.chain(self.meshes.iter().map(|s| (s.angle, s.pose)))
            .collect()
    }

    /// True if some surface may have moved more than `limit` (m) since
    /// `then` ([`Self::poses`] of that time; [`Surface::moved_since`]).
    pub fn moved_beyond(&self, then: &[(f64, Pose)], limit: f64) -> bool {
        let single = |s: u32| self.motion[s as usize].axis.is_some();
        let (ta, tm) = then.split_at(self.analytic.len().min(then.len()));
        let a = (self.analytic.iter().zip(ta))
            .any(|(s, (a, p))| s.moved_since(*a, p, single(s.wall)) > limit);
        a || (self.meshes.iter().zip(tm))
            .any(|(s, (a, p))| s.moved_since(*a, p, single(s.wall)) > limit)
    }

    /// The number of surfaces, of both kinds.
    pub fn surface_count(&self) -> usize {
        self.analytic.len() + self.meshes.len()
    }

    /// True if a sphere (centre `x`, radius `r`, m) overlaps an active
    /// surface; `scratch` holds a mesh query's triangles.
    pub fn overlaps(&self, x: DVec3, r: f64, scratch: &mut Vec<u32>) -> bool {
        let analytic = (self.analytic.iter()).any(|s| s.active && s.shape.hit(x, r, 0.0).is_some());
        analytic
            || (self.meshes.iter()).filter(|s| s.active).any(|s| {
                let m = &s.shape;
                scratch.clear();
                m.mesh.near(m.to_mesh(x), r, scratch);
                !scratch.is_empty()
            })
    }

    /// Meshes of the active walls' surfaces in their current pose, with
    /// wall index, in scenario order.
    pub fn drawn(&self, plane_half: f64) -> Vec<(u32, Mesh)> {
        let a = (self.analytic.iter())
            .filter(|s| s.active)
            .map(|s| (s.wall, s.drawn(plane_half)));
        let m = (self.meshes.iter())
            .filter(|s| s.active)
            .map(|s| (s.wall, s.drawn(plane_half)));
        let mut out: Vec<_> = a.chain(m).collect();
        // stable: each wall's surfaces keep their order within a kind
        out.sort_by_key(|(w, _)| *w);
        out
    }
}
