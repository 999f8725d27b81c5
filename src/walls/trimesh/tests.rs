//! Contact geometry, cleaning and `near` tests.

use super::*;
use proptest::prelude::*;

pub(super) const Z: DVec3 = DVec3::Z;

/// Small deterministic generator (splitmix64).
pub(super) struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [a, b).
    pub fn f(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub(super) fn mesh(tris: &[[DVec3; 3]]) -> TriMesh {
    from_triangles(tris, &MeshOptions::default()).unwrap()
}

fn mesh_angle(tris: &[[DVec3; 3]], deg: f64) -> TriMesh {
    let o = MeshOptions {
        smooth_angle: deg.to_radians(),
        ..MeshOptions::default()
    };
    from_triangles(tris, &o).unwrap()
}

/// Contacts via `near` then `contacts`, as the simulator calls them.
fn hits(m: &TriMesh, x: DVec3, r: f64) -> Vec<MeshHit> {
    let mut near = Vec::new();
    m.near(x, r, &mut near);
    let mut out = Vec::new();
    m.contacts(&near, x, r, &mut Scratch::default(), &mut out);
    out
}

pub(super) fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// Two triangles per quad `a b c d` (anticlockwise seen from the normal side).
pub(super) fn quad(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> [[DVec3; 3]; 2] {
    [[a, b, c], [a, c, d]]
}

/// The 12 triangles of the box [lo, hi], outward normals; `skip_top` leaves
/// the +z face out (an open box).
pub(super) fn cube(lo: DVec3, hi: DVec3, skip_top: bool) -> Vec<[DVec3; 3]> {
    let p = |i: usize| {
        v(
            if i & 1 != 0 { hi.x } else { lo.x },
            if i & 2 != 0 { hi.y } else { lo.y },
            if i & 4 != 0 { hi.z } else { lo.z },
        )
    };
    let faces = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    let mut out = Vec::new();
    for (k, f) in faces.iter().enumerate() {
        if skip_top && k == 1 {
            continue;
        }
        out.extend(quad(p(f[0]), p(f[1]), p(f[2]), p(f[3])));
    }
    out
}

/// A flat floor z = 0 over [0, k s]^2: a grid of k x k cells of side `s` (m)
/// whose interior points are jittered by up to `0.3 s`, each cell split along
/// a random diagonal (the other one where that would fold it). Returns the triangles and the points.
pub(super) fn floor(k: usize, s: f64, seed: u64) -> (Vec<[DVec3; 3]>, Vec<DVec3>) {
    let mut rng = Rng(seed);
    let n = k + 1;
    let mut pts = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let inner = i > 0 && j > 0 && i < k && j < k;
            let (dx, dy) = if inner {
                (rng.f(-0.3, 0.3) * s, rng.f(-0.3, 0.3) * s)
            } else {
                (0.0, 0.0)
            };
            pts.push(v(i as f64 * s + dx, j as f64 * s + dy, 0.0));
        }
    }
    let mut tris = Vec::new();
    for j in 0..k {
        for i in 0..k {
            let a = pts[j * n + i];
            let b = pts[j * n + i + 1];
            let c = pts[(j + 1) * n + i + 1];
            let d = pts[(j + 1) * n + i];
            // A random diagonal, unless that would fold the quad (a jittered
            // quad may be non-convex): every triangle must face +z.
            let up = |t: &[DVec3; 3]| (t[1] - t[0]).cross(t[2] - t[0]).z > 0.0;
            let one = quad(a, b, c, d);
            let other = [[a, b, d], [b, c, d]];
            let pick = if rng.next() & 1 == 0 {
                [one, other]
            } else {
                [other, one]
            };
            let split = pick.into_iter().find(|p| p.iter().all(up)).unwrap();
            tris.extend(split);
        }
    }
    (tris, pts)
}

/// Asserts one contact with the plane z = 0 from above: overlap `r - h`, normal -z.
fn one_floor_contact(m: &TriMesh, x: DVec3, r: f64) -> Feature {
    let h = hits(m, x, r);
    assert_eq!(h.len(), 1, "at {x}: {h:?}");
    assert!((h[0].overlap - (r - x.z)).abs() < 1e-12, "at {x}: {h:?}");
    assert!((h[0].n + Z).length() < 1e-12, "at {x}: {h:?}");
    assert!(
        (h[0].p - v(x.x, x.y, 0.0)).length() < 1e-12,
        "at {x}: {h:?}"
    );
    h[0].feature
}

