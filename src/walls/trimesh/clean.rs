//! Building a [`TriMesh`] from a triangle soup: placement, cleaning, topology.

use super::grid::Grid;
use super::{MeshError, MeshOptions, MeshReport, TriMesh};
use glam::{DQuat, DVec3};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// Merge tolerance as a fraction of the shortest edge at a corner: two
/// corners closer than this fraction of the shortest edge meeting at
/// either are one vertex.
///
/// Local, not relative to the mesh's box, so that a far piece (a stray
/// triangle 1,000 km off) does not change how the rest is welded. The
/// fraction is small enough that what it joins is no feature at the
/// scale of the triangles around it (the merged vertex moves by at most
/// 1e-6 of the shortest edge there), and large enough to weld a soup's
/// copies of a vertex written with a few more digits or a little
/// round-off of their own.
pub(crate) const MERGE: f64 = 1e-6;

/// Snap distance as a fraction of the diagonal of the mesh's bounding box,
/// far pieces left out (see [`TriMesh::snap`]): far above the round-off of
/// closest points on triangles within that box near the origin, and
/// unchanged by where a stray piece lies.
const SNAP: f64 = 1e-9;

/// Builds a mesh from triangles given as corner positions (file units; `opts`
/// places them), with the same cleaning as [`super::load`]:
///
/// - a non-finite coordinate is an error naming the triangle (0-based);
/// - two corners closer than `1e-6` (`MERGE`) of the shortest edge meeting
///   at either are merged into one vertex, the lowest-numbered one kept
///   (so a triangle soup gets its topology back): a tolerance of each
///   vertex's own edges, so that far pieces do not coarsen it;
/// - triangles with two merged corners, or thinner (height over their
///   longest edge) than `1e-6` of their shortest edge, are dropped as
///   degenerate;
/// - a triangle with the same vertex set as an earlier one is dropped;
/// - edges get ids in first-seen order, and open, non-manifold and
///   inconsistently oriented edges are counted in the [`MeshReport`], with
///   the pieces far from the rest ([`super::FarPieces`]).
///
/// An empty result is an error. Errors name the path `<triangles>`.
pub fn from_triangles(tris: &[[DVec3; 3]], opts: &MeshOptions) -> Result<TriMesh, MeshError> {
    build(tris, opts, Path::new("<triangles>"))
}

fn bad(path: &Path, why: String) -> MeshError {
    MeshError::BadOptions {
        path: path.to_path_buf(),
        why,
    }
}

/// The validated placement: scale, unit rotation, translation.
fn placement(opts: &MeshOptions, path: &Path) -> Result<(f64, DQuat, DVec3), MeshError> {
    if !(opts.scale.is_finite() && opts.scale > 0.0) {
        return Err(bad(
            path,
            format!("scale must be positive and finite, got {}", opts.scale),
        ));
    }
    let q = opts.rotate;
    if !q.is_finite() || !q.length().is_finite() || q.length() == 0.0 {
        return Err(bad(
            path,
            format!("rotation must be a finite non-zero quaternion, got {q:?}"),
        ));
    }
    if !opts.translate.is_finite() {
        return Err(bad(
            path,
            format!("translation must be finite, got {:?}", opts.translate),
        ));
    }
    let a = opts.smooth_angle;
    if !(a.is_finite() && (0.0..=std::f64::consts::PI).contains(&a)) {
        return Err(bad(
            path,
            format!("smooth_angle must be between 0 and pi rad, got {a}"),
        ));
    }
    Ok((opts.scale, q.normalize(), opts.translate))
}

