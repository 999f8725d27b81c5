//! Material that enters and leaves during a run.
//!
//! [`Flow::exchange`] is a stage of the step, between the drift and the
//! neighbour-list build: outflows ([`outflow`]) delete the particles whose
//! centre has entered them, inflows ([`inflow`]) add the particles that are
//! due, and the [`Ledger`] accounts for every one. The stage runs at the
//! steps at which an inflow is a whole particle behind or an outflow check
//! is due (every [`OUTFLOW_EVERY`] steps): steps that depend on the step
//! count and the flow's own state, never on when the lists are built, so
//! a resumed run adds and deletes at the same steps. Where it deleted particles,
//! the lists are rebuilt before the force pass (histories follow their
//! ids; ids are never reused, so no history is ever given to another
//! particle); particles it only added are appended to the lists
//! ([`crate::neighbor::NeighborList::append`]), and the particles a new
//! one must not overlap are found through the lists' cell grid: between
//! builds, what an inflow costs is in proportion to what it puts in.
//!
//! **Timing.** A new particle appears at the end of the step, at its
//! placed centre with its initial velocity: it enters during the step
//! with the velocity that the step's closing kick takes to the initial
//! one, `v0 - g dt/2` (it touches nothing, being placed clear of every
//! particle and wall, so its force is its weight). It feels gravity and
//! contacts from that step on.

pub mod inflow;
pub mod outflow;

pub use inflow::{Face, FaceShape, Inflow, InflowSpec, InflowState, Rate, Source};
pub use outflow::{Drain, Outflow};

use crate::neighbor::NeighborList;
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;
use rustc_hash::FxHashMap;
use serde::{Deserialize, Serialize};

/// Steps between outflow checks (a check scans the positions).
pub const OUTFLOW_EVERY: u64 = 100;

/// Every particle that entered and left the run, carried by checkpoints.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ledger {
    /// The id the next particle gets.
    pub next_id: u32,
    /// Particles and mass (kg) put in: placed at the start and added by
    /// inflows since.
    pub inserted: u64,
    /// Mass put in (kg).
    pub mass_inserted: f64,
    /// Particles and mass (kg) deleted by outflows.
    pub deleted: u64,
    /// Mass deleted (kg).
    pub mass_deleted: f64,
    /// Mass put in and deleted per material (kg).
    pub material_inserted: Vec<f64>,
    /// Mass deleted per material (kg).
    pub material_deleted: Vec<f64>,
    /// Mechanical energy (J) that inflows brought in minus what outflows
    /// took out, for the energy audit.
    pub energy: f64,
}

/// What a checkpoint carries of the flow.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FlowState {
    /// The particles and mass that entered and left.
    pub ledger: Ledger,
    /// Each inflow's state, in scenario order.
    pub inflows: Vec<InflowState>,
}

/// The inflows and outflows of a run.
#[derive(Clone, Debug, Default)]
pub struct Flow {
    /// The inflows, in scenario order.
    pub inflows: Vec<Inflow>,
    /// The outflows, in scenario order.
    pub outflows: Vec<Outflow>,
    /// What entered and left so far.
    pub ledger: Ledger,
    /// The names of the scenario's `[[materials]]` (none without them).
    pub material_names: Vec<String>,
    /// Largest radius (m) of any particle the run can hold.
    rmax: f64,
}

impl Flow {
    /// The flow of a run that starts with particles `p` (all counted as put
    /// in), with the named materials (none: the one unnamed material).
    pub fn new(
        inflows: Vec<InflowSpec>,
        outflows: Vec<Outflow>,
        p: &Particles,
        material_names: Vec<String>,
    ) -> Self {
        // particles may carry materials beyond the named ones (a simulation
        // built with its tables alone)
        let materials = (p.material.iter().map(|&m| m as usize + 1))
            .chain(inflows.iter().map(|f| f.material as usize + 1))
            .fold(material_names.len(), usize::max);
        let mut ledger = Ledger {
            next_id: p.id.iter().map(|&i| i + 1).max().unwrap_or(0),
            inserted: p.len() as u64,
            mass_inserted: p.mass.iter().fold(0.0, |a, m| a + m),
            material_inserted: vec![0.0; materials.max(1)],
            material_deleted: vec![0.0; materials.max(1)],
            ..Default::default()
        };
        for (m, &k) in p.mass.iter().zip(&p.material) {
            ledger.material_inserted[k as usize] += m;
        }
        let rmax = inflows
            .iter()
            .map(|f| f.radius.bounds().1)
            .chain(p.radius.iter().copied())
            .fold(0.0, f64::max);
        Flow {
            inflows: inflows.into_iter().map(Inflow::new).collect(),
            outflows,
            ledger,
            material_names,
            rmax,
        }
    }

