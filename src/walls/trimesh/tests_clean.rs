//! Cleaning, placement and `near` tests.

use super::closest::distance_squared;
use super::tests::{Rng, cube, floor, mesh, v};
use super::*;
use proptest::prelude::*;

#[test]
fn cleaning_soup_degenerate_duplicate_open() {
    let c = cube(DVec3::ZERO, DVec3::ONE, false);
    let m = mesh(&c);
    let rep = &m.report;
    assert_eq!(
        (m.len(), m.vertices.len(), rep.vertices_merged),
        (12, 8, 28)
    );
    assert_eq!(
        (
            rep.open_edges,
            rep.nonmanifold_edges,
            rep.inconsistent_edges
        ),
        (0, 0, 0)
    );
    assert_eq!(m.edge_count(), 18);
    assert!((m.area() - 6.0).abs() < 1e-12);
    assert_eq!(m.bounds(), (DVec3::ZERO, DVec3::ONE));
    let (cen, rad) = m.bounding_sphere();
    assert!(m.vertices.iter().all(|p| (*p - cen).length() <= rad));
    assert!(m.bytes() >= 12 * 12 + 8 * 24);
    // Near-coincident copies, a collinear, a repeated-corner and a duplicate triangle.
    let mut soup = c.clone();
    for t in soup.iter_mut().step_by(3) {
        t[0] += DVec3::splat(1e-11);
    }
    soup.push([v(0., 0., 0.), v(0.5, 0., 0.), v(1., 0., 0.)]);
    soup.push([v(0., 0., 0.), v(0., 0., 0.), v(1., 1., 0.)]);
    soup.push([c[4][0], c[4][2], c[4][1]]);
    let m = mesh(&soup);
    let rep = &m.report;
    assert_eq!(rep.triangles_read, 15);
    assert_eq!((rep.degenerate_dropped, rep.duplicate_dropped), (2, 1));
    assert_eq!((m.len(), m.vertices.len(), rep.open_edges), (12, 8, 0));
    // An open box: the rim of the missing face.
    let m = mesh(&cube(DVec3::ZERO, DVec3::ONE, true));
    assert_eq!((m.len(), m.report.open_edges), (10, 4));
    // Two faces glued to one edge of a third: non-manifold.
    let mut t = cube(DVec3::ZERO, DVec3::ONE, false);
    t.push([v(0., 0., 0.), v(1., 0., 0.), v(0.5, -1., -1.)]);
    assert_eq!(mesh(&t).report.nonmanifold_edges, 1);
}

/// One triangle appended 1,000 or 10,000 km off a shipped mesh changes
/// nothing of the mesh itself (the merge tolerance is each vertex's own) and
/// is reported as a far piece; a mesh of two walls a few sizes apart has
/// none.
#[test]
fn a_far_stray_triangle_keeps_the_mesh_and_is_reported() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/meshes");
    for name in ["silo.stl", "drum-60.stl"] {
        let path = dir.join(name);
        let base = load(&path, &MeshOptions::default()).unwrap();
        assert!(base.report.far.is_none(), "{name}: {:?}", base.report.far);
        let n = base.len();
        for off in [1e6, 1e7] {
            let mut soup: Vec<[DVec3; 3]> = (0..n as u32).map(|t| base.triangle(t)).collect();
            let far = v(off, 0.0, 0.0);
            soup.push([far, far + v(0.005, 0.0, 0.0), far + v(0.0, 0.005, 0.0)]);
            let m = mesh(&soup);
            assert_eq!(m.len(), n + 1, "{name}: triangles kept");
            assert_eq!(m.vertices.len(), base.vertices.len() + 3, "{name}");
            assert_eq!(m.report.degenerate_dropped, 0, "{name}");
            assert_eq!(
                m.snap(),
                base.snap(),
                "{name}: the snap distance is local too"
            );
            let f = m
                .report
                .far
                .as_ref()
                .expect("the stray triangle is reported");
            assert_eq!(
                (f.pieces, f.triangles, f.first_triangle),
                (1, 1, n),
                "{name}"
            );
            assert!((f.gap - off).abs() < 1.0, "{f:?}");
            let (lo, hi) = base.bounds();
            assert_eq!(f.main_extent, (hi - lo).max_element(), "{name}");
        }
    }
    // two cubes 3 sizes apart: one machine, nothing far
    let mut two = cube(DVec3::ZERO, DVec3::ONE, false);
    two.extend(cube(v(4., 0., 0.), v(5., 1., 1.), false));
    assert_eq!(mesh(&two).report.far, None);
}

#[test]
fn cleaning_errors() {
    let mut c = cube(DVec3::ZERO, DVec3::ONE, false);
    c[7][2].y = f64::NAN;
    let e = from_triangles(&c, &MeshOptions::default()).unwrap_err();
    assert!(matches!(e, MeshError::NonFinite { triangle: 7, .. }), "{e}");
    assert!(e.to_string().contains("triangle 7"), "{e}");
    let e = from_triangles(&[], &MeshOptions::default()).unwrap_err();
    assert!(matches!(e, MeshError::NoTriangles { .. }), "{e}");
    assert!(e.to_string().contains("contains no triangles"), "{e}");
    let flat = [[v(0., 0., 0.), v(1., 0., 0.), v(2., 0., 0.)]];
    let e = from_triangles(&flat, &MeshOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no triangles left"), "{e}");
    for scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let o = MeshOptions {
            scale,
            ..MeshOptions::default()
        };
        let e = from_triangles(&cube(DVec3::ZERO, DVec3::ONE, false), &o).unwrap_err();
        assert!(matches!(e, MeshError::BadOptions { .. }), "{e}");
        assert!(e.to_string().contains("scale"), "{e}");
    }
}

