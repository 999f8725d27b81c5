//! The step loop: kick, drift, walls, neighbours, forces, kick.
//!
//! The force pass ([`crate::forces`]) adds every particle's contributions in
//! a fixed order (partners by global id, then walls, then gravity), so the
//! result does not depend on the thread count. It also does the step's
//! closing kick, and in a span of steps ([`Simulation::steps_while`]) the
//! next step's opening kick and drift: one parallel region per step.

use crate::contact::{ContactLaw, PairCoeffs, Tables};
use crate::energy::{self, EnergyAudit};
use crate::flow::Flow;
use crate::forces::{self, ForcePass, WallLoads};
use crate::integrate;
use crate::neighbor::{CellGrid, NeighborList};
use crate::state::Particles;
use crate::team::{Team, TeamSlot};
use crate::walls::WallSet;
use glam::DVec3;

mod contacts;
mod exchange;
mod restore;

pub use contacts::{Between, ContactView};

pub use restore::LastEvaluation;

/// Every tunable of the step loop.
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

/// `steps * dt` (s) rounded to 13 significant digits, as
/// [`Simulation::time`] reports it.
pub fn time_of(steps: u64, dt: f64) -> f64 {
    let t = steps as f64 * dt;
    if t == 0.0 || !t.is_finite() {
        return t;
    }
    let scale = 10f64.powi(12 - t.abs().log10().floor() as i32);
    (t * scale).round() / scale
}

/// Default of [`Simulation::parallel_min_pairs`].
pub const DEFAULT_PARALLEL_MIN_PAIRS: usize = 2_000;

/// A running DEM simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub params: SimParams,
    pub law: ContactLaw,
    /// Particle-particle coefficients of material 0 (`[contact.pp]` with
    /// one material).
    pub pp: PairCoeffs,
    /// Wall-particle coefficients of material 0 on wall 0 (`[contact.wp]`
    /// with one material and no wall material).
    pub wp: PairCoeffs,
    /// The pair tables of every material pair and wall kind, which the
    /// force pass reads ([`Tables::single`] of `pp`, `wp` with one material).
    pub tables: Tables,
    pub particles: Particles,
    pub walls: WallSet,
    /// Inflows and outflows, and the ledger of what entered and left.
    pub flow: Flow,
    pub nl: NeighborList,
    /// Steps taken.
    pub step: u64,
    /// Particle-steps taken by this process (the count changes with
    /// inflows and outflows), for rates.
    pub particle_steps: u64,
    /// Contacts (pairs and wall contacts) at the last force evaluation.
    pub contacts: usize,
    /// Largest overlap / smaller radius at the last force evaluation.
    pub max_overlap_ratio: f64,
    /// Load on each wall at the last force evaluation
    /// ([`forces::WallLoads`]): force (N), the torque (N m) about its
    /// rotation point (or reference point) that balances what the particles
    /// receive, and the torque that the contact law applies to it.
    pub wall_force: Vec<DVec3>,
    pub wall_torque: Vec<DVec3>,
    pub wall_torque_model: Vec<DVec3>,
    /// The energy audit's sums, if [`SimParams::energy_audit`].
    pub energy: Option<EnergyAudit>,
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
    /// lists ([`NeighborList::append`]; the same bits as building them
    /// anew, at a cost in proportion to what is added); false builds them.
    pub append_lists: bool,
    /// Per-thread work and scratch of the force pass.
    pass: ForcePass,
    /// Worker threads of the step's parallel regions, made when a region
    /// is first big enough to split, as many as the current rayon pool has.
    team: TeamSlot,
}

/// The step's team if `wanted` and the current rayon pool has more than
/// one thread.
fn team_of(slot: &mut TeamSlot, wanted: bool) -> Option<&Team> {
    let threads = rayon::current_num_threads();
    (wanted && threads > 1).then(|| slot.get(threads))
}

impl Simulation {
    /// Sets up the lists and evaluates the initial forces; with a
    /// `reorder_interval`, re-orders the particles in cell order first.
    pub fn new(
        params: SimParams,
        law: ContactLaw,
        pp: PairCoeffs,
        wp: PairCoeffs,
        particles: Particles,
        walls: WallSet,
    ) -> Self {
        Self::with_tables(params, law, Tables::single(&pp, &wp), particles, walls)
    }

