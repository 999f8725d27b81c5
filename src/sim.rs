//! The step loop: kick, drift, walls, neighbours, forces, kick.
//!
//! Forces are computed in two passes so that the result does not depend on
//! the thread count or on the storage order: (1) every listed pair is
//! evaluated independently into its own slot; (2) every particle gathers its
//! pair contributions in the order of its partners' global ids, then its wall
//! contacts in surface order, then gravity.

use crate::contact::batch::LANES;
use crate::contact::history::pair_key;
use crate::contact::{self, ContactLaw, Geometry, History, PairCoeffs, PairConst, PairTable};
use crate::integrate;
use crate::neighbor::{CellGrid, NO_SLOT, NeighborList, WallCandidate, pair_const};
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;
use rayon::prelude::*;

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
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            dt: 1e-5,
            gravity: DVec3::new(0.0, 0.0, -9.81),
            skin: 1e-3,
            reorder_interval: 0,
        }
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct PairOut {
    f: DVec3,
    ti: DVec3,
    tj: DVec3,
    ratio: f64,
}

/// Default of [`Simulation::parallel_min_pairs`].
pub const DEFAULT_PARALLEL_MIN_PAIRS: usize = 50_000_000;

/// Particles per task of the gather pass.
const CHUNK: usize = 256;

/// A running DEM simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub params: SimParams,
    pub law: ContactLaw,
    /// Particle-particle coefficients.
    pub pp: PairCoeffs,
    /// Wall-particle coefficients.
    pub wp: PairCoeffs,
    pub particles: Particles,
    pub walls: WallSet,
    pub nl: NeighborList,
    /// Steps taken.
    pub step: u64,
    /// Contacts (pairs and wall contacts) at the last force evaluation.
    pub contacts: usize,
    /// Largest overlap / smaller radius at the last force evaluation.
    pub max_overlap_ratio: f64,
    /// Force on each wall (N) at the last force evaluation.
    pub wall_force: Vec<DVec3>,
    /// Torque on each wall about its reference point (N m).
    pub wall_torque: Vec<DVec3>,
    /// Listed pairs from which the force evaluation runs in parallel on more
    /// than one thread; below it the serial pass runs (the same bits either
    /// way). On the 2-core machine this was measured on, the parallel pass
    /// did not beat the serial one at any size up to 2M particles
    /// (docs/performance.md), hence the high default.
    pub parallel_min_pairs: usize,
    /// Evaluate particle pairs [`contact::batch::LANES`] at a time with the
    /// packed kernel where the law allows it (the same bits as the scalar
    /// kernel, faster); false forces the scalar kernel, for comparison.
    pub batch_pairs: bool,
    /// Output of each contact-store slot (parallel pass).
    pair_out: Vec<PairOut>,
    /// One byte per contact-store slot: in contact at the last evaluation. Kept
    /// apart from `pair_out` so that a pair out of contact costs one byte
    /// of memory traffic, not a cache line.
    pair_touch: Vec<u8>,
}

impl Simulation {
    /// Sets up the lists and evaluates the initial forces.
    pub fn new(
        params: SimParams,
        law: ContactLaw,
        pp: PairCoeffs,
        wp: PairCoeffs,
        particles: Particles,
        walls: WallSet,
    ) -> Self {
        let nwalls = walls.walls.len();
        let last = LastEvaluation {
            wall_force: vec![DVec3::ZERO; nwalls],
            wall_torque: vec![DVec3::ZERO; nwalls],
            ..Default::default()
        };
        let mut sim = Self::assemble(params, law, pp, wp, particles, walls, 0, last);
        sim.nl.build(&sim.particles, &sim.walls);
        sim.compute_forces();
        sim
    }

    fn assemble(
        params: SimParams,
        law: ContactLaw,
        pp: PairCoeffs,
        wp: PairCoeffs,
        particles: Particles,
        walls: WallSet,
        step: u64,
        last: LastEvaluation,
    ) -> Self {
        Simulation {
            nl: NeighborList::new(params.skin),
            params,
            law,
            pp,
            wp,
            particles,
            walls,
            step,
            contacts: last.contacts,
            max_overlap_ratio: last.max_overlap_ratio,
            wall_force: last.wall_force,
            wall_torque: last.wall_torque,
            parallel_min_pairs: DEFAULT_PARALLEL_MIN_PAIRS,
            batch_pairs: true,
            pair_out: Vec::new(),
            pair_touch: Vec::new(),
        }
    }

