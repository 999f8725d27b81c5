//! One inflow: particles added at a steady rate from a region or a face.
//!
//! The inflow tracks a target, `rate * (min(t, stop) - start)` of mass (kg)
//! or of particles, capped at `total_mass`. At every step at which the
//! target is a whole next particle ahead of what it has put in, it places
//! that particle (and any more that are due). So what it has put in stays
//! within one particle of the target at every step, never ahead of it and
//! never behind by one, unless the source is blocked, which it counts.
//! When it places depends on the time and its own state only, not on when
//! the neighbour lists are built: the same steps after a resume.

use crate::insert::{RadiusDist, Region};
use glam::DVec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How fast an inflow feeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rate {
    /// kg/s.
    Mass(f64),
    /// Particles per second.
    Particles(f64),
}

/// A disk or rectangle that particles enter through, moving along `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// Centre of the face (m).
    pub center: DVec3,
    /// Unit normal, the side particles enter on.
    pub normal: DVec3,
    /// In-plane unit directions.
    pub u: DVec3,
    /// The second in-plane unit direction.
    pub v: DVec3,
    /// Its outline.
    pub shape: FaceShape,
}

/// The outline of an inflow [`Face`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaceShape {
    /// Radius (m).
    Disk(f64),
    /// Half sides along `u` and `v` (m).
    Rectangle(f64, f64),
}

impl Face {
    /// A random centre for a sphere of radius `r` whose back touches the
    /// face, its whole section within the face; `None` if it cannot fit.
    fn sample(&self, r: f64, rng: &mut ChaCha8Rng) -> Option<DVec3> {
        let (a, b) = match self.shape {
            FaceShape::Disk(radius) => {
                let rr = radius - r;
                if rr < 0.0 {
                    return None;
                }
                let rho = rr * rng.random::<f64>().sqrt();
                let phi = std::f64::consts::TAU * rng.random::<f64>();
                (rho * phi.cos(), rho * phi.sin())
            }
            FaceShape::Rectangle(hu, hv) => {
                let (au, av) = (hu - r, hv - r);
                if au < 0.0 || av < 0.0 {
                    return None;
                }
                let a = au * (2.0 * rng.random::<f64>() - 1.0);
                (a, av * (2.0 * rng.random::<f64>() - 1.0))
            }
        };
        Some(self.center + self.normal * r + self.u * a + self.v * b)
    }

    /// Corners of a box holding every sphere of radius up to `r` it places.
    fn bounds(&self, r: f64) -> (DVec3, DVec3) {
        let (hu, hv) = match self.shape {
            FaceShape::Disk(radius) => (radius, radius),
            FaceShape::Rectangle(hu, hv) => (hu, hv),
        };
        let ext = self.u.abs() * hu + self.v.abs() * hv;
        let c = self.center + self.normal * r;
        (c - ext - DVec3::splat(r), c + ext + DVec3::splat(r))
    }
}

/// Where an inflow places its particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// Anywhere inside (the whole sphere).
    Region(Region),
    /// On a face, moving along its normal.
    Face(Face),
}

impl Source {
    pub(super) fn sample(&self, r: f64, rng: &mut ChaCha8Rng) -> Option<DVec3> {
        match self {
            Source::Region(reg) => reg.sample(r, rng),
            Source::Face(f) => f.sample(r, rng),
        }
    }

    /// Corners of a box holding every sphere of radius up to `r` it places.
    pub(super) fn bounds(&self, r: f64) -> (DVec3, DVec3) {
        match *self {
            Source::Region(Region::Box { min, max }) => (min, max),
            Source::Region(Region::Cylinder {
                center,
                axis,
                radius,
                half_length,
            }) => {
                // the cylinder's box: per coordinate, the axis' extent plus
                // the disk's, `radius sqrt(1 - a_k^2)`
                let a = axis * half_length;
                let disk = (DVec3::ONE - axis * axis).max(DVec3::ZERO).powf(0.5) * radius;
                (center - a.abs() - disk, center + a.abs() + disk)
            }
            Source::Face(f) => f.bounds(r),
        }
    }
}