    /// [`Self::new`] with the pair tables of several materials; every
    /// particle's material must be one of the tables'.
    pub fn with_tables(
        params: SimParams,
        law: ContactLaw,
        tables: Tables,
        particles: Particles,
        walls: WallSet,
    ) -> Self {
        let nwalls = walls.walls.len();
        let last = LastEvaluation {
            wall_force: vec![DVec3::ZERO; nwalls],
            wall_torque: vec![DVec3::ZERO; nwalls],
            wall_torque_model: vec![DVec3::ZERO; nwalls],
            energy: params.energy_audit.then(|| EnergyAudit::new(nwalls)),
            ..Default::default()
        };
        let mut sim = Self::assemble(params, law, tables, particles, walls, 0, last);
        if params.reorder_interval > 0 {
            // start in cell order, not in that of the insertion (random in
            // space: a thread's range would hold particles from everywhere
            // until the first periodic re-ordering); it builds the lists
            sim.reorder();
        } else {
            sim.nl.build(&sim.particles, &sim.walls);
        }
        sim.compute_forces();
        let mechanical = sim.particles.kinetic_translational()
            + sim.particles.kinetic_rotational()
            + sim.potential_energy();
        if let Some(a) = &mut sim.energy {
            // the sums start here, with the springs as this evaluation left them
            *a = EnergyAudit {
                stored: a.stored,
                start: mechanical + a.stored,
                ..EnergyAudit::new(nwalls)
            };
        }
        sim
    }

    fn assemble(
        params: SimParams,
        law: ContactLaw,
        tables: Tables,
        particles: Particles,
        walls: WallSet,
        step: u64,
        last: LastEvaluation,
    ) -> Self {
        let m = tables.materials();
        assert!(
            particles.material.iter().all(|&k| (k as usize) < m),
            "a particle's material is not one of the {m} of the pair tables"
        );
        Simulation {
            nl: NeighborList::new(params.skin),
            params,
            law,
            pp: *tables.pp(0, 0),
            wp: *tables.wp(0, 0),
            tables,
            flow: Flow::new(Vec::new(), Vec::new(), &particles, Vec::new()),
            particles,
            walls,
            step,
            particle_steps: 0,
            contacts: last.contacts,
            max_overlap_ratio: last.max_overlap_ratio,
            wall_force: last.wall_force,
            wall_torque: last.wall_torque,
            wall_torque_model: last.wall_torque_model,
            energy: last.energy.filter(|_| params.energy_audit),
            parallel_min_pairs: DEFAULT_PARALLEL_MIN_PAIRS,
            batch_pairs: true,
            share_min: forces::SHARE_MIN,
            near_fraction: forces::NEAR_FRACTION,
            near_tuned: true,
            append_lists: true,
            pass: ForcePass::default(),
            team: TeamSlot::default(),
        }
    }

    /// Simulated time (s).
    ///
    /// `step * dt` rounded to 13 significant digits, so that 600000 steps
    /// of 1e-5 s are 6 s and not 6.000000000000001 s in every output (the
    /// rounding is far below dt for any run shorter than 1e6 s at dt = 1e-6).
    pub fn time(&self) -> f64 {
        time_of(self.step, self.params.dt)
    }

    /// Advances one time step.
    pub fn step(&mut self) {
        self.steps_while(1, |_| true);
    }

    /// Up to `max` steps, calling `after` with the state after each; stops
    /// early when it returns false. Returns the steps done.
    ///
    /// The same bits as as many [`Self::step`]s with `after` between them,
    /// in fewer passes: the force pass of a step that another follows also
    /// does the next step's opening kick and drift, ahead, in scratch arrays
    /// ([`forces::PassOptions::drift`]); `after` sees this step's state
    /// (it cannot change it), and the drift ahead is dropped if it stops.
    pub fn steps_while(&mut self, max: u64, mut after: impl FnMut(&Simulation) -> bool) -> u64 {
        let dt = self.params.dt;
        let mut ahead = None;
        let mut done = 0;
        while done < max {
            // inflows and outflows change the count
            let split = self.particles.len() >= integrate::PARALLEL_MIN;
            let (moved2, mut near_moved2) = match ahead.take() {
                Some(m) => m,
                None => integrate::kick_drift(
                    &mut self.particles,
                    0.5 * dt,
                    dt,
                    self.nl.build_positions(),
                    self.pass.near_positions(),
                    team_of(&mut self.team, split),
                ),
            };
            self.step += 1;
            self.walls.update(self.time());
            let ri = self.params.reorder_interval;
            let reorder = ri > 0 && self.step.is_multiple_of(ri);
            let build = reorder
                || self
                    .nl
                    .needs_rebuild(moved2, self.particles.len(), &self.walls);
            let changed = self.exchange(moved2);
            if reorder {
                // re-ordering builds the lists
                self.reorder();
            } else {
                // particles only added are appended to the lists if they can be
                let append = changed.added && !build && !changed.deleted && self.append_lists;
                let appended =
                    append && (self.nl).append(&self.particles, &self.walls, moved2.sqrt());
                if !appended && (build || changed.added || changed.deleted) {
                    self.nl.build(&self.particles, &self.walls);
                }
            }
            if changed.deleted {
                // measured for storage as it was
                near_moved2 = None;
            }
            done += 1;
            self.particle_steps += self.particles.len() as u64;
            // the closing kick(dt/2) within the force pass, and the next
            // step's kick and drift if there is one
            let next = (done < max).then_some(dt);
            self.force_pass(near_moved2, Some(0.5 * dt), next);
            if !after(self) {
                self.pass.drop_drift();
                break;
            }
            if next.is_some() {
                ahead = self.pass.take_drift(&mut self.particles);
            }
        }
        done
    }

