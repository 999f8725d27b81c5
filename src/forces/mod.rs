//! The force pass of a step: every touching particle pair (the packed
//! kernel, [`LANES`] at a time), then per particle its wall
//! contacts in surface order (touching ones through the packed kernel
//! too), its mesh contacts (`meshes`), then gravity; then, if asked ([`PassOptions::kick`],
//! [`PassOptions::drift`]), the step's closing kick and the next step's
//! opening kick and drift of each range's particles, whose forces are
//! complete by then.
//!
//! [`compute`] runs it as a list of stages, each in the file named:
//!
//! 1. `partition`: the particles cut into ranges, and each range's list of
//!    the pairs it sweeps (anew at each list build only);
//! 2. `near`: whether the sweeps walk their near lists, build them, or walk
//!    the whole lists;
//! 3. `sweep`: the sweeps, one per range, dispatched to the step's
//!    thread team: `pairs` (the pair sweep, its batches and the history
//!    pointers), then `walls` (wall candidates and their loads), gravity,
//!    and the kicks of `integrate::close_range`;
//! 4. serially, range by range: the new histories kept (`pairs`), the wall
//!    loads summed (`walls`), the kicked velocities put in place
//!    ([`crate::integrate`]).
//!
//! **Summation order.** Each particle adds its pair contributions in the
//! order of the pair list, which holds each particle's pairs in the order
//! of their keys ([`NeighborList::pairs`]), so a particle sees
//! its partners in ascending global id; then its walls; then gravity. That
//! order does not depend on the thread count, hence the same bits on any.
//!
//! **Parallel.** The particles are split into contiguous storage ranges
//! by a cost model: one range per thread, its share corrected at each list
//! build from the measured times, or, from [`SHARE_MIN`] particles,
//! [`RANGES_PER_THREAD`] equal ranges per thread handed out to whichever
//! thread is free. The sweep of a range walks, in key order, every pair
//! with a body in the range and adds forces to the range's particles only:
//! a pair across two ranges is evaluated by both sweeps from the same
//! stored history (the same bits twice); the range of its lower-id body
//! owns it and keeps the new history. Histories of pairs inside a range
//! are written in place by its sweep; those of cross pairs, and of pairs
//! that start or stop touching (which take or give back a store slot),
//! after the pass, serially, range by range. One dispatch to the step's
//! thread team ([`crate::team`]) per step, no atomics, no per-pair result
//! buffer. On one thread the same sweep runs over all pairs. Which range a
//! particle falls in never changes a bit.
//!
//! **Near lists.** Between their builds a sweep walks only the entries of
//! its list that were closer than a near skin (a fraction of the Verlet
//! skin) or held a history when it last walked the whole list, until a
//! particle has moved half the near skin (the drift measures the
//! displacements, [`PassOptions::near_moved2`]): the pairs that can touch,
//! in list order, so the same bits with fewer distance tests.

mod inputs;
mod meshes;
mod near;
mod pairs;
mod partition;
mod sweep;
mod walls;

pub use near::{NEAR_FRACTION, NearTune};
pub use partition::{RANGES_PER_THREAD, SHARE_MIN};
pub use walls::WallLoads;

use crate::contact::StepEnergy;
use crate::contact::batch::{self, LANES};
use crate::contact::lanes::L;
use crate::contact::{Coeffs, ContactLaw, History, PairConst, PairTable, Tables};
use crate::energy::BodyLoads;
use crate::integrate::{self, Closing, FusedKicks, VelocityAtForce};
use crate::neighbor::NeighborList;
use crate::stage::{Lap, Stage, StageSeconds};
use crate::state::Particles;
use crate::team::Team;
use crate::walls::WallSet;
use glam::DVec3;
use pairs::Hist;
use sweep::{Range, RangeBuf};

