//! The wall sweep of one range: per particle its wall candidates in
//! surface order, the touching ones evaluated [`LANES`] at a time through
//! the packed kernel ([`batch::evaluate`]) with their histories kept in
//! the store's wall region (by candidate), each contact's force added to its particle and its load
//! on the wall listed; after the pass the loads are summed per wall in
//! candidate order ([`add_loads`]), as on one thread.

use super::{RangeBuf, Shared};
use crate::contact::batch::{self, LANES};
use crate::contact::lanes::Packed;
use crate::contact::{self, Audited, ContactOut, Geometry, History};
use crate::energy::BodyLoads;
use crate::integrate;
use crate::neighbor::WallCandidate;
use crate::walls::{Analytic, Hit, WallSet};
use glam::DVec3;

/// The range's wall contacts in candidate order (by particle, then
/// surface): the touching ones in batches, each added to its particle
/// `lo..lo + f.len()` in that order. Counts them into `(contacts, ratio)`
/// (contacts and largest overlap ratio so far) and returns those. Compiled
/// for `simd`'s instruction set.
// inline: compiled in the codegen unit of its caller (`sweep.rs`), with
// the rest of the range's sweep: fewer instructions per step
// (docs/performance.md)
#[inline]
pub(super) fn sweep<S: Packed, const AUDIT: bool>(
    simd: S,
    sh: &Shared,
    (cands, hists): (&[WallCandidate], &mut [History]),
    (lo, f, t, coord): (usize, &mut [DVec3], &mut [DVec3], &mut [u32]),
    mech: &mut [BodyLoads],
    buf: &mut RangeBuf,
    counts: (usize, f64),
) -> (usize, f64) {
    simd.run(
        #[inline(always)]
        || {
            let (mut contacts, mut ratio) = counts;
            // then gravity
            let mut wq = WallBatch {
                g: [Geometry::default(); LANES],
                at: [(0, 0); LANES],
                load: [WallLoad::default(); LANES],
                energy: [Audited::default(); LANES],
            };
            let mut nq = 0;
            let mut sums = WallSums {
                f: &mut *f,
                t: &mut *t,
                coord: &mut *coord,
                mech,
                lo,
                buf: &mut *buf,
            };
            debug_assert!(hists.len() == cands.len());
            for ci in 0..cands.len() {
                let (c, h) = (&cands[ci], &mut hists[ci]);
                let k = c.particle as usize;
                // the rest of the body only for a candidate that touches
                let rest = || (sh.vc[k], sh.wc[k], sh.m[k], sh.inertia[k]);
                let forget = |h: &History, wall: u32, removed: Option<&Analytic>| {
                    if AUDIT {
                        // a removed surface still overlapping takes its normal spring too
                        let hit = removed.and_then(|s| s.hit(sh.x[k], sh.r[k], 0.0));
                        let overlap = hit.map_or(0.0, |h| h.overlap);
                        let t = sh.wall_table(k, wall);
                        sh.forget(h, t, (sh.r[k], overlap), &mut sums.mech[k - sums.lo]);
                    }
                };
                let Some((g, load)) =
                    wall_touch(sh.walls, (sh.x[k], sh.r[k]), rest, (c, h), forget)
                else {
                    continue;
                };
                contacts += 1;
                ratio = integrate::raised(ratio, g.overlap / g.radius_i);
                (wq.g[nq], wq.at[nq], wq.load[nq]) = (g, (k, ci), load);
                nq += 1;
                if nq == LANES {
                    // the histories in place, in the store
                    let base = hists.as_mut_ptr();
                    let mut h: [&mut History; LANES] = std::array::from_fn(|l| {
                        let ci = wq.at[l].1;
                        debug_assert!(ci < hists.len() && (l == 0 || wq.at[l - 1].1 < ci));
                        // SAFETY: `wq.at[l].1` is set only by this loop, to its
                        // index `ci < hists.len()`, increasing from lane to
                        // lane (the batch is emptied when full): the lanes'
                        // histories are in the slice and distinct, and
                        // nothing else borrows `hists` until `h` is dropped
                        unsafe { &mut *base.add(ci) }
                    });
                    let mut spare = std::mem::MaybeUninit::uninit();
                    let out = batch::evaluate::<S, false, AUDIT>(
                        simd,
                        sh.law,
                        sh.wall_lanes(|l| (wq.at[l].0, wq.load[l].wall), &mut spare),
                        &wq.g,
                        &mut h,
                        sh.dt,
                        &mut wq.energy,
                    );
                    for (l, o) in out.iter().enumerate() {
                        sums.add(&wq, l, o);
                        if AUDIT {
                            sums.audit(&wq, l, o, &wq.energy[l], sh.dt);
                        }
                    }
                    nq = 0;
                } else if !sh.batched {
                    wall_one::<AUDIT>(sh, &wq, 0, &mut sums, hists);
                    nq = 0;
                }
            }
            for l in 0..nq {
                wall_one::<AUDIT>(sh, &wq, l, &mut sums, hists);
            }
            (contacts, ratio)
        },
    )
}

