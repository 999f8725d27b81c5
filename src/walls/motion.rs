//! Programmed rigid-body motion of a wall.
//!
//! A wall's motion is a list of [`Motion`]s composed in order, each later
//! one in the frame of the earlier ones: the pose that carries a reference
//! point `x` to the world is `G_1(G_2(...G_n(x)))`, so the first motion is
//! the outermost (a charging chute turning about the furnace axis is
//! `[spin, angles]`: the tilt axis turns with the spin). Each motion's
//! angle or displacement and its rate are exact functions of time, so the
//! surface velocity follows exactly from the pose: `v(z) = v_W + w x (z - W)`
//! about the pose's world pivot `W` ([`Kinematics`]).

use glam::{DQuat, DVec3};

/// Prescribed rotation about a fixed axis at a speed, with a linear ramp.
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

/// A piecewise-linear function of time given at increasing times: constant
/// before the first and after the last, its slope in between (the slope of
/// the piece that starts at `t` at a breakpoint).
#[derive(Clone, Debug, PartialEq)]
pub struct Program<T> {
    /// `(time (s), value)`, times strictly increasing, at least one.
    pub points: Vec<(f64, T)>,
}

impl<T> Program<T>
where
    T: Copy
        + std::ops::Sub<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    /// Value and rate at time `t`; `zero` is the rate outside the program.
    pub fn at(&self, t: f64, zero: T) -> (T, T) {
        let p = &self.points;
        let (t0, v0) = p[0];
        if t < t0 || p.len() == 1 {
            return (v0, zero);
        }
        // the piece [t_k, t_k+1) that holds t
        let k = p.partition_point(|e| e.0 <= t);
        if k == p.len() {
            return (p[k - 1].1, zero);
        }
        let ((ta, va), (tb, vb)) = (p[k - 1], p[k]);
        if t == ta {
            // exactly the programmed value at a breakpoint
            return (va, (vb - va) * (1.0 / (tb - ta)));
        }
        let rate = (vb - va) * (1.0 / (tb - ta));
        (va + (vb - va) * ((t - ta) / (tb - ta)), rate)
    }
}

/// One programmed motion, in the frame of the motions before it.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Rotation at a speed (`rotation` / `kind = "spin"`).
    Spin(Rotation),
    /// Rotation about a fixed axis to angles (rad) by a piecewise-linear
    /// program (`kind = "angles"`).
    Angles {
        /// A point on the axis (m).
        point: DVec3,
        /// Unit axis.
        axis: DVec3,
        /// Angle (rad) against time (s).
        program: Program<f64>,
    },
    /// Translation at a constant velocity (m/s) from `start` to `stop` (s).
    Velocity {
        /// Velocity (m/s).
        velocity: DVec3,
        /// Start time (s).
        start: f64,
        /// Stop time (s).
        stop: f64,
    },
    /// Translation by a piecewise-linear path of displacements (m).
    Path(Program<DVec3>),
}

/// A rigid pose: `x -> pivot + q (x - pivot) + shift`. Written about a
/// pivot so that a rotation about a fixed axis moves a point exactly as
/// `c + q (x - c)` does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The rotation.
    pub q: DQuat,
    /// The point rotated about, in the reference frame (m).
    pub pivot: DVec3,
    /// The translation after the rotation (m).
    pub shift: DVec3,
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            q: DQuat::IDENTITY,
            pivot: DVec3::ZERO,
            shift: DVec3::ZERO,
        }
    }
}

impl Pose {
    /// Where the pose carries the reference point `x`.
    #[inline]
    pub fn apply(&self, x: DVec3) -> DVec3 {
        self.pivot + self.q * (x - self.pivot) + self.shift
    }

    /// The reference point that the pose carries to `y`.
    #[inline]
    pub fn invert(&self, y: DVec3) -> DVec3 {
        self.pivot + self.q.inverse() * (y - self.shift - self.pivot)
    }

    /// The world position of the pivot.
    pub fn world_pivot(&self) -> DVec3 {
        self.pivot + self.shift
    }