/// Merges near-coincident points deterministically: point `p` maps onto
/// the lowest-numbered kept point `k` with `|p - k| <= min(tol_p, tol_k)`
/// (`tols` per point, m; `tol_k` the smallest of the points merged into
/// `k`), or becomes a new one. Exact copies always merge. Kept points are
/// hashed by their tolerance's power of 256 into cells of side twice that
/// power, so a point can only be within tolerance of points in the 8 cells
/// on its nearer sides of each level. Returns the kept points and the map
/// from input points.
fn merge_points(pts: &[DVec3], tols: &[f64]) -> (Vec<DVec3>, Vec<u32>) {
    // -0.0 and 0.0 are one coordinate
    let bits = |p: DVec3| [p.x + 0.0, p.y + 0.0, p.z + 0.0].map(f64::to_bits);
    let mut exact: HashMap<[u64; 3], u32> = HashMap::with_capacity(pts.len() / 2);
    // level exponent -> (cell side, cell heads)
    let mut levels: Vec<(i32, f64, HashMap<[i64; 3], u32>)> = Vec::new();
    let mut next: Vec<u32> = Vec::new();
    let mut kept: Vec<DVec3> = Vec::new();
    let mut kept_tol: Vec<f64> = Vec::new();
    let mut map = Vec::with_capacity(pts.len());
    let cell_of = |p: DVec3, side: f64| -> ([i64; 3], [i64; 3]) {
        let f = p / side;
        let c = [f.x.floor(), f.y.floor(), f.z.floor()];
        let s = [0, 1, 2].map(|k| if f[k] - c[k] < 0.5 { -1 } else { 1 });
        (c.map(|c| c as i64), s)
    };
    for (&p, &tol) in pts.iter().zip(tols) {
        let mut found = exact.get(&bits(p)).copied().unwrap_or(u32::MAX);
        if tol > 0.0 {
            for (_, side, heads) in &levels {
                let (key, side_of) = cell_of(p, *side);
                for k in 0..8 {
                    let nb =
                        [0, 1, 2].map(|a| key[a] + if k & (1 << a) != 0 { side_of[a] } else { 0 });
                    let mut i = heads.get(&nb).copied().unwrap_or(u32::MAX);
                    while i != u32::MAX {
                        let t = tol.min(kept_tol[i as usize]);
                        if i < found && (kept[i as usize] - p).length_squared() <= t * t {
                            found = i;
                        }
                        i = next[i as usize];
                    }
                }
            }
        }
        if found == u32::MAX {
            found = kept.len() as u32;
            kept.push(p);
            kept_tol.push(tol);
            exact.insert(bits(p), found);
            let mut link = u32::MAX;
            if tol > 0.0 {
                let e = (tol.log2() / 8.0).ceil() as i32;
                let at = match levels.iter().position(|l| l.0 == e) {
                    Some(at) => at,
                    None => {
                        levels.push((e, 2.0 * 256f64.powi(e), HashMap::new()));
                        levels.len() - 1
                    }
                };
                let (_, side, heads) = &mut levels[at];
                let (key, _) = cell_of(p, *side);
                link = heads.insert(key, found).unwrap_or(u32::MAX);
            }
            next.push(link);
        } else {
            let t = &mut kept_tol[found as usize];
            *t = t.min(tol);
        }
        map.push(found);
    }
    (kept, map)
}

