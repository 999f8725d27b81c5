//! Connected pieces of a cleaned mesh, and the pieces that lie far from
//! the rest (a stray triangle a thousand kilometres off).

use super::FarPieces;
use glam::DVec3;

/// A piece lies far from the main piece (the one with the most triangles)
/// where the gap between their bounding boxes exceeds this many times the
/// larger of their sizes (box diagonals): two walls of one machine in one
/// file are within a few sizes of each other.
pub(crate) const FAR: f64 = 100.0;

fn root(parent: &mut [u32], mut v: u32) -> u32 {
    while parent[v as usize] != v {
        let up = parent[parent[v as usize] as usize];
        parent[v as usize] = up;
        v = up;
    }
    v
}

/// The pieces (triangles joined through shared vertices) of `tris` over
/// `vertices` (m) that lie far from the main piece ([`FAR`]), or `None`;
/// with them, the bounding box (m) of the other pieces. `input` maps each
/// triangle to its index in the input.
pub(crate) fn far_pieces(
    vertices: &[DVec3],
    tris: &[[u32; 3]],
    input: &[usize],
) -> Option<(FarPieces, (DVec3, DVec3))> {
    let mut parent: Vec<u32> = (0..vertices.len() as u32).collect();
    for t in tris {
        let mut a = root(&mut parent, t[0]);
        for &v in &t[1..] {
            let b = root(&mut parent, v);
            // the lower root wins
            let (lo, hi) = (a.min(b), a.max(b));
            parent[hi as usize] = lo;
            a = lo;
        }
    }
    // per piece (by root): triangles, first triangle (input), box
    struct Piece {
        count: usize,
        first: usize,
        lo: DVec3,
        hi: DVec3,
    }
    let mut of_root = vec![u32::MAX; vertices.len()];
    let mut pieces: Vec<Piece> = Vec::new();
    for (t, &i) in tris.iter().zip(input) {
        let r = root(&mut parent, t[0]) as usize;
        if of_root[r] == u32::MAX {
            of_root[r] = pieces.len() as u32;
            pieces.push(Piece {
                count: 0,
                first: i,
                lo: DVec3::INFINITY,
                hi: DVec3::NEG_INFINITY,
            });
        }
        let p = &mut pieces[of_root[r] as usize];
        p.count += 1;
        for &v in t {
            p.lo = p.lo.min(vertices[v as usize]);
            p.hi = p.hi.max(vertices[v as usize]);
        }
    }
    if pieces.len() < 2 {
        return None;
    }
    let main = (0..pieces.len())
        .max_by_key(|&k| (pieces[k].count, std::cmp::Reverse(k)))
        .unwrap_or(0);
    let m = &pieces[main];
    let size = |p: &Piece| (p.hi - p.lo).length();
    let mut far = FarPieces {
        main_extent: (m.hi - m.lo).max_element(),
        ..FarPieces::default()
    };
    let mut near = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for (k, p) in pieces.iter().enumerate() {
        let gap = (m.lo - p.hi).max(p.lo - m.hi).max(DVec3::ZERO).length();
        if k == main || gap <= FAR * size(m).max(size(p)) {
            near = (near.0.min(p.lo), near.1.max(p.hi));
            continue;
        }
        if far.pieces == 0 || gap < far.gap {
            far.gap = gap;
        }
        if far.pieces == 0 || p.first < far.first_triangle {
            far.first_triangle = p.first;
        }
        far.pieces += 1;
        far.triangles += p.count;
    }
    (far.pieces > 0).then_some((far, near))
}
