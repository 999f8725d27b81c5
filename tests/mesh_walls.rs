//! Mesh walls against analytic walls and closed forms.
//!
//! Facts checked: a sphere at rest on a flat floor of triangles (two, an
//! irregular triangulation with a vertex under it, a shared edge under it)
//! sinks `m g / k_n` with one contact, as on a plane; a sphere sliding
//! then rolling across a fine irregular floor follows the plane's
//! trajectory to 1e-6 m with one contact at every step (its springs
//! survive the edges); head-on impacts on a face, a convex edge and a
//! convex vertex rebound at the plane's restitution; a sphere slides down
//! a meshed incline at `g (sin t - mu cos t)`; a lifting floor carries a
//! sphere at its speed and a moving belt brings one to `2/7` of its speed;
//! a tilt program holds its angles at the programmed times; a stray
//! triangle 1,000 km off a shipped silo leaves its triangles as they were
//! and `check` warns of it; a mesh contact's history taken out of the
//! store and put into a fresh one goes on with the same bits.

mod support;

use glam::{DQuat, DVec3};
use scree::contact::{Damping, PairCoeffs};
use scree::neighbor::{ContactKey, NeighborList};
use scree::sim::Simulation;
use scree::walls::{Motion, Plate, Program, Wall, WallSet, tessellate};
use support::binary::{arg, scree_ok, write};
use support::*;

const KN: f64 = 1.0e4;

/// A sphere of `RADIUS` at `x` with velocity `v` among `walls`, Hooke RD
/// `k_n = KN`, `k_s = 0.4 k_n`, restitution `e`, sliding friction `mu_s`.
fn one(x: DVec3, v: DVec3, walls: Vec<Wall>, e: f64, mu_s: f64) -> SimBuilder {
    SimBuilder::new()
        .skin(0.2 * RADIUS)
        .law(hooke_law(Damping::Rd))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, e).with_mu_s(mu_s))
        .sphere(x, v, DVec3::ZERO, RADIUS, DENSITY)
        .walls(WallSet::new(walls))
}

/// The square floor `|x|, |y| <= 0.05` at z = 0 as two triangles split
/// along the diagonal `x = y`.
fn two_triangles() -> Vec<[DVec3; 3]> {
    let h = 0.05;
    let (a, b, c, d) = (
        DVec3::new(-h, -h, 0.0),
        DVec3::new(h, -h, 0.0),
        DVec3::new(h, h, 0.0),
        DVec3::new(-h, h, 0.0),
    );
    vec![[a, b, c], [a, c, d]]
}

/// Steps `sim` `n` times; panics unless it has exactly `contacts`
/// contacts after every step from the first.
fn run_with_contacts(sim: &mut Simulation, n: usize, contacts: usize, what: &str) {
    for k in 0..n {
        sim.step();
        assert_eq!(sim.last.contacts, contacts, "{what}: step {k}");
    }
}

#[test]
fn sphere_rests_on_any_tessellation_at_the_plane_overlap() {
    let m = sphere_mass(RADIUS, DENSITY);
    let d_eq = m * G / KN;
    let on_vertex = DVec3::new(0.0123, -0.0071, 0.0);
    let floors = [
        (
            "two triangles, on a face",
            two_triangles(),
            DVec3::new(0.02, -0.01, 0.0),
        ),
        (
            "two triangles, on the shared edge",
            two_triangles(),
            DVec3::new(0.013, 0.013, 0.0),
        ),
        (
            "irregular, on a vertex",
            floor_triangles(0.05, 9, 0.3, 7, Some(on_vertex)),
            on_vertex,
        ),
        (
            "irregular, on a face",
            floor_triangles(0.05, 9, 0.3, 8, None),
            DVec3::new(-0.0031, 0.0177, 0.0),
        ),
    ];
    // starts half-way to equilibrium, at rest; damped out after 0.05 s
    let start = |xy: DVec3| xy + DVec3::Z * (RADIUS - 0.5 * d_eq);
    let mut plane = one(
        start(DVec3::ZERO),
        DVec3::ZERO,
        vec![plane_wall("floor", DVec3::ZERO, DVec3::Z)],
        0.1,
        0.0,
    )
    .build();
    run_with_contacts(&mut plane, 5000, 1, "plane");
    let z_plane = plane.state.particles.x[0].z;
    assert!(
        (RADIUS - z_plane - d_eq).abs() < 1e-6 * d_eq,
        "plane: {}",
        RADIUS - z_plane
    );
    for (what, tris, xy) in floors {
        let mut sim = one(
            start(xy),
            DVec3::ZERO,
            vec![mesh_wall("floor", &tris)],
            0.1,
            0.0,
        )
        .build();
        run_with_contacts(&mut sim, 5000, 1, what);
        let p = sim.state.particles.x[0];
        assert!(
            (p.z - z_plane).abs() < 1e-15,
            "{what}: z {} against the plane's {z_plane}",
            p.z
        );
        assert!(
            (p.truncate() - xy.truncate()).length() < 1e-15,
            "{what}: drifted to {p}"
        );
        // the wall's load is the sphere's weight
        assert!(
            (sim.last.wall_force[0].z + m * G).abs() < 1e-9 * m * G,
            "{what}: {}",
            sim.last.wall_force[0]
        );
    }
}

