//! The force pass of a step: every touching particle pair (the packed
//! kernel, [`LANES`] at a time), then per particle its wall contacts in
//! surface order (touching ones through the packed kernel too), then
//! gravity; then, if asked ([`PassOptions::kick`], [`PassOptions::drift`]),
//! the step's closing kick and the next step's opening kick and drift of
//! each range's particles, whose forces are complete by then.
//!
//! **Summation order.** Each particle adds its pair contributions in the
//! order of the pair list, which is sorted by pair key, so a particle sees
//! its partners in ascending global id; then its walls; then gravity. That
//! order does not depend on the thread count, hence the same bits on any.
//!
//! **Parallel.** The particles are split into contiguous storage ranges
//! (spatially compact after cell re-ordering) by a cost model (listed
//! pairs, last contacts, wall candidates): one range per thread, its share
//! corrected at each list build from the measured times, or, from
//! [`SHARE_MIN`] particles, [`RANGES_PER_THREAD`] equal ranges per thread
//! handed out to whichever thread is free. The sweep of a range walks, in
//! key order, every pair with a body in the range and adds forces to the
//! range's particles only: a pair across two ranges is evaluated by both
//! sweeps from the same stored history (the same bits twice); the range of
//! its lower-id body owns it and keeps the new history. Histories of pairs
//! inside a range are written in place by its sweep; those of cross pairs,
//! and of pairs that start or stop touching (which take or give back a
//! store slot), after the pass, serially, range by range. One dispatch to
//! the step's thread team ([`crate::team`]) per step, no atomics, no
//! per-pair result buffer. On one thread the same sweep runs over all
//! pairs. Which range a particle falls in never changes a bit.
//!
//! **Near lists.** Between their builds a sweep walks only the entries of
//! its list that were closer than a near skin (a fraction of the Verlet
//! skin) or held a history when it last walked the whole list, until a
//! particle has moved half the near skin ([`ForcePass`]'s `near_mode`;
//! the drift measures the displacements, [`PassOptions::near_moved2`]):
//! the pairs that can touch, in list order, so the same bits with fewer
//! distance tests.

use crate::contact::batch::{self, LANES};
use crate::contact::history::pair_key;
use crate::contact::{self, ContactLaw, ContactOut, Geometry, History, PairConst, PairTable};
use crate::integrate::{self, Closing, ClosingOut, FusedKicks};
use crate::neighbor::{NO_SLOT, NeighborList, WallCandidate, pair_const};
use crate::state::Particles;
use crate::team::Team;
use crate::walls::WallSet;
use glam::DVec3;
use std::mem::MaybeUninit;
use std::time::Instant;

/// Default particle count from which the pass is cut into
/// [`RANGES_PER_THREAD`] ranges per thread, handed out dynamically
/// (`Simulation::share_min`).
pub const SHARE_MIN: usize = 16384;
/// Ranges per thread for a large pass.
pub const RANGES_PER_THREAD: usize = 4;
/// Default near skin as a fraction of the Verlet skin
/// (`Simulation::near_fraction`).
pub const NEAR_FRACTION: f64 = 0.1;

/// Entry flag: the pair's body i (lower id) is in the sweep's range; the
/// range owns the pair.
const SIDE_I: u32 = 1 << 31;
/// Entry flag: body j is in the sweep's range.
const SIDE_J: u32 = 1 << 30;
/// Entry bits holding the pair index.
const INDEX: u32 = SIDE_J - 1;

/// Scratch and per-range work of the force pass, kept between steps so
/// that a step allocates only the short list of per-range slices.
#[derive(Clone, Debug, Default)]
pub struct ForcePass {
    /// `NeighborList::builds`, range count and particle count the
    /// partition was made for.
    made_for: Option<(u64, usize, usize)>,
    /// Range `r` holds particles `bounds[r]..bounds[r + 1]`.
    bounds: Vec<usize>,
    /// Per range, its pairs in key order with [`SIDE_I`] / [`SIDE_J`] flags.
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
}

#[derive(Clone, Debug, Default)]
struct RangeBuf {
    /// Pairs that started touching, with their first history.
    births: Vec<(u32, History)>,
    /// Pairs that stopped touching.
    deaths: Vec<u32>,
    /// New histories of cross-range pairs, by slot.
    deferred: Vec<(u32, History)>,
    /// Loads of the range's wall contacts in candidate order: wall index,
    /// force (N) and torque (N m) on the wall.
    loads: Vec<(u32, DVec3, DVec3)>,
    /// The range's near list: the entries of its pairs closer than the
    /// near skin, or holding a history, at the last near build (list order).
    near: Vec<u32>,
    contacts: usize,
    ratio: f64,
    /// Largest squared displacements (m^2) of the range's particles after
    /// the drift ahead, from the list build's and the near lists' positions.
    moved2: [f64; 2],
    /// Seconds from the dispatch to the end of this range's sweep, summed
    /// since the last partition (timed with one range per thread only).
    busy: f64,
}

impl RangeBuf {
    /// Keeps a new history for after the pass: a pair that started touching,
    /// or a cross-range pair.
    #[cold]
    #[inline(never)]
    fn later(&mut self, e: u32, slot: u32, h: History) {
        if slot == NO_SLOT {
            self.births.push((e & INDEX, h));
        } else {
            self.deferred.push((slot, h));
        }
    }

    #[cold]
    #[inline(never)]
    fn death(&mut self, k: usize) {
        self.deaths.push(k as u32);
    }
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
            + self.bounds.capacity() * size_of::<usize>()
            + self
                .bufs
                .iter()
                .map(|b| {
                    (b.births.capacity() + b.deferred.capacity()) * size_of::<(u32, History)>()
                        + b.deaths.capacity() * size_of::<u32>()
                        + b.loads.capacity() * size_of::<(u32, DVec3, DVec3)>()
                        + b.near.capacity() * size_of::<u32>()
                })
                .sum::<usize>()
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

