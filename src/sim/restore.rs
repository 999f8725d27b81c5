//! Rebuilding a simulation from a checkpoint's state, and the last force
//! evaluation's observables that a checkpoint carries.

use super::SimParams;
use super::Simulation;
use crate::contact::{ContactLaw, History, Tables};
use crate::energy::EnergyAudit;
use crate::neighbor::MeshHistory;
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;

impl Simulation {
    /// Rebuilds a simulation from saved state without evaluating forces
    /// (a force evaluation advances the contact histories, so a resume
    /// must not do one): walls are posed at `step * dt`, the lists are
    /// built with the given histories (by key), and the last evaluation's
    /// observables (`f`, `t`, `coordination` in `particles`, the wall
    /// loads, `contacts`, `max_overlap_ratio`) and the energy audit's sums
    /// are taken as saved. `tables` as for [`Self::with_tables`].
    pub fn restore(
        params: SimParams,
        law: ContactLaw,
        tables: Tables,
        particles: Particles,
        walls: WallSet,
        step: u64,
        pair_hist: &[(u64, History)],
        wall_hist: &[(u64, History)],
        mesh_hist: &[MeshHistory],
        last: LastEvaluation,
    ) -> Self {
        let mut sim = Self::assemble(params, law, tables, particles, walls, step, last);
        sim.state.walls.update(sim.time());
        sim.state.nl.build_with(
            &sim.state.particles,
            &sim.state.walls,
            pair_hist,
            wall_hist,
            mesh_hist,
        );
        sim
    }
}

/// Global results of the last force evaluation, which a checkpoint
/// carries (see [`Simulation::restore`]).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LastEvaluation {
    /// Contacts (pairs and wall contacts).
    pub contacts: usize,
    /// Largest overlap / smaller radius.
    pub max_overlap_ratio: f64,
    /// Load on each wall ([`crate::forces::WallLoads`]): force (N), the
    /// torque (N m) about its rotation point (or reference point) that
    /// balances what the particles receive, and the torque that the contact
    /// law applies to it.
    pub wall_force: Vec<DVec3>,
    /// See `wall_force`.
    pub wall_torque: Vec<DVec3>,
    /// See `wall_force`.
    pub wall_torque_model: Vec<DVec3>,
    /// The energy audit's sums, if [`SimParams::energy_audit`].
    pub energy: Option<EnergyAudit>,
}