/// Scratch and per-range work of the force pass, kept between steps so
/// that a step allocates only the short list of per-range slices.
#[derive(Clone, Debug, Default)]
pub struct ForcePass {
    /// `NeighborList::generation`, range count and particle count the
    /// partition was made for.
    made_for: Option<(u64, usize, usize)>,
    /// Listed pairs the partition covers.
    pairs_made: usize,
    /// Range `r` holds particles `bounds[r]..bounds[r + 1]`.
    bounds: Vec<usize>,
    /// Per range, its pairs in key order with `SIDE_I` / `SIDE_J` flags.
    lists: Vec<Vec<u32>>,
    /// Per range, what the pass leaves to do afterwards.
    bufs: Vec<RangeBuf>,
    /// Per range, the share of the cost model's total weight it gets at
    /// the next partition (equal, or with one range per thread from the
    /// measured times).
    shares: Vec<f64>,
    /// Per range, its cost model weight at the last partition.
    weights: Vec<f64>,
    /// Positions (m) at the last build of the near lists.
    near_from: Vec<DVec3>,
    /// The ranges' near lists were built since the last partition.
    near_valid: bool,
    /// The near skin (m) they were built with.
    near_built: f64,
    /// The near skin's fraction of the Verlet skin, tuned at each near build.
    near_tune: NearTune,
    /// Listed pairs whose distance the last pass tested (entries walked,
    /// a cross-range pair counting twice).
    tested: usize,
    /// The scratch arrays of the kicks that end a pass
    /// ([`PassOptions::kick`], [`PassOptions::drift`]).
    fused: FusedKicks,
    /// Per particle, its contacts' mechanism loads, if the pass audits
    /// energy ([`PassOptions::audit`]).
    mech: Vec<BodyLoads>,
    /// The velocities and angular velocities the contact law reads with
    /// [`VelocityAtForce::Synchronized`] (empty otherwise).
    synced: (Vec<DVec3>, Vec<DVec3>),
    /// Seconds of the last pass by stage ([`ForcePass::seconds`]).
    seconds: StageSeconds,
}

impl ForcePass {
    /// Bytes held by the per-thread lists and buffers.
    pub fn bytes(&self) -> usize {
        self.lists
            .iter()
            .map(|l| l.capacity() * size_of::<u32>())
            .sum::<usize>()
            + self.near_from.capacity() * size_of::<DVec3>()
            + self.fused.bytes()
            + self.mech.capacity() * size_of::<BodyLoads>()
            + (self.synced.0.capacity() + self.synced.1.capacity()) * size_of::<DVec3>()
            + self.bounds.capacity() * size_of::<usize>()
            + self
                .bufs
                .iter()
                .map(|b| {
                    (b.births.capacity() + b.deferred.capacity()) * size_of::<(u32, History)>()
                        + b.deaths.capacity() * size_of::<u32>()
                        + b.loads.capacity() * size_of::<walls::Load>()
                        + b.near.capacity() * size_of::<u32>()
                })
                .sum::<usize>()
    }

    /// Mesh contacts of the last pass beyond a candidate's
    /// [`crate::neighbor::MESH_SLOTS`], evaluated without history.
    pub fn mesh_overflow(&self) -> usize {
        self.bufs.iter().map(|b| b.mesh.overflow).sum()
    }

    /// Seconds of the last pass by stage ([`crate::stage`]): the partition
    /// and the near lists' choice are `lists`; the parallel region's wall
    /// time is split between `pairs`, `walls`, `meshes` and `integrate` in
    /// proportion to its threads' summed time in each; after it, the
    /// histories kept are `pairs`, the wall loads summed `walls`, the
    /// kicked velocities put in place `integrate`.
    pub fn seconds(&self) -> &StageSeconds {
        &self.seconds
    }

    /// Listed pairs whose distance the last pass tested.
    pub fn tested(&self) -> usize {
        self.tested
    }

    /// The near skin's fraction of the Verlet skin that the near lists in
    /// use were built with (0 before any).
    pub fn near_fraction(&self) -> f64 {
        if self.near_valid {
            self.near_tune.f
        } else {
            0.0
        }
    }

    /// Positions (m) at the last build of the near lists (empty: none
    /// built), for the drift to measure the displacements from
    /// ([`crate::integrate::kick_drift`]).
    pub fn near_positions(&self) -> &[DVec3] {
        &self.near_from
    }