    /// Splits the particles into `ranges` ranges (`balance`: one range per
    /// thread, re-balanced from the measured times) and lists each range's
    /// pairs; groups the store's slots by owning range.
    fn partition(&mut self, nl: &mut NeighborList, coord: &[u32], ranges: usize, balance: bool) {
        let n = coord.len();
        let key = (nl.builds, ranges, n);
        if self.made_for == Some(key) {
            return;
        }
        assert!(nl.pairs.len() < INDEX as usize, "too many listed pairs");
        self.bufs.resize_with(ranges, RangeBuf::default);
        if balance && self.made_for.map(|(_, t, _)| t) == Some(ranges) {
            self.rebalance();
        } else {
            self.shares = vec![1.0 / ranges as f64; ranges];
        }
        for b in &mut self.bufs {
            b.busy = 0.0;
        }
        self.made_for = Some(key);
        self.near_valid = false;
        self.bounds.clear();
        if ranges == 1 {
            // one sweep over all pairs, no lists
            self.bounds.extend([0, n]);
            self.lists.clear();
            return;
        }
        // cost model: a listed pair's distance test, a contact's law
        // (about 12 tests; `coord` is the last evaluation's count), a
        // wall candidate's distance query
        let weight = |k: usize| {
            (nl.pair_start[k + 1] - nl.pair_start[k]) as usize
                + 12 * coord[k] as usize
                + 4 * (nl.wall_start[k + 1] - nl.wall_start[k]) as usize
                + 2
        };
        let total: usize = (0..n).map(weight).sum();
        // thread t's range ends where the running weight reaches the sum of
        // the shares up to t
        let mut cut = 0.0;
        let cuts: Vec<f64> = self.shares[..ranges - 1]
            .iter()
            .map(|s| {
                cut += s * total as f64;
                cut
            })
            .collect();
        self.bounds.push(0);
        self.weights.clear();
        let mut acc = 0usize;
        let mut from = 0usize;
        for k in 0..n {
            let t = self.bounds.len();
            if t < ranges && acc as f64 >= cuts[t - 1] {
                self.bounds.push(k);
                self.weights.push((acc - from) as f64);
                from = acc;
            }
            acc += weight(k);
        }
        while self.bounds.len() <= ranges {
            self.bounds.push(n);
            self.weights.push((acc - from) as f64);
            from = acc;
        }
        let mut owner = vec![0u32; n];
        for t in 0..ranges {
            owner[self.bounds[t]..self.bounds[t + 1]].fill(t as u32);
        }
        self.lists.resize_with(ranges, Vec::new);
        for l in &mut self.lists {
            l.clear();
        }
        for (k, &[a, b]) in nl.pairs.iter().enumerate() {
            let (ta, tb) = (owner[a as usize] as usize, owner[b as usize] as usize);
            let k = k as u32;
            if ta == tb {
                self.lists[ta].push(k | SIDE_I | SIDE_J);
            } else {
                self.lists[ta].push(k | SIDE_I);
                self.lists[tb].push(k | SIDE_J);
            }
        }
        // The store comes packed in key order, which interleaves the
        // ranges (ids are not in storage order), so two ranges would
        // write histories into the same cache lines. Regrouped thread by
        // thread, each in its list order: the drum's two-thread pass about
        // 8 % faster (docs/performance.md).
        let mut order = Vec::with_capacity(nl.store.live());
        for l in &self.lists {
            for &e in l.iter().filter(|&&e| e & SIDE_I != 0) {
                let s = nl.slot[(e & INDEX) as usize];
                if s != NO_SLOT {
                    order.push(s);
                }
            }
        }
        debug_assert_eq!(order.len(), nl.store.live());
        let new_of = nl.store.permute(&order);
        for s in nl.slot.iter_mut().filter(|s| **s != NO_SLOT) {
            *s = new_of[*s as usize];
        }
    }

    /// What the sweeps do with their near lists this step: keep using them
    /// while no particle has moved half the near skin `near_skin` (m) since
    /// they were built, else build them anew (off for a skin not above 0).
    ///
    /// A pair left out had a gap of at least `near_skin` at the build, so
    /// it cannot touch before one of its bodies has moved half of that: the
    /// near list holds every pair that can touch, in list order, and the
    /// sweep over it evaluates the same contacts in the same order as a
    /// sweep over the whole list (same bits), with fewer distance tests.
    ///
    /// `moved2` is the largest squared displacement (m^2) from
    /// [`ForcePass::near_positions`] if the drift measured it; else the
    /// positions are scanned here. (The two differ only for a NaN
    /// position, which the scan counts as moved and the drift's maximum
    /// skips; a run stops on it at its next blow-up check either way.)
    fn near_mode(&mut self, x: &[DVec3], near_skin: f64, moved2: Option<f64>) -> Near {
        if near_skin.is_nan() || near_skin <= 0.0 {
            return Near::Off;
        }
        // 0.49: a margin for the rounding of the distances
        let limit = (0.49 * near_skin) * (0.49 * near_skin);
        // lists built with another skin (a given fraction changed) cannot
        // be measured against this one
        let valid = self.near_valid
            && self.near_built == near_skin
            && self.near_from.len() == x.len()
            && match moved2 {
                Some(m) => m < limit,
                None => {
                    (x.iter().zip(&self.near_from)).all(|(a, b)| (*a - *b).length_squared() < limit)
                }
            };
        if valid {
            return Near::Use;
        }
        self.near_from.clear();
        self.near_from.extend_from_slice(x);
        self.near_valid = true;
        self.near_built = near_skin;
        Near::Build(near_skin)
    }