/// Slides at `v0`, rolls once friction has spun it up (at `5/7 v0` less
/// what the rolling resistance took meanwhile), and stops by rolling
/// resistance (EPSD, the default law): the same path on a
/// fine irregular mesh (5 mm cells, corners jittered by 0.3 cells) as on
/// the plane, to 1e-6 m at every step, with one contact at every step.
#[test]
fn sphere_rolls_across_a_fine_irregular_floor_as_on_a_plane() {
    let c = hooke(KN, 0.3, 0.3, 0.05, 0.05, 0.3);
    let m = sphere_mass(RADIUS, DENSITY);
    let x0 = DVec3::new(-0.08, 0.003, RADIUS - m * G / KN);
    let v0 = DVec3::new(0.3, 0.0, 0.0);
    let build = |w: Wall| {
        SimBuilder::new()
            .skin(0.2 * RADIUS)
            .coeffs(c)
            .sphere(x0, v0, DVec3::ZERO, RADIUS, DENSITY)
            .walls(WallSet::new(vec![w]))
            .build()
    };
    let mut plane = build(plane_wall("floor", DVec3::ZERO, DVec3::Z));
    let mut mesh = build(mesh_wall("floor", &floor_triangles(0.1, 40, 0.3, 3, None)));
    let mut rolled = false;
    for k in 0..70_000 {
        plane.step();
        mesh.step();
        assert_eq!(mesh.last.contacts, 1, "step {k}");
        let d = (mesh.state.particles.x[0] - plane.state.particles.x[0]).length();
        assert!(d < 1e-6, "step {k}: {d} m from the plane's path");
        let (v, w) = (mesh.state.particles.v[0].x, mesh.state.particles.w[0].y);
        if !rolled && (v - w * RADIUS).abs() < 1e-4 {
            // friction spins it up against the rolling torque mu_r R F_n:
            // slip ends when v0 - mu g t = 5/2 (mu - mu_r) g t, at
            // v0 5/2 (mu - mu_r) / (mu + 5/2 (mu - mu_r)) (5/7 v0 without
            // rolling resistance)
            let spin = 2.5 * (0.3 - 0.05);
            assert!(
                rel_err(v, 0.3 * spin / (0.3 + spin)) < 1e-3,
                "step {k}: rolls at {v}"
            );
            rolled = true;
        }
    }
    assert!(rolled);
    let v = mesh.state.particles.v[0].length();
    assert!(v < 1e-3, "still moving at {v} m/s");
    assert!(
        mesh.state.particles.x[0].x > -0.05,
        "it did roll: {}",
        mesh.state.particles.x[0]
    );
}