    /// Simulated time (s).
    ///
    /// `step * dt` rounded to 13 significant digits, so that 600000 steps
    /// of 1e-5 s are 6 s and not 6.000000000000001 s in every output (the
    /// rounding is far below dt for any run shorter than 1e6 s at dt = 1e-6).
    pub fn time(&self) -> f64 {
        let t = self.step as f64 * self.params.dt;
        if t == 0.0 || !t.is_finite() {
            return t;
        }
        let scale = 10f64.powi(12 - t.abs().log10().floor() as i32);
        (t * scale).round() / scale
    }

    /// Advances one time step.
    pub fn step(&mut self) {
        let dt = self.params.dt;
        integrate::kick_drift(&mut self.particles, 0.5 * dt, dt);
        self.step += 1;
        self.walls.update(self.time());
        let ri = self.params.reorder_interval;
        if ri > 0 && self.step.is_multiple_of(ri) {
            self.reorder();
        }
        if self.nl.needs_rebuild(&self.particles, &self.walls) {
            self.nl.build(&self.particles, &self.walls);
        }
        self.compute_forces();
        integrate::kick(&mut self.particles, 0.5 * dt);
    }

    /// Re-orders particle storage in cell order (ties by id); histories
    /// follow through their id keys.
    pub fn reorder(&mut self) {
        let p = &self.particles;
        let rmax = p.radius.iter().cloned().fold(0.0, f64::max);
        let grid = CellGrid::build(&p.x, 2.0 * rmax + self.params.skin);
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&k| (grid.cell_index(p.x[k]), p.id[k]));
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
    /// On one thread the pairs are evaluated and scattered in key order; on
    /// several, evaluated in parallel into per-pair slots and gathered per
    /// particle in partner-id order. Key order visits each particle's
    /// partners in ascending id (all lower ids, as first body, come before
    /// its own row), so both paths add the same numbers in the same order:
    /// the result has the same bits on any thread count.
    pub fn compute_forces(&mut self) {
        let tp = PairTable::new(&self.pp);
        let tw = PairTable::new(&self.wp);
        let (contacts, ratio) =
            if rayon::current_num_threads() == 1 || self.nl.pairs.len() < self.parallel_min_pairs {
                self.forces_serial(&tp, &tw)
            } else {
                self.forces_parallel(&tp, &tw)
            };
        self.contacts = contacts;
        self.max_overlap_ratio = ratio;
        for (fw, tw) in self.wall_force.iter_mut().zip(self.wall_torque.iter_mut()) {
            *fw = DVec3::ZERO;
            *tw = DVec3::ZERO;
        }
        for c in self.nl.walls.iter().filter(|c| c.touching) {
            let wall = self.walls.surfaces[c.surface as usize].wall as usize;
            self.wall_force[wall] += c.force;
            self.wall_torque[wall] += c.torque;
        }
    }

