//! Lists extended, between builds, by the particles appended to storage
//! (an inflow's), at a cost in proportion to what is appended: the new
//! particles are searched for in the cell grid of the last build (widened
//! by how far its particles have moved since) and among those appended
//! since, and their pairs, wall and mesh candidates are added at the ends
//! of the lists.
//!
//! **Same forces as a build.** A new particle's id is above every listed
//! one, so each of its pairs sorts, among the pairs of either body, after
//! every pair listed before: appended in key order, the pairs of each
//! particle stay in the order of their keys, the order in which the force
//! pass adds them ([`crate::forces`]). Its wall and mesh candidates come
//! after those of every listed particle, as their storage does. The lists
//! hold every pair and wall contact that can touch before the next build,
//! as a build's do, so a step sums the same contributions in the same
//! order: the same bits as with the lists built anew.
//!
//! **Reach.** A pair is listed if its gap now is below the skin plus
//! `moved`, the largest displacement of a listed particle since it was
//! listed. Until the next build, when a particle has moved half the skin
//! from where it was listed, an old body moves at most `skin / 2 + moved`
//! from where it is now, the new one at most `skin / 2`, so the pair
//! cannot touch unlisted. Walls move up to half the skin from their pose
//! at the build, so up to a skin from where they are now: a new
//! particle's wall and mesh candidates are those within two skins.

use super::{NO_SLOT, NeighborList, mesh_hits, mesh_surfaces, wall_hits};
use crate::contact::History;
use crate::contact::history::pair_key;
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;

impl NeighborList {
    /// Lists the particles appended to storage since the lists were built
    /// or last extended (storage up to them unchanged but for the motion of
    /// its particles), with every particle and wall they may touch before
    /// the next build; `moved` (m) is the largest displacement of a listed
    /// particle since it was listed (the drift's measure,
    /// [`Self::build_positions`]). Returns false, changing nothing, where
    /// the lists cannot be extended (build them instead): none built, or
    /// an appended id not above every listed one.
    // not inlined: it comes rarely, and its cost shows in profiles by name
    #[inline(never)]
    pub fn append(&mut self, p: &Particles, walls: &WallSet, moved: f64) -> bool {
        let (from, n) = (self.x_build.len(), p.len());
        let above = |id: u32| self.max_id.is_none_or(|m| id > m);
        if self.builds == 0
            || from > n
            || self.pair_count.len() != from
            || !moved.is_finite()
            || !p.id[from..].iter().all(|&id| above(id))
        {
            return false;
        }
        let rmax = p.radius[from..].iter().copied().fold(self.rmax, f64::max);
        let skin = self.skin;
        let mut found: Vec<(u64, [u32; 2])> = Vec::new();
        for k in from..n {
            let (xk, rk) = (p.x[k], p.radius[k]);
            let mut test = |j: u32| {
                let j = j as usize;
                let cut = rk + p.radius[j] + skin + moved;
                if (p.x[j] - xk).length_squared() < cut * cut {
                    // j was listed before k: the lower id
                    found.push((pair_key(p.id[j], p.id[k]), [j as u32, k as u32]));
                }
            };
            // where a partner was listed: within `moved` of where it is
            let reach = DVec3::splat(rk + rmax + skin + 2.0 * moved);
            self.grid.for_each_in_box(xk - reach, xk + reach, &mut test);
            self.for_each_fresh(xk - reach, xk + reach, &mut test);
            self.fresh
                .entry(self.cell_of(xk))
                .or_default()
                .push(k as u32);
        }
        found.sort_unstable_by_key(|e| e.0);
        self.pair_count.resize(n, 0);
        for &(_, [a, b]) in &found {
            self.pair_count[a as usize] += 1;
            self.pair_count[b as usize] += 1;
        }
        self.pairs.extend(found.iter().map(|e| e.1));
        self.slot.resize(self.pairs.len(), NO_SLOT);

        // wall and mesh candidates, in storage order after every listed one's
        self.wall_start.resize(n + 1, 0);
        self.mesh_start.resize(n + 1, 0);
        let surfaces = mesh_surfaces(walls);
        let (mut meshes, mut tris) = (Vec::new(), Vec::new());
        for k in from..n {
            let (x, r) = (p.x[k], p.radius[k]);
            for s in wall_hits(walls, x, r, 2.0 * skin) {
                self.push_wall(k as u32, p.id[k], s, History::default());
            }
            mesh_hits(
                &surfaces,
                k as u32,
                x,
                r + 2.0 * skin,
                (&mut meshes, &mut tris),
            );
        }
        self.push_meshes(p, &[], (meshes, tris));
        for k in from..n {
            self.wall_start[k + 1] += self.wall_start[k];
            self.mesh_start[k + 1] += self.mesh_start[k];
        }

        self.x_build.extend_from_slice(&p.x[from..]);
        self.rmax = rmax;
        self.max_id = p.id[from..].iter().copied().max().or(self.max_id);
        self.extended_from = Some(self.generation);
        self.generation = super::next_generation();
        true
    }

    /// Calls `f` with the storage index of every listed particle (those
    /// appended since the build too) that may be in the box `lo..hi` (m)
    /// now, if no listed particle has moved more than `moved` (m) since it
    /// was listed; some outside the box come too. Storage must be as
    /// listed. Nothing before the first build.
    pub fn for_each_near(&self, lo: DVec3, hi: DVec3, moved: f64, mut f: impl FnMut(u32)) {
        let m = DVec3::splat(moved);
        self.grid.for_each_in_box(lo - m, hi + m, &mut f);
        self.for_each_fresh(lo - m, hi + m, &mut f);
    }

    /// Calls `f` with the particles appended since the build whose
    /// listed position is in a cell that meets the box `lo..hi` (m).
    fn for_each_fresh(&self, lo: DVec3, hi: DVec3, f: &mut impl FnMut(u32)) {
        if self.fresh.is_empty() {
            return;
        }
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        let cells = (0..3).map(|d| (b[d] - a[d] + 1) as f64).product::<f64>();
        if cells > self.fresh.len() as f64 {
            // fewer cells held than in the box: look at each
            let inside = |c: &[i64; 3]| (0..3).all(|d| a[d] <= c[d] && c[d] <= b[d]);
            for (_, list) in self.fresh.iter().filter(|(c, _)| inside(c)) {
                list.iter().for_each(|&k| f(k));
            }
            return;
        }
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    if let Some(list) = self.fresh.get(&[x, y, z]) {
                        list.iter().for_each(|&k| f(k));
                    }
                }
            }
        }
    }

    /// The cell of the build's grid that holds `x` (m), unbounded.
    fn cell_of(&self, x: DVec3) -> [i64; 3] {
        let c = ((x - self.grid.origin) / self.grid.cell).floor();
        [c.x as i64, c.y as i64, c.z as i64]
    }
}
