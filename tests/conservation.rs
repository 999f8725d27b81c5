//! Conservation laws of the elastic, frictionless limit and of the pair forces.
//!
//! Facts checked: with `e = 1`, `mu_s = 0` and no gravity the mechanical
//! energy (kinetic plus spring) of a box of spheres stays within 1e-4 over
//! many collisions; pair collisions with the full frictional law conserve
//! linear momentum to round-off; an elastic sphere bouncing in a meshed box
//! keeps kinetic + potential + spring energy (the blow-up check's sum,
//! mesh contacts included) within 1e-3 over many bounces and the check
//! raises no alarm, launched from a compressed mesh contact; the check's
//! spring energy is the energy audit's stored energy, for mesh contacts
//! under Hooke and under Hertz-Mindlin with rolling and twisting springs.

mod support;

use glam::DVec3;
use scree::contact::{ContactLaw, Damping, PairCoeffs};
use scree::sim::Simulation;
use std::f64::consts::PI;
use support::*;

const KN: f64 = 1.0e4;

/// Total mechanical energy: kinetic (translation + rotation) plus the elastic
/// energy stored in the contact springs.
fn energy(sim: &Simulation) -> f64 {
    sim.state.particles.kinetic_translational()
        + sim.state.particles.kinetic_rotational()
        + sim.spring_energy()
}

/// With `e = 1` (`beta = 0`), `mu_s = 0` and no gravity the only force is the
/// conservative spring `k_n d`, so `E = sum m v^2/2 + sum k_n d^2/2` is a
/// constant of motion. Velocity Verlet conserves it up to a bounded
/// O((w0 dt)^2) oscillation during contacts plus a small per-collision error
/// where the force law has a kink (d = 0). With dt = t_c/100 (t_c of the
/// lightest pair) the largest relative deviation over 1e5 steps must stay
/// below 1e-4. The run must see many collisions, pp and wall.
#[test]
fn elastic_frictionless_box_conserves_energy() {
    let (lo, hi) = (DVec3::ZERO, DVec3::splat(0.05));
    let p = lattice_pack(20, lo, hi, 0.0125, 0.004, 0.006, 0.3, 7);
    let m_min = sphere_mass(0.004, DENSITY);
    let t_c = PI / (KN / (0.5 * m_min)).sqrt();
    let c = PairCoeffs::hooke(KN, 0.4 * KN, 1.0); // mu_s = 0 by default
    assert_eq!(c.beta, 0.0);
    let mut sim = SimBuilder::new()
        .dt(t_c / 100.0)
        .no_gravity()
        .skin(0.001)
        .law(hooke_law(Damping::Rd))
        .coeffs(c)
        .particles(p)
        .walls(box_walls(lo, hi, true))
        .build();
    let e0 = energy(&sim);
    let (mut worst, mut contact_steps) = (0.0f64, 0u64);
    for _ in 0..100_000 {
        sim.step();
        if sim.last.contacts > 0 {
            contact_steps += 1;
        }
        worst = worst.max((energy(&sim) - e0).abs() / e0);
    }
    let drift = (energy(&sim) - e0).abs() / e0;
    println!(
        "energy: max rel deviation {worst:.2e}, final {drift:.2e}, steps in contact {contact_steps}, t = {:.3} s",
        sim.time()
    );
    // enough collisions to make the test meaningful (each lasts ~100 steps)
    assert!(
        contact_steps > 5_000,
        "only {contact_steps} steps in contact"
    );
    assert!(worst < 1e-4, "energy deviation {worst:e}");
}

