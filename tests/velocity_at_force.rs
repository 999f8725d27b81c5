//! The velocity the contact law sees (`run.velocity_at_force`) on a contact
//! whose load steadily accelerates its particle: a sphere riding inside a
//! drum that turns at `W` about its axis, no gravity across the axis, held
//! on its circle of radius `rho` by the wall alone, so the wall's normal
//! load is the centripetal `N = m W^2 rho` at every instant.
//!
//! The force pass of step n+1 finds `v(n+1/2)`, half a step behind the
//! positions: under the steady centripetal acceleration it reads a false
//! approach speed `W^2 rho dt/2` towards the wall, the normal dashpot
//! (`nu_n = 2 beta sqrt(k_n m)`) carries `nu_n W^2 rho dt/2` of the load,
//! and the elastic part `k_n d`, on which the Coulomb limit stands, is low
//! by the fraction `beta sqrt(k_n/m) dt`. The synchronized velocity
//! `v(n+1/2) + a(n) dt/2` removes it.
//!
//! Facts checked: with "synchronized" the elastic normal force is
//! `m W^2 rho` to 1e-5 and a sphere sliding along the wall under an axial
//! load feels the friction `mu_s m W^2 rho` to 1e-5; with "half-step" both
//! are low by `beta sqrt(k_n/m) dt` (within 1 % of it), a deficit that
//! halves with dt.

mod support;

use glam::DVec3;
use scree::contact::{Damping, PairCoeffs, damping::beta_from_restitution};
use scree::integrate::VelocityAtForce;
use scree::walls::{Cylinder, Motion, Rotation, Shape, Wall, WallSet};
use support::*;

const KN: f64 = 1.0e4;
const E: f64 = 0.3;
/// Drum inner radius (m) and its angular speed (rad/s).
const DRUM: f64 = 0.1;
const W: f64 = 20.0;

/// The undamped spring half-period `pi sqrt(m/k_n)` (s): the critical time
/// that `run.max_dt_fraction` measures `dt` against.
fn t_crit() -> f64 {
    std::f64::consts::PI * (sphere_mass(RADIUS, DENSITY) / KN).sqrt()
}

/// `beta sqrt(k_n/m) dt`: the half-step velocity's relative deficit of the
/// elastic normal force under a steady normal acceleration.
fn deficit(dt: f64) -> f64 {
    beta_from_restitution(E) * (KN / sphere_mass(RADIUS, DENSITY)).sqrt() * dt
}

/// A sphere at the bottom of the drum, riding rigidly with it at its
/// equilibrium overlap (`k_n d = m W^2 (DRUM - R + d)`), in gravity
/// `g_axial` along the axis only, with sliding friction `mu_s` (NRD
/// damping, no rolling or twisting resistance).
fn riding(dt: f64, mode: VelocityAtForce, mu_s: f64, g_axial: f64) -> scree::sim::Simulation {
    let m = sphere_mass(RADIUS, DENSITY);
    let d = m * W * W * (DRUM - RADIUS) / (KN - m * W * W);
    let x = DVec3::new(0.0, 0.0, -(DRUM - RADIUS + d));
    let omega = W * DVec3::Y;
    let drum = Cylinder {
        center: DVec3::ZERO,
        axis: DVec3::Y,
        radius: DRUM,
        half_length: 1.0,
    };
    let spin = Rotation {
        point: DVec3::ZERO,
        axis: DVec3::Y,
        omega: W,
        start: 0.0,
        ramp: 0.0,
    };
    let walls = WallSet::new(vec![Wall {
        motion: vec![Motion::Spin(spin)],
        ..wall("drum", vec![Shape::Cylinder(drum)])
    }]);
    SimBuilder::new()
        .dt(dt)
        .gravity(g_axial * DVec3::Y)
        .skin(0.1 * RADIUS)
        .law(hooke_law(Damping::Nrd))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, E).with_mu_s(mu_s))
        .sphere(x, omega.cross(x), omega, RADIUS, DENSITY)
        .walls(walls)
        .velocity_at_force(mode)
        .build()
}

/// The sphere's distance from the axis (m).
fn rho(x: DVec3) -> f64 {
    DVec3::new(x.x, 0.0, x.z).length()
}

/// Mean over the last half of 0.05 s of the elastic normal force `k_n d`
/// against the centripetal load `m W^2 rho`, as a relative error.
fn elastic_error(dt: f64, mode: VelocityAtForce) -> f64 {
    let m = sphere_mass(RADIUS, DENSITY);
    let mut sim = riding(dt, mode, 0.0, 0.0);
    let (mut sum, mut count) = (0.0, 0);
    while sim.time() < 0.05 {
        sim.step();
        if sim.time() > 0.025 {
            let r = rho(sim.state.particles.x[0]);
            let elastic = KN * (RADIUS + r - DRUM);
            sum += elastic / (m * W * W * r) - 1.0;
            count += 1;
        }
    }
    sum / count as f64
}

