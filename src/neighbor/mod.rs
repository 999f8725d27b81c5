//! Neighbour search: Verlet lists with a skin, built from a cell grid, for
//! particle pairs and for particle-wall candidates; and the contact
//! histories they carry, keyed by global ids so that they survive rebuilds
//! and particle re-ordering.

pub mod grid;
pub mod store;

use crate::contact::history::{pair_key, wall_key};
use crate::contact::{History, PairConst};
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;
use std::collections::HashMap;

pub use grid::CellGrid;
pub use store::{NO_SLOT, PairStore};

/// A particle-wall-surface candidate with its history.
#[derive(Clone, Copy, Debug)]
pub struct WallCandidate {
    /// Storage index of the particle.
    pub particle: u32,
    /// Global id of the particle (the history key).
    pub id: u32,
    /// Index into `WallSet::surfaces`.
    pub surface: u32,
    pub hist: History,
    /// In contact at the last force evaluation.
    pub touching: bool,
    /// Force on the wall (N) at the last evaluation.
    pub force: DVec3,
    /// Torque on the wall about its reference point (N m) at the last evaluation.
    pub torque: DVec3,
}

/// Verlet lists and their contact histories.
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// Skin (m): pairs closer than `R_i + R_j + skin` are listed.
    pub skin: f64,
    /// Pairs as storage indices, sorted by pair key; `[0]` is the lower
    /// global id (body i).
    pub pairs: Vec<[u32; 2]>,
    /// Slot in `store` of each pair in contact, [`NO_SLOT`] otherwise.
    pub slot: Vec<u32>,
    /// Histories and constants of the pairs in contact.
    pub store: PairStore,
    /// For each particle, `inc_start[k]..inc_start[k + 1]` indexes `incident`.
    pub inc_start: Vec<u32>,
    /// Incident pairs of each particle, sorted by the partner's global id:
    /// `pair << 1 | side` (side 1 when the particle is body j).
    pub incident: Vec<u32>,
    /// Wall candidates sorted by (particle storage index, surface).
    pub walls: Vec<WallCandidate>,
    /// For each particle, its slice of `walls`.
    pub wall_start: Vec<u32>,
    /// Positions at the last build.
    x_build: Vec<DVec3>,
    /// Wall angles at the last build.
    angle_build: Vec<f64>,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighborList {
    pub fn new(skin: f64) -> Self {
        NeighborList {
            skin,
            ..Default::default()
        }
    }

    /// True if some particle or non-invariant wall surface moved more than
    /// half the skin since the last build, or nothing was built yet.
    pub fn needs_rebuild(&self, p: &Particles, walls: &WallSet) -> bool {
        if self.x_build.len() != p.len() || self.angle_build.len() != walls.surfaces.len() {
            return true;
        }
        let half2 = 0.25 * self.skin * self.skin;
        if p.x
            .iter()
            .zip(&self.x_build)
            .any(|(a, b)| (*a - *b).length_squared() > half2)
        {
            return true;
        }
        walls
            .surfaces
            .iter()
            .zip(&self.angle_build)
            .any(|(s, a)| !s.invariant && (s.angle - a).abs() * s.reach > 0.5 * self.skin)
    }

    /// Rebuilds both lists, carrying every history over by key.
    pub fn build(&mut self, p: &Particles, walls: &WallSet) {
        let old = self.store.started_by_key();
        let old_walls: HashMap<u64, History> = self
            .walls
            .iter()
            .filter(|c| c.hist.started)
            .map(|c| (wall_key(c.id, c.surface), c.hist))
            .collect();
        self.build_lists(p, walls, &old, &old_walls);
    }

    /// Builds both lists; `old` are pair histories sorted by key.
    fn build_lists(
        &mut self,
        p: &Particles,
        walls: &WallSet,
        old: &[(u64, History)],
        old_walls: &HashMap<u64, History>,
    ) {
        let n = p.len();

        // particle pairs
        let rmax = p.radius.iter().cloned().fold(0.0, f64::max);
        let grid = CellGrid::build(&p.x, 2.0 * rmax + self.skin);
        let mut found: Vec<(u64, [u32; 2])> = Vec::new();
        for i in 0..n {
            let (xi, ri) = (p.x[i], p.radius[i]);
            grid.for_each_near(xi, |j| {
                let j = j as usize;
                if j <= i {
                    return;
                }
                let reach = ri + p.radius[j] + self.skin;
                if (p.x[j] - xi).length_squared() < reach * reach {
                    let (a, b) = if p.id[i] < p.id[j] { (i, j) } else { (j, i) };
                    found.push((pair_key(p.id[a], p.id[b]), [a as u32, b as u32]));
                }
            });
        }
        drop(grid);
        found.sort_unstable_by_key(|e| e.0);
        self.pairs.clear();
        self.pairs.extend(found.iter().map(|e| e.1));
        self.slot.clear();
        self.slot.resize(found.len(), NO_SLOT);
        // carry the histories over by a merge of the two key-sorted lists;
        // the live slots come out packed in key order
        self.store.clear();
        let mut old = old.iter().peekable();
        for (k, &(key, [a, b])) in found.iter().enumerate() {
            while old.next_if(|o| o.0 < key).is_some() {}
            if let Some(&(_, h)) = old.next_if(|o| o.0 == key) {
                self.slot[k] =
                    self.store
                        .push(key, h, pair_const((&p.radius, &p.mass, &p.inertia), a, b));
            }
        }
        drop(found);

        // incidence, sorted by partner id
        let mut count = vec![0u32; n + 1];
        for pr in &self.pairs {
            count[pr[0] as usize + 1] += 1;
            count[pr[1] as usize + 1] += 1;
        }
        for k in 0..n {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        self.incident = vec![0; 2 * self.pairs.len()];
        for (k, pr) in self.pairs.iter().enumerate() {
            for (side, &me) in pr.iter().enumerate() {
                let me = me as usize;
                self.incident[fill[me] as usize] = ((k as u32) << 1) | side as u32;
                fill[me] += 1;
            }
        }
        let pairs = &self.pairs;
        for k in 0..n {
            let seg = &mut self.incident[count[k] as usize..count[k + 1] as usize];
            seg.sort_unstable_by_key(|&e| {
                let pr = pairs[(e >> 1) as usize];
                p.id[pr[1 - (e & 1) as usize] as usize]
            });
        }
        self.inc_start = count;

        // wall candidates
        self.walls.clear();
        self.wall_start = vec![0; n + 1];
        for k in 0..n {
            for (s, surf) in walls.surfaces.iter().enumerate() {
                if surf.active && surf.shape.hit(p.x[k], p.radius[k], self.skin).is_some() {
                    let hist = old_walls
                        .get(&wall_key(p.id[k], s as u32))
                        .copied()
                        .unwrap_or_default();
                    self.walls.push(WallCandidate {
                        particle: k as u32,
                        id: p.id[k],
                        surface: s as u32,
                        hist,
                        touching: false,
                        force: DVec3::ZERO,
                        torque: DVec3::ZERO,
                    });
                }
            }
            self.wall_start[k + 1] = self.walls.len() as u32;
        }

        self.x_build = p.x.clone();
        self.angle_build = walls.surfaces.iter().map(|s| s.angle).collect();
        self.builds += 1;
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
    ) {
        let mut pairs = pair_hist.to_vec();
        pairs.sort_by_key(|e| e.0);
        let old_walls: HashMap<u64, History> = wall_hist.iter().copied().collect();
        self.build_lists(p, walls, &pairs, &old_walls);
    }

    /// The started histories by key, sorted: `(pairs, wall contacts)`, for checkpoints.
    #[allow(clippy::type_complexity)]
    pub fn histories(&self) -> (Vec<(u64, History)>, Vec<(u64, History)>) {
        let mut w: Vec<(u64, History)> = self
            .walls
            .iter()
            .filter(|c| c.hist.started)
            .map(|c| (wall_key(c.id, c.surface), c.hist))
            .collect();
        w.sort_unstable_by_key(|e| e.0);
        (self.store.started_by_key(), w)
    }

    /// Bytes held by the lists and the contact store (capacity).
    pub fn bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        b(&self.pairs)
            + b(&self.slot)
            + self.store.bytes()
            + b(&self.inc_start)
            + b(&self.incident)
            + b(&self.walls)
            + b(&self.wall_start)
            + b(&self.x_build)
            + b(&self.angle_build)
    }
}

/// Constants of the pair of storage indices `a`, `b`, from the radius,
/// mass and inertia arrays.
#[inline]
pub fn pair_const((r, m, inertia): (&[f64], &[f64], &[f64]), a: u32, b: u32) -> PairConst {
    let (a, b) = (a as usize, b as usize);
    PairConst::new((r[a], m[a], inertia[a]), (r[b], m[b], inertia[b]))
}