/// Sums the ranges' wall loads into each wall's [`WallLoads`] (indexed
/// like `WallSet::walls`), range by range in candidate order.
pub(super) fn add_loads(bufs: &[RangeBuf], out: WallLoads) {
    out.force.fill(DVec3::ZERO);
    out.torque.fill(DVec3::ZERO);
    out.model_torque.fill(DVec3::ZERO);
    for buf in bufs {
        for l in &buf.loads {
            let w = l.wall as usize;
            out.force[w] += l.force;
            out.torque[w] += l.torque;
            out.model_torque[w] += l.model_torque;
        }
    }
}

/// Where the pass puts the load of the particles on each wall.
pub struct WallLoads<'a> {
    /// Force (N): the negative of what the wall's contacts apply to the
    /// particles.
    pub force: &'a mut [DVec3],
    /// Torque (N m) about the wall's rotation point (or reference point):
    /// the negative of the moment that the contacts apply to the particles,
    /// `-sum ((x_i - c) x F_i + T_i)`, what a drive must supply the
    /// reaction of.
    pub torque: &'a mut [DVec3],
    /// The torque (N m) that the contact law applies to the wall, about the
    /// same point: the moment of `-F_i` at the contact point plus the
    /// pseudo-torques that the law puts on body j (rolling, twisting).
    pub model_torque: &'a mut [DVec3],
}

/// One wall contact's load on its wall.
#[derive(Clone, Copy, Debug)]
pub(super) struct Load {
    wall: u32,
    force: DVec3,
    torque: DVec3,
    model_torque: DVec3,
}

/// Touching wall contacts waiting for their batch, in candidate order.
struct WallBatch {
    g: [Geometry; LANES],
    /// Storage index of the particle and index of the candidate in the range.
    at: [(usize, usize); LANES],
    load: [WallLoad; LANES],
    /// The audit's output of the batch.
    energy: [Audited<f64>; LANES],
}

/// What a wall contact's load on its wall needs besides the law's output.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WallLoad {
    pub(super) wall: u32,
    /// Contact point relative to the wall's torque reference point (m).
    lever: DVec3,
    /// The particle's centre relative to the same point (m).
    centre: DVec3,
}

/// Where a range's wall contacts add up.
pub(super) struct WallSums<'a> {
    pub(super) f: &'a mut [DVec3],
    pub(super) t: &'a mut [DVec3],
    pub(super) coord: &'a mut [u32],
    pub(super) mech: &'a mut [BodyLoads],
    pub(super) lo: usize,
    pub(super) buf: &'a mut RangeBuf,
}