#[test]
fn synchronized_velocity_gives_the_centripetal_load_to_the_spring() {
    for fraction in [0.04, 0.02] {
        let dt = fraction * t_crit();
        let sync = elastic_error(dt, VelocityAtForce::Synchronized);
        let half = elastic_error(dt, VelocityAtForce::HalfStep);
        println!(
            "dt = {fraction} t_crit: elastic/load - 1: synchronized {sync:.2e}, \
             half-step {half:.4e} (beta sqrt(kn/m) dt = {:.4e})",
            deficit(dt)
        );
        assert!(sync.abs() < 1e-5, "synchronized: k_n d off by {sync:.2e}");
        assert!(
            rel_err(-half, deficit(dt)) < 0.01,
            "half-step: deficit {half:.4e}, expected {:.4e}",
            deficit(dt)
        );
    }
}

/// Mean over the last half of 0.05 s of the friction on the sphere (the
/// tangential part of the wall's load) against `mu_s m W^2 rho`, while it
/// slides along the axis under `g_axial` (above `7/2 mu_s W^2 rho`, so it
/// never rolls), as a relative error.
fn friction_error(dt: f64, mode: VelocityAtForce) -> f64 {
    let (m, mu_s) = (sphere_mass(RADIUS, DENSITY), 0.3);
    let g_axial = 5.0 * mu_s * W * W * DRUM;
    let mut sim = riding(dt, mode, mu_s, g_axial);
    let (mut sum, mut count) = (0.0, 0);
    while sim.time() < 0.05 {
        sim.step();
        if sim.time() > 0.025 {
            let x = sim.state.particles.x[0];
            let n = DVec3::new(x.x, 0.0, x.z) / rho(x);
            let f = -sim.last.wall_force[0];
            let f_t = f - f.dot(n) * n;
            // the centripetal load of the sphere's own circular motion
            let v_around =
                sim.state.particles.v[0] - sim.state.particles.v[0].dot(DVec3::Y) * DVec3::Y;
            let load = m * v_around.length_squared() / rho(x);
            sum += f_t.length() / (mu_s * load) - 1.0;
            count += 1;
        }
    }
    sum / count as f64
}

#[test]
fn synchronized_velocity_gives_mu_n_on_a_sliding_contact() {
    for fraction in [0.04, 0.02] {
        let dt = fraction * t_crit();
        let sync = friction_error(dt, VelocityAtForce::Synchronized);
        let half = friction_error(dt, VelocityAtForce::HalfStep);
        println!(
            "dt = {fraction} t_crit: friction/(mu N) - 1: synchronized {sync:.2e}, \
             half-step {half:.4e} (beta sqrt(kn/m) dt = {:.4e})",
            deficit(dt)
        );
        assert!(
            sync.abs() < 1e-5,
            "synchronized: friction off by {sync:.2e}"
        );
        assert!(
            rel_err(-half, deficit(dt)) < 0.01,
            "half-step: deficit {half:.4e}, expected {:.4e}",
            deficit(dt)
        );
    }
}

/// The key's default, its two names, and a name it does not know refused
/// with the key and the allowed names.
#[test]
fn the_scenario_key_selects_the_velocity() {
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        scree::scenario::Loaded::from_text("s.toml", scenarios::BOX, &sets)
    };
    let velocity = |sets: &[&str]| load(sets).unwrap().setup.params.velocity_at_force;
    assert_eq!(velocity(&[]), VelocityAtForce::HalfStep);
    let sync = velocity(&["run.velocity_at_force=synchronized"]);
    assert_eq!(sync, VelocityAtForce::Synchronized);
    let half = velocity(&["run.velocity_at_force=half-step"]);
    assert_eq!(half, VelocityAtForce::HalfStep);
    let e = load(&["run.velocity_at_force=half"])
        .unwrap_err()
        .to_string();
    for needle in [
        "`run.velocity_at_force`",
        "value \"half\" is not allowed",
        "\"half-step\", \"synchronized\"",
    ] {
        assert!(e.contains(needle), "missing {needle:?} in {e}");
    }
}

/// With "synchronized", a run cut at a checkpoint and resumed writes the
/// bytes of the run straight through (the key travels in the scenario text
/// the checkpoint holds; the last step's forces, which the synchronized
/// velocities read, in its state).
#[test]
fn synchronized_runs_resume_bit_identically() {
    use support::binary::{arg, scree_ok, tmpdir, write};
    let d = tmpdir("velocity_at_force", "resume");
    let text = scenarios::box_with(&[
        (
            "duration = 0.02",
            "duration = 0.04\nvelocity_at_force = \"synchronized\"",
        ),
        ("[output]", "[checkpoint]\ninterval = 0.01\n\n[output]"),
    ]);
    let sc = write(&d, "s.toml", &text);
    let (a, b) = (d.join("straight"), d.join("split"));
    scree_ok(&["run", arg(&sc), "--out", arg(&a), "--threads", "2", "-q"]);
    let cut = ["--set", "run.duration=0.02"];
    scree_ok(
        &[
            &["run", arg(&sc), "--out", arg(&b), "--threads", "1", "-q"][..],
            &cut,
        ]
        .concat(),
    );
    scree_ok(&["resume", arg(&b), "--until", "0.04", "--threads", "2", "-q"]);
    let read = |dir: &std::path::Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(read(&a) == read(&b), "series.csv differs after the resume");
    let frames = |dir: &std::path::Path| std::fs::read(dir.join("frames/particles_000004.vtu"));
    assert!(
        frames(&a).unwrap() == frames(&b).unwrap(),
        "last frame differs"
    );
}