    fn forces_serial(&mut self, tp: &PairTable, tw: &PairTable) -> (usize, f64) {
        let (law, dt, gravity) = (self.law, self.params.dt, self.params.gravity);
        let p = &mut self.particles;
        let nl = &mut self.nl;
        p.f.fill(DVec3::ZERO);
        p.t.fill(DVec3::ZERO);
        p.coordination.fill(0);
        let mut contacts = 0usize;
        let mut ratio = 0.0f64;
        let store = &mut nl.store;
        // touching pairs wait here in key order until a batch is full
        let batched = self.batch_pairs && contact::batch::supports(law);
        let mut pending = [(0usize, 0usize); LANES];
        let mut pslot = [0usize; LANES];
        let mut pd = [DVec3::ZERO; LANES];
        let mut pdist2 = [0.0; LANES];
        let mut np = 0;
        for (k, (pr, slot)) in nl.pairs.iter().zip(nl.slot.iter_mut()).enumerate() {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            let Some((d, dist2)) = overlap_of(&p.x, &p.radius, a, b) else {
                // out of contact: the history is forgotten
                if *slot != NO_SLOT {
                    store.release(*slot);
                    *slot = NO_SLOT;
                }
                continue;
            };
            if *slot == NO_SLOT {
                let key = pair_key(p.id[a], p.id[b]);
                *slot = store.acquire(key, k as u32, pair_const(p, pr[0], pr[1]));
            }
            let s = *slot as usize;
            contacts += 1;
            if !batched {
                let bodies = (
                    &p.x[..],
                    &p.v[..],
                    &p.w[..],
                    &p.radius[..],
                    &p.mass[..],
                    &p.inertia[..],
                );
                let (o, r) = pair_eval(
                    law,
                    tp,
                    bodies,
                    (a, b, d, dist2),
                    &store.pconst[s],
                    &mut store.hist[s],
                    dt,
                );
                ratio = ratio.max(r);
                scatter(p, a, b, &o);
                continue;
            }
            (pending[np], pslot[np], pd[np], pdist2[np]) = ((a, b), s, d, dist2);
            np += 1;
            if np == LANES {
                let mut h: [History; LANES] = std::array::from_fn(|q| store.hist[pslot[q]]);
                let pc: [PairConst; LANES] = std::array::from_fn(|q| store.pconst[pslot[q]]);
                let (out, r) = contact::batch::evaluate_touching(
                    law,
                    tp,
                    (&p.v, &p.w, &p.radius),
                    &pending,
                    &pd,
                    pdist2,
                    &pc,
                    &mut h,
                    dt,
                );
                for q in 0..LANES {
                    store.hist[pslot[q]] = h[q];
                    scatter(p, pending[q].0, pending[q].1, &out[q]);
                    ratio = ratio.max(r[q]);
                }
                np = 0;
            }
        }
        for q in 0..np {
            let bodies = (
                &p.x[..],
                &p.v[..],
                &p.w[..],
                &p.radius[..],
                &p.mass[..],
                &p.inertia[..],
            );
            let (a, b) = pending[q];
            let s = pslot[q];
            let pair = (a, b, pd[q], pdist2[q]);
            let (o, r) = pair_eval(
                law,
                tp,
                bodies,
                pair,
                &store.pconst[s],
                &mut store.hist[s],
                dt,
            );
            ratio = ratio.max(r);
            scatter(p, a, b, &o);
        }
        let mut cands = nl.walls.iter_mut().peekable();
        for k in 0..p.len() {
            let (mut fk, mut tk) = (p.f[k], p.t[k]);
            let mut ck = p.coordination[k];
            while let Some(c) = cands.next_if(|c| c.particle as usize == k) {
                if let Some(r) = wall_contact(
                    law,
                    tw,
                    &self.walls,
                    (p.x[k], p.v[k], p.w[k], p.radius[k], p.mass[k], p.inertia[k]),
                    c,
                    &mut fk,
                    &mut tk,
                    dt,
                ) {
                    ck += 1;
                    contacts += 1;
                    ratio = ratio.max(r);
                }
            }
            p.f[k] = fk + gravity * p.mass[k];
            p.t[k] = tk;
            p.coordination[k] = ck;
        }
        (contacts, ratio)
    }

