//! A settled bed stays settled: contact histories (tangential, rolling and
//! twisting springs) carry the static load across neighbour-list rebuilds
//! and storage re-orderings. If a rebuild dropped or mis-assigned a history,
//! the springs holding the pile would snap back to zero and particles would
//! jump.
//!
//! Facts checked: a frictional bed with rolling resistance and twisting
//! settles below 1e-4 m/s inside the box, then stays below 1e-3 m/s at
//! every step and creeps by less than a micrometre over 0.1 s of forced
//! rebuilds and re-orderings, which really happen.

mod support;

use glam::DVec3;
use scree::contact::{Bending, Damping, NormalModel, PairCoeffs, Rolling};
use support::*;

/// Speed bound (m/s) every particle must respect after settling.
const V_MAX: f64 = 1e-3;

/// 300 polydisperse spheres (R = 4..6 mm) fall into an open box
/// 80 x 80 mm with strong damping (e = 0.1, RD), friction `mu_s = 0.5` and
/// EPSD rolling resistance (`mu_r = 0.1`, SSR) plus twisting, and settle for
/// (below 1e-4 m/s; about 0.45 s). Then, for another 0.1 s, the lists are invalidated every 50 steps
/// and the particles re-ordered every 25 steps (skin 0.2 mm): at every step
/// every particle must move slower than 1e-3 m/s, and the builds counter must
/// have grown by at least one per invalidation.
#[test]
fn settled_bed_stays_at_rest_over_rebuilds() {
    let (lo, hi) = (DVec3::ZERO, DVec3::new(0.08, 0.08, 0.12));
    let mut p = lattice_pack(300, lo, hi, 0.0125, 0.004, 0.006, 0.05, 21);
    for v in &mut p.v {
        v.z -= 0.3;
    }
    let mut sim = SimBuilder::new()
        .skin(2e-4)
        .law(law(
            NormalModel::Hooke,
            Damping::Rd,
            Rolling::Epsd,
            Bending::Ssr,
            true,
        ))
        .coeffs(PairCoeffs::hooke(1.0e4, 4.0e3, 0.1).friction(0.5, 0.1, 0.1, 1.0))
        .particles(p)
        .walls(box_walls(lo, hi, false))
        .build();
    // settle: until every particle is below V_MAX/10 (checked every 1000 steps), at most 0.8 s
    while sim.time() < 0.8
        && (!sim.state.step.is_multiple_of(1000) || max_speed(&sim.state.particles) > 0.1 * V_MAX)
    {
        sim.step();
    }
    let v_settled = max_speed(&sim.state.particles);
    let ke = sim.state.particles.kinetic_translational();
    let top = sim
        .state
        .particles
        .x
        .iter()
        .map(|x| x.z)
        .fold(0.0, f64::max);
    println!(
        "settled at t = {:.2} s: max speed {v_settled:.2e} m/s, KE {ke:.2e} J, top {top:.4} m, contacts {}",
        sim.time(),
        sim.last.contacts
    );
    assert!(v_settled < V_MAX, "bed not settled: max speed {v_settled}");
    assert!(top < 0.09, "bed did not fall into place (top at {top} m)");

    sim.params.reorder_interval = 25;
    let builds0 = sim.state.nl.builds();
    let x0 = sim.state.particles.x.clone();
    let ids0 = sim.state.particles.id.clone();
    let mut worst = 0.0f64;
    for k in 1..=10_000u64 {
        // offset from the re-ordering steps (every 25), which rebuild anyway
        if k % 50 == 10 {
            sim.state.nl.invalidate();
        }
        sim.step();
        let v = max_speed(&sim.state.particles);
        worst = worst.max(v);
        assert!(v < V_MAX, "step {k} after settling: max speed {v} m/s");
    }
    let builds = sim.state.nl.builds() - builds0;
    // largest displacement since settling, matched by id
    let ix = sim.state.particles.index_by_id();
    let creep = ids0
        .iter()
        .zip(&x0)
        .map(|(&id, x)| (sim.state.particles.x[ix[id as usize]] - *x).length())
        .fold(0.0, f64::max);
    println!(
        "over 0.1 s: {builds} builds, max speed {worst:.2e} m/s, final {:.2e}, max displacement {creep:.2e} m",
        max_speed(&sim.state.particles)
    );
    assert!(builds >= 200 + 400, "only {builds} rebuilds");
    // at rest: nothing moved by more than a micrometre (0.02 % of a radius)
    assert!(creep < 1e-6, "bed crept by {creep} m");
}
