//! Conservation laws of the elastic, frictionless limit and of the pair forces.
//!
//! Facts checked: with `e = 1`, `mu_s = 0` and no gravity the mechanical
//! energy (kinetic plus spring) of a box of spheres stays within 1e-4 over
//! many collisions; pair collisions with the full frictional law conserve
//! linear momentum to round-off.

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
    sim.particles.kinetic_translational() + sim.particles.kinetic_rotational() + sim.spring_energy()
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
        if sim.contacts > 0 {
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
    let p0 = sim.particles.momentum();
    let (mut worst, mut contact_steps) = (0.0f64, 0u64);
    for _ in 0..20_000 {
        sim.step();
        if sim.contacts > 0 {
            contact_steps += 1;
        }
        let scale: f64 = (0..sim.particles.len())
            .map(|k| sim.particles.mass[k] * sim.particles.v[k].length())
            .sum();
        worst = worst.max((sim.particles.momentum() - p0).length() / scale);
    }
    println!("momentum: max rel change {worst:.2e}, steps in contact {contact_steps}");
    assert!(contact_steps > 500, "only {contact_steps} steps in contact");
    assert!(worst < 1e-12, "momentum change {worst:e}");
}
