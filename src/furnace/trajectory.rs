//! The point-mass model of the chute: a sphere's centre sliding down the
//! rotating, tilted trough, then flying freely to a horizontal surface.
//!
//! # Frames and coordinates
//!
//! The furnace axis is the z axis, up is +z, gravity `(0, 0, -g)`; the
//! landing surface is the plane `z = 0` and the chute's pivot is on the
//! axis at `(0, 0, H)`, `H` = [`Model::pivot_height`]. The chute is tilted
//! by `a` from the vertical ([`super::geometry`]: the rotation by `a` about
//! `[0, -1, 0]`) and turns about +z at `w` rad/s ([`Model::omega`];
//! positive is anticlockwise seen from above). At `t = 0` it lies in the
//! plane `y = 0` with its tip towards +x.
//!
//! On the chute the model works in the frame turning with it, where the
//! trough is at rest. Its unit vectors are the chute axis
//! `e_s = (sin a, 0, -cos a)`, the direction from the trough axis to the
//! floor `e_n = (-cos a, 0, -sin a)` and `e_y = e_s x e_n = (0, 1, 0)`. A
//! sphere of radius `R` resting on a floor `D` below the trough axis
//! ([`Model::floor_depth`]) has its centre `c = D - R` from that axis. The
//! acceleration of the centre in the turning frame is
//!
//! ```text
//! a = g + w^2 (x, y, 0) - 2 w z^ x v + (N + F) / m
//! ```
//!
//! gravity, the centrifugal term (about the furnace axis), the Coriolis
//! term and the chute's normal load `N` and friction `F = mu |N|` against
//! the velocity `v` relative to the chute. Its 1-D form below is the chute
//! model usually credited to Radhakrishnan & Ram (J. Process Control 11,
//! 2001) and used in charging models such as Mitra & Saxen's (Metall.
//! Mater. Trans. B, 2014).
//!
//! # The classic line model ([`Path::Line`])
//!
//! The centre runs along the floor's lowest line,
//! `x = s e_s + c e_n` (`s` from the pivot along the chute axis), at a
//! horizontal radius `r = s sin a - c cos a`. With `v = ds/dt`, per unit mass:
//!
//! ```text
//! along:      g cos a + w^2 r sin a
//! on floor:   N1 = g sin a - w^2 r cos a
//! on side:    N2 = 2 w v sin a            (Coriolis, along -e_y for w v > 0)
//! dv/dt = g cos a + w^2 r sin a - mu sgn(v) K(N1, N2)
//! ```
//!
//! `K = N1 + |N2|` ([`Friction::Sum`]) is a flat floor with the side wall
//! taking the Coriolis load (a sphere in the corner of a rectangular
//! trough: two contacts, each with its own friction). `K = sqrt(N1^2 +
//! N2^2)` ([`Friction::Vector`]) is one contact carrying both loads: a
//! sphere in a round trough that has ridden up the side to where the
//! trough's normal is along the resultant, at the angle
//! `atan(N2 / N1)` from the bottom. With `w = 0` both reduce to
//! `g (cos a - mu sin a)`.
//!
//! # The round-trough model ([`Path::Round`])
//!
//! In a half-pipe the quasi-static angle of the vector form is not reached
//! at once: the Coriolis load grows with the speed and the sphere swings
//! up the side like a pendulum (undamped without friction), which moves
//! the exit point sideways and gives the exit velocity a sideways part.
//! The round model follows that swing: the centre lies on the cylinder of
//! radius `c` about the trough axis,
//!
//! ```text
//! x = s e_s + c u(phi),   u = cos phi e_n + sin phi e_y,
//! t = du/dphi = -sin phi e_n + cos phi e_y,
//! v = s' e_s + c phi' t,  a = s'' e_s + c phi'' t - c phi'^2 u.
//! ```
//!
//! With `f` the applied acceleration (gravity, centrifugal, Coriolis), the
//! normal load per unit mass is `n = f . u + c phi'^2` (towards the axis;
//! the sphere would leave the wall if it turned negative, so it is held
//! at 0 and [`Flight::min_normal`] reports the least value), and the
//! friction `-mu n v / |v|`:
//!
//! ```text
//! s''       = f . e_s - mu n v_s / |v|
//! c phi''   = f . t   - mu n c phi' / |v|.
//! ```
//!
//! At rest (`|v| = 0`) the sphere stays if the applied tangential
//! acceleration is within `mu n`; otherwise friction opposes it. Its
//! steady limit is the vector form. This is the physical model of a
//! sphere sliding (not rolling) in a semicircular trough, the one a DEM
//! half-pipe chute reproduces; the line models are the published ones.
//!
//! Without friction, in the turning frame the normal load and the Coriolis
//! term do no work, so the Jacobi integral
//! `v^2 / 2 + g z - w^2 (x^2 + y^2) / 2` is constant along the path.
//!
//! # Exit and flight
//!
//! The sphere leaves the trough when its centre reaches the open end,
//! `s = offset + length`, at time `t_e`. Its inertial position and velocity
//! there are the turning frame's `x` and `v + w z^ x x`, turned by `w t_e`
//! about z. Then it flies without drag, `X(t) = X_e + V_e t - g t^2 z^ / 2`,
//! until its centre reaches `z = R` (the sphere touching the surface
//! `z = 0`): `t = (V_z + sqrt(V_z^2 + 2 g (Z_e - R))) / g` after the exit.
//!
//! The equations are integrated by RK4 at a fixed step of `1/2000` of the
//! shortest time scale among `sqrt(length / g)`, `1 / |w|` and, for the
//! round model, `sqrt(c / g)`; the exit is found within the last step by
//! secant iterations on `s`. A sphere that friction brings to rest stays
//! there if the applied tangential acceleration is within `mu` times the
//! normal load ([`NoFlight::Stuck`]).

