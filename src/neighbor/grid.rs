//! Uniform cell grid over the particles' bounding box (cell-linked lists).

use glam::DVec3;

/// Particles binned into cubic cells, stored as a counting sort.
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    /// The grid's lowest corner (m).
    pub origin: DVec3,
    /// Cell edge length (m).
    pub cell: f64,
    /// Cells along x, y and z.
    pub dims: [usize; 3],
    /// `start[c]..start[c + 1]` indexes `items` for cell `c`.
    pub start: Vec<u32>,
    /// Storage indices sorted by cell.
    pub items: Vec<u32>,
}

impl CellGrid {
    /// Bins `x` into cells at least `min_cell` (m) wide; the cell is widened
    /// when needed so that there are at most `4 len + 64` cells.
    pub fn build(x: &[DVec3], min_cell: f64) -> Self {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in x {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if x.is_empty() {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        let ext = (hi - lo).max(DVec3::splat(min_cell));
        let max_cells = (4 * x.len() + 64) as f64;
        let mut cell = min_cell.max(1e-12);
        while (ext.x / cell).ceil() * (ext.y / cell).ceil() * (ext.z / cell).ceil() > max_cells {
            cell *= 1.26;
        }
        let dims = [
            ((ext.x / cell).floor() as usize + 1),
            ((ext.y / cell).floor() as usize + 1),
            ((ext.z / cell).floor() as usize + 1),
        ];
        let ncell = dims[0] * dims[1] * dims[2];
        let mut grid = CellGrid {
            origin: lo,
            cell,
            dims,
            start: vec![0; ncell + 1],
            items: vec![0; x.len()],
        };
        let ids: Vec<usize> = x.iter().map(|p| grid.cell_index(*p)).collect();
        for &c in &ids {
            grid.start[c + 1] += 1;
        }
        for c in 0..ncell {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (k, &c) in ids.iter().enumerate() {
            grid.items[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
        grid
    }

    /// The cell coordinates of `p` (m), clamped into the grid.
    #[inline]
    pub fn coords(&self, p: DVec3) -> [usize; 3] {
        let r = (p - self.origin) / self.cell;
        [
            (r.x.max(0.0) as usize).min(self.dims[0] - 1),
            (r.y.max(0.0) as usize).min(self.dims[1] - 1),
            (r.z.max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    /// A cell order whose slowest axis is the grid's longest side (then the
    /// middle one, then the shortest): contiguous ranges of it are slabs
    /// across the longest side, so splitting storage in this order into
    /// thread ranges cuts the bed across its smallest cross-section.
    pub fn slab_index(&self, p: DVec3) -> usize {
        let c = self.coords(p);
        let mut axes = [0, 1, 2];
        // stable: on ties z stays slowest, as in `cell_index`
        axes.sort_by_key(|&a| self.dims[a]);
        let [fast, mid, slow] = axes;
        (c[slow] * self.dims[mid] + c[mid]) * self.dims[fast] + c[fast]
    }

    /// The index of `p`'s cell, x fastest, z slowest.
    #[inline]
    pub fn cell_index(&self, p: DVec3) -> usize {
        let c = self.coords(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `f` with every storage index in the 27 cells around `p`: the
    /// full stencil, the reference [`Self::for_each_ahead`] is tested
    /// against (the list build uses the half).
    #[cfg(test)]
    fn for_each_near(&self, p: DVec3, mut f: impl FnMut(u32)) {
        let c = self.coords(p);
        for z in c[2].saturating_sub(1)..=(c[2] + 1).min(self.dims[2] - 1) {
            for y in c[1].saturating_sub(1)..=(c[1] + 1).min(self.dims[1] - 1) {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let x0 = row + c[0].saturating_sub(1);
                let x1 = row + (c[0] + 1).min(self.dims[0] - 1);
                for &k in &self.items[self.start[x0] as usize..self.start[x1 + 1] as usize] {
                    f(k);
                }
            }
        }
    }

    /// Calls `f` with every storage index binned in a cell that meets the
    /// box `lo..hi` (m); points beyond the grid fall in its edge cells.
    pub fn for_each_in_box(&self, lo: DVec3, hi: DVec3, mut f: impl FnMut(u32)) {
        if self.items.is_empty() {
            return;
        }
        let (a, b) = (self.coords(lo), self.coords(hi));
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let (s, e) = (self.start[row + a[0]], self.start[row + b[0] + 1]);
                self.items[s as usize..e as usize]
                    .iter()
                    .for_each(|&k| f(k));
            }
        }
    }

    /// Calls `f` with every storage index `j` that makes a pair with `i`
    /// (at `p`) in the half stencil: `j > i` in `i`'s own cell, and every
    /// item of the 13 neighbour cells ahead of it in cell order (the cell
    /// after it in its row, the three in the next row, the nine in the next
    /// layer). Over all `i`, each pair of items in the same or adjacent
    /// cells comes once, as the full 27-cell stencil with `j > i` gives it,
    /// for half the items visited.
    #[inline]
    pub fn for_each_ahead(&self, i: u32, p: DVec3, mut f: impl FnMut(u32)) {
        let c = self.coords(p);
        let [nx, ny, nz] = self.dims;
        let cell = (c[2] * ny + c[1]) * nx + c[0];
        let (x0, x1) = (c[0].saturating_sub(1), (c[0] + 1).min(nx - 1));
        let items =
            |a: usize, b: usize| &self.items[self.start[a] as usize..self.start[b] as usize];
        for &j in items(cell, cell + 1) {
            if j > i {
                f(j);
            }
        }
        if c[0] + 1 < nx {
            items(cell + 1, cell + 2).iter().for_each(|&j| f(j));
        }
        let mut row = |z: usize, y: usize| {
            let row = (z * ny + y) * nx;
            items(row + x0, row + x1 + 1).iter().for_each(|&j| f(j));
        };
        // the row ahead in this layer, then the three rows of the next layer
        if c[1] + 1 < ny {
            row(c[2], c[1] + 1);
        }
        if c[2] + 1 < nz {
            for y in c[1].saturating_sub(1)..=(c[1] + 1).min(ny - 1) {
                row(c[2] + 1, y);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_order_runs_along_the_longest_side() {
        // a bed 1 m long in y, 0.1 m in x and z: y varies slowest
        let x: Vec<DVec3> = (0..200)
            .map(|k| {
                let s = k as f64;
                DVec3::new(
                    0.1 * (s * 0.37).fract(),
                    s / 200.0,
                    0.1 * (s * 0.73).fract(),
                )
            })
            .collect();
        let g = CellGrid::build(&x, 0.02);
        assert!(g.dims[1] > g.dims[0] && g.dims[1] > g.dims[2]);
        let mut order: Vec<usize> = (0..x.len()).collect();
        order.sort_by_key(|&k| g.slab_index(x[k]));
        let cy: Vec<usize> = order.iter().map(|&k| g.coords(x[k])[1]).collect();
        assert!(cy.windows(2).all(|w| w[0] <= w[1]), "y cells not slowest");
        // cell_index keeps z slowest, which here would cut along the bed
        order.sort_by_key(|&k| g.cell_index(x[k]));
        let cy: Vec<usize> = order.iter().map(|&k| g.coords(x[k])[1]).collect();
        assert!(!cy.windows(2).all(|w| w[0] <= w[1]));
        // a cube: the same order as cell_index
        let c: Vec<DVec3> = (0..64)
            .map(|k| DVec3::new((k % 4) as f64, (k / 4 % 4) as f64, (k / 16) as f64) * 0.1)
            .collect();
        let g = CellGrid::build(&c, 0.1);
        assert!(c.iter().all(|&p| g.slab_index(p) == g.cell_index(p)));
    }

    /// The half stencil gives every pair of the full one once, and no other.
    #[test]
    fn the_half_stencil_finds_each_pair_of_the_full_one_once() {
        use rand::{RngExt, SeedableRng};
        // a dense clump, a thin sheet and scattered points: cells at every
        // face, edge and corner of the grid
        for (seed, ext) in [
            (1, [0.1, 0.1, 0.1]),
            (2, [0.5, 0.03, 0.2]),
            (3, [1.0, 1.0, 0.01]),
        ] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let x: Vec<DVec3> = (0..800)
                .map(|_| {
                    DVec3::new(
                        rng.random_range(0.0..ext[0]),
                        rng.random_range(0.0..ext[1]),
                        rng.random_range(0.0..ext[2]),
                    )
                })
                .collect();
            let g = CellGrid::build(&x, 0.02);
            let (mut full, mut half) = (Vec::new(), Vec::new());
            for (i, &p) in x.iter().enumerate() {
                let i = i as u32;
                g.for_each_near(p, |j| {
                    if j > i {
                        full.push((i, j));
                    }
                });
                g.for_each_ahead(i, p, |j| half.push((i.min(j), i.max(j))));
            }
            let n = half.len();
            full.sort_unstable();
            half.sort_unstable();
            half.dedup();
            assert_eq!(half.len(), n, "a pair came twice");
            assert!(full.len() > 1000, "too few pairs to test: {}", full.len());
            assert_eq!(full, half);
        }
    }
}