    /// Forgets the drift the last pass did ahead.
    pub fn drop_drift(&mut self) {
        self.fused.drop_drift();
    }

    /// Puts the drift that the last pass did ahead ([`PassOptions::drift`])
    /// into the particles' positions and velocities and returns what it
    /// measured, as [`crate::integrate::kick_drift`] would have; `None` (and
    /// nothing changed) if there is none.
    pub fn take_drift(&mut self, p: &mut Particles) -> Option<(f64, Option<f64>)> {
        self.fused.take_drift(p)
    }
}

/// What every thread reads.
struct Shared<'a> {
    law: ContactLaw,
    /// The pair tables of the materials; with one table for all particle
    /// pairs (all wall contacts) `single_pp` (`single_wp`) is set and the
    /// sweeps read `tp`, `cp` (`tw`, `cw`) without looking at materials.
    tables: &'a Tables,
    single_pp: bool,
    single_wp: bool,
    tp: &'a PairTable,
    tw: &'a PairTable,
    cp: &'a Coeffs<L>,
    cw: &'a Coeffs<L>,
    /// Each particle's material.
    mat: &'a [u16],
    walls: &'a WallSet,
    dt: f64,
    gravity: DVec3,
    /// The kicks that end each range's sweep, if the pass kicks.
    closing: Option<Closing<'a>>,
    batched: bool,
    /// Audit the contacts' energy ([`PassOptions::audit`]).
    audit: bool,
    x: &'a [DVec3],
    /// The velocities the kicks start from: the half-step's.
    v: &'a [DVec3],
    w: &'a [DVec3],
    /// The velocities the contact law reads ([`PassOptions::velocity`]).
    vc: &'a [DVec3],
    wc: &'a [DVec3],
    /// The `h` (s) of `vc = v + f(n)/m h` when the law reads synchronized
    /// velocities (the energy audit takes the last step's acceleration
    /// back out of them).
    synced_h: Option<f64>,
    r: &'a [f64],
    m: &'a [f64],
    inertia: &'a [f64],
    pairs: &'a [[u32; 2]],
    /// The mesh candidates' triangles.
    mesh_tris: &'a [u32],
    slot: &'a [u32],
    pconst: &'a [PairConst],
    hist: Hist,
    nslots: usize,
}

impl Shared<'_> {
    /// The table of the particle pair `(a, b)` (storage indices).
    #[inline(always)]
    fn pair_table(&self, a: usize, b: usize) -> &PairTable {
        if self.single_pp {
            self.tp
        } else {
            let i = self.tables.pp_index(self.mat[a], self.mat[b]);
            self.tables.pp_at(i).0
        }
    }

    /// The one forget path of a contact that ends, pair, wall or mesh:
    /// the energy its springs held in `h` (of table `t`, rolling radius
    /// `r_roll` (m), with `overlap` (m) where it ends still overlapping)
    /// given to its body i's loads `m` as dissipated
    /// ([`crate::contact::audit::discarded`]). The caller then drops the history
    /// (a pair's slot released, a wall's or mesh's reset to the fresh one).
    #[cold]
    #[inline(never)]
    fn forget(&self, h: &History, t: &PairTable, (r_roll, overlap): (f64, f64), m: &mut BodyLoads) {
        m.own(&crate::contact::audit::discarded(
            self.law, t, h, r_roll, overlap,
        ));
    }

    /// The table of particle `k` (storage index) on wall `wall`.
    #[inline(always)]
    fn wall_table(&self, k: usize, wall: u32) -> &PairTable {
        if self.single_wp {
            self.tw
        } else {
            let i = self.tables.wp_index(self.mat[k], wall);
            self.tables.wp_at(i).0
        }
    }

    /// The lanes' coefficients of a batch of wall contacts, lane `l` of
    /// particle `at(l).0` (storage index) on wall `at(l).1`; with one wall
    /// table, `cw` without looking at either.
    #[inline(always)]
    fn wall_lanes<'s>(
        &'s self,
        at: impl Fn(usize) -> (usize, u32),
        spare: &'s mut std::mem::MaybeUninit<Coeffs<L>>,
    ) -> &'s Coeffs<L> {
        if self.single_wp {
            self.cw
        } else {
            let t = self.tables;
            let table = |l| {
                let (k, w) = at(l);
                t.wp_at(t.wp_index(self.mat[k], w))
            };
            lanes_of(std::array::from_fn(table), spare)
        }
    }
}