#[test]
fn two_triangle_floor_interior_and_diagonal() {
    let m = mesh(&quad(
        v(-1., -1., 0.),
        v(1., -1., 0.),
        v(1., 1., 0.),
        v(-1., 1., 0.),
    ));
    assert_eq!(m.len(), 2);
    assert_eq!(m.report.open_edges, 4);
    let r = 0.1;
    let f = one_floor_contact(&m, v(0.3, -0.5, 0.07), r);
    assert!(matches!(f, Feature::Face(_)));
    // Exactly above the shared diagonal.
    let f = one_floor_contact(&m, v(0.2, 0.2, 0.07), r);
    assert!(matches!(f, Feature::Edge(_)), "{f:?}");
    // A hair off it on either side: within the snap distance the edge, its
    // point moved onto the edge (normal tilted by offset / height), beyond it the face.
    for d in [1e-13, -1e-13, 1e-10, 1e-6, -1e-6] {
        let x = v(0.2 + d, 0.2, 0.07);
        let h = hits(&m, x, r);
        assert_eq!(h.len(), 1, "{h:?}");
        assert!((h[0].overlap - 0.03).abs() < 1e-12, "{h:?}");
        let tilt = if d.abs() < m.snap() {
            d.abs() / 0.07
        } else {
            0.0
        };
        assert!((h[0].n + Z).length() < 1e-12 + tilt, "{h:?}");
        let edge = matches!(h[0].feature, Feature::Edge(_));
        assert_eq!(edge, d.abs() < m.snap(), "{h:?}");
    }
}

#[test]
fn irregular_floor_every_face_edge_and_vertex() {
    let s = 0.05;
    let (tris, pts) = floor(7, s, 17);
    let m = mesh(&tris);
    assert_eq!(m.len(), 98);
    assert_eq!(m.vertices.len(), pts.len());
    assert_eq!(m.report.vertices_merged, 3 * 98 - 64);
    assert_eq!(m.report.open_edges, 28);
    assert_eq!(m.report.inconsistent_edges, 0);
    assert!((m.area() - (7.0 * s) * (7.0 * s)).abs() < 1e-12);
    let inside = |p: DVec3| p.x > 0.5 * s && p.y > 0.5 * s && p.x < 6.5 * s && p.y < 6.5 * s;
    for r in [0.3 * s, 2.0 * s] {
        let h = 0.6 * r;
        let (mut faces, mut edges, mut verts) = (0, 0, 0);
        for t in 0..m.len() as u32 {
            let [a, b, c] = m.triangle(t);
            let g = (a + b + c) / 3.0;
            if inside(g) {
                let f = one_floor_contact(&m, g + h * Z, r);
                assert_eq!(f, Feature::Face(t));
                faces += 1;
            }
        }
        for e in 0..m.edge_count() as u32 {
            let [a, b] = m.edge(e).map(|i| m.vertices[i as usize]);
            for w in [0.5, 0.23] {
                let p = a + w * (b - a);
                if inside(p) {
                    assert_eq!(one_floor_contact(&m, p + h * Z, r), Feature::Edge(e));
                    edges += 1;
                }
            }
        }
        for (i, p) in m.vertices.iter().enumerate() {
            if inside(*p) {
                let f = one_floor_contact(&m, *p + h * Z, r);
                assert_eq!(f, Feature::Vertex(i as u32));
                verts += 1;
            }
        }
        assert!(
            faces > 40 && edges > 100 && verts == 36,
            "{faces} {edges} {verts}"
        );
    }
}

proptest! {
    #[test]
    fn jittered_floor_always_one_contact(
        seed in any::<u64>(),
        fx in 0.1f64..0.9, fy in 0.1f64..0.9,
        rr in 0.2f64..3.0, hh in 0.01f64..0.99,
        mode in 0usize..3, pick in any::<u64>(), w in 0.0f64..1.0,
    ) {
        let (k, s) = (8, 0.01);
        let (tris, _) = floor(k, s, seed);
        let m = mesh(&tris);
        let r = rr * s;
        let lo = 0.5 * s;
        let hi = k as f64 * s - 0.5 * s;
        let ok = |p: DVec3| p.x > lo && p.y > lo && p.x < hi && p.y < hi;
        // A random point, a point on a random interior edge, or a random
        // interior vertex.
        let verts: Vec<DVec3> = m.vertices.iter().copied().filter(|p| ok(*p)).collect();
        let edges: Vec<[DVec3; 2]> = (0..m.edge_count() as u32)
            .map(|e| m.edge(e).map(|i| m.vertices[i as usize]))
            .filter(|[a, b]| ok(*a) && ok(*b))
            .collect();
        let foot = match mode {
            0 => v(lo + fx * (hi - lo), lo + fy * (hi - lo), 0.0),
            1 => {
                let [a, b] = edges[(pick % edges.len() as u64) as usize];
                a + w * (b - a)
            }
            _ => verts[(pick % verts.len() as u64) as usize],
        };
        prop_assert!(ok(foot));
        let x = foot + hh * r * Z;
        let h = hits(&m, x, r);
        prop_assert_eq!(h.len(), 1, "{:?}", h);
        prop_assert!((h[0].overlap - (r - x.z)).abs() < 1e-12, "{:?}", h);
        prop_assert!((h[0].n + Z).length() < 1e-12, "{:?}", h);
    }
}