    /// Moves the shares toward equal finishing times: thread `t` did weight
    /// `W_t` in `T_t` seconds, so a range it finishes as fast as the others
    /// has weight in proportion to `W_t / T_t`. Half way there per
    /// partition (the times are noisy and the ranges' costs change as the
    /// cut moves), and no thread below half or above 1.5 times an equal
    /// share. Which particles a thread gets never changes a bit of the
    /// result, only who waits for whom.
    fn rebalance(&mut self) {
        let threads = self.bufs.len();
        if threads < 2
            || self.weights.len() != threads
            || self.bufs.iter().any(|b| b.busy <= 0.0)
            || self.weights.iter().any(|&w| w <= 0.0)
        {
            return;
        }
        let total_w: f64 = self.weights.iter().sum();
        let rate: Vec<f64> = self
            .weights
            .iter()
            .zip(&self.bufs)
            .map(|(w, b)| w / b.busy)
            .collect();
        let total_rate: f64 = rate.iter().sum();
        let equal = 1.0 / threads as f64;
        for ((share, w), r) in self.shares.iter_mut().zip(&self.weights).zip(&rate) {
            let fit = (r / total_rate).clamp(0.5 * equal, 1.5 * equal);
            *share = 0.5 * (w / total_w + fit);
        }
        let sum: f64 = self.shares.iter().sum();
        for s in &mut self.shares {
            *s /= sum;
        }
    }
}

/// The near skin's fraction `f` of the Verlet skin, tuned at every
/// near-list build from what the lists cost since the last one (which
/// skin is used never changes a bit of the result; see
/// `ForcePass::near_mode`).
///
/// Lists held for `T` steps cost the walk of the whole list at their
/// build (`L` entries) and `T` walks of the `H` entries kept: `(w L + T H)
/// / (T + 1)` per step, an entry walked at a build weighted
/// [`NearTune::BUILD_WEIGHT`] (weighted 1, instructions per step stayed
/// flat but the drum on two threads ran 0.95x, with a skin half the
/// default). A thicker near skin keeps more pairs that
/// do not touch (`H` up) and lasts longer (`T` up); where the balance lies
/// depends on the flow (a slow pile wants a thin skin, a tumbling drum a
/// thicker one) and on how the gaps are distributed, so `f` climbs the
/// measured cost instead of a model of it: each build steps `f` by a
/// factor [`NearTune::STEP`] in the direction that lowered the cost last
/// time, and turns back when the cost went up, within 1/32 to 4 times (at
/// most 0.9) the given fraction. The counts are those of the pass, not
/// times, so the tuning is the same on every run of a scenario with the
/// same thread count.
#[derive(Clone, Copy, Debug, Default)]
pub struct NearTune {
    /// The fraction the lists in use were built with (0: not started).
    f: f64,
    /// The fraction given, the tuning's start.
    given: f64,
    tuned: bool,
    /// Steps that used the lists since their build.
    steps: u64,
    /// At the lists' build: entries walked (`L`) and kept (`H`); `L` is 0
    /// before the first build.
    walked: usize,
    held: usize,
    /// Entries per step of the lists before these (0: none measured).
    cost: f64,
    /// The last step made `f` larger.
    up: bool,
}

impl NearTune {
    /// Factor of one tuning step.
    pub const STEP: f64 = 1.25;
    /// Cost of an entry walked at a build against one of a near list.
    pub const BUILD_WEIGHT: f64 = 2.0;

    /// The fraction the lists in use were built with, starting (again)
    /// from `given` if that changed.
    fn fraction(&mut self, given: f64, tuned: bool) -> f64 {
        if self.f <= 0.0 || self.given != given || self.tuned != tuned {
            *self = NearTune {
                f: given,
                given,
                tuned,
                ..NearTune::default()
            };
        }
        self.f
    }

    /// The fraction for lists built now, from what the last ones cost.
    fn retuned(&mut self) -> f64 {
        if self.tuned && self.walked > 0 {
            let walk = Self::BUILD_WEIGHT * self.walked as f64;
            let cost = (walk + self.steps as f64 * self.held as f64) / (self.steps + 1) as f64;
            if self.cost > 0.0 && cost > self.cost {
                self.up = !self.up;
            }
            self.cost = cost;
            let f = if self.up {
                self.f * Self::STEP
            } else {
                self.f / Self::STEP
            };
            self.f = f.clamp(self.given / 32.0, (4.0 * self.given).min(0.9));
        }
        self.f
    }

    /// Lists were built: `walked` entries, `held` kept.
    fn built(&mut self, walked: usize, held: usize) {
        (self.steps, self.walked, self.held) = (0, walked, held);
    }

    /// A pass used the lists.
    fn used(&mut self) {
        self.steps += 1;
    }
}

/// Pair histories shared by the sweeps of a pass. Each slot is written by
/// at most one range's sweep, that of a pair inside the range, which is
/// also the only sweep that reads it; cross-range slots are only read
/// during the pass.
#[derive(Clone, Copy)]
struct Hist(*mut History);
// SAFETY: see the type's invariant; the pointer outlives the pass.
unsafe impl Send for Hist {}
unsafe impl Sync for Hist {}

/// What every thread reads.
struct Shared<'a> {
    law: ContactLaw,
    tp: &'a PairTable,
    tw: &'a PairTable,
    walls: &'a WallSet,
    dt: f64,
    gravity: DVec3,
    /// The kicks that end each range's sweep, if the pass kicks.
    closing: Option<Closing<'a>>,
    batched: bool,
    x: &'a [DVec3],
    v: &'a [DVec3],
    w: &'a [DVec3],
    r: &'a [f64],
    m: &'a [f64],
    inertia: &'a [f64],
    pairs: &'a [[u32; 2]],
    slot: &'a [u32],
    pconst: &'a [PairConst],
    hist: Hist,
    nslots: usize,
}

/// A range's particles `lo..lo + f.len()`, their wall candidates and their
/// part of the kicks' scratch arrays.
struct Range<'a> {
    lo: usize,
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    coord: &'a mut [u32],
    cands: &'a mut [WallCandidate],
    closing: ClosingOut<'a>,
}

/// Touching pairs waiting for their batch, in list order.
struct Batch {
    entry: [u32; LANES],
    ab: [(usize, usize); LANES],
    slot: [u32; LANES],
    d: [DVec3; LANES],
    dist2: [f64; LANES],
}

