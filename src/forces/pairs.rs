//! The pair sweep of one range: the entries of its list (or near list) in
//! key order, the touching pairs evaluated [`LANES`] at a time through the
//! packed kernel ([`batch::evaluate_touching`]) or one at a time through
//! the scalar law, their forces added to the range's bodies in list order.
//!
//! **Histories.** The sweeps of a pass share the store's histories
//! through a raw pointer ([`Hist`]). A pair inside a range (both bodies in
//! it, a slot held) has its history read and written in place by that
//! range's sweep only. A cross-range pair is read by both ranges' sweeps
//! and written by neither during the pass: its owner (the range of its
//! lower-id body, [`SIDE_I`]) keeps the new history in its buffer, as it
//! does for a pair that starts touching (which needs a new slot); a pair
//! that stops touching is listed for release. [`keep_histories`] applies
//! them after the pass, serially, range by range.

use super::near::Near;
use super::partition::{INDEX, SIDE_I, SIDE_J};
use super::{RangeBuf, Shared};
use crate::contact::batch::{self, LANES};
use crate::contact::history::pair_key;
use crate::contact::lanes::Packed;
use crate::contact::{self, Audited, ContactOut, Geometry, History, PairConst};
use crate::energy::BodyLoads;
use crate::integrate;
use crate::neighbor::{NO_SLOT, NeighborList, pair_const};
use crate::state::Particles;
use glam::DVec3;
use std::mem::MaybeUninit;

/// Pair histories shared by the sweeps of a pass: the store's `nslots`
/// histories ([`Shared::nslots`]), borrowed mutably for the pass
/// (`views`). Each slot is written by at most one range's sweep, that of
/// a pair inside the range, which is also the only sweep that reads it;
/// cross-range slots are only read during the pass. What holds it:
/// each listed pair has a slot of its own (the store's invariant, its
/// fields crate-private); an entry with both [`SIDE_I`] and [`SIDE_J`] is
/// in one range's list only (`partition`), and only such an entry is
/// written in place ([`in_place`]); the lanes of a batch are distinct
/// entries (a list holds each entry once). A slot is below `nslots` (the
/// neighbour list's invariant; tested where it is cheap).
#[derive(Clone, Copy)]
pub(super) struct Hist(pub(super) *mut History);
// SAFETY: the pointer is to histories borrowed mutably for the pass, which
// outlive it; the threads' accesses are disjoint as the type's invariant
// says, so sharing it between the sweeps' threads is no data race
unsafe impl Send for Hist {}
// SAFETY: as for `Send`
unsafe impl Sync for Hist {}

/// Touching pairs waiting for their batch, in list order.
struct Batch {
    entry: [u32; LANES],
    ab: [(usize, usize); LANES],
    slot: [u32; LANES],
    d: [DVec3; LANES],
    dist2: [f64; LANES],
}

/// The range's pairs in key order (`list`, or all pairs when `None`; its
/// near list when `near` says so), their forces and torques added to the
/// range's particles `lo..lo + f.len()`; returns the contacts counted and
/// the largest overlap ratio (on the side of body i). Compiled for `s`'s
/// instruction set.
// inline: compiled in the codegen unit of its caller (`sweep.rs`), with
// the rest of the range's sweep: fewer instructions per step
// (docs/performance.md)
#[inline]
pub(super) fn sweep<S: Packed, const AUDIT: bool>(
    simd: S,
    sh: &Shared,
    list: Option<&[u32]>,
    near: Near,
    (lo, f, t, coord): (usize, &mut [DVec3], &mut [DVec3], &mut [u32]),
    mech: &mut [BodyLoads],
    buf: &mut RangeBuf,
) -> (usize, f64) {
    simd.run(
        #[inline(always)]
        || {
            // `Acc`'s invariant, which `finish`'s unchecked writes rest on
            let n = f.len();
            assert!(
                t.len() == n && coord.len() == n,
                "a range's arrays differ in length"
            );
            let mut acc = Acc {
                lo,
                f,
                t,
                coord,
                mech,
                energy: [Audited::default(); LANES],
                buf,
                contacts: 0,
                ratio: 0.0,
            };
            let mut kept = std::mem::take(&mut acc.buf.near);
            match (near, list) {
                (Near::Use, _) => pairs_of::<S, false, AUDIT>(
                    simd,
                    sh,
                    kept.iter().copied(),
                    (0.0, &mut Vec::new()),
                    &mut acc,
                ),
                (_, Some(list)) => {
                    walk::<S, AUDIT>(simd, sh, list.iter().copied(), near, &mut kept, &mut acc)
                }
                (_, None) => {
                    let all = (0..sh.pairs.len() as u32).map(|k| k | SIDE_I | SIDE_J);
                    walk::<S, AUDIT>(simd, sh, all, near, &mut kept, &mut acc)
                }
            }
            acc.buf.near = kept;
            (acc.contacts, acc.ratio)
        },
    )
}