use glam::DVec3;

/// How the sphere's path down the chute is modelled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path {
    /// The centre on the floor's lowest line (the classic 1-D model).
    Line(Friction),
    /// The centre free to swing across a round trough (a half-pipe).
    Round,
}

/// How the line model adds the floor's and the side's loads in friction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Friction {
    /// `mu (N1 + |N2|)`: two contacts, floor and side wall.
    Sum,
    /// `mu sqrt(N1^2 + N2^2)`: one contact carrying both.
    Vector,
}

/// The inputs of the model. Lengths in m, angles in rad, times in s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    /// Tilt of the chute from the vertical (rad).
    pub alpha: f64,
    /// Rotation speed of the chute about +z (rad/s, signed).
    pub omega: f64,
    /// Length (m) of the trough along its axis.
    pub length: f64,
    /// Distance (m) from the pivot along the chute axis to the trough's
    /// upper end.
    pub offset: f64,
    /// Distance (m) from the trough axis to the floor's lowest line.
    pub floor_depth: f64,
    /// The sphere's radius (m).
    pub radius: f64,
    /// Sliding friction coefficient between sphere and chute (0 for none).
    pub mu: f64,
    /// Start: the centre's distance (m) from the pivot along the chute axis.
    pub s0: f64,
    /// Start speed (m/s) along the chute, relative to the chute.
    pub v0: f64,
    /// Height (m) of the pivot above the landing surface.
    pub pivot_height: f64,
    /// Gravitational acceleration (m/s^2), positive.
    pub gravity: f64,
    /// The path model.
    pub path: Path,
}

