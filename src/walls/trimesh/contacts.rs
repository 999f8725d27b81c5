//! Sphere-surface contacts: the local-minimum rule and the merge.

use super::closest::{Region, closest_point_bary, snapped};
use super::{Candidate, Feature, MeshHit, Scratch, TriMesh};
use glam::DVec3;

impl TriMesh {
    /// The contacts of the sphere (centre `x`, radius `r`, m) with the
    /// surface, considering only the triangles `tris` (ascending, a superset of
    /// those within `r` of `x`, e.g. from [`TriMesh::near`]). `out` is cleared
    /// and filled, deepest first (ties by [`Feature`] order), so the order is
    /// deterministic. Allocates nothing once `scratch` and `out` have grown.
    /// Repeated indices in `tris` are ignored; an index `>= self.len()` panics.
    ///
    /// 1. Each triangle's closest point `q` is found and classified (face,
    ///    edge, vertex), snapping to a vertex or edge within [`Self::snap`];
    ///    triangles with `|x - q| >= r` are skipped.
    /// 2. A face point is a contact. An edge (vertex) point is a contact only
    ///    if every triangle sharing that edge (vertex) reported it, i.e. the
    ///    distance is a local minimum over the surface: if some triangle of
    ///    the edge found a closer point in its interior, that face is the
    ///    contact and the edge is not. An edge is reported once, with the point
    ///    of its lowest-numbered triangle. A triangle of the edge missing from
    ///    `tris` (a caller breaking the superset rule) loses the edge contact.
    /// 3. Contacts are sorted by overlap, deepest first; one whose normal is
    ///    within `smooth_angle` of an already kept one is dropped (merged into
    ///    the deeper contact), so a slightly creased or finely curved patch
    ///    gives one contact, not several stacked ones.
    ///
    /// The normal is `(q - x) / |q - x|`. For a centre within the snap
    /// distance of the surface, where round-off would decide that direction,
    /// it is the unit normal `N` of the (lowest-numbered) triangle, pointing
    /// from the side `x` is on; a centre exactly on the surface gets `-N`
    /// (taken to lie on the side the vertex order's normal points to).
    ///
    /// Accuracy: snapping moves `q` by at most the snap distance, which
    /// changes the overlap only at second order (`snap^2 / |q - x|`) and tilts
    /// the normal by at most `snap / |q - x|` rad.
    pub fn contacts(
        &self,
        tris: &[u32],
        x: DVec3,
        r: f64,
        scratch: &mut Scratch,
        out: &mut Vec<MeshHit>,
    ) {
        out.clear();
        let cands = &mut scratch.cands;
        cands.clear();
        if r.is_nan() || r <= 0.0 || !x.is_finite() {
            return;
        }
        let mut prev = u32::MAX;
        for &t in tris {
            if t == prev {
                continue;
            }
            prev = t;
            // Snapping moves q by less than `snap`: skip far triangles first,
            // by the distance to the triangle's plane (a lower bound, cheaper
            // than the closest point; most candidates of a step are clear)
            let reach = r + self.snap;
            let k = t as usize;
            let d = x.dot(self.normals[k]) - self.offsets[k];
            if d.abs() >= reach {
                continue;
            }
            // and by how far outside its farthest edge the centre is
            let out = self.edge_planes[k]
                .iter()
                .map(|e| e[3] - (e[0] * x.x + e[1] * x.y + e[2] * x.z))
                .fold(0.0, f64::max);
            if d * d + out * out >= reach * reach {
                continue;
            }
            let p = self.triangle(t);
            let (q0, region0, bary) = closest_point_bary(x, p);
            if (q0 - x).length_squared() >= reach * reach {
                continue;
            }
            // a face point farther than `snap` from every edge needs no
            // snapping: its distance to an edge is at least its smallest
            // barycentric coordinate times the smallest height
            let (q, region) = if bary * self.min_height[k] > 2.0 * self.snap {
                (q0, region0)
            } else {
                snapped(x, p, (q0, region0), self.snap)
            };
            let dist = (q - x).length();
            if dist.is_nan() || dist >= r {
                continue;
            }
            let vs = self.triangles[t as usize];
            let feature = match region {
                Region::Face => Feature::Face(t),
                Region::Edge(k) => Feature::Edge(self.tri_edges[t as usize][k as usize]),
                Region::Vertex(k) => Feature::Vertex(vs[k as usize]),
            };
            cands.push(Candidate {
                feature,
                tri: t,
                q,
                dist,
            });
        }
        if let [c] = cands[..] {
            // the common case: one triangle within reach; its face, or an
            // edge or vertex that only it has (an open boundary)
            let alone = match c.feature {
                Feature::Face(_) => true,
                Feature::Edge(e) => self.edge_valence[e as usize] == 1,
                Feature::Vertex(v) => self.vertex_valence[v as usize] == 1,
            };
            if alone {
                out.push(self.hit(x, r, &c));
            }
            return;
        }
        // Group by feature; within a group the triangles ascend.
        cands.sort_unstable_by_key(|c| (c.feature, c.tri));
        let mut i = 0;
        while i < cands.len() {
            let c = cands[i];
            let mut j = i + 1;
            while j < cands.len() && cands[j].feature == c.feature {
                j += 1;
            }
            let count = (j - i) as u32;
            let accept = match c.feature {
                Feature::Face(_) => true,
                Feature::Edge(e) => count == self.edge_valence[e as usize],
                Feature::Vertex(v) => count == self.vertex_valence[v as usize],
            };
            if accept {
                out.push(self.hit(x, r, &c));
            }
            i = j;
        }
        if out.len() < 2 {
            return;
        }
        out.sort_unstable_by(|a, b| {
            b.overlap
                .total_cmp(&a.overlap)
                .then(a.feature.cmp(&b.feature))
        });
        let mut kept = 1;
        for k in 1..out.len() {
            let h = out[k];
            if out[..kept].iter().all(|o| o.n.dot(h.n) <= self.cos_smooth) {
                out[kept] = h;
                kept += 1;
            }
        }
        out.truncate(kept);
    }

    /// The contact of a sphere (centre `x`, radius `r`) at an accepted
    /// candidate.
    #[inline]
    fn hit(&self, x: DVec3, r: f64, c: &Candidate) -> MeshHit {
        let n = if c.dist > self.snap {
            (c.q - x) / c.dist
        } else {
            // Too close for (q - x) to carry a direction: the
            // triangle's normal, towards the surface from the side x is on.
            let nt = self.normals[c.tri as usize];
            if (x - c.q).dot(nt) < 0.0 { nt } else { -nt }
        };
        MeshHit {
            n,
            overlap: r - c.dist,
            p: c.q,
            feature: c.feature,
        }
    }
}