/// Pair forces are equal and opposite (`F_j = -F_i` in the gather pass) and
/// rolling pseudo-forces act through torques only, so with no walls and no
/// gravity the total momentum `P = sum m v` changes only by round-off, even
/// with the full frictional law. Tolerance: `|P - P0| < 1e-12 sum m |v|`.
#[test]
fn pair_collisions_conserve_linear_momentum() {
    let (lo, hi) = (DVec3::ZERO, DVec3::splat(0.04));
    let mut p = lattice_pack(27, lo, hi, 0.0125, 0.004, 0.006, 0.3, 11);
    // a common drift so that P is not small
    for v in &mut p.v {
        *v += DVec3::new(0.1, -0.05, 0.02);
    }
    let mut sim = SimBuilder::new()
        .no_gravity()
        .skin(0.001)
        .law(ContactLaw::default())
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, 0.5).friction(0.5, 0.1, 0.1, 0.5))
        .particles(p)
        .build();
    let p0 = sim.state.particles.momentum();
    let (mut worst, mut contact_steps) = (0.0f64, 0u64);
    for _ in 0..20_000 {
        sim.step();
        if sim.last.contacts > 0 {
            contact_steps += 1;
        }
        let scale: f64 = (0..sim.state.particles.len())
            .map(|k| sim.state.particles.mass[k] * sim.state.particles.v[k].length())
            .sum();
        worst = worst.max((sim.state.particles.momentum() - p0).length() / scale);
    }
    println!("momentum: max rel change {worst:.2e}, steps in contact {contact_steps}");
    assert!(contact_steps > 500, "only {contact_steps} steps in contact");
    assert!(worst < 1e-12, "momentum change {worst:e}");
}

/// The closed box `[0, 0.1]^3` as a mesh, each face two triangles.
fn meshed_box() -> scree::walls::WallSet {
    let (a, b) = (0.0, 0.1);
    let c = |i: usize| DVec3::new([a, b][i & 1], [a, b][(i >> 1) & 1], [a, b][i >> 2]);
    let mut tris = Vec::new();
    for quad in [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ] {
        let [p, q, r, t] = quad.map(c);
        tris.push([p, q, r]);
        tris.push([p, r, t]);
    }
    scree::walls::WallSet::new(vec![mesh_wall("box", &tris)])
}

/// One elastic (`e = 1`, `mu = 0`) sphere in [`meshed_box`] under gravity,
/// moving horizontally with its foot `d0` into the floor.
fn sphere_in_meshed_box(audit: bool) -> (Simulation, f64) {
    let m = sphere_mass(RADIUS, DENSITY);
    let t_c = PI * (m / KN).sqrt();
    let d0 = 0.3 * RADIUS;
    let mut b = SimBuilder::new()
        .dt(t_c / 100.0)
        .skin(0.2 * RADIUS)
        .law(hooke_law(Damping::Rd))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, 1.0))
        .sphere(
            DVec3::new(0.03, 0.05, RADIUS - d0),
            DVec3::new(0.7, 0.45, 0.0),
            DVec3::ZERO,
            RADIUS,
            DENSITY,
        )
        .walls(meshed_box());
    if audit {
        b = b.audit();
    }
    (b.build(), d0)
}

/// Kinetic + potential + stored spring energy, the sum the blow-up check
/// watches, is conserved by an elastic sphere bouncing off the faces of a
/// meshed box: within 1e-3 of the largest kinetic + spring energy over 20
/// bounces. Its start, at rest vertically with `d0` of overlap on the mesh
/// floor, holds `k_n d0^2 / 2`, which a sum without mesh contacts counts as
/// zero: its check then sees the energy grow by that much once the sphere
/// is released, a false alarm. The check passes every step here.
#[test]
fn elastic_sphere_in_a_meshed_box_keeps_its_energy_and_raises_no_alarm() {
    use scree::driver::{Control, Plan, advance_with};
    let (mut sim, d0) = sphere_in_meshed_box(false);
    let held = sim.spring_energy();
    let spring0 = 0.5 * KN * d0 * d0;
    assert!(
        (held - spring0).abs() < 1e-9 * spring0,
        "the compressed mesh contact holds k_n d0^2 / 2 = {spring0:.6e} J, counted {held:.6e} J"
    );
    let total = |s: &Simulation| {
        s.state.particles.kinetic_translational()
            + s.state.particles.kinetic_rotational()
            + s.potential_energy()
            + s.spring_energy()
    };
    let e0 = total(&sim);
    let (mut scale, mut worst, mut bounces, mut touching) = (0.0f64, 0.0f64, 0, true);
    let steps = 40_000;
    for _ in 0..steps {
        sim.step();
        let kin =
            sim.state.particles.kinetic_translational() + sim.state.particles.kinetic_rotational();
        scale = scale.max(kin + sim.spring_energy());
        worst = worst.max((total(&sim) - e0).abs());
        if sim.last.contacts > 0 && !touching {
            bounces += 1;
        }
        touching = sim.last.contacts > 0;
    }
    println!("meshed box: {bounces} bounces, max |E - E0| = {worst:.3e} J of {scale:.3e} J");
    assert!(bounces >= 20, "{bounces} bounces");
    assert!(
        worst < 1e-3 * scale,
        "|E - E0| up to {worst:.3e} J of {scale:.3e} J"
    );

    // the run loop's check, every step, at 1e-3 of growth
    let (mut sim, _) = sphere_in_meshed_box(false);
    let d = support::binary::tmpdir("conservation", "meshed-box");
    let mut out = scree::output::OutputDir::create(&d.join("run"), false, 0.1).unwrap();
    let ctl = Control {
        energy_growth: Some(1e-3),
        ..Control::default()
    };
    let plan = Plan {
        total_steps: steps,
        series_every: 1,
        frame_every: 0,
    };
    let r = advance_with(&mut sim, plan, &mut out, &ctl, |_| {});
    assert!(r.is_ok(), "{r:?}");
}

