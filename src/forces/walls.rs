//! The wall sweep of one range: per particle its wall candidates in
//! surface order, the touching ones evaluated [`LANES`] at a time through
//! the packed kernel ([`batch::evaluate`]) with their histories kept in
//! the candidates, each contact's force added to its particle and its load
//! on the wall listed; after the pass the loads are summed per wall in
//! candidate order ([`add_loads`]), as on one thread.

use super::{RangeBuf, Shared};
use crate::contact::batch::{self, LANES};
use crate::contact::{self, ContactOut, Geometry, History};
use crate::integrate;
use crate::neighbor::WallCandidate;
use crate::walls::WallSet;
use glam::DVec3;

/// The range's wall contacts in candidate order (by particle, then
/// surface): the touching ones in batches, each added to its particle
/// `lo..lo + f.len()` in that order. Counts them into `(contacts, ratio)`
/// (contacts and largest overlap ratio so far) and returns those.
// inline: compiled in the codegen unit of its caller (`sweep.rs`), with
// the rest of the range's sweep: fewer instructions per step
// (docs/performance.md)
#[inline]
pub(super) fn sweep(
    sh: &Shared,
    cands: &mut [WallCandidate],
    (lo, f, t, coord): (usize, &mut [DVec3], &mut [DVec3], &mut [u32]),
    buf: &mut RangeBuf,
    (mut contacts, mut ratio): (usize, f64),
) -> (usize, f64) {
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
    (contacts, ratio)
}

/// Sums the ranges' wall loads into the total force (N) and torque (N m)
/// on each wall, `wall_load` (indexed like `WallSet::walls`), range by
/// range in candidate order.
pub(super) fn add_loads(bufs: &[RangeBuf], (wall_f, wall_t): (&mut [DVec3], &mut [DVec3])) {
    wall_f.fill(DVec3::ZERO);
    wall_t.fill(DVec3::ZERO);
    for buf in bufs {
        for &(w, f, t) in &buf.loads {
            wall_f[w as usize] += f;
            wall_t[w as usize] += t;
        }
    }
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