/// The coefficients of a batch whose lanes read `tables` (table, lanes):
/// the lanes splatted from the table if all share one, else gathered lane
/// by lane into `spare`.
#[inline(never)]
fn lanes_of<'s>(
    tables: [(&'s PairTable, &'s Coeffs<L>); LANES],
    spare: &'s mut std::mem::MaybeUninit<Coeffs<L>>,
) -> &'s Coeffs<L> {
    let first = tables[0].0;
    if tables.iter().all(|t| std::ptr::eq(t.0, first)) {
        return tables[0].1;
    }
    spare.write(Coeffs::gather(tables.map(|t| &t.0.k)))
}

/// How one force pass runs. No choice here changes a bit of the result;
/// `near_moved2` must be what the drift measured (or `None`).
#[derive(Clone, Copy, Debug)]
pub struct PassOptions<'t> {
    /// The threads to split it over (`None`: the calling thread).
    pub team: Option<&'t Team>,
    /// Evaluate pairs with the packed kernel where the law allows it.
    pub batched: bool,
    /// Particles from which the pass is cut into several ranges per thread.
    pub share_min: usize,
    /// Near skin as a fraction of the Verlet skin (0: no near lists), the
    /// start of its tuning if `near_tuned`.
    pub near_fraction: f64,
    /// Tune the near skin at every near-list build ([`NearTune`]).
    pub near_tuned: bool,
    /// Largest squared displacement (m^2) since the near lists were built,
    /// if the drift measured it ([`ForcePass::near_positions`]).
    pub near_moved2: Option<f64>,
    /// Ends the pass with the step's closing kick `v += f/m h`,
    /// `w += t/I h` for this `h` (s): each range kicks its particles once
    /// their forces are complete, into scratch arrays that replace the
    /// particles' after the pass (other ranges read the old velocities
    /// until then). The same operations as [`crate::integrate::kick`], so
    /// the same bits, without a pass and a dispatch of its own
    /// (`integrate::close_range`).
    pub kick: Option<f64>,
    /// With `kick`, also the next step's opening kick and drift
    /// (`v += f/m h`, `w += t/I h`, `x += v dt` for this `dt`, s), done
    /// ahead in scratch arrays together with its displacement measures
    /// (those of [`crate::integrate::kick_drift`], from the list build's
    /// positions `since` and the near lists'); the particles keep this
    /// step's state until [`ForcePass::take_drift`]. The same operations,
    /// so the same bits, with one pass and dispatch per step fewer.
    pub drift: Option<f64>,
    /// Audit the energy of every contact ([`crate::energy`]); it does not
    /// change a bit of the forces.
    pub audit: bool,
    /// The velocity the contact law reads in a pass that kicks: with
    /// [`VelocityAtForce::Synchronized`], `v + f/m h` and `w + t/I h` for
    /// the kick's `h` from the forces still in `f`, `t` (the last step's);
    /// a pass that does not kick (the first evaluation, velocities at the
    /// positions' time already) reads the velocities as they are.
    pub velocity: VelocityAtForce,
}