#[test]
fn concave_corner_gives_two_and_three_contacts() {
    let mut t = Vec::new();
    t.extend(quad(
        v(0., -0.5, 0.),
        v(1., -0.5, 0.),
        v(1., 0.5, 0.),
        v(0., 0.5, 0.),
    ));
    t.extend(quad(
        v(0., -0.5, 0.),
        v(0., 0.5, 0.),
        v(0., 0.5, 1.),
        v(0., -0.5, 1.),
    ));
    let m = mesh(&t);
    let h = hits(&m, v(0.08, 0.1, 0.07), 0.1);
    assert_eq!(h.len(), 2, "{h:?}");
    assert!((h[0].overlap - 0.03).abs() < 1e-12 && (h[0].n + Z).length() < 1e-12);
    assert!((h[1].overlap - 0.02).abs() < 1e-12 && (h[1].n + DVec3::X).length() < 1e-12);
    // Inside an open box, near a bottom corner: floor and two walls.
    let m = mesh(&cube(DVec3::ZERO, DVec3::ONE, true));
    let h = hits(&m, v(0.05, 0.06, 0.07), 0.1);
    assert_eq!(h.len(), 3, "{h:?}");
    let ov: Vec<f64> = h.iter().map(|h| h.overlap).collect();
    for (a, b) in ov.iter().zip([0.05, 0.04, 0.03]) {
        assert!((a - b).abs() < 1e-12, "{ov:?}");
    }
}

#[test]
fn convex_ridge_is_one_edge_contact() {
    // A roof: slopes down from the ridge x = 0, z = 0.5, with a ridge vertex at y = 0.
    let mut t = Vec::new();
    for (y0, y1) in [(-1.0, 0.0), (0.0, 1.0)] {
        t.extend(quad(
            v(-1., y0, 0.),
            v(0., y0, 0.5),
            v(0., y1, 0.5),
            v(-1., y1, 0.),
        ));
        t.extend(quad(
            v(0., y0, 0.5),
            v(1., y0, 0.),
            v(1., y1, 0.),
            v(0., y1, 0.5),
        ));
    }
    let m = mesh(&t);
    let r = 0.1;
    let x = v(0.02, 0.3, 0.58);
    let h = hits(&m, x, r);
    assert_eq!(h.len(), 1, "{h:?}");
    let Feature::Edge(e) = h[0].feature else {
        panic!("{h:?}")
    };
    let [a, b] = m.edge(e).map(|i| m.vertices[i as usize]);
    assert!(a.x == 0.0 && b.x == 0.0 && a.z == 0.5 && b.z == 0.5);
    let d = (0.02f64).hypot(0.08);
    assert!((h[0].overlap - (r - d)).abs() < 1e-12);
    assert!((h[0].p - v(0., 0.3, 0.5)).length() < 1e-12);
    // Above the ridge vertex: one vertex contact.
    let h = hits(&m, v(0.02, 0.0, 0.58), r);
    assert_eq!(h.len(), 1, "{h:?}");
    assert!(matches!(h[0].feature, Feature::Vertex(_)));
    assert!((h[0].overlap - (r - d)).abs() < 1e-12);
    // Beyond the wedge of the ridge: a face contact with the slope's plane.
    let n = v(0.5, 0., 1.).normalize();
    let x = v(0.5, 0.3, 0.25) + 0.07 * n;
    let h = hits(&m, x, r);
    assert_eq!(h.len(), 1, "{h:?}");
    assert!(matches!(h[0].feature, Feature::Face(_)));
    assert!((h[0].overlap - 0.03).abs() < 1e-12 && (h[0].n + n).length() < 1e-12);
}

#[test]
fn box_edge_and_corner() {
    let m = mesh(&cube(DVec3::ZERO, DVec3::ONE, false));
    let r = 0.1;
    let h = hits(&m, v(1.05, 1.04, 0.5), r);
    assert_eq!(h.len(), 1, "{h:?}");
    assert!(matches!(h[0].feature, Feature::Edge(_)));
    assert!((h[0].overlap - (r - 0.05f64.hypot(0.04))).abs() < 1e-12);
    let h = hits(&m, v(1.05, 1.04, 1.03), r);
    assert_eq!(h.len(), 1, "{h:?}");
    assert_eq!(
        h[0].feature,
        Feature::Vertex(m.vertices.iter().position(|p| *p == DVec3::ONE).unwrap() as u32)
    );
    let d = v(0.05, 0.04, 0.03).length();
    assert!((h[0].overlap - (r - d)).abs() < 1e-12);
    assert!((h[0].n + v(0.05, 0.04, 0.03) / d).length() < 1e-12);
    // Above a face's diagonal.
    let h = hits(&m, v(0.3, 0.3, 1.06), r);
    assert_eq!(h.len(), 1, "{h:?}");
    assert!((h[0].overlap - 0.04).abs() < 1e-12);
}