/// A sweep's use of its near list ([`ForcePass::near_mode`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Near {
    /// Walk the whole list.
    Off,
    /// Walk the whole list and keep the pairs closer than this gap (m),
    /// and those holding a history, as the near list.
    Build(f64),
    /// Walk the near list.
    Use,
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
}

/// Evaluates all contact forces, and the total force (N) and torque (N m)
/// on each wall into `wall_load` (indexed like `WallSet::walls`); returns
/// (contacts, largest overlap ratio).
#[allow(clippy::too_many_arguments)]
pub fn compute(
    pass: &mut ForcePass,
    law: ContactLaw,
    (tp, tw): (&PairTable, &PairTable),
    (dt, gravity): (f64, DVec3),
    opt: PassOptions,
    p: &mut Particles,
    nl: &mut NeighborList,
    walls: &WallSet,
    wall_load: (&mut [DVec3], &mut [DVec3]),
) -> (usize, f64) {
    let PassOptions {
        team,
        batched,
        share_min,
        near_fraction,
        near_tuned,
        near_moved2,
        kick,
        drift,
    } = opt;
    let threads = team.map_or(1, Team::threads);
    // large cases: more ranges than threads, handed out to whichever thread
    // is free (one slowed by the machine takes fewer); small ones: one range
    // per thread (more cuts would mean more pairs evaluated twice), sized
    // from the measured times
    let ranges = if threads > 1 && p.len() >= share_min {
        RANGES_PER_THREAD * threads
    } else {
        threads
    };
    pass.partition(nl, &p.coordination, ranges, ranges == threads);
    let near_skin = if near_fraction < 1.0 {
        nl.skin * pass.near_tune.fraction(near_fraction, near_tuned)
    } else {
        0.0
    };
    let near = match pass.near_mode(&p.x, near_skin, near_moved2) {
        Near::Build(_) => {
            // built with the retuned skin, which the next steps measure against
            pass.near_built = nl.skin * pass.near_tune.retuned();
            Near::Build(pass.near_built)
        }
        m => m,
    };
    pass.tested = match near {
        Near::Use => pass.bufs.iter().map(|b| b.near.len()).sum(),
        _ if ranges == 1 => nl.pairs.len(),
        _ => pass.lists.iter().map(Vec::len).sum(),
    };
    let n = p.len();
    // the drift ahead measures as `integrate::kick_drift` does
    let moves = (&nl.x_build[..], &pass.near_from[..]);
    let (closing, mut scratch) = pass.fused.begin(n, (kick, drift), moves);
    let Particles {
        id,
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
    {
        let shared = Shared {
            law,
            tp,
            tw,
            walls,
            dt,
            gravity,
            closing,
            batched: batched && batch::supports(law),
            x,
            v,
            w,
            r: radius,
            m: mass,
            inertia,
            pairs: &nl.pairs,
            slot: &nl.slot,
            pconst: &nl.store.pconst,
            hist: Hist(nl.store.hist.as_mut_ptr()),
            nslots: nl.store.hist.len(),
        };
        let nranges = ranges;
        let mut ranges = Vec::with_capacity(nranges);
        let (mut f, mut t, mut coord) = (&mut f[..], &mut t[..], &mut coordination[..]);
        let mut cands = &mut nl.walls[..];
        for k in 0..nranges {
            let (lo, hi) = (pass.bounds[k], pass.bounds[k + 1]);
            let nw = (nl.wall_start[hi] - nl.wall_start[lo]) as usize;
            ranges.push(Range {
                lo,
                f: cut(&mut f, hi - lo),
                t: cut(&mut t, hi - lo),
                coord: cut(&mut coord, hi - lo),
                cands: cut(&mut cands, nw),
                closing: scratch.next(hi - lo),
            });
        }
        match team {
            Some(team) if threads > 1 => {
                let mut work: Vec<_> = ranges
                    .into_iter()
                    .zip(&pass.lists)
                    .zip(&mut pass.bufs)
                    .map(Some)
                    .collect();
                let (start, timed) = (Instant::now(), nranges == threads);
                let one = |w: &mut Option<_>| {
                    let ((rg, list), buf): ((Range, &Vec<u32>), &mut RangeBuf) =
                        w.take().expect("one sweep per range");
                    sweep(&shared, Some(list), near, rg, buf);
                    if timed {
                        // from the dispatch: a late start counts against the thread
                        buf.busy += start.elapsed().as_secs_f64();
                    }
                };
                if nranges > threads {
                    team.share(&mut work, one);
                } else {
                    team.each(&mut work, one);
                }
            }
            _ => {
                let rg = ranges.pop().expect("one range");
                sweep(&shared, None, near, rg, &mut pass.bufs[0]);
            }
        }
    }

    let bufs = &pass.bufs[..ranges];
    match near {
        Near::Build(_) => pass
            .near_tune
            .built(pass.tested, bufs.iter().map(|b| b.near.len()).sum()),
        Near::Use => pass.near_tune.used(),
        Near::Off => {}
    }

    // serial epilogue, range by range (the slot each contact gets never
    // enters the physics; the wall loads add up in candidate order, as on
    // one thread)
    let store = &mut nl.store;
    let (mut contacts, mut ratio) = (0usize, 0.0f64);
    let (wall_f, wall_t) = wall_load;
    wall_f.fill(DVec3::ZERO);
    wall_t.fill(DVec3::ZERO);
    for buf in &mut pass.bufs {
        contacts += buf.contacts;
        ratio = ratio.max(buf.ratio);
        for &(w, f, t) in &buf.loads {
            wall_f[w as usize] += f;
            wall_t[w as usize] += t;
        }
        for &(s, h) in &buf.deferred {
            store.hist[s as usize] = h;
        }
        for &k in &buf.deaths {
            store.release(nl.slot[k as usize]);
            nl.slot[k as usize] = NO_SLOT;
        }
    }
    for buf in &mut pass.bufs {
        for &(k, h) in &buf.births {
            let [a, b] = nl.pairs[k as usize];
            let key = pair_key(id[a as usize], id[b as usize]);
            let s = store.acquire(key, pair_const((radius, mass, inertia), a, b));
            store.hist[s as usize] = h;
            nl.slot[k as usize] = s;
        }
    }
    let moved2 = pass.bufs.iter().take(ranges).map(|b| b.moved2);
    pass.fused.end((v, w), moved2);
    (contacts, ratio)
}

/// The first `k` items of `s`, leaving the rest in `s`.
fn cut<'a, T>(s: &mut &'a mut [T], k: usize) -> &'a mut [T] {
    let (head, tail) = std::mem::take(s).split_at_mut(k);
    *s = tail;
    head
}