/// What the model predicts. Positions in the furnace frame (m, the
/// landing surface at `z = 0`), velocities inertial (m/s), times from the
/// start (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flight {
    /// Time (s) the centre reaches the trough's end.
    pub exit_time: f64,
    /// Speed (m/s) relative to the chute at the exit.
    pub exit_speed: f64,
    /// Angle (rad) of the centre across the trough at the exit, from the
    /// floor's lowest line, positive towards +e_y (0 for the line model).
    pub exit_angle: f64,
    /// The centre at the exit (m).
    pub exit_position: DVec3,
    /// The centre's velocity at the exit (m/s).
    pub exit_velocity: DVec3,
    /// Time (s) the centre reaches `z = radius`.
    pub landing_time: f64,
    /// The centre there (m).
    pub landing_point: DVec3,
    /// Its distance (m) from the furnace axis.
    pub landing_radius: f64,
    /// Its azimuth (rad, from +x towards +y, in `(-pi, pi]`).
    pub landing_azimuth: f64,
    /// Least normal load per unit mass (m/s^2) met on the chute, before
    /// holding it at 0: negative means the sphere would have lifted off.
    pub min_normal: f64,
}

/// Why the model gives no landing.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum NoFlight {
    /// An input is not finite or out of its range.
    #[error("{0}")]
    Input(&'static str),
    /// The sphere stops on the chute (friction holds it).
    #[error("the sphere stops on the chute at s = {s} m after {time} s")]
    Stuck {
        /// Where (m along the chute).
        s: f64,
        /// When (s).
        time: f64,
    },
    /// The sphere slides back out of the trough's upper end.
    #[error("the sphere leaves the trough's upper end after {time} s")]
    BackOut {
        /// When (s).
        time: f64,
    },
    /// The sphere rides over the trough's rim (round model).
    #[error("the sphere rides over the trough's rim at s = {s} m after {time} s")]
    Spilled {
        /// Where (m along the chute).
        s: f64,
        /// When (s).
        time: f64,
    },
    /// The exit is below the landing plane.
    #[error("the chute's end is below the landing plane")]
    BelowSurface,
    /// No exit within the step limit.
    #[error("no exit after {0} steps")]
    TooLong(usize),
}

/// Most RK4 steps on the chute.
const MAX_STEPS: usize = 10_000_000;

/// State on the chute: `[s, phi, ds/dt, dphi/dt]`.
type State = [f64; 4];

impl Model {
    fn axes(&self) -> (DVec3, DVec3, DVec3) {
        (
            super::geometry::axis_direction(self.alpha),
            super::geometry::floor_direction(self.alpha),
            DVec3::Y,
        )
    }

    /// Distance (m) of the centre's path from the trough axis, `D - R`.
    pub fn centre_offset(&self) -> f64 {
        self.floor_depth - self.radius
    }

    /// The centre (m, relative to the pivot) and its velocity (m/s) in the
    /// turning frame, for a state.
    fn kinematics(&self, y: &State) -> (DVec3, DVec3, DVec3) {
        let (es, en, ey) = self.axes();
        let c = self.centre_offset();
        let (sp, cp) = y[1].sin_cos();
        let u = cp * en + sp * ey;
        let t = -sp * en + cp * ey;
        (y[0] * es + c * u, y[2] * es + c * y[3] * t, t)
    }

    /// Applied acceleration (gravity, centrifugal, Coriolis) in the turning
    /// frame at `x` (relative to the pivot) moving at `v`.
    fn applied(&self, x: DVec3, v: DVec3) -> DVec3 {
        let w = self.omega;
        DVec3::new(0.0, 0.0, -self.gravity) + w * w * DVec3::new(x.x, x.y, 0.0)
            - 2.0 * w * DVec3::Z.cross(v)
    }