/// A sphere sliding across the fine irregular floor: after 3,000 steps
/// its one mesh contact comes out of the store (key, started history,
/// unit normal in the mesh frame), the store then empty; put into a fresh
/// list's store, the next 3,000 steps agree bit for bit with a run left
/// alone, and a run that lost the contact does not.
#[test]
fn a_mesh_contact_taken_out_and_put_back_keeps_the_trajectory() {
    let c = hooke(KN, 0.3, 0.3, 0.05, 0.05, 0.3);
    let m = sphere_mass(RADIUS, DENSITY);
    let x0 = DVec3::new(-0.08, 0.003, RADIUS - m * G / KN);
    let build = || {
        SimBuilder::new()
            .skin(0.2 * RADIUS)
            .coeffs(c)
            .sphere(x0, DVec3::new(0.3, 0.0, 0.0), DVec3::ZERO, RADIUS, DENSITY)
            .walls(WallSet::new(vec![mesh_wall(
                "floor",
                &floor_triangles(0.1, 40, 0.3, 3, None),
            )]))
            .build()
    };
    let (mut a, mut b, mut lost) = (build(), build(), build());
    for _ in 0..3000 {
        a.step();
        b.step();
        lost.step();
    }
    let id = b.state.particles.id[0];
    let out = b.state.nl.take_contacts(id);
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(matches!(out[0].key, ContactKey::Mesh { id: 0, .. }));
    assert!(out[0].hist.started && out[0].hist.s.length() > 0.0);
    assert!((out[0].normal.length() - 1.0).abs() < 1e-12);
    assert!(b.state.nl.contacts().is_empty());
    let mut fresh = NeighborList::new(b.state.nl.skin());
    fresh.put_contacts(&b.state.particles, &b.state.walls, &out);
    b.state.nl = fresh;
    assert_eq!(b.state.nl.contacts(), out);
    lost.state.nl.take_contacts(id);
    for k in 0..3000 {
        a.step();
        b.step();
        lost.step();
        assert_same_bits(&state_bits(&a), &state_bits(&b), &format!("step {k}"));
    }
    assert_ne!(state_bits(&a), state_bits(&lost), "the history mattered");
}

/// Rebound speed over approach speed of a head-on impact at 0.5 m/s, no
/// gravity, the sphere starting 1 mm clear of the feature.
fn restitution(walls: Vec<Wall>, towards: DVec3, feature: DVec3) -> f64 {
    let v = 0.5 * towards;
    let x = feature - towards * (RADIUS + 1e-3);
    let mut sim = one(x, v, walls, 0.5, 0.0).no_gravity().build();
    let mut touched = false;
    for _ in 0..20_000 {
        sim.step();
        touched |= sim.last.contacts > 0;
        if touched && sim.last.contacts == 0 {
            break;
        }
    }
    assert!(touched && sim.last.contacts == 0, "the impact did not end");
    -sim.state.particles.v[0].dot(towards) / 0.5
}

#[test]
fn impacts_on_a_face_an_edge_and_a_vertex_rebound_at_the_plane_restitution() {
    let e_plane = restitution(
        vec![plane_wall("floor", DVec3::ZERO, DVec3::Z)],
        -DVec3::Z,
        DVec3::ZERO,
    );
    assert!((e_plane - 0.5).abs() < 0.01, "plane: {e_plane}");
    let down = -DVec3::Z;
    let face = restitution(
        vec![mesh_wall("floor", &two_triangles())],
        down,
        DVec3::new(0.01, -0.02, 0.0),
    );
    // a roof ridge along y (faces 30 degrees down each side)
    let s = 0.03 * 30f64.to_radians().tan();
    let (l0, l1) = (DVec3::new(0.0, -0.03, 0.0), DVec3::new(0.0, 0.03, 0.0));
    let (a0, a1) = (DVec3::new(-0.03, -0.03, -s), DVec3::new(-0.03, 0.03, -s));
    let (b0, b1) = (DVec3::new(0.03, -0.03, -s), DVec3::new(0.03, 0.03, -s));
    let roof = vec![[a0, l0, l1], [a0, l1, a1], [l0, b0, b1], [l0, b1, l1]];
    let edge = restitution(vec![mesh_wall("roof", &roof)], down, DVec3::ZERO);
    // a four-sided pyramid with its apex at the origin
    let base = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .map(|(x, y)| DVec3::new(0.03 * x, 0.03 * y, -0.02));
    let pyramid: Vec<_> = (0..4)
        .map(|k| [base[k], base[(k + 1) % 4], DVec3::ZERO])
        .collect();
    let vertex = restitution(vec![mesh_wall("pyramid", &pyramid)], down, DVec3::ZERO);
    for (what, e) in [("face", face), ("edge", edge), ("vertex", vertex)] {
        assert!(
            (e - e_plane).abs() < 1e-9,
            "{what}: {e} against the plane's {e_plane}"
        );
    }
}

