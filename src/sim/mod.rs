//! The step loop: kick, drift, walls, neighbours, forces, kick.
//!
//! The force pass ([`crate::forces`]) adds every particle's contributions in
//! a fixed order (partners by global id, then walls, then gravity), so the
//! result does not depend on the thread count. It also does the step's
//! closing kick, and in a span of steps ([`Simulation::steps_while`]) the
//! next step's opening kick and drift: one parallel region per step.
//!
//! A [`Simulation`] is kept in parts, each a public field:
//!
//! - `state` ([`SimState`]): what a checkpoint holds and a rank owns, the
//!   particles, walls, flows, the neighbour lists with the contacts'
//!   histories, and the step counters (`sim.state.particles`,
//!   `sim.state.step`);
//! - `params` ([`SimParams`]), `law` and `tables`: what a step computes
//!   with (the pair tables are the only copy of the coefficients:
//!   `sim.tables.pp(0, 0)`);
//! - `tuning` ([`Tuning`]): how the step runs, thread count included;
//!   nothing in it changes a bit;
//! - `last` ([`LastEvaluation`]): what the last force evaluation found
//!   (contacts, wall loads, the energy audit's sums);
//! - `stage_seconds`: the seconds spent in each stage of the steps
//!   ([`crate::stage`]), a counter that the caller may read or reset;
//!
//! and a private workspace (the force pass's scratch and the worker
//! threads), which [`Simulation::drop_workspace`] frees.

use crate::contact::{ContactLaw, PairCoeffs, Tables};
use crate::energy::{self, EnergyAudit};
use crate::flow::Flow;
use crate::forces::{self, ForcePass, WallLoads};
use crate::integrate;
use crate::neighbor::{CellGrid, NeighborList};
use crate::stage::{Lap, Stage, StageSeconds};
use crate::state::Particles;
use crate::team::{Team, TeamSlot};
use crate::walls::WallSet;
use glam::DVec3;

mod contacts;
mod exchange;
mod params;
mod restore;

pub use contacts::{Between, ContactView};

pub use params::{DEFAULT_PARALLEL_MIN_PAIRS, SimParams, Tuning};
pub use restore::LastEvaluation;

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

/// What a checkpoint holds and an MPI rank owns: the particles, walls and
/// flows, the neighbour lists with the contact histories, and the step
/// counters.
#[derive(Clone, Debug)]
pub struct SimState {
    /// The particles, a structure of arrays in storage order.
    pub particles: Particles,
    /// The walls and their motion.
    pub walls: WallSet,
    /// Inflows and outflows, and the ledger of what entered and left.
    pub flow: Flow,
    /// The neighbour lists and the contacts' histories.
    pub nl: NeighborList,
    /// Steps taken.
    pub step: u64,
    /// Particle-steps taken by this process (the count changes with
    /// inflows and outflows), for rates.
    pub particle_steps: u64,
}

/// The stepper's workspace: per-thread work and scratch of the force pass
/// and the worker threads. Nothing in it is state: dropped, the next step
/// makes it again, with the same bits.
#[derive(Clone, Debug, Default)]
struct Workspace {
    /// Per-thread work and scratch of the force pass.
    pass: ForcePass,
    /// Worker threads of the step's parallel regions, made when a region
    /// is first big enough to split, as many as [`Tuning::threads_now`].
    team: TeamSlot,
}

/// A running DEM simulation: its state, the parameters and contact law it
/// steps with, how it runs, the last force evaluation's results, and a
/// private workspace.
///
/// The parts are public fields (`sim.state.particles`, `sim.params.dt`,
/// `sim.tuning.threads`, `sim.last.contacts`); the workspace is reached
/// through methods only ([`Self::drop_workspace`], [`Self::pairs_tested`]).
#[derive(Clone, Debug)]
pub struct Simulation {
    /// What a checkpoint holds.
    pub state: SimState,
    /// Step parameters.
    pub params: SimParams,
    /// The contact law.
    pub law: ContactLaw,
    /// The pair tables of every material pair and wall kind, which the
    /// force pass reads (`tables.pp(0, 0)` and `tables.wp(0, 0)` with one
    /// material and no wall material).
    pub tables: Tables,
    /// How the step loop runs (the same bits for any choice).
    pub tuning: Tuning,
    /// Global results of the last force evaluation.
    pub last: LastEvaluation,
    /// Seconds this process spent in each stage of this simulation's steps
    /// ([`crate::stage`]; the driver adds its output); reading the clock
    /// changes no bit.
    pub stage_seconds: StageSeconds,
    work: Workspace,
}