/// An inflow as the scenario defines it.
#[derive(Clone, Debug, PartialEq)]
pub struct InflowSpec {
    /// The inflow's name, unique among the inflows.
    pub name: String,
    /// Index into the scenario's materials.
    pub material: u16,
    /// Density (kg/m^3).
    pub density: f64,
    /// How fast it adds particles.
    pub rate: Rate,
    /// Start and stop times (s); `stop` may be infinite.
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Mass after which it stops (kg); may be infinite.
    pub total_mass: f64,
    /// Initial velocity (m/s) and the half width of its uniform spread per
    /// component (m/s).
    pub velocity: DVec3,
    /// Half width of the velocity spread per component (m/s).
    pub spread: f64,
    /// The radius distribution of its particles.
    pub radius: RadiusDist,
    /// Where it places them.
    pub source: Source,
    /// Placement tries per particle and step.
    pub max_attempts: u64,
    /// Seed of its random stream.
    pub seed: u64,
}

/// What an inflow has done, carried by checkpoints.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InflowState {
    /// Position of its random stream (words drawn).
    pub word_pos: u128,
    /// Radius of the next particle (m), drawn ahead so that its mass is
    /// known when deciding whether it is due.
    pub next_radius: f64,
    /// Particles and mass (kg) put in.
    pub inserted: u64,
    /// Mass put in (kg).
    pub mass: f64,
    /// Steps at which a particle was due and found no free place.
    pub blocked_steps: u64,
    /// The last placement at a due step failed.
    pub blocked: bool,
}

/// An inflow: its definition, state and random stream.
#[derive(Clone, Debug)]
pub struct Inflow {
    /// Its definition.
    pub spec: InflowSpec,
    /// What it has done so far.
    pub state: InflowState,
    rng: ChaCha8Rng,
}