    fn forces_parallel(&mut self, tp: &PairTable, tw: &PairTable) -> (usize, f64) {
        let (law, dt, gravity) = (self.law, self.params.dt, self.params.gravity);
        let p = &mut self.particles;
        let nl = &mut self.nl;
        let n = p.len();

        // pass 0: slots for the pairs that start touching (in key order)
        let starting: Vec<u32> = nl
            .pairs
            .par_iter()
            .zip(nl.slot.par_iter())
            .enumerate()
            .with_min_len(CHUNK)
            .filter_map(|(k, (pr, slot))| {
                let touching = overlap_of(&p.x, &p.radius, pr[0] as usize, pr[1] as usize);
                (*slot == NO_SLOT && touching.is_some()).then_some(k as u32)
            })
            .collect();
        for k in starting {
            let [a, b] = nl.pairs[k as usize];
            let key = pair_key(p.id[a as usize], p.id[b as usize]);
            nl.slot[k as usize] = nl.store.acquire(key, k, pair_const(p, a, b));
        }

        // pass 1: every live slot's pair
        let slots = nl.store.len();
        self.pair_out.resize(slots, PairOut::default());
        self.pair_touch.resize(slots, 0);
        {
            let bodies: BodySlices = (&p.x, &p.v, &p.w, &p.radius, &p.mass, &p.inertia);
            let (x, r) = (bodies.0, bodies.3);
            let pairs = &nl.pairs;
            let st = &mut nl.store;
            st.hist
                .par_iter_mut()
                .zip(st.pconst.par_iter())
                .zip(st.key.par_iter().zip(st.owner.par_iter()))
                .zip(
                    self.pair_out
                        .par_iter_mut()
                        .zip(self.pair_touch.par_iter_mut()),
                )
                .with_min_len(CHUNK)
                .for_each(|(((h, pc), (key, owner)), (out, touch))| {
                    *touch = 0;
                    if *key == crate::neighbor::store::FREE_KEY {
                        return;
                    }
                    let [a, b] = pairs[*owner as usize];
                    let (a, b) = (a as usize, b as usize);
                    if let Some((d, dist2)) = overlap_of(x, r, a, b) {
                        let (o, ratio) = pair_eval(law, tp, bodies, (a, b, d, dist2), pc, h, dt);
                        *out = PairOut {
                            f: o.force_i,
                            ti: o.torque_i,
                            tj: o.torque_j,
                            ratio,
                        };
                        *touch = 1;
                    }
                });
        }

        // pass 2: gather per particle, walls, gravity
        let mut jobs: Vec<&mut [WallCandidate]> = Vec::with_capacity(n.div_ceil(CHUNK));
        {
            let mut rest: &mut [WallCandidate] = &mut nl.walls;
            for lo in (0..n).step_by(CHUNK) {
                let hi = (lo + CHUNK).min(n);
                let cnt = (nl.wall_start[hi] - nl.wall_start[lo]) as usize;
                let (head, tail) = rest.split_at_mut(cnt);
                jobs.push(head);
                rest = tail;
            }
        }
        let pair_out = &self.pair_out;
        let pair_touch = &self.pair_touch;
        let (inc_start, incident, slot) = (&nl.inc_start, &nl.incident, &nl.slot);
        let walls = &self.walls;
        let Particles {
            x,
            v,
            w,
            f,
            t,
            radius,
            mass,
            inertia,
            coordination,
            ..
        } = p;
        let stats: Vec<(usize, f64)> = f
            .par_chunks_mut(CHUNK)
            .zip(t.par_chunks_mut(CHUNK))
            .zip(coordination.par_chunks_mut(CHUNK))
            .zip(jobs.into_par_iter())
            .enumerate()
            .map(|(chunk, (((fs, ts), cs), wc))| {
                let base = chunk * CHUNK;
                let mut contacts = 0usize;
                let mut ratio = 0.0f64;
                let mut cands = wc.iter_mut().peekable();
                for (off, ((fk, tk), ck)) in fs
                    .iter_mut()
                    .zip(ts.iter_mut())
                    .zip(cs.iter_mut())
                    .enumerate()
                {
                    let k = base + off;
                    let mut fsum = DVec3::ZERO;
                    let mut tsum = DVec3::ZERO;
                    let mut coord = 0u32;
                    for &e in &incident[inc_start[k] as usize..inc_start[k + 1] as usize] {
                        let s = slot[(e >> 1) as usize];
                        if s == NO_SLOT || pair_touch[s as usize] == 0 {
                            continue;
                        }
                        let o = &pair_out[s as usize];
                        coord += 1;
                        if e & 1 == 0 {
                            fsum += o.f;
                            tsum += o.ti;
                            contacts += 1;
                            ratio = ratio.max(o.ratio);
                        } else {
                            fsum -= o.f;
                            tsum += o.tj;
                        }
                    }
                    while let Some(c) = cands.next_if(|c| c.particle as usize == k) {
                        if let Some(r) = wall_contact(
                            law,
                            tw,
                            walls,
                            (x[k], v[k], w[k], radius[k], mass[k], inertia[k]),
                            c,
                            &mut fsum,
                            &mut tsum,
                            dt,
                        ) {
                            coord += 1;
                            contacts += 1;
                            ratio = ratio.max(r);
                        }
                    }
                    *fk = fsum + gravity * mass[k];
                    *tk = tsum;
                    *ck = coord;
                }
                (contacts, ratio)
            })
            .collect();

        // pass 3: the pairs that separated give their slots back
        for s in 0..slots {
            if self.pair_touch[s] == 0 && nl.store.is_live(s) {
                nl.slot[nl.store.owner[s] as usize] = NO_SLOT;
                nl.store.release(s as u32);
            }
        }
        (
            stats.iter().map(|s| s.0).sum(),
            stats.iter().map(|s| s.1).fold(0.0, f64::max),
        )
    }