    /// Re-orders particle storage in cell order (ties by id), the bed's
    /// longest side slowest ([`CellGrid::slab_index`]: the force pass's
    /// thread ranges are then slabs across it); histories follow through
    /// their id keys.
    pub fn reorder(&mut self) {
        let p = &self.particles;
        let rmax = p.radius.iter().cloned().fold(0.0, f64::max);
        let grid = CellGrid::build(&p.x, 2.0 * rmax + self.params.skin);
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&k| (grid.slab_index(p.x[k]), p.id[k]));
        self.apply_order(&order);
    }

    /// Re-orders particle storage by an explicit permutation (new k holds old `order[k]`).
    pub fn apply_order(&mut self, order: &[usize]) {
        self.particles.permute(order);
        // the lists hold storage indices: rebuild them (histories carry over by key)
        self.nl.build(&self.particles, &self.walls);
    }

    /// Evaluates all contact forces and torques at the current state.
    ///
    /// See [`crate::forces`]: every particle adds the same numbers in the
    /// same order on any thread count, so the result has the same bits.
    pub fn compute_forces(&mut self) {
        self.force_pass(None, None, None);
    }

    /// [`Self::compute_forces`], given the largest squared displacement
    /// (m^2) from the near lists' positions if this step's drift measured
    /// it (`None`: the force pass scans the positions), then the kick
    /// `v += f/m h`, `w += t/I h` if `kick` gives `h` (s), then the next
    /// step's kick and drift ahead if `drift` gives its `dt` (s).
    fn force_pass(&mut self, near_moved2: Option<f64>, kick: Option<f64>, drift: Option<f64>) {
        let split = self.nl.pairs.len() >= self.parallel_min_pairs;
        let team = team_of(&mut self.team, split);
        let audit = self.energy.is_some();
        let (contacts, ratio, energy) = forces::compute(
            &mut self.pass,
            self.law,
            &self.tables,
            (self.params.dt, self.params.gravity),
            forces::PassOptions {
                team,
                batched: self.batch_pairs,
                share_min: self.share_min,
                near_fraction: self.near_fraction,
                near_tuned: self.near_tuned,
                near_moved2,
                kick,
                drift,
                audit,
                velocity: self.params.velocity_at_force,
            },
            &mut self.particles,
            &mut self.nl,
            &self.walls,
            WallLoads {
                force: &mut self.wall_force,
                torque: &mut self.wall_torque,
                model_torque: &mut self.wall_torque_model,
            },
        );
        self.contacts = contacts;
        self.max_overlap_ratio = ratio;
        if let (Some(a), Some(e)) = (&mut self.energy, energy) {
            let walls = (
                &self.wall_force[..],
                &self.wall_torque[..],
                &self.walls.motion[..],
            );
            a.add_pass(&e, walls, self.params.dt);
        }
    }

    /// Gravitational potential energy (J), zero at the origin.
    pub fn potential_energy(&self) -> f64 {
        let p = &self.particles;
        energy::potential(&p.mass, &p.x, self.params.gravity)
    }

    /// Mesh contacts of the last force evaluation beyond a particle's
    /// [`crate::neighbor::MESH_SLOTS`] with one mesh, evaluated without
    /// history.
    pub fn mesh_overflow(&self) -> usize {
        self.pass.mesh_overflow()
    }

    /// Listed pairs whose distance the last force pass tested (all listed
    /// pairs, or those of the near lists; a pair across two threads'
    /// ranges counts twice).
    pub fn pairs_tested(&self) -> usize {
        self.pass.tested()
    }

    /// The near skin's fraction of the Verlet skin that the near lists in
    /// use were built with (0 before any was built or with near lists off).
    pub fn near_fraction_now(&self) -> f64 {
        self.pass.near_fraction()
    }

    /// Bytes held by the particle arrays, lists, histories and buffers.
    pub fn state_bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        let p = &self.particles;
        b(&p.id)
            + b(&p.x)
            + b(&p.v)
            + b(&p.w)
            + b(&p.f)
            + b(&p.t)
            + b(&p.radius)
            + b(&p.mass)
            + b(&p.inertia)
            + b(&p.coordination)
            + b(&p.material)
            + self.nl.bytes()
            + self.pass.bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::time_of;

    #[test]
    fn times_are_rounded_to_13_digits_not_to_dt() {
        // the plain products carry a last-digit error
        assert_ne!(30000.0 * 1e-5, 0.3);
        assert_ne!(600000.0 * 1e-5, 6.0);
        assert_eq!(time_of(30000, 1e-5), 0.3);
        assert_eq!(time_of(600000, 1e-5), 6.0);
        assert_eq!(time_of(0, 1e-5), 0.0);
        // a step still moves the time at dt = 1e-6 after 60 s
        assert!(time_of(60_000_001, 1e-6) > time_of(60_000_000, 1e-6));
        assert_eq!(time_of(60_000_000, 1e-6), 60.0);
    }
}
