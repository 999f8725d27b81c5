//! The mesh sweep of one range: per particle its mesh candidates in
//! surface order; each one's contacts with the surface
//! ([`crate::walls::trimesh::TriMesh::contacts`], in the mesh's frame),
//! matched to the candidate's kept histories
//! ([`crate::neighbor::MeshCandidate::assign`]) and evaluated through the
//! scalar law, each added to its particle and its load listed on the wall
//! after the range's analytic wall loads.

use super::walls::{WallSums, contact_at};
use super::{RangeBuf, Shared};
use crate::contact::{self, History};
use crate::energy::BodyLoads;
use crate::integrate;
use crate::neighbor::MeshCandidate;
use crate::walls::trimesh::{MeshHit, Scratch};
use crate::walls::{Hit, Shape};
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
/// surface, then the surface's contact order), each added to its particle
/// `lo..lo + f.len()`. Counts them into `(contacts, ratio)` and returns those.
pub(super) fn sweep<const AUDIT: bool>(
    sh: &Shared,
    cands: &mut [MeshCandidate],
    (lo, f, t, coord): (usize, &mut [DVec3], &mut [DVec3], &mut [u32]),
    mech: &mut [BodyLoads],
    buf: &mut RangeBuf,
    (mut contacts, mut ratio): (usize, f64),
) -> (usize, f64) {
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
    for c in cands.iter_mut() {
        let k = c.particle as usize;
        let (x, r) = (sh.x[k], sh.r[k]);
        let surf = &sh.walls.surfaces[c.surface as usize];
        let Shape::Mesh(m) = surf.shape else {
            unreachable!("mesh candidates are of mesh surfaces")
        };
        let mesh = &sh.walls.walls[surf.wall as usize]
            .mesh
            .as_ref()
            .expect("a mesh surface's wall holds its mesh")
            .mesh;
        let tris = &sh.mesh_tris[c.tri_start as usize..(c.tri_start + c.tri_len) as usize];
        mesh.contacts(tris, m.to_mesh(x), r, &mut ms.tri, &mut ms.hits);
        ms.normals.clear();
        ms.normals.extend(ms.hits.iter().map(|h| h.n));
        ms.slot_of.clear();
        ms.slot_of.resize(ms.hits.len(), None);
        let forget = |h: &History, overlap: f64, mech: &mut [BodyLoads]| {
            if AUDIT {
                let e = contact::audit::discarded(sh.law, sh.tw, h, r, overlap);
                mech[k - lo].own(&e);
            }
        };
        c.assign(&ms.normals, &mut ms.slot_of, |h| forget(h, 0.0, sums.mech));
        if !surf.active {
            // the surface was removed: every contact ends, its springs
            // (the normal one too) discarded
            for (h, s) in ms.hits.iter().zip(&ms.slot_of) {
                if let Some(s) = *s
                    && c.slots[s].hist.started
                {
                    forget(&c.slots[s].hist, h.overlap, sums.mech);
                }
            }
            c.forget_all(|_| {});
            continue;
        }
        for (h, s) in ms.hits.iter().zip(&ms.slot_of) {
            let hit = Hit {
                n: m.q * h.n,
                overlap: h.overlap,
                p: m.to_world(h.p),
            };
            let rest = (sh.v[k], sh.w[k], sh.m[k], sh.inertia[k]);
            let (g, load) = contact_at(sh.walls, surf.wall, hit, (x, r), rest);
            contacts += 1;
            ratio = integrate::raised(ratio, g.overlap / g.radius_i);
            let mut spare = History::default();
            let hist = match *s {
                Some(s) => {
                    c.slots[s].n = h.n;
                    &mut c.slots[s].hist
                }
                None => {
                    ms.overflow += 1;
                    &mut spare
                }
            };
            let (o, e) = contact::evaluate_audited::<false, AUDIT>(sh.law, sh.tw, &g, hist, sh.dt);
            sums.add_one(k, &g, &load, &o);
            if let Some(e) = e {
                sums.audit_one(k, &g, &load, &o, &e, sh.dt);
            }
        }
    }
    sums.buf.mesh = ms;
    (contacts, ratio)
}