    /// A bound (m) on how far any point within `radius` of the reference
    /// point `c` moved between pose `other` and this one: the centre's
    /// displacement plus `2 sin(phi/2) radius` for the relative rotation
    /// angle `phi`.
    pub fn moved_since(&self, other: &Pose, c: DVec3, radius: f64) -> f64 {
        let shift = (self.apply(c) - other.apply(c)).length();
        let rel = self.q * other.q.inverse();
        // |sin(phi/2)| is the length of the quaternion's vector part
        let half_sin = rel.xyz().length().min(1.0);
        if half_sin == 0.0 {
            shift
        } else {
            shift + 2.0 * half_sin * radius
        }
    }
}

/// A pose with its velocity: angular velocity `omega` (rad/s) and the
/// velocity `v_pivot` (m/s) of the body's point at the world pivot.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Kinematics {
    /// The pose.
    pub pose: Pose,
    /// Angular velocity (rad/s).
    pub omega: DVec3,
    /// Velocity of the body's point at the world pivot (m/s).
    pub v_pivot: DVec3,
}

impl Kinematics {
    /// Velocity (m/s) of the body's point at the world position `z`.
    #[inline]
    pub fn velocity_at(&self, z: DVec3) -> DVec3 {
        self.v_pivot + self.omega.cross(z - self.pose.world_pivot())
    }

    /// `self` followed (inside) by `inner`: the pose `self(inner(x))`.
    fn then(&self, inner: &Kinematics) -> Kinematics {
        let (a, b) = (&self.pose, &inner.pose);
        let world = a.apply(b.world_pivot());
        let pose = Pose {
            q: a.q * b.q,
            pivot: b.pivot,
            shift: world - b.pivot,
        };
        Kinematics {
            pose,
            omega: self.omega + a.q * inner.omega,
            v_pivot: self.velocity_at(world) + a.q * inner.v_pivot,
        }
    }
}

impl Motion {
    /// This motion alone at time `t` (s), in its own frame.
    pub fn at(&self, t: f64) -> Kinematics {
        let turn = |point: DVec3, axis: DVec3, angle: f64, speed: f64| Kinematics {
            pose: Pose {
                q: DQuat::from_axis_angle(axis, angle),
                pivot: point,
                shift: DVec3::ZERO,
            },
            omega: axis * speed,
            v_pivot: DVec3::ZERO,
        };
        let shift = |d: DVec3, v: DVec3| Kinematics {
            pose: Pose {
                shift: d,
                ..Pose::default()
            },
            omega: DVec3::ZERO,
            v_pivot: v,
        };
        match self {
            Motion::Spin(r) => turn(r.point, r.axis, r.angle(t), r.speed(t)),
            Motion::Angles {
                point,
                axis,
                program,
            } => {
                let (angle, speed) = program.at(t, 0.0);
                turn(*point, *axis, angle, speed)
            }
            &Motion::Velocity {
                velocity,
                start,
                stop,
            } => {
                let moving = t >= start && t < stop;
                let d = velocity * (t.clamp(start, stop) - start);
                shift(d, if moving { velocity } else { DVec3::ZERO })
            }
            Motion::Path(p) => {
                let (d, v) = p.at(t, DVec3::ZERO);
                shift(d, v)
            }
        }
    }

    /// Point and axis if this motion turns about a fixed axis.
    pub fn axis(&self) -> Option<(DVec3, DVec3)> {
        match self {
            Motion::Spin(r) => Some((r.point, r.axis)),
            Motion::Angles { point, axis, .. } => Some((*point, *axis)),
            _ => None,
        }
    }

    /// Angular speed (rad/s) about [`Self::axis`] at time `t`.
    pub fn speed(&self, t: f64) -> f64 {
        match self {
            Motion::Spin(r) => r.speed(t),
            Motion::Angles { program, .. } => program.at(t, 0.0).1,
            _ => 0.0,
        }
    }

    /// Angle (rad) about [`Self::axis`] at time `t`.
    pub fn angle(&self, t: f64) -> f64 {
        match self {
            Motion::Spin(r) => r.angle(t),
            Motion::Angles { program, .. } => program.at(t, 0.0).0,
            _ => 0.0,
        }
    }
}

