//! Wall geometry through the public API: finite plates (faces, edges,
//! corners) and a rotating drum shell.
//!
//! Facts checked: a plate carries a rolling sphere at its weight overlap and
//! drops it past its edge; a contact beyond a corner (an edge) has its
//! normal towards the corner (perpendicular to the edge), the overlap and
//! the force `k_n d` along it, the wall load opposite; a turning drum's
//! friction on a resting sphere points along the surface velocity `W x r`
//! and drags it along.

mod support;

use glam::DVec3;
use scree::contact::{Damping, PairCoeffs};
use scree::sim::Simulation;
use scree::walls::{Analytic, Cylinder, Motion, Plate, Rotation, Shape, WallSet};
use support::*;

const KN: f64 = 1.0e4;

/// Horizontal square plate, 60 x 60 mm, centred at the origin, normal +z.
fn plate() -> Plate {
    Plate {
        center: DVec3::ZERO,
        normal: DVec3::Z,
        u: DVec3::X,
        half: [0.03, 0.03],
    }
}

fn wall_of(name: &str, shapes: Vec<Shape>, rotation: Option<Rotation>) -> WallSet {
    WallSet::new(vec![scree::walls::Wall {
        motion: rotation.map(Motion::Spin).into_iter().collect(),
        ..wall(name, shapes)
    }])
}

/// One sphere (`RADIUS`, `DENSITY`) at `x`, moving at `v`, spinning at `w`,
/// among `walls`; Hooke `k_n = KN`, `k_s = 0.4 k_n`, restitution `e`,
/// `mu_s`, RD; skin `0.1 R`.
fn one_sphere(x: DVec3, v: DVec3, w: DVec3, walls: WallSet, e: f64, mu_s: f64) -> SimBuilder {
    SimBuilder::new()
        .skin(0.1 * RADIUS)
        .law(hooke_law(Damping::Rd))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, e).with_mu_s(mu_s))
        .sphere(x, v, w, RADIUS, DENSITY)
        .walls(walls)
}

/// A sphere rolling on a finite plate is carried (centre at `R - m g/k_n`)
/// while over the plate, and past the edge (`x = 0.03`) it tips over and
/// drops: 0.3 s later its centre is more than one radius below the plate
/// (a plane would hold it at `z = R` forever). Tolerances: supported height
/// within 1e-3 R of the equilibrium while over the face.
#[test]
fn sphere_rolls_off_plate_edge_and_falls() {
    let m = sphere_mass(RADIUS, DENSITY);
    let d_eq = m * G / KN;
    let v0 = 0.2;
    let walls = wall_of("plate", vec![Shape::Plate(plate())], None);
    let mut sim = one_sphere(
        DVec3::new(0.0, 0.0, RADIUS - d_eq),
        v0 * DVec3::X,
        (v0 / RADIUS) * DVec3::Y, // rolling, no slip
        walls,
        0.3,
        0.5,
    )
    .build();
    let mut worst_face = 0.0f64;
    while sim.time() < 0.3 {
        sim.step();
        let x = sim.state.particles.x[0];
        if x.x < 0.03 - 1e-4 {
            worst_face = worst_face.max((x.z - (RADIUS - d_eq)).abs());
        }
    }
    let x = sim.state.particles.x[0];
    println!("plate edge: height error over face {worst_face:.2e} m, final x = {x}");
    assert!(
        worst_face < 1e-3 * RADIUS,
        "not carried by the face: {worst_face}"
    );
    assert!(x.x > 0.03, "did not pass the edge: {x}");
    assert!(x.z < -RADIUS, "did not fall below the plate: {x}");
    assert_eq!(sim.last.contacts, 0);
}