    /// True with neither inflows nor outflows.
    pub fn is_empty(&self) -> bool {
        self.inflows.is_empty() && self.outflows.is_empty()
    }

    /// What a checkpoint carries of the flow: the ledger and each inflow's state.
    pub fn state(&self) -> FlowState {
        FlowState {
            ledger: self.ledger.clone(),
            inflows: self.inflows.iter().map(|f| f.state.clone()).collect(),
        }
    }

    /// Puts a checkpoint's state back; it must have one state per inflow.
    pub fn restore(&mut self, s: FlowState) -> Result<(), String> {
        if s.inflows.len() != self.inflows.len() {
            return Err(format!(
                "the checkpoint has {} inflows, the scenario {}",
                s.inflows.len(),
                self.inflows.len()
            ));
        }
        self.ledger = s.ledger;
        for (f, st) in self.inflows.iter_mut().zip(s.inflows) {
            *f = Inflow::restored(f.spec.clone(), st);
        }
        Ok(())
    }

    /// Whether the outflows are checked at `step`.
    fn draining(&self, step: u64) -> bool {
        !self.outflows.is_empty() && step.is_multiple_of(OUTFLOW_EVERY)
    }

    /// Whether the stage has work at `step` (time `t`, s): an inflow a
    /// whole particle behind, or an outflow check due.
    pub fn due(&self, step: u64, t: f64) -> bool {
        self.draining(step) || self.inflows.iter().any(|f| f.wants(t))
    }

    /// The stage at `step`: deletes what the outflows take, if they are
    /// checked at this step, and adds what the inflows are due. `p` holds
    /// positions at `t` (s) and half-step velocities; `dt_g` is `(dt,
    /// gravity)`; `lists` the neighbour lists of `p` and the largest
    /// displacement (m) since their particles were listed.
    pub fn exchange(
        &mut self,
        p: &mut Particles,
        walls: &WallSet,
        (step, t, dt_g): (u64, f64, (f64, DVec3)),
        lists: (&NeighborList, f64),
    ) -> Exchanged {
        let deleted = self.draining(step) && self.drain(p, dt_g);
        // storage is as listed unless some were deleted
        let lists = (!deleted).then_some(lists);
        let added = self.feed(p, walls, t, dt_g, lists);
        Exchanged { deleted, added }
    }

    /// Deletes the particles that an outflow takes.
    fn drain(&mut self, p: &mut Particles, (dt, gravity): (f64, DVec3)) -> bool {
        if self.outflows.is_empty() {
            return false;
        }
        let gone: Vec<bool> =
            p.x.iter()
                .map(|&x| self.outflows.iter().any(|o| o.takes(x)))
                .collect();
        if !gone.contains(&true) {
            return false;
        }
        let l = &mut self.ledger;
        for k in (0..p.len()).filter(|&k| gone[k]) {
            let m = p.mass[k];
            l.deleted += 1;
            l.mass_deleted += m;
            l.material_deleted[p.material[k] as usize] += m;
            // its energy at the last step's end, where the audit last counted it
            let v = p.v[k] - p.f[k] / m * (0.5 * dt);
            let w = p.w[k] - p.t[k] / p.inertia[k] * (0.5 * dt);
            let x = p.x[k] - p.v[k] * dt;
            l.energy -= 0.5 * m * v.length_squared() + 0.5 * p.inertia[k] * w.length_squared()
                - m * gravity.dot(x);
        }
        p.remove(&gone);
        true
    }

