//! Neighbour search: Verlet lists with a skin, built from a cell grid, for
//! particle pairs and for particle-wall candidates; and the contact store
//! they refer into ([`contacts`]), keyed by global ids so that histories
//! survive rebuilds, particle re-ordering and moves between stores.

mod append;
pub mod contacts;
pub mod grid;
pub mod mesh;
pub mod store;

use crate::contact::history::{pair_key, wall_key};
use crate::contact::{History, PairConst};
use crate::state::Particles;
use crate::walls::{Pose, WallSet};
use glam::DVec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;

pub use contacts::{Contact, ContactKey, ContactStore, Histories};
pub use grid::CellGrid;
pub use mesh::{MESH_SLOTS, MeshCandidate, MeshHistory, MeshSlot, MeshSlots};
pub use store::{NO_SLOT, PairStore};

/// Listed pairs from which a list build sorts them in parallel.
const PAR_SORT_MIN: usize = 1 << 16;

/// A particle-wall-surface candidate; its history is the store's of the
/// same index ([`ContactStore::walls`]).
#[derive(Clone, Copy, Debug)]
pub struct WallCandidate {
    /// Storage index of the particle.
    pub particle: u32,
    /// Global id of the particle (the history key).
    pub id: u32,
    /// Index into `WallSet::analytic`.
    pub surface: u32,
}

/// Verlet lists and the contact store they refer into.
///
/// Built only by [`Self::build`], [`Self::build_with`] and
/// [`Self::append`], for the particles given: every index it holds is a
/// storage index below that count ([`Self::len`]), or a slot of its own
/// store; the force pass relies on both. From outside the crate the
/// lists are read only:
///
/// ```compile_fail
/// let mut nl = scree::neighbor::NeighborList::new(1e-3);
/// nl.pairs.push([u32::MAX, 0]);
/// ```
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// Skin (m): pairs closer than `R_i + R_j + skin` are listed.
    pub(crate) skin: f64,
    /// Pairs as storage indices, `[0]` the lower global id (body i):
    /// sorted by pair key, then those appended since the build
    /// ([`Self::append`]) in key order, so that each particle's pairs are
    /// in the order of their keys.
    pub(crate) pairs: Vec<[u32; 2]>,
    /// Slot in the store's pair region of each pair in contact,
    /// [`NO_SLOT`] otherwise.
    pub(crate) slot: Vec<u32>,
    /// The contacts' histories.
    pub(crate) contacts: ContactStore,
    /// Listed pairs of each particle (the force pass's cost model).
    pub(crate) pair_count: Vec<u32>,
    /// Wall candidates sorted by (particle storage index, surface).
    pub(crate) walls: Vec<WallCandidate>,
    /// For each particle, its slice of `walls`.
    pub(crate) wall_start: Vec<u32>,
    /// Mesh candidates sorted by (particle storage index, surface).
    pub(crate) meshes: Vec<MeshCandidate>,
    /// For each particle, its slice of `meshes`.
    pub(crate) mesh_start: Vec<u32>,
    /// The mesh candidates' triangles (indices into their meshes).
    pub(crate) mesh_tris: Vec<u32>,
    /// Positions at the last build, and of the particles appended since
    /// ([`Self::append`]) where they were placed.
    pub(crate) x_build: Vec<DVec3>,
    /// The particles of the last build in their cells, by their positions
    /// then: what [`Self::append`] and [`Self::for_each_near`] search.
    grid: CellGrid,
    /// The particles appended since, by the same cells.
    fresh: FxHashMap<[i64; 3], Vec<u32>>,
    /// Largest radius (m) and largest id of the particles listed.
    rmax: f64,
    max_id: Option<u32>,
    /// Wall angles and poses at the last build.
    angle_build: Vec<(f64, Pose)>,
    /// Number of builds so far.
    pub(crate) builds: u64,
    /// Which lists these are: unique to each build and each extension
    /// (over all lists of the process), so that what a force pass keeps of
    /// them ([`crate::forces::ForcePass`]) is never taken for another's.
    pub(crate) generation: u64,
    /// The generation these lists were extended from ([`Self::append`]).
    pub(crate) extended_from: Option<u64>,
}