pub(crate) fn build(
    soup: &[[DVec3; 3]],
    opts: &MeshOptions,
    path: &Path,
) -> Result<TriMesh, MeshError> {
    let (scale, rot, shift) = placement(opts, path)?;
    let mut pts = Vec::with_capacity(3 * soup.len());
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for (i, t) in soup.iter().enumerate() {
        for &p in t {
            let q = rot * (scale * p) + shift;
            if !p.is_finite() || !q.is_finite() {
                return Err(MeshError::NonFinite {
                    path: path.to_path_buf(),
                    triangle: i,
                });
            }
            lo = lo.min(q);
            hi = hi.max(q);
            pts.push(q);
        }
    }
    let mut report = MeshReport {
        triangles_read: soup.len(),
        ..MeshReport::default()
    };
    let none_left = |r: &MeshReport| MeshError::NoTriangles {
        path: PathBuf::from(path),
        read: r.triangles_read,
        degenerate: r.degenerate_dropped,
        duplicate: r.duplicate_dropped,
    };
    let diag = (hi - lo).length();
    if soup.is_empty() || !diag.is_finite() || diag <= 0.0 {
        report.degenerate_dropped = soup.len();
        return Err(none_left(&report));
    }
    // each corner's tolerance: of the shortest of its two edges
    let tols: Vec<f64> = (0..pts.len())
        .map(|c| {
            let (t, k) = (c / 3 * 3, c % 3);
            let at = pts[c];
            let a = (pts[t + (k + 1) % 3] - at).length();
            let b = (pts[t + (k + 2) % 3] - at).length();
            MERGE * a.min(b)
        })
        .collect();
    let (merged, map) = merge_points(&pts, &tols);
    report.vertices_merged = pts.len() - merged.len();

    // Drop degenerate and duplicate triangles.
    let mut seen: HashSet<[u32; 3]> = HashSet::with_capacity(soup.len());
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(soup.len());
    let mut input: Vec<usize> = Vec::with_capacity(soup.len());
    for i in 0..soup.len() {
        let t = [map[3 * i], map[3 * i + 1], map[3 * i + 2]];
        let p = t.map(|k| merged[k as usize]);
        let e = [p[1] - p[0], p[2] - p[1], p[0] - p[2]].map(|e| e.length());
        let (longest, shortest) = (e[0].max(e[1]).max(e[2]), e[0].min(e[1]).min(e[2]));
        let twice_area = (p[1] - p[0]).cross(p[2] - p[0]).length();
        // height below the merge tolerance of its shortest edge
        if t[0] == t[1]
            || t[1] == t[2]
            || t[2] == t[0]
            || twice_area.is_nan()
            || twice_area < MERGE * shortest * longest
        {
            report.degenerate_dropped += 1;
            continue;
        }
        let mut key = t;
        key.sort_unstable();
        if !seen.insert(key) {
            report.duplicate_dropped += 1;
            continue;
        }
        tris.push(t);
        input.push(i);
    }
    drop(seen);
    if tris.is_empty() {
        return Err(none_left(&report));
    }

    // Compact the vertices to those still used, keeping their order.
    let mut new_id = vec![u32::MAX; merged.len()];
    for t in &tris {
        for &v in t {
            new_id[v as usize] = 0;
        }
    }
    let mut vertices = Vec::new();
    for (old, id) in new_id.iter_mut().enumerate() {
        if *id == 0 {
            *id = vertices.len() as u32;
            vertices.push(merged[old]);
        }
    }
    for t in &mut tris {
        *t = t.map(|v| new_id[v as usize]);
    }
    drop(new_id);
    drop(merged);

    // Edges in first-seen order; valences; orientation.
    let mut edge_id: HashMap<[u32; 2], u32> = HashMap::with_capacity(tris.len() * 2);
    let mut edges: Vec<[u32; 2]> = Vec::new();
    let mut edge_valence: Vec<u32> = Vec::new();
    let mut forward: Vec<u32> = Vec::new();
    let mut tri_edges = Vec::with_capacity(tris.len());
    let mut vertex_valence = vec![0u32; vertices.len()];
    for t in &tris {
        let mut ids = [0u32; 3];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = [a.min(b), a.max(b)];
            let id = *edge_id.entry(key).or_insert_with(|| {
                edges.push(key);
                edge_valence.push(0);
                forward.push(0);
                (edges.len() - 1) as u32
            });
            edge_valence[id as usize] += 1;
            if a < b {
                forward[id as usize] += 1;
            }
            ids[k] = id;
            vertex_valence[t[k] as usize] += 1;
        }
        tri_edges.push(ids);
    }
    drop(edge_id);
    for (v, f) in edge_valence.iter().zip(&forward) {
        match v {
            1 => report.open_edges += 1,
            2 if *f != 1 => report.inconsistent_edges += 1,
            2 => {}
            _ => report.nonmanifold_edges += 1,
        }
    }

    let mut normals = Vec::with_capacity(tris.len());
    let mut offsets = Vec::with_capacity(tris.len());
    let mut min_height = Vec::with_capacity(tris.len());
    let mut edge_planes = Vec::with_capacity(tris.len());
    let mut area = 0.0;
    for t in &tris {
        let p = t.map(|k| vertices[k as usize]);
        let c = (p[1] - p[0]).cross(p[2] - p[0]);
        area += 0.5 * c.length();
        let n = c.normalize();
        normals.push(n);
        offsets.push(n.dot(p[0]));
        let longest = [p[1] - p[0], p[2] - p[1], p[0] - p[2]]
            .iter()
            .map(|e| e.length())
            .fold(0.0, f64::max);
        min_height.push(c.length() / longest);
        // each edge's in-plane inward normal (left of the edge, about n)
        // and its offset
        edge_planes.push([0, 1, 2].map(|k| {
            let m = n.cross(p[(k + 1) % 3] - p[k]).normalize();
            [m.x, m.y, m.z, m.dot(p[k])]
        }));
    }
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for &v in &vertices {
        min = min.min(v);
        max = max.max(v);
    }
    let centre = 0.5 * (min + max);
    let radius = vertices
        .iter()
        .map(|v| (*v - centre).length())
        .fold(0.0, f64::max);
    report.area = area;
    report.min = min;
    report.max = max;
    let far = super::pieces::far_pieces(&vertices, &tris, &input);
    // snap: of the mesh's size without its far pieces, which would
    // otherwise coarsen it for the rest
    let snap = SNAP
        * far
            .as_ref()
            .map_or(diag, |(_, (lo, hi))| (*hi - *lo).length());
    report.far = far.map(|f| f.0);
    let grid = Grid::build(&vertices, &tris, min, max);
    Ok(TriMesh {
        vertices,
        triangles: tris,
        report,
        tri_edges,
        edges,
        edge_valence,
        vertex_valence,
        normals,
        offsets,
        min_height,
        edge_planes,
        grid,
        snap,
        cos_smooth: opts.smooth_angle.cos(),
        sphere: (centre, radius),
    })
}