    /// Time derivative of the state, and the normal load per unit mass
    /// (before holding it at 0).
    fn rate(&self, y: &State) -> (State, f64) {
        let (es, en, ey) = self.axes();
        let (x, v, t) = self.kinematics(y);
        let f = self.applied(x, v);
        let mu = self.mu;
        match self.path {
            Path::Line(form) => {
                let n1 = f.dot(en);
                let n2 = f.dot(ey);
                let load = n1.max(0.0);
                let k = match form {
                    Friction::Sum => load + n2.abs(),
                    Friction::Vector => load.hypot(n2),
                };
                let drive = f.dot(es);
                let acc = if y[2] != 0.0 {
                    drive - mu * k * y[2].signum()
                } else if drive.abs() <= mu * k {
                    0.0
                } else {
                    drive - mu * k * drive.signum()
                };
                ([y[2], 0.0, acc, 0.0], n1)
            }
            Path::Round => {
                let c = self.centre_offset();
                let (sp, cp) = y[1].sin_cos();
                let u = cp * en + sp * ey;
                let n_raw = f.dot(u) + c * y[3] * y[3];
                let n = n_raw.max(0.0);
                let (fs, ft) = (f.dot(es), f.dot(t));
                let speed = v.length();
                let (a_s, a_t) = if speed > 0.0 {
                    (fs - mu * n * y[2] / speed, ft - mu * n * c * y[3] / speed)
                } else {
                    let drive = fs.hypot(ft);
                    if drive <= mu * n {
                        (0.0, 0.0)
                    } else {
                        let k = 1.0 - mu * n / drive;
                        (k * fs, k * ft)
                    }
                };
                ([y[2], y[3], a_s, a_t / c], n_raw)
            }
        }
    }

