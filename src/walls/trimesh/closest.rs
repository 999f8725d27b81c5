//! Closest point on a triangle, with the region it lies in.

use glam::DVec3;

/// Where on a triangle `[a, b, c]` the closest point lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Region {
    /// Interior.
    Face,
    /// Local edge k: 0 = (a, b), 1 = (b, c), 2 = (c, a).
    Edge(u8),
    /// Local vertex k: 0 = a, 1 = b, 2 = c.
    Vertex(u8),
}

/// The point of triangle `[a, b, c]` closest to `p` (m) and its region, by
/// the Voronoi-region method of Ericson, *Real-Time Collision Detection*,
/// 5.1.5. Robust for any non-degenerate triangle; no division by a quantity
/// that can vanish unless the triangle has zero area (cleaned out beforehand).
#[inline]
pub(crate) fn closest_point(p: DVec3, tri: [DVec3; 3]) -> (DVec3, Region) {
    let (q, region, _) = closest_point_bary(p, tri);
    (q, region)
}

/// [`closest_point`] with, for a face point, its smallest barycentric
/// coordinate (0 for an edge or vertex point): the point is at least that
/// times the triangle's smallest height from every edge.
#[inline]
pub(crate) fn closest_point_bary(p: DVec3, [a, b, c]: [DVec3; 3]) -> (DVec3, Region, f64) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Region::Vertex(0), 0.0);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Region::Vertex(1), 0.0);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + v * ab, Region::Edge(0), 0.0);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Region::Vertex(2), 0.0);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + w * ac, Region::Edge(2), 0.0);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + w * (c - b), Region::Edge(1), 0.0);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    let u = 1.0 - v - w;
    (a + ab * v + ac * w, Region::Face, u.min(v).min(w))
}

/// Closest point to `p` on the segment `[a, b]` (m).
#[inline]
pub(crate) fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 <= 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + t * ab
}

/// Squared distance (m^2) from `p` to triangle `tri`.
#[inline]
pub(crate) fn distance_squared(p: DVec3, tri: [DVec3; 3]) -> f64 {
    (closest_point(p, tri).0 - p).length_squared()
}

/// The closest point `q` and region from [`closest_point`], after snapping: a point within `snap` (m) of
/// a vertex becomes that vertex exactly; otherwise a point within `snap` of an
/// edge segment is replaced by the centre's closest point on that segment and classified as that edge. This makes the
/// triangles sharing a feature agree about it despite round-off (a centre
/// exactly above a shared edge may land a hair inside one face).
#[inline]
pub(crate) fn snapped(
    p: DVec3,
    tri: [DVec3; 3],
    (q, region): (DVec3, Region),
    snap: f64,
) -> (DVec3, Region) {
    if let Region::Vertex(_) = region {
        return (q, region);
    }
    let s2 = snap * snap;
    let mut best = (f64::INFINITY, 0u8);
    for (k, v) in tri.iter().enumerate() {
        let d2 = (q - *v).length_squared();
        if d2 < best.0 {
            best = (d2, k as u8);
        }
    }
    if best.0 < s2 {
        return (tri[best.1 as usize], Region::Vertex(best.1));
    }
    if let Region::Edge(_) = region {
        return (q, region);
    }
    let mut best = (f64::INFINITY, 0u8);
    for k in 0..3u8 {
        let a = tri[k as usize];
        let b = tri[(k as usize + 1) % 3];
        let d2 = (q - closest_on_segment(q, a, b)).length_squared();
        if d2 < best.0 {
            best = (d2, k);
        }
    }
    if best.0 < s2 {
        let k = best.1 as usize;
        (
            closest_on_segment(p, tri[k], tri[(k + 1) % 3]),
            Region::Edge(best.1),
        )
    } else {
        (q, Region::Face)
    }
}
