//! The mesh sweep of one range: per particle its mesh candidates in
//! surface order; each one's contacts with the surface
//! ([`crate::walls::trimesh::TriMesh::contacts`], in the mesh's frame),
//! matched to the candidate's kept histories
//! ([`crate::neighbor::MeshSlots::assign`]) and evaluated through the
//! packed kernel, each added to its particle and its load listed on the
//! wall after the range's analytic wall loads.

use super::walls::{WallLoad, WallSums, contact_at};
use super::{RangeBuf, Shared};
use crate::contact::batch::{self, LANES};
use crate::contact::lanes::Packed;
use crate::contact::{self, Audited, ContactOut, Geometry, History};
use crate::energy::BodyLoads;
use crate::integrate;
use crate::neighbor::{MeshCandidate, MeshSlots};
use crate::walls::Hit;
use crate::walls::trimesh::{MeshHit, Scratch};
use glam::DVec3;

/// A range's scratch for its mesh contacts.
#[derive(Clone, Debug, Default)]
pub(super) struct MeshScratch {
    tri: Scratch,
    hits: Vec<MeshHit>,
    normals: Vec<DVec3>,
    slot_of: Vec<Option<usize>>,
    /// Contacts of this pass beyond a candidate's
    /// [`crate::neighbor::MESH_SLOTS`],
    /// evaluated without history.
    pub(super) overflow: usize,
}

/// The range's mesh contacts in candidate order (by particle, then
/// surface, then the surface's contact order), evaluated [`LANES`] at a
/// time through the packed kernel (one at a time where the law has no
/// packed form), each added to its particle `lo..lo + f.len()` in that
/// order. Counts them into `(contacts, ratio)` and returns those. Compiled
/// for `simd`'s instruction set.
pub(super) fn sweep<S: Packed, const AUDIT: bool>(
    simd: S,
    sh: &Shared,
    (cands, slots): (&mut [MeshCandidate], &mut [MeshSlots]),
    (lo, f, t, coord): (usize, &mut [DVec3], &mut [DVec3], &mut [u32]),
    mech: &mut [BodyLoads],
    buf: &mut RangeBuf,
    counts: (usize, f64),
) -> (usize, f64) {
    simd.run(
        #[inline(always)]
        || {
            let (mut contacts, mut ratio) = counts;
            let mut ms = std::mem::take(&mut buf.mesh);
            ms.overflow = 0;
            let mut sums = WallSums {
                f,
                t,
                coord,
                mech,
                lo,
                buf,
            };
            let mut q = MeshBatch::default();
            for (ci, c) in cands.iter_mut().enumerate() {
                let k = c.particle as usize;
                let (x, r) = (sh.x[k], sh.r[k]);
                let surf = &sh.walls.meshes[c.surface as usize];
                let m = &surf.shape;
                let mesh = &m.mesh;
                let tris = &sh.mesh_tris[c.tri_start as usize..(c.tri_start + c.tri_len) as usize];
                mesh.contacts(tris, m.to_mesh(x), r, &mut ms.tri, &mut ms.hits);
                if ms.hits.is_empty() && c.live == 0 {
                    // clear of the surface, nothing to forget: most candidates
                    continue;
                }
                ms.normals.clear();
                ms.normals.extend(ms.hits.iter().map(|h| h.n));
                ms.slot_of.clear();
                ms.slot_of.resize(ms.hits.len(), None);
                let forget = |h: &History, overlap: f64, mech: &mut [BodyLoads]| {
                    if AUDIT {
                        sh.forget(
                            h,
                            sh.wall_table(k, surf.wall),
                            (r, overlap),
                            &mut mech[k - lo],
                        );
                    }
                };
                let kept = &mut slots[ci];
                kept.assign(&ms.normals, &mut ms.slot_of, c.live, |h| {
                    forget(h, 0.0, sums.mech)
                });
                if !surf.active {
                    // the surface was removed: every contact ends, its springs
                    // (the normal one too) discarded
                    for (h, s) in ms.hits.iter().zip(&ms.slot_of) {
                        if let Some(s) = *s
                            && kept.0[s].hist.started
                        {
                            forget(&kept.0[s].hist, h.overlap, sums.mech);
                        }
                    }
                    kept.forget_all(|_| {});
                    c.live = 0;
                    continue;
                }
                // the slots that hold a history once the batch is evaluated
                let mut live = kept.live();
                for (h, s) in ms.hits.iter().zip(&ms.slot_of) {
                    let hit = Hit {
                        n: m.q * h.n,
                        overlap: h.overlap,
                        p: m.to_world(h.p),
                    };
                    let rest = (sh.vc[k], sh.wc[k], sh.m[k], sh.inertia[k]);
                    let (g, load) = contact_at(sh.walls, surf.wall, hit, (x, r), rest);
                    contacts += 1;
                    ratio = integrate::raised(ratio, g.overlap / g.radius_i);
                    let l = q.n;
                    (q.g[l], q.load[l], q.k[l]) = (g, load, k);
                    (q.at[l], q.hist[l]) = match *s {
                        Some(s) => {
                            slots[ci].0[s].n = h.n;
                            live |= 1 << s;
                            (Some((ci, s)), slots[ci].0[s].hist)
                        }
                        None => {
                            ms.overflow += 1;
                            (None, History::default())
                        }
                    };
                    q.n += 1;
                    if q.n == LANES || !sh.batched {
                        q.flush::<S, AUDIT>(simd, sh, slots, &mut sums);
                    }
                }
                c.live = live;
            }
            q.flush::<S, AUDIT>(simd, sh, slots, &mut sums);
            sums.buf.mesh = ms;
            (contacts, ratio)
        },
    )
}