    fn rk4(&self, y: &State, h: f64) -> (State, f64) {
        let add = |a: &State, k: &State, f: f64| -> State {
            [
                a[0] + f * k[0],
                a[1] + f * k[1],
                a[2] + f * k[2],
                a[3] + f * k[3],
            ]
        };
        let (k1, n) = self.rate(y);
        let (k2, _) = self.rate(&add(y, &k1, 0.5 * h));
        let (k3, _) = self.rate(&add(y, &k2, 0.5 * h));
        let (k4, _) = self.rate(&add(y, &k3, h));
        let mut out = *y;
        for i in 0..4 {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        (out, n)
    }

    fn check(&self) -> Result<(), NoFlight> {
        let all = [
            self.alpha,
            self.omega,
            self.length,
            self.offset,
            self.floor_depth,
            self.radius,
            self.mu,
            self.s0,
            self.v0,
            self.pivot_height,
            self.gravity,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(NoFlight::Input("every input must be finite"));
        }
        if self.length <= 0.0 || self.radius <= 0.0 || self.gravity <= 0.0 || self.mu < 0.0 {
            return Err(NoFlight::Input(
                "length, radius and gravity must be positive and mu at least 0",
            ));
        }
        if self.s0 < self.offset || self.s0 >= self.offset + self.length {
            return Err(NoFlight::Input(
                "s0 must lie on the trough, in [offset, offset + length)",
            ));
        }
        if self.path == Path::Round && self.centre_offset() <= 0.0 {
            return Err(NoFlight::Input(
                "the round model needs floor_depth greater than the radius",
            ));
        }
        Ok(())
    }

    /// The fixed RK4 step (s).
    fn step(&self) -> f64 {
        let g = self.gravity;
        let mut scale = (self.length / g).sqrt();
        if self.path == Path::Round {
            scale = scale.min((self.centre_offset() / g).sqrt());
        }
        if self.omega != 0.0 {
            scale = scale.min(1.0 / self.omega.abs());
        }
        scale / 2000.0
    }

    /// Slides the sphere down the chute and flies it to the surface.
    pub fn fly(&self) -> Result<Flight, NoFlight> {
        self.check()?;
        let end = self.offset + self.length;
        let h = self.step();
        let mut y: State = [self.s0, 0.0, self.v0, 0.0];
        let mut t = 0.0;
        let mut min_normal = f64::INFINITY;
        let mut steps = 0usize;
        loop {
            if steps == MAX_STEPS {
                return Err(NoFlight::TooLong(steps));
            }
            steps += 1;
            let (next, n) = self.rk4(&y, h);
            min_normal = min_normal.min(n);
            if next[0] >= end {
                // secant on the step length for s(h') = end
                let (mut a, mut fa) = (0.0, y[0] - end);
                let (mut b, mut fb) = (h, next[0] - end);
                let mut exit = next;
                let mut he = h;
                for _ in 0..8 {
                    if fb == fa {
                        break;
                    }
                    let m = (b - fb * (b - a) / (fb - fa)).clamp(0.0, h);
                    let (ym, _) = self.rk4(&y, m);
                    (a, fa, b, fb) = (b, fb, m, ym[0] - end);
                    (exit, he) = (ym, m);
                    if fb.abs() < 1e-13 * end.abs().max(1.0) {
                        break;
                    }
                }
                return self.flight(&exit, t + he, min_normal);
            }
            if next[0] < self.offset {
                return Err(NoFlight::BackOut { time: t + h });
            }
            if self.path == Path::Round && next[1].abs() > 0.5 * std::f64::consts::PI {
                return Err(NoFlight::Spilled {
                    s: next[0],
                    time: t + h,
                });
            }
            let mut next = next;
            let at_rest = next[2] == 0.0 && next[3] == 0.0;
            if self.mu > 0.0 && (at_rest || self.stops(&y, &mut next, h)) {
                let (rest, _) = self.rate(&next);
                if rest == [0.0; 4] {
                    return Err(NoFlight::Stuck {
                        s: next[0],
                        time: t + h,
                    });
                }
            }
            y = next;
            t += h;
        }
    }

    /// Whether friction brought the sphere to rest within the step from
    /// `y` to `next` (the speed along the chute changed sign, or the speed
    /// fell, to below what friction removes in one step); if so `next` is set
    /// to rest, for [`Self::rate`] to decide between sticking and
    /// sliding on.
    fn stops(&self, y: &State, next: &mut State, h: f64) -> bool {
        let (_, v, _) = self.kinematics(next);
        let (_, was, _) = self.kinematics(y);
        let (_, n) = self.rate(next);
        let reversed = y[2] * next[2] < 0.0;
        let speed = v.length();
        let slow = speed < was.length() && speed < 2.0 * h * self.mu * n.max(0.0);
        let lateral_rest = self.path != Path::Round || y[3] * next[3] <= 0.0;
        if (reversed || slow) && lateral_rest {
            next[2] = 0.0;
            next[3] = 0.0;
            true
        } else {
            false
        }
    }

    /// The free flight from the exit state `y` at time `t_e`.
    fn flight(&self, y: &State, t_e: f64, min_normal: f64) -> Result<Flight, NoFlight> {
        let (x, v, _) = self.kinematics(y);
        let w = self.omega;
        let turn = glam::DQuat::from_rotation_z(w * t_e);
        let pivot = DVec3::new(0.0, 0.0, self.pivot_height);
        let xe = turn * x + pivot;
        let ve = turn * (v + w * DVec3::Z.cross(x));
        let g = self.gravity;
        let drop = xe.z - self.radius;
        if drop < 0.0 {
            return Err(NoFlight::BelowSurface);
        }
        // the root of z(tau) = R with tau >= 0
        let tau = (ve.z + (ve.z * ve.z + 2.0 * g * drop).sqrt()) / g;
        let land = xe + ve * tau - 0.5 * g * tau * tau * DVec3::Z;
        Ok(Flight {
            exit_time: t_e,
            exit_speed: v.length(),
            exit_angle: y[1],
            exit_position: xe,
            exit_velocity: ve,
            landing_time: t_e + tau,
            landing_point: DVec3::new(land.x, land.y, self.radius),
            landing_radius: land.x.hypot(land.y),
            landing_azimuth: land.y.atan2(land.x),
            min_normal,
        })
    }

    /// The Jacobi integral per unit mass (J/kg) of the centre at `x`
    /// (relative to the pivot, turning frame) moving at `v` relative to the
    /// chute: `v^2 / 2 + g z - w^2 (x^2 + y^2) / 2`.
    pub fn jacobi(&self, x: DVec3, v: DVec3) -> f64 {
        0.5 * v.length_squared() + self.gravity * x.z
            - 0.5 * self.omega * self.omega * (x.x * x.x + x.y * x.y)
    }
}

#[cfg(test)]
mod tests;