/// The step's team if `wanted` and `threads` is more than one.
fn team_of(slot: &mut TeamSlot, threads: usize, wanted: bool) -> Option<&Team> {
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
            sim.state.nl.build(&sim.state.particles, &sim.state.walls);
        }
        sim.compute_forces();
        let mechanical = sim.state.particles.kinetic_translational()
            + sim.state.particles.kinetic_rotational()
            + sim.potential_energy();
        if let Some(a) = &mut sim.last.energy {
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
        let energy_audit = params.energy_audit;
        Simulation {
            state: SimState {
                nl: NeighborList::new(params.skin),
                flow: Flow::new(Vec::new(), Vec::new(), &particles, Vec::new()),
                particles,
                walls,
                step,
                particle_steps: 0,
            },
            params,
            law,
            tables,
            tuning: Tuning::default(),
            last: LastEvaluation {
                energy: last.energy.filter(|_| energy_audit),
                ..last
            },
            stage_seconds: StageSeconds::default(),
            work: Workspace::default(),
        }
    }

    /// Simulated time (s).
    ///
    /// `step * dt` rounded to 13 significant digits, so that 600000 steps
    /// of 1e-5 s are 6 s and not 6.000000000000001 s in every output (the
    /// rounding is far below dt for any run shorter than 1e6 s at dt = 1e-6).
    pub fn time(&self) -> f64 {
        time_of(self.state.step, self.params.dt)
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
        let mut lap = Lap::start();
        while done < max {
            // inflows and outflows change the count
            let split = self.state.particles.len() >= integrate::PARALLEL_MIN;
            let (moved2, mut near_moved2) = match ahead.take() {
                Some(m) => m,
                None => integrate::kick_drift(
                    &mut self.state.particles,
                    0.5 * dt,
                    dt,
                    self.state.nl.build_positions(),
                    self.work.pass.near_positions(),
                    team_of(&mut self.work.team, self.tuning.threads_now(), split),
                ),
            };
            lap.lap(&mut self.stage_seconds, Stage::Integrate);
            self.state.step += 1;
            self.state.walls.update(self.time());
            lap.lap(&mut self.stage_seconds, Stage::Walls);
            let ri = self.params.reorder_interval;
            let reorder = ri > 0 && self.state.step.is_multiple_of(ri);
            let build = reorder
                || self.state.nl.needs_rebuild(
                    moved2,
                    self.state.particles.len(),
                    &self.state.walls,
                );
            lap.lap(&mut self.stage_seconds, Stage::Lists);
            let changed = self.exchange(moved2);
            lap.lap(&mut self.stage_seconds, Stage::Flow);
            if reorder {
                // re-ordering builds the lists
                self.reorder();
            } else {
                // particles only added are appended to the lists if they can be
                let append =
                    changed.added && !build && !changed.deleted && self.tuning.append_lists;
                let appended = append
                    && (self.state.nl).append(
                        &self.state.particles,
                        &self.state.walls,
                        moved2.sqrt(),
                    );
                if !appended && (build || changed.added || changed.deleted) {
                    self.state
                        .nl
                        .build(&self.state.particles, &self.state.walls);
                }
            }
            if changed.deleted {
                // measured for storage as it was
                near_moved2 = None;
            }
            done += 1;
            self.state.particle_steps += self.state.particles.len() as u64;
            // the closing kick(dt/2) within the force pass, and the next
            // step's kick and drift if there is one
            let next = (done < max).then_some(dt);
            lap.lap(&mut self.stage_seconds, Stage::Lists);
            self.force_pass(near_moved2, Some(0.5 * dt), next);
            // the pass and `after` time themselves (the driver its output)
            let go_on = after(self);
            lap = Lap::start();
            if !go_on {
                self.work.pass.drop_drift();
                break;
            }
            if next.is_some() {
                ahead = self.work.pass.take_drift(&mut self.state.particles);
            }
        }
        done
    }

    /// Re-orders particle storage in cell order (ties by id), the bed's
    /// longest side slowest ([`CellGrid::slab_index`]: the force pass's
    /// thread ranges are then slabs across it); histories follow through
    /// their id keys.
    pub fn reorder(&mut self) {
        let p = &self.state.particles;
        let rmax = p.radius.iter().cloned().fold(0.0, f64::max);
        let grid = CellGrid::build(&p.x, 2.0 * rmax + self.params.skin);
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&k| (grid.slab_index(p.x[k]), p.id[k]));
        self.apply_order(&order);
    }

    /// Re-orders particle storage by an explicit permutation (new k holds old `order[k]`).
    pub fn apply_order(&mut self, order: &[usize]) {
        self.state.particles.permute(order);
        // the lists hold storage indices: rebuild them (histories carry over by key)
        self.state
            .nl
            .build(&self.state.particles, &self.state.walls);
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
        let mut lap = Lap::start();
        let split = self.state.nl.pairs.len() >= self.tuning.parallel_min_pairs;
        let team = team_of(&mut self.work.team, self.tuning.threads_now(), split);
        let audit = self.last.energy.is_some();
        let (contacts, ratio, energy) = forces::compute(
            &mut self.work.pass,
            self.law,
            &self.tables,
            (self.params.dt, self.params.gravity),
            forces::PassOptions {
                team,
                batched: self.tuning.batch_pairs,
                share_min: self.tuning.share_min,
                near_fraction: self.tuning.near_fraction,
                near_tuned: self.tuning.near_tuned,
                near_moved2,
                kick,
                drift,
                audit,
                velocity: self.params.velocity_at_force,
            },
            &mut self.state.particles,
            &mut self.state.nl,
            &self.state.walls,
            WallLoads {
                force: &mut self.last.wall_force,
                torque: &mut self.last.wall_torque,
                model_torque: &mut self.last.wall_torque_model,
            },
        );
        self.last.contacts = contacts;
        self.last.max_overlap_ratio = ratio;
        if let (Some(a), Some(e)) = (&mut self.last.energy, energy) {
            let walls = (
                &self.last.wall_force[..],
                &self.last.wall_torque[..],
                &self.state.walls.motion[..],
            );
            a.add_pass(&e, walls, self.params.dt);
        }
        // what the pass did not time itself: the audit's sums, the set-up
        let pass = *self.work.pass.seconds();
        let rest = lap.take() - pass.total();
        self.stage_seconds += pass;
        self.stage_seconds.add(Stage::Integrate, rest.max(0.0));
    }

    /// Gravitational potential energy (J), zero at the origin.
    pub fn potential_energy(&self) -> f64 {
        let p = &self.state.particles;
        energy::potential(&p.mass, &p.x, self.params.gravity)
    }

    /// Frees the stepper's workspace (the force pass's scratch and
    /// partition, its near lists and the worker threads); the next step
    /// makes it again, with the same bits.
    pub fn drop_workspace(&mut self) {
        self.work = Workspace::default();
    }

    /// Mesh contacts of the last force evaluation beyond a particle's
    /// [`crate::neighbor::MESH_SLOTS`] with one mesh, evaluated without
    /// history.
    pub fn mesh_overflow(&self) -> usize {
        self.work.pass.mesh_overflow()
    }

    /// Listed pairs whose distance the last force pass tested (all listed
    /// pairs, or those of the near lists; a pair across two threads'
    /// ranges counts twice).
    pub fn pairs_tested(&self) -> usize {
        self.work.pass.tested()
    }

    /// The near skin's fraction of the Verlet skin that the near lists in
    /// use were built with (0 before any was built or with near lists off).
    pub fn near_fraction_now(&self) -> f64 {
        self.work.pass.near_fraction()
    }

    /// Bytes held by the particle arrays, lists, histories and buffers.
    pub fn state_bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        let p = &self.state.particles;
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
            + self.state.nl.bytes()
            + self.work.pass.bytes()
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