/// A sphere on a 30 degree incline of 60 triangles with `mu_s = 0.1`
/// (below `2/7 tan 30 = 0.165`, so it slides) accelerates at `g (sin 30 -
/// 0.1 cos 30) = 4.055 m/s^2`: measured from its travel between 0.05 s
/// and 0.15 s, to 1e-3 relative, one contact at every step.
#[test]
fn sphere_slides_down_a_meshed_incline_at_the_closed_form_rate() {
    let t = 30f64.to_radians();
    let (down_slope, normal) = (
        DVec3::new(t.cos(), 0.0, -t.sin()),
        DVec3::new(t.sin(), 0.0, t.cos()),
    );
    let incline = Plate {
        center: DVec3::ZERO,
        normal,
        u: down_slope,
        half: [0.3, 0.05],
    };
    let m = sphere_mass(RADIUS, DENSITY);
    let d_eq = m * G * t.cos() / KN;
    let x0 = -0.25 * down_slope + (RADIUS - d_eq) * normal;
    let tris = tessellate::plate(&incline, 30, 1);
    let mut sim = one(x0, DVec3::ZERO, vec![mesh_wall("incline", &tris)], 0.3, 0.1).build();
    let along = |sim: &Simulation| (sim.state.particles.x[0] - x0).dot(down_slope);
    run_with_contacts(&mut sim, 5000, 1, "incline");
    let s1 = along(&sim);
    run_with_contacts(&mut sim, 10_000, 1, "incline");
    let s2 = along(&sim);
    let v1 = sim.state.particles.v[0].dot(down_slope);
    let a = 2.0 * (s2 - s1 - 0.0) / (0.15f64.powi(2) - 0.05f64.powi(2));
    let expected = G * (t.sin() - 0.1 * t.cos());
    assert!(rel_err(a, expected) < 1e-3, "a = {a} against {expected}");
    assert!(rel_err(v1, expected * 0.15) < 1e-3, "v = {v1}");
}

/// A floor lifting at 0.05 m/s carries a resting sphere at its speed; a
/// belt moving at 0.1 m/s under a sphere at rest (friction 0.5) brings it
/// to `2/7` of its speed, rolling without slip (`v + w R = V`... the
/// contact point moves with the belt).
#[test]
fn moving_mesh_floors_lift_and_carry_a_sphere() {
    let m = sphere_mass(RADIUS, DENSITY);
    let d_eq = m * G / KN;
    let moving = |v: DVec3| Wall {
        motion: vec![Motion::Velocity {
            velocity: v,
            start: 0.0,
            stop: f64::INFINITY,
        }],
        ..mesh_wall("floor", &two_triangles())
    };
    let x0 = DVec3::new(0.01, 0.0, RADIUS - d_eq);
    let mut lift = one(x0, DVec3::ZERO, vec![moving(0.05 * DVec3::Z)], 0.1, 0.0).build();
    run_with_contacts(&mut lift, 20_000, 1, "lift");
    let (z, vz) = (lift.state.particles.x[0].z, lift.state.particles.v[0].z);
    assert!((vz - 0.05).abs() < 1e-6, "lifted at {vz}");
    assert!((z - (x0.z + 0.05 * 0.2)).abs() < 1e-6, "at {z}");
    // the drive lifts the weight: power m g V
    assert!(rel_err(-lift.last.wall_force[0].z, m * G) < 1e-6);

    let mut belt = one(x0, DVec3::ZERO, vec![moving(0.1 * DVec3::X)], 0.1, 0.5).build();
    run_with_contacts(&mut belt, 20_000, 1, "belt");
    let v = belt.state.particles.v[0].x;
    assert!(rel_err(v, 0.2 / 7.0) < 1e-3, "carried at {v}");
    let slip = v - belt.state.particles.w[0].y * RADIUS - 0.1;
    assert!(slip.abs() < 1e-4, "slips at {slip} m/s");
}