#[test]
fn placement_scale_rotate_translate() {
    let o = MeshOptions {
        scale: 2.0,
        rotate: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
        translate: v(10., 0., 0.),
        ..MeshOptions::default()
    };
    let m = from_triangles(&cube(DVec3::ZERO, v(1., 2., 3.), false), &o).unwrap();
    let (lo, hi) = m.bounds();
    assert!((lo - v(6., 0., 0.)).length() < 1e-12, "{lo}");
    assert!((hi - v(10., 2., 6.)).length() < 1e-12, "{hi}");
    assert!((m.area() - 4.0 * 22.0).abs() < 1e-9);
}

/// A bumpy open surface plus a random soup, for `near`.
fn random_mesh(seed: u64) -> TriMesh {
    let mut rng = Rng(seed);
    let (mut t, _) = floor(10, 0.1, seed);
    for tri in &mut t {
        for p in tri.iter_mut() {
            p.z = 0.05 * (7.0 * p.x).sin() * (5.0 * p.y).cos();
        }
    }
    for _ in 0..60 {
        let c = v(rng.f(-0.2, 1.2), rng.f(-0.2, 1.2), rng.f(-0.3, 0.5));
        let s = rng.f(0.01, 0.4);
        let mut p = || c + s * v(rng.f(-1., 1.), rng.f(-1., 1.), rng.f(-1., 1.));
        t.push([p(), p(), p()]);
    }
    mesh(&t)
}

fn brute(m: &TriMesh, x: DVec3, reach: f64) -> Vec<u32> {
    (0..m.len() as u32)
        .filter(|&t| distance_squared(x, m.triangle(t)) < reach * reach)
        .collect()
}

#[test]
fn near_matches_brute_force() {
    let m = random_mesh(5);
    let mut rng = Rng(99);
    let mut out = vec![u32::MAX];
    for _ in 0..3000 {
        let x = v(rng.f(-0.5, 1.5), rng.f(-0.5, 1.5), rng.f(-0.6, 0.8));
        let reach = rng.f(0.0, 0.3);
        out.truncate(1);
        m.near(x, reach, &mut out);
        assert_eq!(out[0], u32::MAX, "near must append");
        assert_eq!(&out[1..], &brute(&m, x, reach)[..], "{x} {reach}");
    }
    let all: Vec<u32> = (0..m.len() as u32).collect();
    for (x, reach, want) in [
        (v(0.5, 0.5, 0.), f64::INFINITY, all.clone()),
        (v(1e300, -1e300, 0.), 1.0, vec![]),
        (v(1e150, -1e150, 0.), 1e151, all.clone()),
        (v(f64::NAN, 0., 0.), 1.0, vec![]),
        (v(0.5, 0.5, 0.), f64::NAN, vec![]),
        (v(0.5, 0.5, 0.), 0.0, vec![]),
        (v(50., 50., 50.), 1.0, vec![]),
    ] {
        let mut out = Vec::new();
        m.near(x, reach, &mut out);
        assert_eq!(out, want, "{x} {reach}");
    }
}

proptest! {
    #[test]
    fn near_matches_brute_force_prop(
        seed in 0u64..20, x in -1.0f64..2.0, y in -1.0f64..2.0, z in -1.0f64..1.0,
        reach in 0.0f64..0.5,
    ) {
        let m = random_mesh(seed);
        let p = v(x, y, z);
        let mut out = Vec::new();
        m.near(p, reach, &mut out);
        prop_assert_eq!(out, brute(&m, p, reach));
    }
}

#[test]
fn grid_stays_small_for_slivers_and_mixed_sizes() {
    let mut rng = Rng(3);
    let mut t = Vec::new();
    // Long slivers across the whole box, and a cloud of tiny triangles.
    for i in 0..500 {
        let o = v(rng.f(0., 1.), rng.f(0., 1.), 0.0);
        let dz = 0.01 * (i as f64 + 1.0) / 500.0;
        t.push([o, v(1.0 - o.x, 1.0 - o.y, 1.0), o + v(0.001, 0.0, dz)]);
    }
    for _ in 0..3000 {
        let c = v(rng.f(0., 1.), rng.f(0., 1.), rng.f(0., 1.));
        let s = 1e-3;
        let mut p = || c + s * v(rng.f(-1., 1.), rng.f(-1., 1.), rng.f(-1., 1.));
        t.push([p(), p(), p()]);
    }
    let m = mesh(&t);
    let (dims, _, entries) = m.grid.stats();
    assert!(dims.iter().product::<usize>() <= 4 * m.len() + 8);
    assert!(entries <= 64 * m.len() + 4096, "{entries}");
    for _ in 0..500 {
        let x = v(rng.f(-0.1, 1.1), rng.f(-0.1, 1.1), rng.f(-0.1, 1.1));
        let reach = rng.f(0.0, 0.05);
        let mut out = Vec::new();
        m.near(x, reach, &mut out);
        assert_eq!(out, brute(&m, x, reach));
    }
}