/// A generation not given before.
fn next_generation() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl NeighborList {
    /// Empty lists of skin `skin` (m), built at the first step.
    pub fn new(skin: f64) -> Self {
        NeighborList {
            skin,
            ..Default::default()
        }
    }

    /// The skin (m).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Particles the lists were built (or extended) for.
    pub fn len(&self) -> usize {
        self.x_build.len()
    }

    /// True before the first build (or after [`Self::invalidate`]).
    pub fn is_empty(&self) -> bool {
        self.x_build.is_empty()
    }

    /// Number of builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Listed pairs as storage indices, `[0]` the lower global id (body
    /// i): sorted by pair key, then those appended since the build
    /// ([`Self::append`]) in key order, so that each particle's pairs are
    /// in the order of their keys.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// Slot in the store's pair region ([`ContactStore::pairs`]) of each
    /// listed pair in contact, [`NO_SLOT`] otherwise.
    pub fn slots(&self) -> &[u32] {
        &self.slot
    }

    /// The contact store.
    pub fn store(&self) -> &ContactStore {
        &self.contacts
    }

    /// Wall candidates sorted by (particle storage index, surface).
    pub fn walls(&self) -> &[WallCandidate] {
        &self.walls
    }

    /// Mesh candidates sorted by (particle storage index, surface).
    pub fn meshes(&self) -> &[MeshCandidate] {
        &self.meshes
    }

    /// The triangles of mesh candidate `c` (indices into its mesh).
    pub fn mesh_tris(&self, c: &MeshCandidate) -> &[u32] {
        &self.mesh_tris[c.tri_start as usize..(c.tri_start + c.tri_len) as usize]
    }

    /// Positions at the last build (empty before the first), for the
    /// drift to measure displacements against
    /// ([`crate::integrate::kick_drift`]).
    pub fn build_positions(&self) -> &[DVec3] {
        &self.x_build
    }

    /// True if nothing was built yet for `n` particles, or some particle
    /// moved more than half the skin since the last build (`moved2`: the
    /// largest squared displacement, m^2), or a wall surface did
    /// ([`crate::walls::Surface::moved_since`]).
    pub fn needs_rebuild(&self, moved2: f64, n: usize, walls: &WallSet) -> bool {
        if self.x_build.len() != n || self.angle_build.len() != walls.surface_count() {
            return true;
        }
        if moved2 > 0.25 * self.skin * self.skin {
            return true;
        }
        walls.moved_beyond(&self.angle_build, 0.5 * self.skin)
    }

    /// Rebuilds both lists, carrying every history over by key.
    pub fn build(&mut self, p: &Particles, walls: &WallSet) {
        let keys = self.contacts.pairs.started_keys();
        let old_walls = self.wall_histories();
        let old_meshes = self.mesh_histories();
        self.build_lists(p, walls, &keys, None, &old_walls);
        self.build_meshes(p, walls, &old_meshes);
    }

    /// Builds both lists. `old` are the keys of the pair histories to carry
    /// over, sorted, each with the index of its history: a slot of the
    /// store (`loaded` is `None`; the kept slots are permuted in place, with
    /// their constants) or an index into `loaded` (from a checkpoint);
    /// `old_walls` the wall-contact histories to carry over, sorted by key.
    ///
    /// The pair search and the wall queries run on the current rayon pool
    /// (a build comes every hundred steps or so and takes milliseconds, so
    /// the pool's wake-up does not matter here); the lists come out the
    /// same on any thread count: pairs sorted by key (keys are unique),
    /// wall candidates by particle, then surface.
    fn build_lists(
        &mut self,
        p: &Particles,
        walls: &WallSet,
        old: &[(u64, u32)],
        loaded: Option<&[History]>,
        old_walls: &[(u64, History)],
    ) {
        let n = p.len();
        // pieces of work for the pool: enough to balance, few enough to be cheap
        let chunk = n.div_ceil(8 * rayon::current_num_threads()).max(256);

        // particle pairs
        let rmax = p.radius.iter().cloned().fold(0.0, f64::max);
        let grid = CellGrid::build(&p.x, 2.0 * rmax + self.skin);
        self.rmax = rmax;
        self.max_id = p.id.iter().copied().max();
        let skin = self.skin;
        let mut found: Vec<(u64, [u32; 2])> = (0..n.div_ceil(chunk))
            .into_par_iter()
            .flat_map_iter(|c| {
                let mut out = Vec::new();
                for i in c * chunk..((c + 1) * chunk).min(n) {
                    let (xi, ri) = (p.x[i], p.radius[i]);
                    grid.for_each_ahead(i as u32, xi, |j| {
                        let j = j as usize;
                        let reach = ri + p.radius[j] + skin;
                        if (p.x[j] - xi).length_squared() < reach * reach {
                            let (a, b) = if p.id[i] < p.id[j] { (i, j) } else { (j, i) };
                            out.push((pair_key(p.id[a], p.id[b]), [a as u32, b as u32]));
                        }
                    });
                }
                out
            })
            .collect();
        // kept for appends and searches until the next build
        self.grid = grid;
        self.fresh.clear();
        // a small list is sorted on this thread: rayon's splitting cost more
        // than it saved on the drum's 5,651 pairs (230-330 us against
        // 135-185 us serially, one thread); the threshold is not tuned
        // (the long drum's 171,591 pairs stay parallel)
        if found.len() >= PAR_SORT_MIN {
            found.par_sort_unstable_by_key(|e| e.0);
        } else {
            found.sort_unstable_by_key(|e| e.0);
        }
        self.pairs.clear();
        self.pairs.extend(found.iter().map(|e| e.1));
        self.slot.clear();
        self.slot.resize(found.len(), NO_SLOT);
        // carry the histories over by a merge of the two key-sorted lists;
        // the live slots come out packed in key order
        let mut kept = Vec::with_capacity(old.len());
        let mut old = old.iter().peekable();
        for (k, &(key, _)) in found.iter().enumerate() {
            while old.next_if(|o| o.0 < key).is_some() {}
            if let Some(&(_, h)) = old.next_if(|o| o.0 == key) {
                self.slot[k] = kept.len() as u32;
                kept.push(h);
            }
        }
        match loaded {
            None => {
                self.contacts.pairs.permute(&kept);
            }
            Some(hist) => {
                self.contacts.pairs.clear();
                for (&(key, [a, b]), &s) in found.iter().zip(&self.slot) {
                    if s != NO_SLOT {
                        let h = hist[kept[s as usize] as usize];
                        let pc = pair_const((&p.radius, &p.mass, &p.inertia), a, b);
                        self.contacts.pairs.push(key, h, pc);
                    }
                }
            }
        }
        drop(found);

        // listed pairs per particle (the force pass's cost model)
        self.pair_count.clear();
        self.pair_count.resize(n, 0);
        for pr in &self.pairs {
            self.pair_count[pr[0] as usize] += 1;
            self.pair_count[pr[1] as usize] += 1;
        }

        // wall candidates
        let cands: Vec<(u32, u32)> = (0..n.div_ceil(chunk))
            .into_par_iter()
            .flat_map_iter(|c| {
                let mut out = Vec::new();
                for k in c * chunk..((c + 1) * chunk).min(n) {
                    out.extend(wall_hits(walls, p.x[k], p.radius[k], skin).map(|s| (k as u32, s)));
                }
                out
            })
            .collect();
        self.walls.clear();
        self.contacts.walls.clear();
        self.wall_start.clear();
        self.wall_start.resize(n + 1, 0);
        for &(k, s) in &cands {
            let id = p.id[k as usize];
            let hist = old_walls
                .binary_search_by_key(&wall_key(id, s), |e| e.0)
                .map_or_else(|_| History::default(), |i| old_walls[i].1);
            self.push_wall(k, id, s, hist);
        }
        for k in 0..n {
            self.wall_start[k + 1] += self.wall_start[k];
        }

        self.x_build.clear();
        self.x_build.extend_from_slice(&p.x);
        self.angle_build = walls.poses();
        self.builds += 1;
        self.generation = next_generation();
        self.extended_from = None;
    }

    /// Forces the next [`Self::needs_rebuild`] to say yes (after re-ordering).
    pub fn invalidate(&mut self) {
        self.x_build.clear();
    }

    /// Builds both lists from scratch with the given histories (by key:
    /// [`pair_key`] for pairs, [`wall_key`] for wall contacts), as when
    /// resuming from a checkpoint. Histories whose pair or wall contact is
    /// not a candidate are dropped, like in [`Self::build`].
    pub fn build_with(
        &mut self,
        p: &Particles,
        walls: &WallSet,
        pair_hist: &[(u64, History)],
        wall_hist: &[(u64, History)],
        mesh_hist: &[MeshHistory],
    ) {
        let mut keys: Vec<(u64, u32)> = (pair_hist.iter().enumerate())
            .map(|(k, e)| (e.0, k as u32))
            .collect();
        keys.sort_unstable();
        let hist: Vec<History> = pair_hist.iter().map(|e| e.1).collect();
        let mut old_walls = wall_hist.to_vec();
        old_walls.sort_unstable_by_key(|e| e.0);
        self.build_lists(p, walls, &keys, Some(&hist), &old_walls);
        let mut old_meshes = mesh_hist.to_vec();
        old_meshes.sort_unstable_by_key(|e| (e.0, e.1));
        self.build_meshes(p, walls, &old_meshes);
    }

    /// Builds the mesh candidates: per particle and active mesh surface,
    /// the triangles within `radius + skin` (in the mesh's frame), with
    /// the histories of `old` (sorted by key and slot) carried over.
    fn build_meshes(&mut self, p: &Particles, walls: &WallSet, old: &[MeshHistory]) {
        let n = p.len();
        self.meshes.clear();
        self.contacts.meshes.clear();
        self.mesh_tris.clear();
        self.mesh_start.clear();
        self.mesh_start.resize(n + 1, 0);
        let surfaces = mesh_surfaces(walls);
        if !surfaces.is_empty() {
            let chunk = n.div_ceil(8 * rayon::current_num_threads()).max(256);
            let skin = self.skin;
            // per chunk: (particle, surface, triangle count) and the triangles
            let found: Vec<ChunkMeshes> = (0..n.div_ceil(chunk))
                .into_par_iter()
                .map(|c| {
                    let (mut out, mut tris) = (Vec::new(), Vec::new());
                    for k in c * chunk..((c + 1) * chunk).min(n) {
                        let reach = p.radius[k] + skin;
                        mesh_hits(&surfaces, k as u32, p.x[k], reach, (&mut out, &mut tris));
                    }
                    (out, tris)
                })
                .collect();
            for chunk in found {
                self.push_meshes(p, old, chunk);
            }
        }
        for k in 0..n {
            self.mesh_start[k + 1] += self.mesh_start[k];
        }
    }

    /// Appends a wall candidate of particle `k` (storage index, id `id`)
    /// and counts it in `wall_start[k + 1]`.
    fn push_wall(&mut self, k: u32, id: u32, surface: u32, hist: History) {
        self.walls.push(WallCandidate {
            particle: k,
            id,
            surface,
        });
        self.contacts.walls.push(hist);
        self.wall_start[k as usize + 1] += 1;
    }

    /// Appends mesh candidates with the histories of `old` (sorted by key
    /// and slot), each counted in `mesh_start[particle + 1]`.
    fn push_meshes(&mut self, p: &Particles, old: &[MeshHistory], (cands, tris): ChunkMeshes) {
        let mut at = 0usize;
        for (k, s, len) in cands {
            let id = p.id[k as usize];
            let slots = mesh::slots_of(old, wall_key(id, s));
            self.meshes.push(MeshCandidate {
                particle: k,
                id,
                surface: s,
                tri_start: (self.mesh_tris.len() + at) as u32,
                tri_len: len,
                live: slots.live(),
            });
            self.contacts.meshes.push(slots);
            at += len as usize;
            self.mesh_start[k as usize + 1] += 1;
        }
        self.mesh_tris.extend_from_slice(&tris);
    }

    /// Bytes held by the lists and the contact store (capacity).
    pub fn bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        b(&self.pairs)
            + b(&self.slot)
            + self.contacts.bytes()
            + b(&self.pair_count)
            + b(&self.grid.start)
            + b(&self.grid.items)
            + self.fresh.capacity() * size_of::<([i64; 3], Vec<u32>)>()
            + b(&self.walls)
            + b(&self.wall_start)
            + b(&self.meshes)
            + b(&self.mesh_start)
            + b(&self.mesh_tris)
            + b(&self.x_build)
            + b(&self.angle_build)
    }
}