/// Evaluates all contact forces, and the loads on each wall into
/// `wall_load`; returns (contacts, largest overlap ratio) and, if
/// [`PassOptions::audit`], the energy of the pass's contacts.
#[allow(clippy::too_many_arguments)]
pub fn compute(
    pass: &mut ForcePass,
    law: ContactLaw,
    tables: &Tables,
    step: (f64, DVec3),
    opt: PassOptions,
    p: &mut Particles,
    nl: &mut NeighborList,
    walls: &WallSet,
    wall_load: WallLoads,
) -> (usize, f64, Option<StepEnergy<f64>>) {
    if nl.len() != p.len() {
        // the sweeps index the particles by the lists, unchecked: lists of
        // another count are built anew (a list built for these particles
        // holds only indices below their count)
        nl.build(p, walls);
    }
    inputs::check(p, nl);
    let (mut lap, mut secs) = (Lap::start(), StageSeconds::default());
    let threads = opt.team.map_or(1, Team::threads);
    let ranges = partition::range_count(threads, p.len(), opt.share_min);
    pass.partition(nl, (&p.x, &p.coordination), ranges, ranges == threads);
    // the sweeps' entries index the pairs the partition was made for
    assert_eq!(
        pass.pairs_made,
        nl.pairs.len(),
        "the force pass: its partition is of another neighbour list"
    );
    let near = pass.near_for(nl, &p.x, &opt);
    lap.lap(&mut secs, Stage::Lists);
    pass.mech
        .resize(if opt.audit { p.len() } else { 0 }, BodyLoads::default());
    let sync = opt
        .kick
        .filter(|_| opt.velocity == VelocityAtForce::Synchronized);
    if let Some(h) = sync {
        // before the sweeps overwrite `f`, `t` with this step's forces
        let (sv, sw) = &mut pass.synced;
        integrate::kicked_into(p, h, (sv, sw));
    }
    lap.lap(&mut secs, Stage::Integrate);
    {
        let ForcePass {
            bounds,
            lists,
            bufs,
            fused,
            near_from,
            mech,
            synced,
            ..
        } = &mut *pass;
        let synced = sync.map(|h| (&synced.0[..], &synced.1[..], h));
        let scratch = (&bounds[..], fused, &near_from[..], &mut mech[..], synced);
        let (shared, parts) = views(law, tables, walls, step, &opt, scratch, p, nl);
        sweep::sweep_all(opt.team, &shared, parts, lists, bufs, near);
    }
    split_region(lap.take(), &pass.bufs, &mut secs);
    pass.near_counted(near);
    lap.lap(&mut secs, Stage::Lists);
    pairs::keep_histories(&pass.bufs, nl, p);
    lap.lap(&mut secs, Stage::Pairs);
    walls::add_loads(&pass.bufs, wall_load);
    lap.lap(&mut secs, Stage::Walls);
    let moved2 = pass.bufs.iter().map(|b| b.moved2);
    pass.fused.end((&mut p.v, &mut p.w), moved2);
    let (contacts, ratio) = totals(&pass.bufs);
    let energy = opt.audit.then(|| energy_of(&pass.mech));
    lap.lap(&mut secs, Stage::Integrate);
    pass.seconds = secs;
    (contacts, ratio, energy)
}

/// The parallel region's `wall` seconds into `secs`, split between the
/// sweeps' stages in proportion to the ranges' summed time in each.
fn split_region(wall: f64, bufs: &[RangeBuf], secs: &mut StageSeconds) {
    const SWEEP: [Stage; 4] = [Stage::Pairs, Stage::Walls, Stage::Meshes, Stage::Integrate];
    let mut spent = [0.0; 4];
    for b in bufs {
        for (s, t) in spent.iter_mut().zip(b.seconds) {
            *s += t;
        }
    }
    let total: f64 = spent.iter().sum();
    if total > 0.0 {
        for (stage, s) in SWEEP.iter().zip(spent) {
            secs.add(*stage, wall * s / total);
        }
    } else {
        secs.add(Stage::Pairs, wall);
    }
}

/// The synchronized velocities and angular velocities of a pass and the
/// `h` (s) of the kick they were made with ([`PassOptions::velocity`]).
type Synced<'a> = (&'a [DVec3], &'a [DVec3], f64);