impl Inflow {
    /// An inflow that has put nothing in yet, its random stream at the start.
    pub fn new(spec: InflowSpec) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let next_radius = spec.radius.sample(&mut rng);
        let state = InflowState {
            word_pos: rng.get_word_pos(),
            next_radius,
            ..Default::default()
        };
        Inflow { spec, state, rng }
    }

    /// The inflow with a checkpoint's state.
    pub fn restored(spec: InflowSpec, state: InflowState) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        rng.set_word_pos(state.word_pos);
        Inflow { spec, state, rng }
    }

    /// Mass (kg) of a particle of radius `r`, as `Particles::push_sphere` computes it.
    pub fn mass_of(&self, r: f64) -> f64 {
        self.spec.density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
    }

    /// The target at time `t` (s), in the rate's unit (kg or particles).
    pub fn target(&self, t: f64) -> f64 {
        let s = &self.spec;
        let elapsed = (t.min(s.stop) - s.start).max(0.0);
        match s.rate {
            Rate::Mass(r) => (r * elapsed).min(s.total_mass),
            Rate::Particles(r) => r * elapsed,
        }
    }

    /// What it has put in, in the rate's unit, and the next particle's share of it.
    fn progress(&self) -> (f64, f64) {
        match self.spec.rate {
            Rate::Mass(_) => (self.state.mass, self.mass_of(self.state.next_radius)),
            Rate::Particles(_) => (self.state.inserted as f64, 1.0),
        }
    }

    /// True once `total_mass` is in.
    pub fn exhausted(&self) -> bool {
        self.state.mass >= self.spec.total_mass
    }

    /// Whether a particle is to be placed at time `t`: once the target is
    /// a whole next particle ahead.
    pub fn wants(&self, t: f64) -> bool {
        if self.exhausted() {
            return false;
        }
        let (done, next) = self.progress();
        self.target(t) - done >= next
    }

    /// How far behind its target it is at `t` (kg or particles; negative:
    /// ahead by less than a particle).
    pub fn backlog(&self, t: f64) -> f64 {
        self.target(t) - self.progress().0
    }

    /// Backlog in kg, for the series (particle rates by the mean mass).
    pub fn backlog_kg(&self, t: f64) -> f64 {
        match self.spec.rate {
            Rate::Mass(_) => self.backlog(t),
            Rate::Particles(_) => self.backlog(t) * self.mass_of(self.spec.radius.mean()),
        }
    }

    /// Tries to place the next particle: up to `max_attempts` centres,
    /// the first that `clear` accepts. On success returns (centre, radius,
    /// velocity) and draws the following radius.
    pub(super) fn place(
        &mut self,
        mut clear: impl FnMut(DVec3, f64) -> bool,
    ) -> Option<(DVec3, f64, DVec3)> {
        let r = self.state.next_radius;
        let mut found = None;
        for _ in 0..self.spec.max_attempts {
            let Some(x) = self.spec.source.sample(r, &mut self.rng) else {
                break;
            };
            if clear(x, r) {
                found = Some(x);
                break;
            }
        }
        let out = found.map(|x| {
            let s = self.spec.spread;
            let mut v = self.spec.velocity;
            if s > 0.0 {
                let mut jitter = || s * (2.0 * self.rng.random::<f64>() - 1.0);
                v += DVec3::new(jitter(), jitter(), jitter());
            }
            self.state.inserted += 1;
            self.state.mass += self.mass_of(r);
            self.state.next_radius = self.spec.radius.sample(&mut self.rng);
            (x, r, v)
        });
        self.state.word_pos = self.rng.get_word_pos();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(rate: Rate) -> InflowSpec {
        InflowSpec {
            name: "feed".into(),
            material: 0,
            density: 2500.0,
            rate,
            start: 0.5,
            stop: 1.5,
            total_mass: f64::INFINITY,
            velocity: DVec3::new(0.0, 0.0, -1.0),
            spread: 0.0,
            radius: RadiusDist::Uniform {
                min: 1e-3,
                max: 2e-3,
            },
            source: Source::Face(Face {
                center: DVec3::ZERO,
                normal: DVec3::NEG_Z,
                u: DVec3::X,
                v: DVec3::NEG_Y,
                shape: FaceShape::Disk(0.02),
            }),
            max_attempts: 10,
            seed: 7,
        }
    }

    /// The target is rate x time inside [start, stop], held outside, capped.
    #[test]
    fn target_follows_the_window() {
        let mut f = Inflow::new(spec(Rate::Mass(2.0)));
        assert_eq!(f.target(0.2), 0.0);
        assert!((f.target(1.0) - 1.0).abs() < 1e-15);
        assert!((f.target(9.0) - 2.0).abs() < 1e-15);
        f.spec.total_mass = 0.3;
        assert_eq!(f.target(9.0), 0.3);
    }

    /// Face particles lie on the entry side, their back on the face, their
    /// section inside the disk.
    #[test]
    fn face_places_on_the_entry_side_inside_the_disk() {
        let mut f = Inflow::new(spec(Rate::Particles(10.0)));
        for _ in 0..200 {
            let (x, r, v) = f.place(|_, _| true).unwrap();
            assert!((x.z + r).abs() < 1e-15, "back on the face: {x} {r}");
            assert!(x.truncate().length() <= 0.02 - r + 1e-15);
            assert_eq!(v, DVec3::new(0.0, 0.0, -1.0));
        }
        assert_eq!(f.state.inserted, 200);
    }

    /// A restored inflow draws the same numbers as the one it was saved from.
    #[test]
    fn restored_stream_continues() {
        let mut a = Inflow::new(spec(Rate::Particles(10.0)));
        for _ in 0..5 {
            a.place(|_, _| true);
        }
        let mut b = Inflow::restored(a.spec.clone(), a.state.clone());
        for _ in 0..5 {
            assert_eq!(a.place(|_, _| true), b.place(|_, _| true));
        }
    }
}
