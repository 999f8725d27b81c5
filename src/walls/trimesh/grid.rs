//! A uniform grid of triangles over the mesh's bounding box, for
//! [`TriMesh::near`].

use super::TriMesh;
use super::closest::distance_squared;
use glam::DVec3;

/// Cells of side `h` (m) from `min`; each triangle is listed in every cell its
/// bounding box overlaps. Compressed rows: the triangles of cell `c` are
/// `cell_tris[cell_start[c]..cell_start[c + 1]]`, ascending.
#[derive(Clone, Debug, Default)]
pub(crate) struct Grid {
    min: DVec3,
    max: DVec3,
    inv_h: f64,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    cell_tris: Vec<u32>,
    /// Bounding box of each triangle (m): a cheap lower bound on its distance,
    /// stored contiguously so that rejecting a candidate costs one cache line.
    tri_box: Vec<[DVec3; 2]>,
}

/// Most cells per axis, so that indices stay small whatever the aspect ratio.
const MAX_DIM: f64 = (1u32 << 20) as f64;

impl Grid {
    /// Builds the grid for triangles `tris` over `vertices` with box `[min, max]` (m).
    ///
    /// The cell side starts at the mean edge length (a triangle then spans
    /// about one cell, so a query of a particle's size visits a handful of
    /// cells and triangles) and grows until there are at most `4 n + 8` cells
    /// and `64 n + 4096` cell entries, which bounds memory for meshes with a
    /// few large and many small triangles or with long slivers.
    pub(crate) fn build(vertices: &[DVec3], tris: &[[u32; 3]], min: DVec3, max: DVec3) -> Grid {
        let n = tris.len();
        let mut sum = 0.0;
        for t in tris {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            sum += (b - a).length() + (c - b).length() + (a - c).length();
        }
        let ext = max - min;
        let diag = ext.length();
        let mut h = if n > 0 { sum / (3 * n) as f64 } else { diag };
        if !h.is_finite() || h <= 0.0 {
            h = diag.max(1.0);
        }
        let mut tri_box = Vec::with_capacity(n);
        for t in tris {
            let p = t.map(|i| vertices[i as usize]);
            tri_box.push([p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2])]);
        }
        let cap = (4 * n + 8) as f64;
        let budget = 64 * n as u64 + 4096;
        let dims_for = |h: f64| -> [f64; 3] {
            let d = |e: f64| (e / h).ceil().clamp(1.0, MAX_DIM);
            [d(ext.x), d(ext.y), d(ext.z)]
        };
        let mut g = Grid {
            min,
            max,
            ..Grid::default()
        };
        loop {
            let d = dims_for(h);
            g.dims = d.map(|v| v as usize);
            g.inv_h = 1.0 / h;
            // Few enough cells, and few enough entries: long slivers spanning
            // many cells would otherwise blow up the lists (and overflow u32).
            if d[0] * d[1] * d[2] <= cap {
                let entries: u64 = tri_box
                    .iter()
                    .map(|[lo, hi]| {
                        let (a, b) = (g.cell_of(*lo), g.cell_of(*hi));
                        (0..3).map(|k| (b[k] - a[k] + 1) as u64).product::<u64>()
                    })
                    .sum();
                if entries <= budget || g.dims == [1, 1, 1] {
                    break;
                }
            }
            h *= 1.25;
        }
        let cells = g.dims[0] * g.dims[1] * g.dims[2];
        g.cell_start = vec![0; cells + 1];
        g.tri_box = tri_box;
        // Two passes: count, then fill, so the rows come out in ascending order.
        for pass in 0..2 {
            let mut fill = g.cell_start.clone();
            for ti in 0..n {
                let [lo, hi] = g.tri_box[ti];
                let (a, b) = (g.cell_of(lo), g.cell_of(hi));
                for iz in a[2]..=b[2] {
                    for iy in a[1]..=b[1] {
                        for ix in a[0]..=b[0] {
                            let c = g.index(ix, iy, iz);
                            if pass == 0 {
                                g.cell_start[c + 1] += 1;
                            } else {
                                g.cell_tris[fill[c] as usize] = ti as u32;
                                fill[c] += 1;
                            }
                        }
                    }
                }
            }
            if pass == 0 {
                for c in 0..cells {
                    g.cell_start[c + 1] += g.cell_start[c];
                }
                g.cell_tris = vec![0; g.cell_start[cells] as usize];
            }
        }
        g
    }

    #[inline]
    fn index(&self, ix: usize, iy: usize, iz: usize) -> usize {
        ix + self.dims[0] * (iy + self.dims[1] * iz)
    }

    /// Cell containing `p` (m), clamped to the grid; safe for any finite or
    /// infinite `p` (the clamp happens in floating point, before the cast).
    #[inline]
    fn cell_of(&self, p: DVec3) -> [usize; 3] {
        let f = (p - self.min) * self.inv_h;
        let c = |v: f64, n: usize| v.floor().clamp(0.0, (n - 1) as f64) as usize;
        [
            c(f.x, self.dims[0]),
            c(f.y, self.dims[1]),
            c(f.z, self.dims[2]),
        ]
    }

    /// Cells per axis, cell side (m) and total entries, for tests and reports.
    #[cfg(test)]
    pub(crate) fn stats(&self) -> ([usize; 3], f64, usize) {
        (self.dims, 1.0 / self.inv_h, self.cell_tris.len())
    }

    pub(crate) fn bytes(&self) -> usize {
        (self.cell_start.capacity() + self.cell_tris.capacity()) * std::mem::size_of::<u32>()
            + self.tri_box.capacity() * std::mem::size_of::<[DVec3; 2]>()
    }
}

impl TriMesh {
    /// Appends to `out` the triangles whose distance from `x` (m) is less than
    /// `reach` (m), in ascending index order, each once. Nothing for a
    /// non-finite `x`, a `reach` that is not positive, or a query box that
    /// misses the mesh's bounding box (which returns after a few comparisons).
    /// Allocates only if `out` must grow.
    pub fn near(&self, x: DVec3, reach: f64, out: &mut Vec<u32>) {
        let g = &self.grid;
        if !x.is_finite() || reach.is_nan() || reach <= 0.0 {
            return;
        }
        let lo = x - DVec3::splat(reach);
        let hi = x + DVec3::splat(reach);
        if hi.cmplt(g.min).any() || lo.cmpgt(g.max).any() {
            return;
        }
        let (a, b) = (g.cell_of(lo), g.cell_of(hi));
        let start = out.len();
        for iz in a[2]..=b[2] {
            for iy in a[1]..=b[1] {
                let c0 = g.index(a[0], iy, iz);
                let c1 = g.index(b[0], iy, iz);
                let s = g.cell_start[c0] as usize;
                let e = g.cell_start[c1 + 1] as usize;
                out.extend_from_slice(&g.cell_tris[s..e]);
            }
        }
        let tail = &mut out[start..];
        tail.sort_unstable();
        // Dedup and exact distance test in one compaction pass.
        let r2 = reach * reach;
        let mut w = start;
        let mut last = u32::MAX;
        for i in start..out.len() {
            let t = out[i];
            if t == last {
                continue;
            }
            last = t;
            let [lo, hi] = g.tri_box[t as usize];
            let gap = (lo - x).max(x - hi).max(DVec3::ZERO);
            if gap.length_squared() < r2 && distance_squared(x, self.triangle(t)) < r2 {
                out[w] = t;
                w += 1;
            }
        }
        out.truncate(w);
    }
}
