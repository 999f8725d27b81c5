//! The energy audit: where the energy of a run goes.
//!
//! Each force pass sums what its contacts dissipate per mechanism, the
//! energy their springs hold and the work of the pseudo-torques that a
//! wall does not balance ([`crate::contact::audit`]), and the work that
//! each turning wall's drive does on the particles: the reaction of what
//! the particles receive, `-(tau_w . W_w) dt`. [`EnergyAudit`] sums them
//! over the run. The closure
//!
//! `E_kin + E_pot + E_spring - E_0 + D_normal + D_sliding + D_rolling +
//! D_twisting - sum W_wall - W_unbalanced`
//!
//! is what the time integration leaves unaccounted (`E_0`: the first three
//! at the start).
//!
//! **Same bits on any thread count.** Each contact's energy goes to one of
//! its bodies (a pair's body i, a wall contact's particle), added in the
//! order that body adds its forces; after the pass the particles' energies
//! are summed in storage order. Neither order depends on the thread count.

use crate::contact::{Mechanisms, StepEnergy};
use crate::walls::WallMotion;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// One body's share of its contacts' dissipating mechanisms over a force
/// pass: their forces (N) and torques (N m) on it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyLoads {
    /// The energy of the contacts the body owns (J): those with a wall,
    /// and the pairs it is body i of.
    pub energy: StepEnergy<f64>,
    /// Damping force (N).
    pub damping: DVec3,
    /// Sliding friction force (N).
    pub sliding_force: DVec3,
    /// Sliding friction's torque (N m).
    pub sliding_torque: DVec3,
    /// Rolling friction torque (N m).
    pub rolling: DVec3,
    /// Twisting friction torque (N m).
    pub twisting: DVec3,
}

impl BodyLoads {
    /// Adds a contact's mechanisms as body i of it.
    #[inline(always)]
    pub fn add_i(&mut self, m: &Mechanisms<f64>) {
        self.damping += m.damping.to_dvec3();
        self.sliding_force += m.sliding[0].to_dvec3();
        self.sliding_torque += m.sliding[1].to_dvec3();
        self.rolling += m.rolling[0].to_dvec3();
        self.twisting += m.twisting.to_dvec3();
    }

    /// Adds a contact's mechanisms as body j of it.
    #[inline(always)]
    pub fn add_j(&mut self, m: &Mechanisms<f64>) {
        self.damping -= m.damping.to_dvec3();
        self.sliding_force -= m.sliding[0].to_dvec3();
        self.sliding_torque += m.sliding[2].to_dvec3();
        self.rolling += m.rolling[1].to_dvec3();
        self.twisting -= m.twisting.to_dvec3();
    }

    /// Adds an owned contact's energy.
    #[inline(always)]
    pub fn own(&mut self, e: &StepEnergy<f64>) {
        self.energy += *e;
    }

    /// The body's part of the pass's energy: its owned contacts' and the
    /// leapfrog's term ([`crate::contact::audit`]), the work that the
    /// mechanisms do on the body beyond their power at the law's velocities,
    /// `F . a dt^2 / 2 + T . alpha dt^2 / 2` for the part of its
    /// acceleration `a` (m/s^2) and angular acceleration `alpha` (rad/s^2)
    /// that the law's velocities do not hold (the step's whole acceleration
    /// at the half-step velocity; its change since the last step at the
    /// synchronized one), as dissipation (the negative of that work).
    #[inline(always)]
    pub fn pass_energy(&self, a: DVec3, alpha: DVec3, dt: f64) -> StepEnergy<f64> {
        let h = -0.5 * dt * dt;
        let e = &self.energy;
        StepEnergy {
            normal: e.normal + h * self.damping.dot(a),
            sliding: e.sliding + h * (self.sliding_force.dot(a) + self.sliding_torque.dot(alpha)),
            rolling: e.rolling + h * self.rolling.dot(alpha),
            twisting: e.twisting + h * self.twisting.dot(alpha),
            stored: e.stored,
            unbalanced: e.unbalanced,
        }
    }
}