/// One range's part: its pairs in key order (`list`, or all pairs when
/// `None`; its near list when `near` says so), then its particles' walls
/// and gravity, then (if the pass kicks) their closing kick.
fn sweep(sh: &Shared, list: Option<&[u32]>, near: Near, rg: Range, buf: &mut RangeBuf) {
    buf.births.clear();
    buf.deaths.clear();
    buf.deferred.clear();
    buf.loads.clear();
    rg.f.fill(DVec3::ZERO);
    rg.t.fill(DVec3::ZERO);
    rg.coord.fill(0);
    let Range {
        lo,
        f,
        t,
        coord,
        cands,
        closing,
    } = rg;
    let mut acc = Acc {
        lo,
        f,
        t,
        coord,
        buf,
        contacts: 0,
        ratio: 0.0,
    };
    let mut kept = std::mem::take(&mut acc.buf.near);
    match (near, list) {
        (Near::Use, _) => {
            pairs_of::<false>(sh, kept.iter().copied(), (0.0, &mut Vec::new()), &mut acc)
        }
        (_, Some(list)) => walk(sh, list.iter().copied(), near, &mut kept, &mut acc),
        (_, None) => {
            let all = (0..sh.pairs.len() as u32).map(|k| k | SIDE_I | SIDE_J);
            walk(sh, all, near, &mut kept, &mut acc)
        }
    }
    acc.buf.near = kept;

    let Acc {
        f,
        t,
        coord,
        buf,
        lo,
        mut contacts,
        mut ratio,
        ..
    } = acc;
    // wall contacts in candidate order (by particle, then surface): the
    // touching ones in batches, each added to its particle in that order,
    // then gravity
    let mut wq = WallBatch {
        g: [Geometry::default(); LANES],
        at: [(0, 0); LANES],
        load: [WallLoad::default(); LANES],
    };
    let mut nq = 0;
    let mut sums = WallSums {
        f: &mut *f,
        t: &mut *t,
        coord: &mut *coord,
        lo,
        buf: &mut *buf,
    };
    for ci in 0..cands.len() {
        let c = &mut cands[ci];
        let k = c.particle as usize;
        // the rest of the body only for a candidate that touches
        let rest = || (sh.v[k], sh.w[k], sh.m[k], sh.inertia[k]);
        let Some((g, load)) = wall_touch(sh.walls, (sh.x[k], sh.r[k]), rest, c) else {
            continue;
        };
        contacts += 1;
        ratio = integrate::raised(ratio, g.overlap / g.radius_i);
        (wq.g[nq], wq.at[nq], wq.load[nq]) = (g, (k, ci), load);
        nq += 1;
        if nq == LANES {
            // the histories in place, in their candidates
            let base = cands.as_mut_ptr();
            let mut h: [&mut History; LANES] = std::array::from_fn(|l| {
                let ci = wq.at[l].1;
                debug_assert!(ci < cands.len() && (l == 0 || wq.at[l - 1].1 < ci));
                // SAFETY: the batch's candidates are distinct (taken in
                // increasing order) and in the range's slice
                unsafe { &mut (*base.add(ci)).hist }
            });
            let out = batch::evaluate::<false>(sh.law, sh.tw, &wq.g, &mut h, sh.dt);
            for (l, o) in out.iter().enumerate() {
                sums.add(&wq, l, o);
            }
            nq = 0;
        } else if !sh.batched {
            wall_one(sh, &wq, 0, &mut sums, cands);
            nq = 0;
        }
    }
    for l in 0..nq {
        wall_one(sh, &wq, l, &mut sums, cands);
    }
    let n = f.len();
    for (fk, m) in f.iter_mut().zip(&sh.m[lo..lo + n]) {
        *fk += sh.gravity * *m;
    }
    if let Some(c) = &sh.closing {
        // the particles' forces are complete: the closing kick, and the
        // next step's kick and drift if asked for
        let state = (sh.x, sh.v, sh.w);
        buf.moved2 = integrate::close_range(c, closing, lo, state, (f, t), (sh.m, sh.inertia));
    }
    buf.contacts = contacts;
    buf.ratio = ratio;
}

/// The whole list `entries`, building the near list `kept` anew if `near`
/// says so.
#[inline(always)]
fn walk(
    sh: &Shared,
    entries: impl Iterator<Item = u32>,
    near: Near,
    kept: &mut Vec<u32>,
    acc: &mut Acc,
) {
    if let Near::Build(gap) = near {
        kept.clear();
        pairs_of::<true>(sh, entries, (gap, kept), acc)
    } else {
        pairs_of::<false>(sh, entries, (0.0, kept), acc)
    }
}