    /// Elastic energy stored in the normal and tangential springs (J), for
    /// energy balances. Hooke: `k_n d^2/2 + k_s |s|^2/2`; Hertz: `8/15 E* sqrt(R*) d^(5/2)`.
    pub fn spring_energy(&self) -> f64 {
        let p = &self.particles;
        let mut e = 0.0;
        let mut add = |c: &PairCoeffs, d: f64, r_eff: f64, s: DVec3| {
            e += match self.law.normal {
                contact::NormalModel::Hooke => 0.5 * c.kn * d * d + 0.5 * c.ks * s.length_squared(),
                contact::NormalModel::Hertz => 8.0 / 15.0 * c.e_star * r_eff.sqrt() * d.powf(2.5),
            };
        };
        for (pr, &slot) in self.nl.pairs.iter().zip(&self.nl.slot) {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            let d = p.radius[a] + p.radius[b] - (p.x[b] - p.x[a]).length();
            if d > 0.0 {
                let s = if slot == NO_SLOT {
                    DVec3::ZERO
                } else {
                    self.nl.store.hist[slot as usize].s
                };
                add(
                    &self.pp,
                    d,
                    p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]),
                    s,
                );
            }
        }
        for c in &self.nl.walls {
            let k = c.particle as usize;
            let s = &self.walls.surfaces[c.surface as usize];
            if let Some(hit) = s.shape.hit(p.x[k], p.radius[k], 0.0).filter(|_| s.active) {
                add(&self.wp, hit.overlap, p.radius[k], c.hist.s);
            }
        }
        e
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
            + self.nl.bytes()
            + b(&self.pair_out)
            + b(&self.pair_touch)
    }
}

/// Position, velocity, angular velocity, radius, mass, inertia slices.
type BodySlices<'a> = (
    &'a [DVec3],
    &'a [DVec3],
    &'a [DVec3],
    &'a [f64],
    &'a [f64],
    &'a [f64],
);

/// `(x_b - x_a, |x_b - x_a|^2)` if spheres `a` and `b` overlap.
#[inline(always)]
fn overlap_of(x: &[DVec3], r: &[f64], a: usize, b: usize) -> Option<(DVec3, f64)> {
    let d = x[b] - x[a];
    let reach = r[a] + r[b];
    let dist2 = d.length_squared();
    (dist2 < reach * reach).then_some((d, dist2))
}

/// Geometry of the touching pair (`a`, `b`) with centre offset `d` and its
/// squared length, and overlap / smaller radius.
#[inline(always)]
fn pair_geometry(
    (_, v, w, r, m, inertia): BodySlices,
    (a, b, d, dist2): (usize, usize, DVec3, f64),
    pc: &PairConst,
) -> (Geometry, f64) {
    let dist = dist2.sqrt();
    let overlap = r[a] + r[b] - dist;
    let g = Geometry::particles_with(
        d * (1.0 / dist),
        overlap,
        (r[a], m[a], inertia[a], v[a], w[a]),
        (r[b], m[b], inertia[b], v[b], w[b]),
        pc,
    );
    (g, overlap / r[a].min(r[b]))
}

/// Adds a pair's force and torques to its two particles.
#[inline(always)]
fn scatter(p: &mut Particles, a: usize, b: usize, o: &contact::ContactOut) {
    p.f[a] += o.force_i;
    p.t[a] += o.torque_i;
    p.f[b] -= o.force_i;
    p.t[b] += o.torque_j;
    p.coordination[a] += 1;
    p.coordination[b] += 1;
}