    /// Adds the particles that the inflows are due; `lists` as for
    /// [`Self::exchange`], if storage is as listed.
    fn feed(
        &mut self,
        p: &mut Particles,
        walls: &WallSet,
        t: f64,
        (dt, gravity): (f64, DVec3),
        lists: Option<(&NeighborList, f64)>,
    ) -> bool {
        let mut added = false;
        let mut scratch = Vec::new();
        for f in &mut self.inflows {
            if !f.wants(t) {
                continue;
            }
            let bounds = f.spec.source.bounds(f.spec.radius.bounds().1);
            let mut near = Nearby::around(p, bounds, self.rmax, lists);
            while f.wants(t) && self.ledger.next_id < u32::MAX {
                let placed =
                    f.place(|x, r| near.clear(p, x, r) && !walls.overlaps(x, r, &mut scratch));
                let Some((x, r, v0)) = placed else {
                    f.state.blocked_steps += 1;
                    f.state.blocked = true;
                    break;
                };
                f.state.blocked = false;
                let l = &mut self.ledger;
                let id = l.next_id;
                l.next_id += 1;
                // the step's closing kick takes it to v0 ([`crate::flow`])
                p.push_sphere(
                    id,
                    x,
                    v0 - gravity * (0.5 * dt),
                    DVec3::ZERO,
                    r,
                    f.spec.density,
                );
                let k = p.len() - 1;
                p.material[k] = f.spec.material;
                let m = p.mass[k];
                l.inserted += 1;
                l.mass_inserted += m;
                l.material_inserted[f.spec.material as usize] += m;
                l.energy += 0.5 * m * v0.length_squared() - m * gravity.dot(x);
                near.add(k, x);
                added = true;
            }
        }
        added
    }
}

/// What the flow stage changed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Exchanged {
    /// Particles were deleted: storage moved.
    pub deleted: bool,
    /// Particles were appended to storage.
    pub added: bool,
}

/// The particles near an inflow's source, in a hash grid of cells of the
/// largest diameter: what a new particle must not overlap.
struct Nearby {
    cell: f64,
    cells: FxHashMap<(i64, i64, i64), Vec<u32>>,
}

impl Nearby {
    /// The particles whose centre is within `rmax` (m) of spheres placed
    /// in the box `(lo, hi)`: those the neighbour lists' grid holds near
    /// it if `lists` are given (the lists of `p` and how far their
    /// particles moved since they were listed, m), else all scanned.
    fn around(
        p: &Particles,
        (lo, hi): (DVec3, DVec3),
        rmax: f64,
        lists: Option<(&NeighborList, f64)>,
    ) -> Self {
        let mut near = Nearby {
            cell: (2.0 * rmax).max(1e-12),
            cells: FxHashMap::default(),
        };
        let (lo, hi) = (lo - DVec3::splat(2.0 * rmax), hi + DVec3::splat(2.0 * rmax));
        let mut take = |k: usize| {
            let x = p.x[k];
            if x.cmpge(lo).all() && x.cmple(hi).all() {
                near.add(k, x);
            }
        };
        match lists {
            Some((nl, moved)) if nl.builds > 0 && nl.build_positions().len() <= p.len() => {
                nl.for_each_near(lo, hi, moved, |k| take(k as usize));
                // those another inflow has just put in
                (nl.build_positions().len()..p.len()).for_each(take);
            }
            _ => (0..p.len()).for_each(take),
        }
        near
    }

    fn key(&self, x: DVec3) -> (i64, i64, i64) {
        let c = (x / self.cell).floor();
        (c.x as i64, c.y as i64, c.z as i64)
    }

    fn add(&mut self, k: usize, x: DVec3) {
        self.cells.entry(self.key(x)).or_default().push(k as u32);
    }

    /// True if a sphere of radius `r` at `x` overlaps none of them.
    fn clear(&self, p: &Particles, x: DVec3, r: f64) -> bool {
        let (cx, cy, cz) = self.key(x);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = self.cells.get(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    for &k in list {
                        let reach = r + p.radius[k as usize];
                        if (p.x[k as usize] - x).length_squared() < reach * reach {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}