/// The whole list `entries`, building the near list `kept` anew if `near`
/// says so.
#[inline(always)]
fn walk<S: Packed, const AUDIT: bool>(
    simd: S,
    sh: &Shared,
    entries: impl Iterator<Item = u32>,
    near: Near,
    kept: &mut Vec<u32>,
    acc: &mut Acc,
) {
    if let Near::Build(gap) = near {
        kept.clear();
        pairs_of::<S, true, AUDIT>(simd, sh, entries, (gap, kept), acc)
    } else {
        pairs_of::<S, false, AUDIT>(simd, sh, entries, (0.0, kept), acc)
    }
}

/// The pairs of `entries` (key order): touching ones are evaluated in
/// batches and added in order, the others forget their history. With
/// `BUILD`, the entries closer than `gap` (m) or holding a history are
/// pushed to `near`.
#[inline(always)]
fn pairs_of<S: Packed, const BUILD: bool, const AUDIT: bool>(
    simd: S,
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
        // SAFETY: k < pairs.len() = slot.len(): the entries are of the
        // lists that `partition` made for this neighbour list (or all its
        // pairs), and `compute` checked `pairs_made == pairs.len()` after
        // it and `slot.len() == pairs.len()` (`inputs::check`)
        let ([a, b], s) = unsafe { (*sh.pairs.get_unchecked(k), *sh.slot.get_unchecked(k)) };
        let (a, b) = (a as usize, b as usize);
        debug_assert!(a < sh.x.len() && b < sh.x.len() && sh.r.len() == sh.x.len());
        // SAFETY: a, b < n = x.len() = r.len(): the neighbour list holds
        // storage indices below `build_positions().len()` (`build` and
        // `append` list only those, its fields crate-private), which
        // `inputs::check` asserted is the particle count n, and every
        // particle array's length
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
            if AUDIT {
                discard(sh, (a, b), s, &mut acc.mech[a - acc.lo]);
            }
        }
        // written either way, kept by advancing `np` only when touching:
        // about half the listed pairs touch, a branch here would mispredict
        (q.entry[np], q.ab[np], q.slot[np], q.d[np], q.dist2[np]) = (e, (a, b), s, d, dist2);
        np += touching as usize;
        if np == LANES {
            eval_batch::<S, AUDIT>(simd, sh, &q, acc);
            np = 0;
        } else if !sh.batched && np == 1 {
            eval_one::<AUDIT>(sh, &q, 0, acc);
            np = 0;
        }
    }
    for l in 0..np {
        eval_one::<AUDIT>(sh, &q, l, acc);
    }
}