/// The run's energy sums (J), carried by checkpoints.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyAudit {
    /// Dissipated in the normal dashpots, in sliding (slider and
    /// tangential dashpot), rolling (slider and dashpot) and twisting.
    pub dissipated: [f64; 4],
    /// Work of each wall on the particles (indexed like `WallSet::walls`).
    pub work_walls: Vec<f64>,
    /// Work of the rolling pseudo-torques that the walls do not balance.
    pub work_unbalanced: f64,
    /// Held by the contact springs at the last force pass.
    pub stored: f64,
    /// Kinetic, potential and spring energy at the start.
    pub start: f64,
    /// Mechanical energy that inflows brought in minus what outflows took
    /// out ([`crate::flow::Ledger::energy`]).
    #[serde(default)]
    pub flow: f64,
}

impl EnergyAudit {
    /// An audit with nothing summed yet, for `walls` walls.
    pub fn new(walls: usize) -> Self {
        EnergyAudit {
            work_walls: vec![0.0; walls],
            ..Default::default()
        }
    }

    /// Adds one force pass: its contacts' energy `e`, and the work of each
    /// wall's drive over `dt` (s) from the wall's load (`force` (N) and
    /// `torque` (N m) about its reference point, the reaction of what the
    /// particles receive) and its motion: `-(F . v_c + T . omega) dt`.
    pub fn add_pass(
        &mut self,
        e: &StepEnergy<f64>,
        (force, torque, motion): (&[DVec3], &[DVec3], &[WallMotion]),
        dt: f64,
    ) {
        for (d, x) in self
            .dissipated
            .iter_mut()
            .zip([e.normal, e.sliding, e.rolling, e.twisting])
        {
            *d += x;
        }
        self.work_unbalanced += e.unbalanced;
        self.stored = e.stored;
        for (k, w) in self.work_walls.iter_mut().enumerate() {
            // the drive supplies the negative of the load
            let m = &motion[k];
            *w -= (force[k].dot(m.v_reference) + torque[k].dot(m.omega)) * dt;
        }
    }

    /// Total dissipated (J).
    pub fn dissipated_total(&self) -> f64 {
        self.dissipated.iter().sum()
    }

    /// Total work done on the particles (J): walls and unbalanced torques.
    pub fn work_total(&self) -> f64 {
        self.work_walls.iter().sum::<f64>() + self.work_unbalanced
    }

    /// What the sums leave unaccounted (J) with kinetic energy `kinetic`
    /// and potential energy `potential` (J) now.
    pub fn closure(&self, kinetic: f64, potential: f64) -> f64 {
        kinetic + potential + self.stored - self.start - self.flow + self.dissipated_total()
            - self.work_total()
    }
}

/// Gravitational potential energy `-sum m g . x` (J), zero at the origin.
pub fn potential(mass: &[f64], x: &[DVec3], gravity: DVec3) -> f64 {
    mass.iter().zip(x).map(|(m, x)| -m * gravity.dot(*x)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drive's work is the negative of the load's torque times the
    /// angular velocity: a bed that holds the drum back (load along -W)
    /// takes positive work.
    #[test]
    fn drive_work_opposes_the_load() {
        let mut a = EnergyAudit::new(1);
        let m = WallMotion {
            omega: DVec3::new(0.0, 2.0, 0.0),
            ..Default::default()
        };
        let load = DVec3::new(0.0, -3.0, 0.0);
        let f = [DVec3::new(5.0, 0.0, 0.0)];
        a.add_pass(&StepEnergy::default(), (&f, &[load], &[m]), 0.5);
        assert_eq!(a.work_walls, vec![3.0]);
        assert_eq!(a.closure(0.0, 0.0), -3.0);
        // and a pushing plate's drive works against the force it feels
        let m = WallMotion {
            v_reference: DVec3::new(0.5, 0.0, 0.0),
            ..Default::default()
        };
        a.add_pass(
            &StepEnergy::default(),
            (&[-f[0]], &[DVec3::ZERO], &[m]),
            2.0,
        );
        assert_eq!(a.work_walls, vec![8.0]);
    }
}