#[test]
fn flipped_triangle_and_both_sides() {
    let s = 0.05;
    let (mut tris, _) = floor(5, s, 3);
    // Flip an interior triangle.
    let t = (0..tris.len())
        .find(|&t| {
            let g = (tris[t][0] + tris[t][1] + tris[t][2]) / 3.0;
            g.x > 2.0 * s && g.y > 2.0 * s
        })
        .unwrap();
    tris[t].swap(1, 2);
    let m = mesh(&tris);
    assert_eq!(m.report.inconsistent_edges, 3);
    let r = 0.02;
    let [a, b, c] = m.triangle(t as u32);
    for foot in [(a + b + c) / 3.0, a, b, c, 0.5 * (a + b), 0.3 * b + 0.7 * c] {
        one_floor_contact(&m, foot + 0.01 * Z, r);
    }
    // A single triangle, from above and below.
    let m = mesh(&[[v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)]]);
    for sign in [1.0, -1.0] {
        let h = hits(&m, v(0.2, 0.3, 0.06 * sign), r * 4.0);
        assert_eq!(h.len(), 1);
        assert!((h[0].overlap - 0.02).abs() < 1e-12);
        assert!((h[0].n + sign * Z).length() < 1e-12);
    }
    // Centre exactly on the surface: the normal is minus the triangle's.
    let h = hits(&m, v(0.2, 0.3, 0.0), r);
    assert_eq!(h.len(), 1);
    assert_eq!(h[0].n, -Z);
    assert!((h[0].overlap - r).abs() < 1e-15);
    // Just below it, the normal points up.
    let h = hits(&m, v(0.2, 0.3, -1e-12), r);
    assert_eq!((h.len(), h[0].n), (1, Z));
}

/// A valley along y whose two faces' normals differ by `deg` degrees.
fn valley(deg: f64) -> Vec<[DVec3; 3]> {
    let z = (0.5 * deg).to_radians().tan();
    let mut t = Vec::new();
    t.extend(quad(
        v(-1., -1., z),
        v(0., -1., 0.),
        v(0., 1., 0.),
        v(-1., 1., z),
    ));
    t.extend(quad(
        v(0., -1., 0.),
        v(1., -1., z),
        v(1., 1., z),
        v(0., 1., 0.),
    ));
    t
}

#[test]
fn shallow_valley_merges_steep_valley_does_not() {
    let r = 0.1;
    let x = v(0.0004, 0.2, 0.06);
    for (deg, want) in [(2.0, 1), (20.0, 2)] {
        let m = mesh(&valley(deg));
        let a = (0.5 * deg).to_radians();
        // Plane distances of the left and right faces.
        let dl = x.dot(v(a.sin(), 0., a.cos()));
        let dr = x.dot(v(-a.sin(), 0., a.cos()));
        let h = hits(&m, x, r);
        assert_eq!(h.len(), want, "{deg}: {h:?}");
        assert!((h[0].overlap - (r - dr.min(dl))).abs() < 1e-12, "{h:?}");
        if want == 2 {
            assert!((h[1].overlap - (r - dr.max(dl))).abs() < 1e-12);
        }
    }
    // With merging off, the shallow valley gives both.
    let m = mesh_angle(&valley(2.0), 0.0);
    assert_eq!(hits(&m, x, r).len(), 2);
}

#[test]
fn contacts_reuse_buffers_and_ignore_duplicates() {
    let m = mesh(&cube(DVec3::ZERO, DVec3::ONE, true));
    let x = v(0.05, 0.06, 0.07);
    let mut near = Vec::new();
    m.near(x, 0.1, &mut near);
    let (mut sc, mut out) = (Scratch::default(), Vec::new());
    m.contacts(&near, x, 0.1, &mut sc, &mut out);
    let first = out.clone();
    let mut twice: Vec<u32> = near.iter().flat_map(|&t| [t, t]).collect();
    m.contacts(&twice, x, 0.1, &mut sc, &mut out);
    assert_eq!(out, first);
    twice.clear();
    m.contacts(&twice, x, 0.1, &mut sc, &mut out);
    assert!(out.is_empty());
    m.contacts(&near, x, f64::NAN, &mut sc, &mut out);
    assert!(out.is_empty());
}