/// Mesh contacts waiting for their batch, in candidate order, each with a
/// copy of its history (written back after the law).
#[derive(Default)]
struct MeshBatch {
    n: usize,
    g: [Geometry; LANES],
    load: [WallLoad; LANES],
    /// Storage index of the particle.
    k: [usize; LANES],
    /// Candidate and slot the history goes back to; `None` for a contact
    /// beyond the candidate's slots (evaluated without history).
    at: [Option<(usize, usize)>; LANES],
    hist: [History; LANES],
    energy: [Audited<f64>; LANES],
}

impl MeshBatch {
    /// Evaluates the waiting contacts (a full batch through the packed
    /// kernel, fewer one at a time), adds them up in order and puts the
    /// histories back.
    fn flush<S: Packed, const AUDIT: bool>(
        &mut self,
        simd: S,
        sh: &Shared,
        slots: &mut [MeshSlots],
        sums: &mut WallSums,
    ) {
        simd.run(
            #[inline(always)]
            || {
                let mut out = [ContactOut::default(); LANES];
                if self.n == LANES && sh.batched {
                    let mut h = self.hist.each_mut();
                    let mut spare = std::mem::MaybeUninit::uninit();
                    out = batch::evaluate::<S, false, AUDIT>(
                        simd,
                        sh.law,
                        sh.wall_lanes(|l| (self.k[l], self.load[l].wall), &mut spare),
                        &self.g,
                        &mut h,
                        sh.dt,
                        &mut self.energy,
                    );
                } else {
                    let lanes = out.iter_mut().zip(&self.g).zip(&mut self.hist);
                    for (l, ((o, g), h)) in lanes.enumerate().take(self.n) {
                        let t = sh.wall_table(self.k[l], self.load[l].wall);
                        let (one, e) =
                            contact::evaluate_audited::<false, AUDIT>(sh.law, t, g, h, sh.dt);
                        *o = one;
                        if let Some(e) = e {
                            self.energy[l] = e;
                        }
                    }
                }
                for (l, o) in out.iter().enumerate().take(self.n) {
                    let (k, g, load) = (self.k[l], &self.g[l], &self.load[l]);
                    sums.add_one(k, g, load, o);
                    if AUDIT {
                        sums.audit_one(k, g, load, o, &self.energy[l], sh.dt);
                    }
                    if let Some((ci, s)) = self.at[l] {
                        slots[ci].0[s].hist = self.hist[l];
                    }
                }
                self.n = 0;
            },
        )
    }
}