/// A range's force accumulators and buffer; `f`, `t` and `coord` have
/// one length (checked where it is made, in [`sweep`]).
struct Acc<'a, 'b> {
    lo: usize,
    f: &'a mut [DVec3],
    t: &'a mut [DVec3],
    coord: &'a mut [u32],
    mech: &'a mut [BodyLoads],
    /// The audit's output of a batch (kept here: one per range to clear).
    energy: [Audited<f64>; LANES],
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
            // SAFETY: SIDE_I: body i is in the range, i < n (`partition`,
            // which made the entries for this very list: its partition is
            // keyed by the list's generation, unique in the process, and
            // `compute` checked `pairs_made == pairs.len()`); `t`, `coord`
            // have the length n of `f` (`Acc`'s invariant)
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
                assert!(
                    (slot as usize) < sh.nslots,
                    "a pair's slot outside the store"
                );
                // SAFETY: slot < nslots (tested above); an in-range pair's
                // slot is touched by this range's sweep only (`Hist`)
                unsafe { *sh.hist.0.add(slot as usize) = *h };
            }
        }
        if e & SIDE_J != 0 {
            let j = b - self.lo;
            debug_assert!(j < n);
            // SAFETY: SIDE_J: body j is in the range, j < n, as for body i
            unsafe {
                *self.f.get_unchecked_mut(j) -= o.force_i;
                *self.t.get_unchecked_mut(j) += o.torque_j;
                *self.coord.get_unchecked_mut(j) += 1;
            }
        }
    }
}