/// What every range reads ([`Shared`]), and each range's own part, which
/// only its sweep writes: its particles' forces, torques and contact
/// counts, their wall candidates and their part of the kicks' scratch.
#[allow(clippy::too_many_arguments)]
fn views<'a>(
    law: ContactLaw,
    tables: &'a Tables,
    walls: &'a WallSet,
    (dt, gravity): (f64, DVec3),
    opt: &PassOptions,
    (bounds, fused, near_from, mech, synced): (
        &[usize],
        &'a mut FusedKicks,
        &'a [DVec3],
        &'a mut [BodyLoads],
        Option<Synced<'a>>,
    ),
    p: &'a mut Particles,
    nl: &'a mut NeighborList,
) -> (Shared<'a>, Vec<Range<'a>>) {
    let n = p.len();
    // the drift ahead measures as `integrate::kick_drift` does
    let moves = (&nl.x_build[..], near_from);
    let (closing, mut scratch) = fused.begin(n, (opt.kick, opt.drift), moves);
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
        material,
        ..
    } = p;
    let (vc, wc, synced_h) = match synced {
        Some((vc, wc, h)) => (vc, wc, Some(h)),
        None => (&v[..], &w[..], None),
    };
    // with one wall table, wall 0's is every wall's
    let ((tp, cp), (tw, cw)) = (tables.pp_at(0), tables.wp_at(tables.wp_index(0, 0)));
    let shared = Shared {
        law,
        tables,
        single_pp: tables.single_pp(),
        single_wp: tables.single_wp(),
        tp,
        tw,
        cp,
        cw,
        mat: material,
        walls,
        dt,
        gravity,
        closing,
        batched: opt.batched && batch::supports(law),
        audit: opt.audit,
        x,
        v,
        w,
        vc,
        wc,
        synced_h,
        r: radius,
        m: mass,
        inertia,
        pairs: &nl.pairs,
        mesh_tris: &nl.mesh_tris,
        slot: &nl.slot,
        pconst: &nl.contacts.pairs.pconst,
        hist: Hist(nl.contacts.pairs.hist.as_mut_ptr()),
        nslots: nl.contacts.pairs.hist.len(),
    };
    let nranges = bounds.len() - 1;
    let mut ranges = Vec::with_capacity(nranges);
    let (mut f, mut t, mut coord) = (&mut f[..], &mut t[..], &mut coordination[..]);
    let mut cands = &nl.walls[..];
    let mut whist = &mut nl.contacts.walls[..];
    let mut mcands = &mut nl.meshes[..];
    let mut mslots = &mut nl.contacts.meshes[..];
    let mut mech = mech;
    for k in 0..nranges {
        let (lo, hi) = (bounds[k], bounds[k + 1]);
        let nw = (nl.wall_start[hi] - nl.wall_start[lo]) as usize;
        let nm = (nl.mesh_start[hi] - nl.mesh_start[lo]) as usize;
        ranges.push(Range {
            lo,
            f: cut(&mut f, hi - lo),
            t: cut(&mut t, hi - lo),
            coord: cut(&mut coord, hi - lo),
            cands: cut_ref(&mut cands, nw),
            whist: cut(&mut whist, nw),
            mcands: cut(&mut mcands, nm),
            mslots: cut(&mut mslots, nm),
            closing: scratch.next(hi - lo),
            mech: cut(&mut mech, if opt.audit { hi - lo } else { 0 }),
        });
    }
    (shared, ranges)
}

/// The pass's contacts and largest overlap ratio, over its ranges.
fn totals(bufs: &[RangeBuf]) -> (usize, f64) {
    let (mut contacts, mut ratio) = (0usize, 0.0f64);
    for buf in bufs {
        contacts += buf.contacts;
        ratio = ratio.max(buf.ratio);
    }
    (contacts, ratio)
}

/// The pass's energy: its particles', summed in storage order (the same
/// order on any thread count).
fn energy_of(mech: &[BodyLoads]) -> StepEnergy<f64> {
    let mut e = StepEnergy::default();
    for b in mech {
        e += b.energy;
    }
    e
}

/// The first `k` items of `s`, leaving the rest in `s`.
fn cut_ref<'a, T>(s: &mut &'a [T], k: usize) -> &'a [T] {
    let (head, tail) = s.split_at(k);
    *s = tail;
    head
}

/// The first `k` items of `s`, leaving the rest in `s`.
fn cut<'a, T>(s: &mut &'a mut [T], k: usize) -> &'a mut [T] {
    let (head, tail) = std::mem::take(s).split_at_mut(k);
    *s = tail;
    head
}