/// The pairs of `entries` (key order): touching ones are evaluated in
/// batches and added in order, the others forget their history. With
/// `BUILD`, the entries closer than `gap` (m) or holding a history are
/// pushed to `near`.
#[inline(always)]
fn pairs_of<const BUILD: bool>(
    sh: &Shared,
    entries: impl Iterator<Item = u32>,
    (gap, near): (f64, &mut Vec<u32>),
    acc: &mut Acc,
) {
    let mut q = Batch {
        entry: [0; LANES],
        ab: [(0, 0); LANES],
        slot: [0; LANES],
        d: [DVec3::ZERO; LANES],
        dist2: [0.0; LANES],
    };
    let mut np = 0;
    for e in entries {
        let k = (e & INDEX) as usize;
        debug_assert!(k < sh.pairs.len() && k < sh.slot.len());
        // SAFETY: entries index the pair list (`ForcePass::partition`)
        let ([a, b], s) = unsafe { (*sh.pairs.get_unchecked(k), *sh.slot.get_unchecked(k)) };
        let (a, b) = (a as usize, b as usize);
        debug_assert!(a < sh.x.len() && b < sh.x.len() && sh.r.len() == sh.x.len());
        // SAFETY: the list holds storage indices of particles (`NeighborList::build`)
        let (xa, xb, ra, rb) = unsafe {
            (
                *sh.x.get_unchecked(a),
                *sh.x.get_unchecked(b),
                *sh.r.get_unchecked(a),
                *sh.r.get_unchecked(b),
            )
        };
        let d = xb - xa;
        let reach = ra + rb;
        let dist2 = d.length_squared();
        let touching = dist2 < reach * reach;
        if BUILD && (dist2 < (reach + gap) * (reach + gap) || s != NO_SLOT) {
            near.push(e);
        }
        // out of contact: the history is forgotten (rare, so one branch on
        // all three conditions)
        if !touching & (s != NO_SLOT) & (e & SIDE_I != 0) {
            acc.buf.death(k);
        }
        // written either way, kept by advancing `np` only when touching:
        // about half the listed pairs touch, a branch here would mispredict
        (q.entry[np], q.ab[np], q.slot[np], q.d[np], q.dist2[np]) = (e, (a, b), s, d, dist2);
        np += touching as usize;
        if np == LANES {
            eval_batch(sh, &q, acc);
            np = 0;
        } else if !sh.batched && np == 1 {
            eval_one(sh, &q, 0, acc);
            np = 0;
        }
    }
    for l in 0..np {
        eval_one(sh, &q, l, acc);
    }
}

/// A range's force accumulators and buffer.
struct Acc<'a, 'b> {
    lo: usize,
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    coord: &'a mut [u32],
    buf: &'b mut RangeBuf,
    contacts: usize,
    ratio: f64,
}

impl Acc<'_, '_> {
    /// Keeps lane `l`'s new history `h` (unless `stored`: the kernel wrote
    /// it in place, [`in_place`]) and adds its output to the range's bodies.
    #[inline(always)]
    fn finish(
        &mut self,
        sh: &Shared,
        q: &Batch,
        l: usize,
        (h, stored): (&History, bool),
        o: &ContactOut,
        ratio: f64,
    ) {
        let (e, (a, b), slot) = (q.entry[l], q.ab[l], q.slot[l]);
        let n = self.f.len();
        debug_assert!(self.t.len() == n && self.coord.len() == n);
        if e & SIDE_I != 0 {
            let i = a - self.lo;
            debug_assert!(i < n);
            // SAFETY: SIDE_I: body i is in the range (`ForcePass::partition`)
            unsafe {
                *self.f.get_unchecked_mut(i) += o.force_i;
                *self.t.get_unchecked_mut(i) += o.torque_i;
                *self.coord.get_unchecked_mut(i) += 1;
            }
            self.contacts += 1;
            self.ratio = integrate::raised(self.ratio, ratio);
            if !in_place(e, slot) {
                self.buf.later(e, slot, *h);
            } else if !stored {
                // SAFETY: an in-range pair's slot is touched by this range's sweep only
                unsafe { *sh.hist.0.add(slot as usize) = *h };
            }
        }
        if e & SIDE_J != 0 {
            let j = b - self.lo;
            debug_assert!(j < n);
            // SAFETY: SIDE_J: body j is in the range
            unsafe {
                *self.f.get_unchecked_mut(j) -= o.force_i;
                *self.t.get_unchecked_mut(j) += o.torque_j;
                *self.coord.get_unchecked_mut(j) += 1;
            }
        }
    }
}

/// Whether the pass writes the new history of list entry `e` holding `slot`
/// straight into the store: a pair with both bodies in the range (no other
/// range touches its slot) that touched the step before.
#[inline(always)]
fn in_place(e: u32, slot: u32) -> bool {
    (e & SIDE_I != 0) & (e & SIDE_J != 0) & (slot != NO_SLOT)
}

/// The stored history and constants of lane `l` (fresh ones if the pair
/// has just started touching).
#[inline(always)]
fn inputs(sh: &Shared, q: &Batch, l: usize) -> (History, PairConst) {
    let (a, b) = q.ab[l];
    let s = q.slot[l] as usize;
    if q.slot[l] == NO_SLOT {
        fresh(sh, a, b)
    } else {
        debug_assert!(s < sh.nslots);
        // SAFETY: read by the owner before its own write, or by a thread of
        // a cross pair, which no thread writes during the pass
        (unsafe { *sh.hist.0.add(s) }, sh.pconst[s])
    }
}

#[cold]
#[inline(never)]
fn fresh(sh: &Shared, a: usize, b: usize) -> (History, PairConst) {
    let pc = pair_const((sh.r, sh.m, sh.inertia), a as u32, b as u32);
    (History::default(), pc)
}

#[inline(always)]
fn eval_one(sh: &Shared, q: &Batch, l: usize, acc: &mut Acc) {
    let (mut h, pc) = inputs(sh, q, l);
    let (a, b) = q.ab[l];
    let (g, ratio) = pair_geometry(sh, (a, b, q.d[l], q.dist2[l]), &pc);
    let o = contact::evaluate_with::<true>(sh.law, sh.tp, &g, &mut h, sh.dt);
    acc.finish(sh, q, l, (&h, false), &o, ratio);
}