impl WallSums<'_> {
    /// Gives lane `l`'s energy and mechanisms to its particle.
    #[inline(always)]
    fn audit(&mut self, q: &WallBatch, l: usize, o: &ContactOut, e: &Audited<f64>, dt: f64) {
        self.audit_one(q.at[l].0, &q.g[l], &q.load[l], o, e, dt);
    }

    /// Gives a wall contact's energy and mechanisms to its particle `k`
    /// (storage index). The law takes the particle's surface velocity at
    /// `x_i + r_i` and the wall's at the contact point `p`: the moment of
    /// the contact force about the one point relative to the other, `((p -
    /// x_i - r_i) x F) . W_w`, is work that the drive's balanced load does
    /// not see (counted as unbalanced).
    #[inline(always)]
    pub(super) fn audit_one(
        &mut self,
        k: usize,
        g: &Geometry,
        at: &WallLoad,
        o: &ContactOut,
        e: &Audited<f64>,
        dt: f64,
    ) {
        let offset = at.lever - at.centre - g.r_i;
        let mut energy = e.energy;
        energy.unbalanced += offset.cross(o.force_i).dot(g.w_j) * dt;
        let m = &mut self.mech[k - self.lo];
        m.own(&energy);
        m.add_i(&e.mechanisms);
    }

    /// Adds lane `l`'s output to its particle and lists the load on the
    /// wall (the law kept the history in the candidate).
    #[inline(always)]
    fn add(&mut self, q: &WallBatch, l: usize, o: &ContactOut) {
        self.add_one(q.at[l].0, &q.g[l], &q.load[l], o);
    }

    /// Adds a wall contact's output to its particle `k` (storage index)
    /// and lists the load on the wall.
    #[inline(always)]
    pub(super) fn add_one(&mut self, k: usize, g: &Geometry, at: &WallLoad, o: &ContactOut) {
        let i = k - self.lo;
        self.f[i] += o.force_i;
        self.t[i] += o.torque_i;
        self.coord[i] += 1;
        // the law's torque on the wall about its reference point: the
        // contact force at p plus the pseudo-torques (rolling, twisting)
        // it puts on body j
        let f_t = o.force_i - o.force_i.dot(g.n) * g.n;
        let model_torque = at.lever.cross(-o.force_i) + o.torque_j + g.r_j.cross(f_t);
        self.buf.loads.push(Load {
            wall: at.wall,
            force: -o.force_i,
            torque: -(at.centre.cross(o.force_i) + o.torque_i),
            model_torque,
        });
    }
}

/// Lane `l` through the scalar law.
#[inline(always)]
fn wall_one<const AUDIT: bool>(
    sh: &Shared,
    q: &WallBatch,
    l: usize,
    sums: &mut WallSums,
    hists: &mut [History],
) {
    let h = &mut hists[q.at[l].1];
    let t = sh.wall_table(q.at[l].0, q.load[l].wall);
    let (o, e) = contact::evaluate_audited::<false, AUDIT>(sh.law, t, &q.g[l], h, sh.dt);
    sums.add(q, l, &o);
    if let Some(e) = e {
        sums.audit(q, l, &o, &e, sh.dt);
    }
}

/// The geometry of a particle's wall candidate `c` and what its load
/// needs, if it touches; else forgets its history `h`, after passing it
/// to `forget` with the surface's shape if the surface was removed.
/// The particle's centre and radius decide; `rest` (velocity, angular
/// velocity, mass, inertia) is read only for a candidate that touches.
#[inline(always)]
fn wall_touch(
    walls: &WallSet,
    (x, radius): (DVec3, f64),
    rest: impl FnOnce() -> (DVec3, DVec3, f64, f64),
    (c, h): (&WallCandidate, &mut History),
    forget: impl FnOnce(&History, u32, Option<&Analytic>),
) -> Option<(Geometry, WallLoad)> {
    let surf = &walls.analytic[c.surface as usize];
    let hit = if surf.active {
        surf.shape.hit(x, radius, 0.0)
    } else {
        None
    };
    let Some(hit) = hit else {
        if h.started {
            forget(h, surf.wall, (!surf.active).then_some(&surf.shape));
            *h = History::default();
        }
        return None;
    };
    Some(contact_at(walls, surf.wall, hit, (x, radius), rest()))
}

/// The geometry of a wall contact `hit` of the wall `wall` with the
/// particle (centre, radius; velocity, angular velocity, mass, inertia),
/// and what its load needs.
#[inline(always)]
pub(super) fn contact_at(
    walls: &WallSet,
    wall: u32,
    hit: Hit,
    (x, radius): (DVec3, f64),
    (v, w, mass, inertia): (DVec3, DVec3, f64, f64),
) -> (Geometry, WallLoad) {
    let motion = &walls.motion[wall as usize];
    let (c_w, v_wall) = motion.lever_origin(hit.p);
    let g = Geometry::wall(
        (hit.n, hit.overlap),
        (radius, mass, inertia, v, w),
        (hit.p - c_w, v_wall, motion.omega),
    );
    let origin = motion.reference;
    let load = WallLoad {
        wall,
        lever: hit.p - origin,
        centre: x - origin,
    };
    (g, load)
}