impl Acc<'_, '_> {
    /// Gives lane `l`'s energy to its body i if in the range (the range
    /// owns the pair, [`SIDE_I`]: a cross-range pair is evaluated by both),
    /// and adds its mechanisms to its bodies in the range.
    #[inline(always)]
    fn audit(&mut self, q: &Batch, l: usize, e: &Audited<f64>) {
        let (e_, (a, b)) = (q.entry[l], q.ab[l]);
        if e_ & SIDE_I != 0 {
            let m = &mut self.mech[a - self.lo];
            m.own(&e.energy);
            m.add_i(&e.mechanisms);
        }
        if e_ & SIDE_J != 0 {
            self.mech[b - self.lo].add_j(&e.mechanisms);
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
        assert!(s < sh.nslots, "a pair's slot outside the store");
        // SAFETY: s < nslots (tested above); read by the owner before its
        // own write, or by a thread of a cross pair, which no thread writes
        // during the pass (`Hist`)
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
fn eval_one<const AUDIT: bool>(sh: &Shared, q: &Batch, l: usize, acc: &mut Acc) {
    let (mut h, pc) = inputs(sh, q, l);
    let (a, b) = q.ab[l];
    let (g, ratio) = pair_geometry(sh, (a, b, q.d[l], q.dist2[l]), &pc);
    let t = sh.pair_table(a, b);
    let (o, e) = contact::evaluate_audited::<true, AUDIT>(sh.law, t, &g, &mut h, sh.dt);
    acc.finish(sh, q, l, (&h, false), &o, ratio);
    if let Some(e) = e {
        acc.audit(q, l, &e);
    }
}

// a function of its own (`run_apart`, never inlined): the distance tests'
// loop keeps its values in registers (fewer instructions per step,
// docs/performance.md)
#[inline(always)]
fn eval_batch<S: Packed, const AUDIT: bool>(simd: S, sh: &Shared, q: &Batch, acc: &mut Acc) {
    simd.run_apart(
        #[inline(always)]
        || {
            // the kernel reads and writes each in-place lane's history in the
            // store itself; the others (new pairs, cross-range pairs) work on a
            // copy that `finish` keeps for after the pass. One plain loop over the
            // lanes with unchecked slots: building the lanes' references through
            // iterators and `from_fn` costs a tenth of the batch's instructions
            // (docs/performance.md).
            let mut spare = [const { MaybeUninit::<History>::uninit() }; LANES];
            let mut new_pc = [const { MaybeUninit::<PairConst>::uninit() }; LANES];
            let mut pc = [std::ptr::null::<PairConst>(); LANES];
            let mut hp = [std::ptr::null_mut::<History>(); LANES];
            // the store's constants and histories have `nslots` entries
            // (`inputs::check`)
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
                // SAFETY: s < nslots: a listed pair's slot is NO_SLOT or one
                // of the store's (the neighbour list's invariant, kept by
                // `build`, `append` and `keep_histories`, its fields
                // crate-private), and the store's constants and histories
                // have `nslots` entries (`inputs::check`)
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
                    // SAFETY: `stored` is in the store (above); a cross-range
                    // pair's slot is read by both ranges and written by
                    // neither during the pass (`Hist`)
                    spare[l].write(unsafe { *stored })
                };
            }
            // SAFETY: every lane's pointers were set above (the loop sets
            // both for each lane, or `continue`s after setting both), to a
            // slot of the store or to this frame's copies
            let pc: [&PairConst; LANES] = pc.map(|c| unsafe { &*c });
            // SAFETY: set above as `pc`; distinct across lanes (the lanes
            // are distinct entries, each with a slot of its own, or this
            // frame's copies), and an in-place slot is touched by this
            // range's sweep only (`Hist`), so no other reference aliases one
            let mut h: [&mut History; LANES] = hp.map(|p| unsafe { &mut *p });
            let energy = &mut acc.energy;
            let mut spare = MaybeUninit::uninit();
            let k = if sh.single_pp {
                sh.cp
            } else {
                let t = sh.tables;
                let table = |(a, b): (usize, usize)| t.pp_at(t.pp_index(sh.mat[a], sh.mat[b]));
                super::lanes_of(q.ab.map(table), &mut spare)
            };
            let (out, ratio) = batch::evaluate_touching::<S, AUDIT>(
                simd,
                sh.law,
                k,
                (sh.vc, sh.wc, sh.r),
                &q.ab,
                &q.d,
                q.dist2,
                &pc,
                (&mut h, energy),
                sh.dt,
            );
            for l in 0..LANES {
                acc.finish(sh, q, l, (&*h[l], true), &out[l], ratio[l]);
                if AUDIT {
                    let e = acc.energy[l];
                    acc.audit(q, l, &e);
                }
            }
        },
    )
}

/// Geometry of the touching pair (`a`, `b`) with centre offset `d` and its
/// squared length, and overlap / smaller radius.
#[inline(always)]
fn pair_geometry(
    sh: &Shared,
    (a, b, d, dist2): (usize, usize, DVec3, f64),
    pc: &PairConst,
) -> (Geometry, f64) {
    let (v, w, r, m, inertia) = (sh.vc, sh.wc, sh.r, sh.m, sh.inertia);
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

/// Gives the springs' energy of the pair `(a, b)` in `slot`, which stopped
/// touching, to its body i `m` as dissipated ([`contact::audit::discarded`]).
#[cold]
#[inline(never)]
fn discard(sh: &Shared, (a, b): (usize, usize), slot: u32, m: &mut BodyLoads) {
    assert!(
        (slot as usize) < sh.nslots,
        "a pair's slot outside the store"
    );
    // SAFETY: slot < nslots (tested above); the pair does not touch, so
    // no sweep writes it during the pass (`Hist`)
    let h = unsafe { &*sh.hist.0.add(slot as usize) };
    let r_roll = sh.pconst[slot as usize].r_roll;
    sh.forget(h, sh.pair_table(a, b), (r_roll, 0.0), m);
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

/// After the pass, serially and range by range: the new histories of
/// cross-range pairs written to their slots, the slots of pairs that
/// stopped touching released, then the pairs that started touching given
/// a slot and their first history (the slot a contact gets never enters
/// the physics).
pub(super) fn keep_histories(bufs: &[RangeBuf], nl: &mut NeighborList, p: &Particles) {
    let store = &mut nl.contacts.pairs;
    for buf in bufs {
        for &(s, h) in &buf.deferred {
            store.hist[s as usize] = h;
        }
        for &k in &buf.deaths {
            store.release(nl.slot[k as usize]);
            nl.slot[k as usize] = NO_SLOT;
        }
    }
    let (id, radius, mass, inertia) = (&p.id, &p.radius, &p.mass, &p.inertia);
    for buf in bufs {
        for &(k, h) in &buf.births {
            let [a, b] = nl.pairs[k as usize];
            let key = pair_key(id[a as usize], id[b as usize]);
            let s = store.acquire(key, pair_const((radius, mass, inertia), a, b));
            store.hist[s as usize] = h;
            nl.slot[k as usize] = s;
        }
    }
}