// not inlined: the distance tests' loop keeps its values in registers
// (4 % fewer instructions per ledge step, cachegrind)
#[inline(never)]
fn eval_batch(sh: &Shared, q: &Batch, acc: &mut Acc) {
    // the kernel reads and writes each in-place lane's history in the
    // store itself; the others (new pairs, cross-range pairs) work on a
    // copy that `finish` keeps for after the pass. One plain loop over the
    // lanes with unchecked slots: building the lanes' references through
    // iterators and `from_fn` cost about 140 instructions a batch
    // (cachegrind, drum), a tenth of the batch.
    let mut spare = [const { MaybeUninit::<History>::uninit() }; LANES];
    let mut new_pc = [const { MaybeUninit::<PairConst>::uninit() }; LANES];
    let mut pc = [std::ptr::null::<PairConst>(); LANES];
    let mut hp = [std::ptr::null_mut::<History>(); LANES];
    debug_assert!(sh.pconst.len() == sh.nslots);
    for l in 0..LANES {
        let (e, s) = (q.entry[l], q.slot[l]);
        if s == NO_SLOT {
            let (a, b) = q.ab[l];
            let (h, c) = fresh(sh, a, b);
            pc[l] = new_pc[l].write(c);
            hp[l] = spare[l].write(h);
            continue;
        }
        debug_assert!((s as usize) < sh.nslots);
        // SAFETY: a listed pair's slot indexes the store (`NeighborList`),
        // whose constants and histories have `nslots` entries
        let (c, stored) = unsafe {
            (
                sh.pconst.as_ptr().add(s as usize),
                sh.hist.0.add(s as usize),
            )
        };
        pc[l] = c;
        hp[l] = if in_place(e, s) {
            // an in-range pair's slot is touched by this range's sweep
            // only, and the lanes of a batch are distinct pairs
            stored
        } else {
            // a cross-range pair's slot is read by both ranges and
            // written by neither during the pass
            spare[l].write(unsafe { *stored })
        };
    }
    // SAFETY: every lane's pointers were set above, to a live slot or to
    // this frame's copies, distinct across lanes
    let pc: [&PairConst; LANES] = pc.map(|c| unsafe { &*c });
    let mut h: [&mut History; LANES] = hp.map(|p| unsafe { &mut *p });
    let (out, ratio) = batch::evaluate_touching(
        sh.law,
        sh.tp,
        (sh.v, sh.w, sh.r),
        &q.ab,
        &q.d,
        q.dist2,
        &pc,
        &mut h,
        sh.dt,
    );
    for l in 0..LANES {
        acc.finish(sh, q, l, (&*h[l], true), &out[l], ratio[l]);
    }
}

/// Geometry of the touching pair (`a`, `b`) with centre offset `d` and its
/// squared length, and overlap / smaller radius.
#[inline(always)]
fn pair_geometry(
    sh: &Shared,
    (a, b, d, dist2): (usize, usize, DVec3, f64),
    pc: &PairConst,
) -> (Geometry, f64) {
    let (v, w, r, m, inertia) = (sh.v, sh.w, sh.r, sh.m, sh.inertia);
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

/// Touching wall contacts waiting for their batch, in candidate order.
struct WallBatch {
    g: [Geometry; LANES],
    /// Storage index of the particle and index of the candidate in the range.
    at: [(usize, usize); LANES],
    load: [WallLoad; LANES],
}

/// What a wall contact's load on its wall needs besides the law's output.
#[derive(Clone, Copy, Debug, Default)]
struct WallLoad {
    wall: u32,
    /// Contact point relative to the wall's torque reference point (m).
    lever: DVec3,
}

/// Where a range's wall contacts add up.
struct WallSums<'a> {
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    coord: &'a mut [u32],
    lo: usize,
    buf: &'a mut RangeBuf,
}

impl WallSums<'_> {
    /// Adds lane `l`'s output to its particle and lists the load on the
    /// wall (the law kept the history in the candidate).
    #[inline(always)]
    fn add(&mut self, q: &WallBatch, l: usize, o: &ContactOut) {
        let (k, g) = (q.at[l].0, &q.g[l]);
        let i = k - self.lo;
        self.f[i] += o.force_i;
        self.t[i] += o.torque_i;
        self.coord[i] += 1;
        // torque on the wall about its reference point: the contact force at p
        // plus the pseudo-torques (rolling, twisting) the law puts on body j
        let f_t = o.force_i - o.force_i.dot(g.n) * g.n;
        let torque = q.load[l].lever.cross(-o.force_i) + o.torque_j + g.r_j.cross(f_t);
        self.buf.loads.push((q.load[l].wall, -o.force_i, torque));
    }
}

/// Lane `l` through the scalar law.
#[inline(always)]
fn wall_one(
    sh: &Shared,
    q: &WallBatch,
    l: usize,
    sums: &mut WallSums,
    cands: &mut [WallCandidate],
) {
    let h = &mut cands[q.at[l].1].hist;
    let o = contact::evaluate_with::<false>(sh.law, sh.tw, &q.g[l], h, sh.dt);
    sums.add(q, l, &o);
}

