//! What a step is computed with ([`SimParams`]) and how it is run
//! ([`Tuning`]): no tuning knob changes a bit of the trajectory.

use crate::forces;
use crate::integrate;
use glam::DVec3;

/// The step's physical and numerical parameters (the contact law and its
/// pair tables sit beside them in [`super::Simulation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// Time step (s).
    pub dt: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: DVec3,
    /// Verlet skin (m).
    pub skin: f64,
    /// Re-order particles in cell order every this many steps (0: never).
    pub reorder_interval: u64,
    /// Keep the energy audit ([`crate::energy`]); it does not change a bit
    /// of the trajectory.
    pub energy_audit: bool,
    /// The velocity the contact law reads (`run.velocity_at_force`).
    pub velocity_at_force: integrate::VelocityAtForce,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            dt: 1e-5,
            gravity: DVec3::new(0.0, 0.0, -9.81),
            skin: 1e-3,
            reorder_interval: 0,
            energy_audit: false,
            velocity_at_force: integrate::VelocityAtForce::default(),
        }
    }
}

/// Default of [`Tuning::parallel_min_pairs`].
pub const DEFAULT_PARALLEL_MIN_PAIRS: usize = 2_000;

/// How the step loop runs: the same bits for every choice here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuning {
    /// Threads of the step's parallel regions; `None`: as many as the rayon
    /// pool the step runs in has ([`rayon::current_num_threads`]).
    pub threads: Option<usize>,
    /// Listed pairs from which the force pass is split over the threads;
    /// below it one thread does it (the same bits either way). The default
    /// sits below the smallest case measured to gain (the ledge and drum,
    /// about 5,600 listed pairs; docs/performance.md): a guess for where
    /// the split stops paying, not a measurement.
    pub parallel_min_pairs: usize,
    /// Evaluate particle pairs [`crate::contact::batch::LANES`] at a time with the
    /// packed kernel where the law allows it (the same bits as the scalar
    /// kernel, faster); false forces the scalar kernel, for comparison.
    pub batch_pairs: bool,
    /// Particles from which the force pass is cut into several ranges per
    /// thread, handed out dynamically ([`forces::SHARE_MIN`] by default;
    /// the same bits either way).
    pub share_min: usize,
    /// Near skin as a fraction of the Verlet skin ([`forces::NEAR_FRACTION`]
    /// by default): between near-list builds the force pass tests only the
    /// listed pairs that were closer than it (the same bits; 0 or 1 and
    /// above: every listed pair every step).
    pub near_fraction: f64,
    /// Tune the near skin from `near_fraction` at every near-list build
    /// ([`forces::NearTune`]; the same bits either way); false keeps it.
    pub near_tuned: bool,
    /// Append the particles an inflow adds between list builds to the
    /// lists ([`crate::neighbor::NeighborList::append`]; the same bits as
    /// building them anew, at a cost in proportion to what is added); false
    /// builds them.
    pub append_lists: bool,
}

impl Default for Tuning {
    fn default() -> Self {
        Tuning {
            threads: None,
            parallel_min_pairs: DEFAULT_PARALLEL_MIN_PAIRS,
            batch_pairs: true,
            share_min: forces::SHARE_MIN,
            near_fraction: forces::NEAR_FRACTION,
            near_tuned: true,
            append_lists: true,
        }
    }
}

impl Tuning {
    /// The threads a parallel region of the step runs on.
    pub fn threads_now(&self) -> usize {
        self.threads
            .unwrap_or_else(rayon::current_num_threads)
            .max(1)
    }
}