/// Evaluates the touching pair (`a`, `b`): the law's output and overlap / smaller radius.
#[inline(always)]
fn pair_eval(
    law: ContactLaw,
    tp: &PairTable,
    bodies: BodySlices,
    pair: (usize, usize, DVec3, f64),
    pc: &PairConst,
    h: &mut History,
    dt: f64,
) -> (contact::ContactOut, f64) {
    let (g, ratio) = pair_geometry(bodies, pair, pc);
    (contact::evaluate_with::<true>(law, tp, &g, h, dt), ratio)
}

/// Evaluates one wall candidate of a particle, adding its force and torque
/// to `fsum`, `tsum` and recording the wall's load; returns overlap / radius
/// when in contact.
#[inline(always)]
fn wall_contact(
    law: ContactLaw,
    tw: &PairTable,
    walls: &WallSet,
    (x, v, w, radius, mass, inertia): (DVec3, DVec3, DVec3, f64, f64, f64),
    c: &mut WallCandidate,
    fsum: &mut DVec3,
    tsum: &mut DVec3,
    dt: f64,
) -> Option<f64> {
    let surf = &walls.surfaces[c.surface as usize];
    let hit = if surf.active {
        surf.shape.hit(x, radius, 0.0)
    } else {
        None
    };
    let Some(hit) = hit else {
        if c.hist.started {
            c.hist = History::default();
        }
        c.touching = false;
        return None;
    };
    let wall = &walls.walls[surf.wall as usize];
    let omega = walls.omega[surf.wall as usize];
    let r_j = hit.p - wall.lever_origin(hit.p);
    let g = Geometry::wall(hit.n, hit.overlap, radius, mass, inertia, v, w, r_j, omega);
    let o = contact::evaluate_with::<false>(law, tw, &g, &mut c.hist, dt);
    *fsum += o.force_i;
    *tsum += o.torque_i;
    // torque on the wall about its reference point: the contact force at p
    // plus the pseudo-torques (rolling, twisting) the law puts on body j
    let origin = wall
        .rotation
        .map_or_else(|| wall.lever_origin(hit.p), |r| r.point);
    let f_t = o.force_i - o.force_i.dot(hit.n) * hit.n;
    c.touching = true;
    c.force = -o.force_i;
    c.torque = (hit.p - origin).cross(-o.force_i) + o.torque_j + r_j.cross(f_t);
    Some(hit.overlap / radius)
}

/// Checkpoint support (kept apart from the step loop above).
impl Simulation {
    /// Rebuilds a simulation from saved state without evaluating forces
    /// (a force evaluation advances the contact histories, so a resume
    /// must not do one): walls are posed at `step * dt`, the lists are
    /// built with the given histories (by key), and the last evaluation's
    /// observables (`f`, `t`, `coordination` in `particles`, `wall_force`,
    /// `wall_torque`, `contacts`, `max_overlap_ratio`) are taken as saved.
    pub fn restore(
        params: SimParams,
        law: ContactLaw,
        pp: PairCoeffs,
        wp: PairCoeffs,
        particles: Particles,
        walls: WallSet,
        step: u64,
        pair_hist: &[(u64, History)],
        wall_hist: &[(u64, History)],
        last: LastEvaluation,
    ) -> Self {
        let mut sim = Self::assemble(params, law, pp, wp, particles, walls, step, last);
        sim.walls.update(sim.time());
        sim.nl
            .build_with(&sim.particles, &sim.walls, pair_hist, wall_hist);
        sim
    }

    /// The last force evaluation's global observables, for checkpoints.
    pub fn last_evaluation(&self) -> LastEvaluation {
        LastEvaluation {
            contacts: self.contacts,
            max_overlap_ratio: self.max_overlap_ratio,
            wall_force: self.wall_force.clone(),
            wall_torque: self.wall_torque.clone(),
        }
    }
}

/// Global results of the last force evaluation (see [`Simulation::restore`]).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LastEvaluation {
    pub contacts: usize,
    pub max_overlap_ratio: f64,
    pub wall_force: Vec<DVec3>,
    pub wall_torque: Vec<DVec3>,
}