/// The geometry of a particle's wall candidate and what its load needs, if
/// it touches; else forgets the candidate's history. The particle's centre
/// and radius decide; `rest` (velocity, angular velocity, mass, inertia)
/// is read only for a candidate that touches.
#[inline(always)]
fn wall_touch(
    walls: &WallSet,
    (x, radius): (DVec3, f64),
    rest: impl FnOnce() -> (DVec3, DVec3, f64, f64),
    c: &mut WallCandidate,
) -> Option<(Geometry, WallLoad)> {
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
        return None;
    };
    let (v, w, mass, inertia) = rest();
    let wall = &walls.walls[surf.wall as usize];
    let omega = walls.omega[surf.wall as usize];
    let r_j = hit.p - wall.lever_origin(hit.p);
    let g = Geometry::wall(hit.n, hit.overlap, radius, mass, inertia, v, w, r_j, omega);
    let origin = wall
        .rotation
        .map_or_else(|| wall.lever_origin(hit.p), |r| r.point);
    let load = WallLoad {
        wall: surf.wall,
        lever: hit.p - origin,
    };
    Some((g, load))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass_with(busy: &[f64], weights: &[f64]) -> ForcePass {
        let n = busy.len();
        let mut p = ForcePass {
            shares: vec![1.0 / n as f64; n],
            weights: weights.to_vec(),
            ..ForcePass::default()
        };
        p.bufs = busy
            .iter()
            .map(|&b| RangeBuf {
                busy: b,
                ..RangeBuf::default()
            })
            .collect();
        p
    }

    #[test]
    fn the_near_skin_climbs_to_the_cheapest_fraction() {
        // a model flow: lists of fraction f last 2000 f steps and keep
        // 900 + 30000 f of the 6000 listed pairs; cheapest near
        // f = sqrt(2 * 6000 / (2000 * 30000)) = 0.014 with builds weighted 2
        assert_eq!(NearTune::BUILD_WEIGHT, 2.0);
        let held = |f: f64| (900.0 + 30000.0 * f) as usize;
        let lasts = |f: f64| (2000.0 * f) as u64;
        let cost = |f: f64| {
            let t = lasts(f) as f64;
            (2.0 * 6000.0 + t * held(f) as f64) / (t + 1.0)
        };
        let best = (1..=9000).map(|k| k as f64 * 1e-4);
        let best = best.min_by(|a, b| cost(*a).total_cmp(&cost(*b))).unwrap();
        assert!((best - 0.014).abs() < 2e-3, "{best}");
        for tuned in [true, false] {
            let mut nt = NearTune::default();
            let mut seen = Vec::new();
            for _ in 0..120 {
                let f = nt.fraction(0.1, tuned);
                assert_eq!(nt.retuned(), nt.fraction(0.1, tuned));
                let f_new = nt.fraction(0.1, tuned);
                // one step per build once a cost was measured
                let stepped = f_new == f * NearTune::STEP || f_new == f / NearTune::STEP;
                assert!(stepped || seen.is_empty() || !tuned, "{f} -> {f_new}");
                nt.built(6000, held(f_new));
                (0..lasts(f_new)).for_each(|_| nt.used());
                seen.push(f_new);
            }
            let last = &seen[80..];
            if tuned {
                // it stays within a step or two of the cheapest, wherever it started
                let s2 = NearTune::STEP * NearTune::STEP;
                assert!(
                    last.iter().all(|f| *f > best / s2 && *f < best * s2),
                    "{last:?}"
                );
                let mean = last.iter().map(|f| cost(*f)).sum::<f64>() / last.len() as f64;
                assert!(mean < 1.05 * cost(best), "{mean} vs {}", cost(best));
            } else {
                assert!(seen.iter().all(|f| *f == 0.1), "fixed: {seen:?}");
            }
        }
        // a new given fraction starts over from it
        let mut nt = NearTune::default();
        nt.fraction(0.1, true);
        nt.built(6000, 4000);
        assert!(nt.retuned() < 0.1);
        assert_eq!(nt.fraction(0.2, true), 0.2);
    }

    #[test]
    fn near_lists_are_kept_until_a_particle_moves_half_the_near_skin() {
        let mut p = ForcePass::default();
        let mut x = vec![DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0)];
        let skin = 1e-3;
        assert_eq!(p.near_mode(&x, 0.0, None), Near::Off);
        assert_eq!(p.near_mode(&x, f64::NAN, None), Near::Off);
        assert_eq!(p.near_mode(&x, skin, None), Near::Build(skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Use);
        assert_eq!(p.near_positions(), &x[..]);
        // lists of another skin are not measured against this one: built
        assert_eq!(p.near_mode(&x, 2.0 * skin, None), Near::Build(2.0 * skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Build(skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Use);
        // either particle, just under 0.49 of the skin: kept; at it: built
        for k in [0, 1] {
            x[k].y += 0.4899 * skin;
            assert_eq!(p.near_mode(&x, skin, None), Near::Use, "particle {k}");
            x[k].y += 0.001 * skin;
            assert_eq!(
                p.near_mode(&x, skin, None),
                Near::Build(skin),
                "particle {k}"
            );
            // measured from the new build
            assert_eq!(p.near_mode(&x, skin, None), Near::Use, "particle {k}");
        }
        // the drift's measure, when given, decides instead of a scan
        let at = (0.49 * skin) * (0.49 * skin);
        assert_eq!(p.near_mode(&x, skin, Some(at * 0.999)), Near::Use);
        assert_eq!(p.near_mode(&x, skin, Some(at)), Near::Build(skin));
        // a new partition (list build) or particle count: built, whatever
        // the measure says
        p.near_valid = false;
        assert_eq!(p.near_mode(&x, skin, Some(0.0)), Near::Build(skin));
        x.push(DVec3::ONE);
        assert_eq!(p.near_mode(&x, skin, Some(0.0)), Near::Build(skin));
    }

    #[test]
    fn rebalance_moves_work_to_the_faster_thread() {
        // thread 0 took twice as long for the same weight: it runs at half
        // the speed, so a third of the work would finish together; half way
        // from 1/2 there is 5/12
        let mut p = pass_with(&[2.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert!((p.shares[0] - 5.0 / 12.0).abs() < 1e-12, "{:?}", p.shares);
        assert!((p.shares[1] - 7.0 / 12.0).abs() < 1e-12, "{:?}", p.shares);
        // balanced already: unchanged
        let mut p = pass_with(&[1.0, 1.0, 1.0], &[2.0, 1.0, 1.0]);
        p.shares = vec![0.5, 0.25, 0.25];
        // thread 0 did twice the weight in the same time: keep
        p.rebalance();
        for (s, e) in p.shares.iter().zip([0.5, 0.25, 0.25]) {
            assert!((s - e).abs() < 1e-12, "{:?}", p.shares);
        }
        // a thread stalled by something else: no more than 1.5 equal shares
        // for the other, and nothing measured: no change
        let mut p = pass_with(&[100.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert!((p.shares[1] - 0.5 * (0.5 + 0.75)).abs() < 1e-12);
        let mut p = pass_with(&[0.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert_eq!(p.shares, vec![0.5, 0.5]);
    }
}