/// The check's spring energy is the energy audit's stored energy at every
/// step of a sphere in mesh contact: Hooke in the meshed box, and a
/// Hertz-Mindlin sphere with friction, EPSD rolling and twisting springs
/// rolling and spinning on a mesh floor (tangential, rolling and twisting
/// springs loaded), whose stored energy the former sum left out in part.
#[test]
fn spring_energy_is_the_audits_stored_energy_with_meshes() {
    use scree::contact::{Bending, NormalModel, Rolling};
    let hertz = {
        let mut c = hertz_rigid_wall(STEEL, 0.7, 0.4);
        (c.mu_r, c.mu_t, c.eta_r) = (0.05, 0.05, 0.3);
        let floor = floor_triangles(0.05, 6, 0.3, 3, None);
        // at rest on it: m g = 4/3 E* sqrt(R) d^(3/2)
        let m = sphere_mass(RADIUS, STEEL.rho);
        let d_eq = (0.75 * m * G / (c.e_star * RADIUS.sqrt())).powf(2.0 / 3.0);
        SimBuilder::new()
            .dt(2e-7)
            .skin(0.2 * RADIUS)
            .law(law(
                NormalModel::Hertz,
                Damping::Rd,
                Rolling::Epsd,
                Bending::Ssr,
                true,
            ))
            .coeffs(c)
            .sphere(
                DVec3::new(0.0, 0.0, RADIUS - d_eq),
                DVec3::new(0.3, 0.1, 0.0),
                DVec3::new(0.0, 0.0, 40.0),
                RADIUS,
                STEEL.rho,
            )
            .walls(scree::walls::WallSet::new(vec![mesh_wall("floor", &floor)]))
            .audit()
            .build()
    };
    for (what, mut sim, steps) in [
        ("hooke, meshed box", sphere_in_meshed_box(true).0, 5000),
        ("hertz, mesh floor", hertz, 5000),
    ] {
        let (mut compared, mut tangential) = (0, 0.0f64);
        for _ in 0..steps {
            sim.step();
            let stored = sim.last.energy.as_ref().unwrap().stored;
            let held = sim.spring_energy();
            assert!(
                (held - stored).abs() <= 1e-12 * stored.abs().max(1e-30),
                "{what}: check {held:e} J, audit {stored:e} J at step {}",
                sim.state.step
            );
            if stored > 0.0 {
                compared += 1;
            }
            if let Some(c) = sim.state.nl.store().meshes().first() {
                tangential = tangential.max(c.0[0].hist.s.length());
            }
        }
        assert!(compared >= 200, "{what}: {compared} steps in contact");
        if what.starts_with("hertz") {
            assert!(tangential > 0.0, "{what}: the tangential spring is loaded");
        }
    }
}