/// Beyond a corner of the plate, the contact is with the corner point `c`:
/// the normal is the unit vector from the sphere centre to `c`, the overlap
/// `R - |c - x|`, and the force pushes the sphere straight away from `c`
/// with magnitude `k_n d`. An edge contact's normal is perpendicular to the
/// edge. Tolerances: 1e-12 on directions, 1e-9 relative on the force.
#[test]
fn plate_corner_and_edge_normals() {
    let corner = DVec3::new(0.03, 0.03, 0.0);
    let dir = DVec3::new(1.0, 2.0, 1.5).normalize();
    let d = 0.01 * RADIUS;
    let x = corner + (RADIUS - d) * dir;
    let hit = Analytic::Plate(plate())
        .hit(x, RADIUS, 0.0)
        .expect("corner contact");
    println!(
        "corner hit: n = {}, overlap = {:e}, p = {}",
        hit.n, hit.overlap, hit.p
    );
    assert!(
        (hit.n + dir).length() < 1e-12,
        "normal {} vs {}",
        hit.n,
        -dir
    );
    assert!((hit.p - corner).length() < 1e-15);
    assert!((hit.overlap - d).abs() < 1e-12 * RADIUS);

    // an edge: beyond x = 0.03 only; the normal has no y component
    let xe = DVec3::new(0.03, 0.01, 0.0) + (RADIUS - d) * DVec3::new(0.6, 0.0, 0.8);
    let he = Analytic::Plate(plate())
        .hit(xe, RADIUS, 0.0)
        .expect("edge contact");
    assert!(
        (he.n - DVec3::new(-0.6, 0.0, -0.8)).length() < 1e-12,
        "edge normal {}",
        he.n
    );

    // the same corner contact in a simulation (no gravity, at rest)
    let walls = wall_of("plate", vec![Shape::Plate(plate())], None);
    let sim: Simulation = one_sphere(x, DVec3::ZERO, DVec3::ZERO, walls, 0.5, 0.0)
        .dt(1e-6)
        .no_gravity()
        .build();
    let f = sim.state.particles.f[0];
    assert_eq!(sim.last.contacts, 1);
    assert!(
        (f.normalize() - dir).length() < 1e-12,
        "force {f} not along {dir}"
    );
    assert!(
        rel_err(f.length(), KN * d) < 1e-9,
        "|F| = {} vs {}",
        f.length(),
        KN * d
    );
    assert!((sim.last.wall_force[0] + f).length() < 1e-12 * f.length());
}

/// A sphere resting at the bottom of a drum (inner radius 0.1 m, axis y)
/// that starts turning at `W = 2 rad/s` about +y: the wall surface at the
/// contact point `p` moves with `W x (p - c)` (here `-x`), so the friction
/// force on the sphere points along `W x r` and drags it that way.
/// Tolerances: direction cosine > 0.999 at every step of the first 10 ms;
/// after 50 ms the sphere moves along `-x`.
#[test]
fn drum_wall_drags_resting_sphere_along_surface_velocity() {
    let m = sphere_mass(RADIUS, DENSITY);
    let d_eq = m * G / KN;
    let drum = Cylinder {
        center: DVec3::ZERO,
        axis: DVec3::Y,
        radius: 0.1,
        half_length: 0.05,
    };
    let rot = Rotation {
        point: DVec3::ZERO,
        axis: DVec3::Y,
        omega: 2.0,
        start: 0.0,
        ramp: 0.0,
    };
    let walls = wall_of("drum", vec![Shape::Cylinder(drum)], Some(rot));
    let mut sim = one_sphere(
        DVec3::new(0.0, 0.0, -(0.1 - RADIUS + d_eq)),
        DVec3::ZERO,
        DVec3::ZERO,
        walls,
        0.3,
        0.5,
    )
    .build();
    let mut worst_cos = 1.0f64;
    while sim.time() < 0.05 {
        sim.step();
        let x = sim.state.particles.x[0];
        let hit = sim.state.walls.analytic[0]
            .shape
            .hit(x, RADIUS, 0.0)
            .expect("left the drum wall");
        let surface_v = sim.state.walls.motion[0].omega.cross(hit.p - rot.point);
        let f = -sim.last.wall_force[0]; // force on the sphere
        let f_t = f - f.dot(hit.n) * hit.n;
        if sim.time() <= 0.01 {
            let cos = f_t.dot(surface_v) / (f_t.length() * surface_v.length());
            worst_cos = worst_cos.min(cos);
        }
    }
    let v = sim.state.particles.v[0];
    println!("drum: worst direction cosine {worst_cos:.6}, v after 50 ms = {v}");
    assert!(
        worst_cos > 0.999,
        "friction not along W x r (cos {worst_cos})"
    );
    assert!(
        v.x < -1e-3 && v.x.abs() > 10.0 * v.y.abs(),
        "not dragged along -x: {v}"
    );
}