/// A plate tilting by a program of (time, angle) about x: at each
/// programmed time its triangles are turned by the programmed angle.
#[test]
fn tilt_program_reaches_its_angles_at_the_programmed_times() {
    let program = Program {
        points: vec![
            (0.0, 0.0),
            (0.01, 10f64.to_radians()),
            (0.03, 40f64.to_radians()),
        ],
    };
    let chute = Wall {
        motion: vec![Motion::Angles {
            point: DVec3::ZERO,
            axis: DVec3::X,
            program: program.clone(),
        }],
        ..mesh_wall("chute", &two_triangles())
    };
    let mut sim = one(
        DVec3::new(0.0, 0.0, 0.5),
        DVec3::ZERO,
        vec![chute],
        0.1,
        0.0,
    )
    .build();
    let mut at = 0;
    for (t, angle) in [(0.01, 10.0), (0.02, 25.0), (0.03, 40.0), (0.04, 40.0)] {
        let steps = (t / 1e-5f64).round() as usize;
        for _ in at..steps {
            sim.step();
        }
        at = steps;
        let m = &sim.state.walls.meshes[0].shape;
        let q = DQuat::from_axis_angle(DVec3::X, f64::to_radians(angle));
        let corner = DVec3::new(0.05, 0.05, 0.0);
        let d = (m.to_world(corner) - q * corner).length();
        assert!(
            d < 1e-12,
            "t = {t} s: {d} m off the programmed {angle} degrees"
        );
        // walls.pvd draws the triangles where they are
        let drawn = sim.state.walls.drawn(0.1);
        assert_eq!((drawn.len(), drawn[0].1.polys.len()), (1, 2));
        let off = (drawn[0].1.points.iter())
            .map(|p| (*p - q * corner).length())
            .fold(f64::INFINITY, f64::min);
        assert!(off < 1e-12, "t = {t} s: the drawn corner is {off} m off");
    }
}

/// The drum mesh that `scenarios/drum-60-mesh.toml` reads is what
/// `examples/drum_mesh.rs` writes.
/// A shipped silo with one triangle appended 1,000 km away keeps every
/// triangle, and `scree check` warns of the stray piece, naming it; the
/// particle-size warning judges the silo, not the box the stray widens.
#[test]
fn check_warns_of_a_far_stray_triangle_and_keeps_the_mesh() {
    use scree::walls::trimesh::{MeshOptions, load, write_stl};
    let silo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/meshes/silo.stl");
    let m = load(&silo, &MeshOptions::default()).unwrap();
    let mut tris: Vec<[DVec3; 3]> = (0..m.len() as u32).map(|t| m.triangle(t)).collect();
    let far = DVec3::new(1e6, 0.0, 0.0);
    tris.push([far, far + DVec3::X, far + DVec3::Y]);
    let d = support::binary::tmpdir("mesh_walls", "stray");
    write_stl(&d.join("silo.stl"), &tris).unwrap();
    let text = r#"[run]
duration = 0.01
dt = 5e-6

[contact]
kn = 1.0e4
ks = 4.0e3

[contact.pp]
restitution = 0.5

[contact.wp]
restitution = 0.5

[[particles]]
count = 10
density = 2500.0
radius = { distribution = "fixed", value = 0.002 }
region = { kind = "box", min = [-0.01, -0.01, 0.2], max = [0.01, 0.01, 0.25] }

[[walls]]
name = "silo"
kind = "mesh"
file = "silo.stl"
"#;
    let sc = write(&d, "s.toml", text);
    let out = support::binary::stdout(&scree_ok(&["check", arg(&sc)]));
    assert!(out.contains(&format!("{} triangles", m.len() + 1)), "{out}");
    assert!(
        out.contains(
            "warning: mesh `silo`: 1 triangle(s) in 1 piece(s) lie far from the rest, the nearest 1.0000e6 m from the main piece (largest extent 3.6000e-1 m)"
        ),
        "{out}"
    );
    assert!(
        out.contains(&format!(
            "the first is triangle {} (0-based, in file order)",
            m.len()
        )),
        "{out}"
    );
    assert!(!out.contains("is scale right"), "{out}");
}