/// The composition of `motions` at time `t` (s); the identity at rest.
pub fn compose(motions: &[Motion], t: f64) -> Kinematics {
    let mut acc = Kinematics::default();
    for (k, m) in motions.iter().enumerate() {
        let next = m.at(t);
        acc = if k == 0 { next } else { acc.then(&next) };
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn spin(rpm: f64, axis: DVec3, point: DVec3) -> Motion {
        Motion::Spin(Rotation {
            point,
            axis,
            omega: rpm * 2.0 * PI / 60.0,
            start: 0.0,
            ramp: 0.0,
        })
    }

    /// The velocity of every point matches the central difference of its
    /// path, for a spin carrying a tilt program carrying a translation.
    #[test]
    fn velocity_is_the_rate_of_the_pose() {
        let motions = vec![
            spin(8.0, DVec3::Z, DVec3::new(0.1, 0.0, 0.0)),
            Motion::Angles {
                point: DVec3::new(0.0, 0.0, 1.0),
                axis: DVec3::X,
                program: Program {
                    points: vec![(0.0, 0.0), (2.0, 0.5), (4.0, -0.25)],
                },
            },
            Motion::Velocity {
                velocity: DVec3::new(0.0, 0.3, -0.1),
                start: 0.5,
                stop: 10.0,
            },
        ];
        let x = DVec3::new(0.3, -0.2, 0.4);
        for &t in &[1.0, 2.7, 3.3] {
            let h = 1e-6;
            let k = compose(&motions, t);
            let (a, b) = (
                compose(&motions, t - h).pose.apply(x),
                compose(&motions, t + h).pose.apply(x),
            );
            let fd = (b - a) / (2.0 * h);
            let v = k.velocity_at(k.pose.apply(x));
            assert!((v - fd).length() < 1e-7, "t {t}: {v} against {fd}");
            // the pose inverts
            assert!((k.pose.invert(k.pose.apply(x)) - x).length() < 1e-14);
        }
    }

    /// A tilt program reaches each programmed angle at its time, and holds
    /// the last.
    #[test]
    fn program_reaches_its_angles_on_time() {
        let p = Program {
            points: vec![(1.0, 0.2), (3.0, 0.8), (4.0, 0.5)],
        };
        assert_eq!(p.at(0.0, 0.0), (0.2, 0.0));
        assert_eq!(p.at(1.0, 0.0).0, 0.2);
        assert_eq!(p.at(3.0, 0.0).0, 0.8);
        assert_eq!(p.at(4.0, 0.0), (0.5, 0.0));
        assert_eq!(p.at(9.0, 0.0), (0.5, 0.0));
        let (v, rate) = p.at(2.0, 0.0);
        assert!((v - 0.5).abs() < 1e-15 && (rate - 0.3).abs() < 1e-15);
        assert!((p.at(3.5, 0.0).1 + 0.3).abs() < 1e-15);
    }

    /// One spin alone moves a point exactly as `c + q (x - c)`: the pose
    /// keeps the analytic walls' arithmetic.
    #[test]
    fn a_single_spin_is_the_rotation_about_its_point() {
        let c = DVec3::new(0.1, 0.2, 0.3);
        let m = spin(30.0, DVec3::Y, c);
        let k = compose(std::slice::from_ref(&m), 0.7);
        let x = DVec3::new(-0.4, 0.5, 0.9);
        let q = DQuat::from_axis_angle(DVec3::Y, m.angle(0.7));
        assert_eq!(k.pose.apply(x), c + q * (x - c) + DVec3::ZERO);
        assert_eq!(k.v_pivot, DVec3::ZERO);
    }

    /// The bound on a pose change covers every point of the ball.
    #[test]
    fn moved_since_bounds_the_displacement() {
        let m = vec![
            spin(20.0, DVec3::new(1.0, 1.0, 0.0).normalize(), DVec3::X),
            Motion::Velocity {
                velocity: DVec3::new(0.2, 0.0, 0.1),
                start: 0.0,
                stop: 5.0,
            },
        ];
        let (p0, p1) = (compose(&m, 0.3).pose, compose(&m, 0.35).pose);
        let (c, r) = (DVec3::new(0.5, 0.0, 0.2), 0.4);
        let bound = p1.moved_since(&p0, c, r);
        for k in 0..200 {
            let a = k as f64 * 0.7;
            let d = DVec3::new(a.cos() * (a * 0.3).sin(), a.sin(), (a * 0.3).cos()).normalize() * r;
            let moved = (p1.apply(c + d) - p0.apply(c + d)).length();
            assert!(moved <= bound * (1.0 + 1e-12), "{moved} > {bound}");
        }
    }
}