/// One chunk's mesh candidates, `(particle, surface, triangle count)`,
/// and their triangles in that order.
type ChunkMeshes = (Vec<(u32, u32, u32)>, Vec<u32>);

/// The active analytic surfaces (indices into `WallSet::analytic`)
/// within `margin` (m) of a sphere of radius `r` at `x`, in surface order.
fn wall_hits(walls: &WallSet, x: DVec3, r: f64, margin: f64) -> impl Iterator<Item = u32> + '_ {
    (walls.analytic.iter().enumerate())
        .filter(move |(_, s)| s.active && s.shape.hit(x, r, margin).is_some())
        .map(|(s, _)| s as u32)
}

/// The active mesh surfaces (indices into `WallSet::meshes`) with their
/// meshes.
fn mesh_surfaces(walls: &WallSet) -> Vec<(u32, MeshShapeRef<'_>)> {
    (walls.meshes.iter().enumerate())
        .filter(|(_, s)| s.active)
        .map(|(k, s)| (k as u32, &s.shape))
        .collect()
}

/// Particle `k`'s mesh candidates at `x`: per surface of `surfaces`
/// with triangles within `reach` (m), `(k, surface, triangle count)`
/// pushed to `out` and the triangles to `tris`.
fn mesh_hits(
    surfaces: &[(u32, MeshShapeRef)],
    k: u32,
    x: DVec3,
    reach: f64,
    (out, tris): (&mut Vec<(u32, u32, u32)>, &mut Vec<u32>),
) {
    for &(s, m) in surfaces {
        let mesh = &m.mesh;
        let xb = m.to_mesh(x);
        if (xb - m.center).length() >= m.radius + reach {
            continue;
        }
        let before = tris.len();
        mesh.near(xb, reach, tris);
        if tris.len() > before {
            out.push((k, s, (tris.len() - before) as u32));
        }
    }
}

/// A mesh surface's triangles in their pose.
type MeshShapeRef<'a> = &'a crate::walls::MeshShape;

/// Constants of the pair of storage indices `a`, `b`, from the radius,
/// mass and inertia arrays.
#[inline]
pub fn pair_const((r, m, inertia): (&[f64], &[f64], &[f64]), a: u32, b: u32) -> PairConst {
    let (a, b) = (a as usize, b as usize);
    PairConst::new((r[a], m[a], inertia[a]), (r[b], m[b], inertia[b]))
}
