//! Contacts with a closed convex faceted surface (an icosphere), where edge
//! and vertex contacts are common and the faces are not coplanar.

use super::closest::closest_point;
use super::tests::{Rng, floor, mesh};
use super::*;
use proptest::prelude::*;

/// An icosphere of radius 1 m (vertices on the sphere), `k` subdivisions,
/// outward normals.
fn icosphere(k: usize) -> Vec<[DVec3; 3]> {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let p: Vec<DVec3> = [
        [-1., g, 0.],
        [1., g, 0.],
        [-1., -g, 0.],
        [1., -g, 0.],
        [0., -1., g],
        [0., 1., g],
        [0., -1., -g],
        [0., 1., -g],
        [g, 0., -1.],
        [g, 0., 1.],
        [-g, 0., -1.],
        [-g, 0., 1.],
    ]
    .iter()
    .map(|c| DVec3::from_array(*c).normalize())
    .collect();
    let f: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut tris: Vec<[DVec3; 3]> = f.iter().map(|t| t.map(|i| p[i])).collect();
    for _ in 0..k {
        let mid = |a: DVec3, b: DVec3| (a + b).normalize();
        tris = tris
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    tris
}

/// Closest surface point by brute force.
fn closest(m: &TriMesh, x: DVec3) -> DVec3 {
    (0..m.len() as u32)
        .map(|t| closest_point(x, m.triangle(t)).0)
        .min_by(|a, b| (*a - x).length().total_cmp(&(*b - x).length()))
        .unwrap()
}

#[test]
fn icosphere_is_closed_and_oriented() {
    let m = mesh(&icosphere(3));
    let rep = &m.report;
    assert_eq!(
        (m.len(), m.vertices.len(), m.edge_count()),
        (1280, 642, 1920)
    );
    assert_eq!(
        (
            rep.open_edges,
            rep.nonmanifold_edges,
            rep.inconsistent_edges
        ),
        (0, 0, 0)
    );
    assert!(m.area() < 4.0 * std::f64::consts::PI && m.area() > 12.4);
}

proptest! {
    /// From outside a convex surface: exactly one contact, at the closest point.
    #[test]
    fn icosphere_one_contact_from_outside(
        dx in -1.0f64..1.0, dy in -1.0f64..1.0, dz in -1.0f64..1.0,
        h in 0.02f64..0.9, mode in 0usize..3, pick in any::<u64>(), w in 0.0f64..1.0,
    ) {
        let m = mesh(&icosphere(3));
        let r = 0.05;
        // Direction: random, through a random vertex, or through an edge point.
        let dir = match mode {
            0 => DVec3::new(dx, dy, dz),
            1 => m.vertices[(pick % m.vertices.len() as u64) as usize],
            _ => {
                let [a, b] = m.edge((pick % m.edge_count() as u64) as u32)
                    .map(|i| m.vertices[i as usize]);
                a + w * (b - a)
            }
        };
        prop_assume!(dir.length() > 0.1);
        // Outside the circumscribed sphere, so outside the polyhedron.
        let x = dir.normalize() * (1.0 + h * r);
        let p = closest(&m, x);
        let d = (p - x).length();
        let mut near = Vec::new();
        m.near(x, r, &mut near);
        let mut out = Vec::new();
        m.contacts(&near, x, r, &mut Scratch::default(), &mut out);
        prop_assert_eq!(out.len(), 1, "{:?}", out);
        prop_assert!((out[0].overlap - (r - d)).abs() < 1e-12, "{:?} {}", out, d);
        prop_assert!((out[0].p - p).length() < 1e-8, "{:?} {}", out, p);
        prop_assert!((out[0].n - (p - x) / d).length() < 1e-6, "{:?}", out);
    }
}

proptest! {
    /// A rotated and shifted jittered floor: its vertices are coplanar only to
    /// round-off, so neighbouring faces meet at creases of ~1e-16 rad, convex
    /// or concave at random. Still exactly one contact, with the plane's overlap.
    #[test]
    fn rotated_floor_one_contact(
        seed in any::<u64>(), ax in -1.0f64..1.0, ay in -1.0f64..1.0, az in -1.0f64..1.0,
        angle in 0.0f64..6.3, fx in 0.1f64..0.9, fy in 0.1f64..0.9,
        rr in 0.2f64..3.0, hh in 0.01f64..0.99, mode in 0usize..2,
    ) {
        let (k, s) = (8, 0.01);
        let (tris, pts) = floor(k, s, seed);
        let axis = DVec3::new(ax, ay, az);
        prop_assume!(axis.length() > 0.1);
        let rot = DQuat::from_axis_angle(axis.normalize(), angle);
        let shift = DVec3::new(0.3, -1.7, 2.9);
        let o = MeshOptions { rotate: rot, translate: shift, ..MeshOptions::default() };
        let m = from_triangles(&tris, &o).unwrap();
        let r = rr * s;
        let (lo, hi) = (0.5 * s, k as f64 * s - 0.5 * s);
        // A random point, or a random interior vertex (in the floor's frame).
        let foot = match mode {
            0 => DVec3::new(lo + fx * (hi - lo), lo + fy * (hi - lo), 0.0),
            _ => {
                let inner: Vec<DVec3> = pts.iter().copied()
                    .filter(|p| p.x > lo && p.y > lo && p.x < hi && p.y < hi).collect();
                inner[((fx * inner.len() as f64) as usize).min(inner.len() - 1)]
            }
        };
        let h = hh * r;
        let nz = rot * DVec3::Z;
        let x = rot * (foot + h * DVec3::Z) + shift;
        let mut near = Vec::new();
        m.near(x, r, &mut near);
        let mut out = Vec::new();
        m.contacts(&near, x, r, &mut Scratch::default(), &mut out);
        prop_assert_eq!(out.len(), 1, "{:?}", out);
        prop_assert!((out[0].overlap - (r - h)).abs() < 1e-12, "{:?}", out);
        // Snapping may tilt the normal by up to snap / distance.
        prop_assert!((out[0].n + nz).length() < 1e-12 + m.snap() / h, "{:?}", out);
    }
}

/// Timing of `near` + `contacts` (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn time_near_and_contacts() {
    let m = mesh(&icosphere(5));
    let mut rng = Rng(1);
    let (mut near, mut out, mut sc) = (Vec::new(), Vec::new(), Scratch::default());
    let n = 1_000_000;
    let r = 0.01;
    let t0 = std::time::Instant::now();
    let mut hits = 0;
    let mut pos = DVec3::X;
    // Consecutive queries are near each other, as for particles in cell order.
    fn walk(rng: &mut Rng, pos: &mut DVec3, r: f64) -> DVec3 {
        let d = DVec3::new(rng.f(-1., 1.), rng.f(-1., 1.), rng.f(-1., 1.));
        *pos = (*pos + 0.2 * r * d).normalize();
        *pos * (1.0 + rng.f(-0.5, 1.0) * r)
    }
    for _ in 0..n {
        let x = walk(&mut rng, &mut pos, r);
        near.clear();
        m.near(x, r, &mut near);
        m.contacts(&near, x, r, &mut sc, &mut out);
        hits += out.len();
    }
    let dt = t0.elapsed().as_secs_f64();
    println!("grid {:?}", m.grid.stats());
    let mut rng = Rng(1);
    let mut pos = DVec3::X;
    let t1 = std::time::Instant::now();
    let mut cands = 0;
    for _ in 0..n {
        let x = walk(&mut rng, &mut pos, r);
        near.clear();
        m.near(x, r, &mut near);
        cands += near.len();
    }
    println!(
        "near alone {:.0} ns, {:.1} triangles per query",
        t1.elapsed().as_secs_f64() / n as f64 * 1e9,
        cands as f64 / n as f64
    );
    println!(
        "{} triangles, {} bytes: {:.0} ns per query, {hits} contacts",
        m.len(),
        m.bytes(),
        dt / n as f64 * 1e9
    );
}