#[test]
fn shipped_drum_mesh_is_the_generator_output() {
    support::binary::assert_shipped_mesh_is_example_output("drum_mesh", "drum-60.stl");
}

/// 300 spheres in the shipped drum mesh, which turns at 60 rpm about its
/// axis while that axis rises at 1 cm/s (a composed motion), with the
/// energy audit: the same bytes on 1 and 2 threads, and from a run
/// stopped half-way and resumed, with the mesh histories saved.
#[test]
fn moving_mesh_runs_are_bit_identical_across_threads_and_resume() {
    use scree::checkpoint::{self, Checkpoint};
    let mesh =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/meshes/drum-60.stl");
    let text = format!(
        r#"[run]
duration = 0.06
dt = 1.0e-5

[contact]
kn = 16000.0
ks = 6154.0
eta_r = 1.5

[contact.pp]
restitution = 0.1
mu_s = 0.8
mu_r = 0.2
mu_t = 0.2

[contact.wp]
restitution = 0.1
mu_s = 0.8
mu_r = 0.4
mu_t = 0.4

[output]
series_interval = 0.005
frame_interval = 0.02
energy_audit = true

[checkpoint]
interval = 0.03

[[particles]]
count = 300
density = 4500.0
radius = {{ distribution = "uniform", min = 0.006, max = 0.008 }}
region = {{ kind = "cylinder", center = [0.0, 0.0, -0.08], axis = [0.0, 1.0, 0.0], radius = 0.06, length = 0.19 }}

[[walls]]
name = "drum"
kind = "mesh"
file = {mesh:?}

[[walls.motion]]
kind = "velocity"
velocity = [0.0, 0.0, 0.01]

[[walls.motion]]
kind = "spin"
rpm = 60.0
axis = [0.0, -1.0, 0.0]
point = [0.0, 0.0, 0.0]
"#
    );
    let d = support::binary::tmpdir("mesh_walls", "resume");
    let sc = write(&d, "s.toml", &text);
    let (a, b, c) = (d.join("two"), d.join("one"), d.join("split"));
    scree_ok(&["run", arg(&sc), "--out", arg(&a), "--threads", "2", "-q"]);
    scree_ok(&["run", arg(&sc), "--out", arg(&b), "--threads", "1", "-q"]);
    let half = ["--set", "run.duration=0.04"];
    scree_ok(
        &[
            &["run", arg(&sc), "--out", arg(&c), "--threads", "1", "-q"][..],
            &half,
        ]
        .concat(),
    );
    scree_ok(&["resume", arg(&c), "--until", "0.06", "--threads", "2", "-q"]);
    for dir in [&b, &c] {
        for f in [
            "series.csv",
            "walls.pvd",
            "frames/particles_000003.vtu",
            "frames/walls_000003.vtu",
        ] {
            let (x, y) = (
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(dir.join(f)).unwrap(),
            );
            assert!(x == y, "{f} differs between {a:?} and {dir:?}");
        }
    }
    let newest = |dir: &std::path::Path| {
        let list = checkpoint::list(&checkpoint::dir_of(dir));
        Checkpoint::read(&list[0].1).unwrap()
    };
    let (ca, cc) = (newest(&a), newest(&c));
    assert_eq!(ca.meta.step, 6000);
    assert!(!ca.body.mesh_hist.is_empty(), "no mesh contacts saved");
    assert_eq!(ca.body.mesh_hist, cc.body.mesh_hist);
    assert_eq!(ca.body.particles, cc.body.particles);
    // the drive did work: the spin's power is in the series
    let series = std::fs::read_to_string(a.join("series.csv")).unwrap();
    assert!(series.lines().next().unwrap().contains("work_drum"));
}
