//! Contact histories are keyed by global ids and gathered in partner-id
//! order, so neither neighbour-list rebuilds nor storage re-ordering may
//! change a trajectory by a single bit.
//!
//! Facts checked: frequent rebuilds, cell re-ordering and random
//! permutations leave the trajectory bit-identical to a single-build run
//! (with the rebuilds and contacts really happening); a new simulation
//! starts in cell order when re-ordering is on and keeps the given order
//! when it is off; contacts taken out of the store as plain data and put
//! into a fresh one, after the storage is reversed, go on with the same
//! bits.

mod support;

use glam::DVec3;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use scree::contact::{ContactLaw, PairCoeffs};
use scree::neighbor::{ContactKey, NeighborList};
use scree::sim::Simulation;
use support::*;

const STEPS: u64 = 6000;
const CHECK_EVERY: u64 = 50;

/// 150 polydisperse spheres thrown about in a closed box under gravity, with
/// the paper's full law (`ContactLaw::default()`: NRD, EPSD rolling, SSR,
/// twisting) and all friction coefficients nonzero, so that every history
/// field (s, b, vb_prev, ab_prev, twist, ...) matters.
fn frictional_run(skin: f64, reorder_interval: u64) -> Simulation {
    let (lo, hi) = (DVec3::ZERO, DVec3::new(0.05, 0.05, 0.15));
    let mut p = lattice_pack(150, lo, hi, 0.0121, 0.004, 0.006, 0.3, 3);
    for v in &mut p.v {
        v.z -= 0.5; // thrown down: a dense, long-lived contact network forms early
    }
    let pp = PairCoeffs::hooke(1.0e4, 4.0e3, 0.3).friction(0.5, 0.1, 0.1, 0.5);
    SimBuilder::new()
        .skin(skin)
        .reorder_interval(reorder_interval)
        .law(ContactLaw::default())
        .pp(pp)
        .wp(pp.friction(0.4, 0.05, 0.05, 0.5))
        .particles(p)
        .walls(box_walls(lo, hi, true))
        .build()
}

/// (a) skin 2e-5 m (lists rebuilt every few steps), cell-order re-ordering
/// every 7 steps (`reorder_interval`) and an explicit random permutation
/// every 13 steps (`apply_order`), against (b) a 1 m skin with a single
/// build and no re-ordering. Positions, velocities and angular velocities
/// must agree bit-for-bit, by particle id, at every check. Tolerance: zero.
#[test]
fn rebuilds_and_reordering_do_not_change_trajectory() {
    let mut a = frictional_run(2e-5, 7);
    let mut b = frictional_run(1.0, 0);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut contact_steps = 0u64;
    for step in 1..=STEPS {
        a.step();
        b.step();
        if step % 13 == 0 {
            let mut order: Vec<usize> = (0..a.state.particles.len()).collect();
            order.shuffle(&mut rng);
            a.apply_order(&order);
        }
        if b.last.contacts > 0 {
            contact_steps += 1;
        }
        if step % CHECK_EVERY == 0 || step == STEPS {
            assert_eq!(
                a.last.contacts, b.last.contacts,
                "contact counts differ at step {step}"
            );
            assert_same_bits(
                &state_bits(&a),
                &state_bits(&b),
                &format!("trajectories diverge by step {step}"),
            );
        }
    }
    println!(
        "history: builds (a) {} vs (b) {}, final contacts {}, steps with contacts {contact_steps}",
        a.state.nl.builds(),
        b.state.nl.builds(),
        b.last.contacts
    );
    assert_eq!(b.state.nl.builds(), 1, "the large skin must never rebuild");
    assert!(
        a.state.nl.builds() > 1000,
        "only {} rebuilds in (a)",
        a.state.nl.builds()
    );
    assert!(
        a.state.nl.builds() > 1000,
        "only {} rebuilds in (a)",
        a.state.nl.builds()
    );
    assert!(
        b.last.contacts > 100,
        "too few contacts ({}) to test histories",
        b.last.contacts
    );
}

/// With periodic re-ordering on, a new simulation starts in cell order
/// (re-ordering it again keeps every particle in place); with it off, the
/// order given is kept (the lattice's, which re-ordering changes).
#[test]
fn new_simulation_starts_in_cell_order_when_reordering_is_on() {
    let ids = |s: &Simulation| s.state.particles.id.clone();
    let mut on = frictional_run(1e-3, 1000);
    let before = ids(&on);
    on.reorder();
    assert_eq!(ids(&on), before, "not in cell order at the start");
    let mut off = frictional_run(1e-3, 0);
    let given = ids(&off);
    assert_eq!(
        given,
        (0..150).collect::<Vec<u32>>(),
        "insertion order kept"
    );
    off.reorder();
    assert_ne!(ids(&off), given, "the lattice order is not cell order");
}

/// After 4000 steps of the frictional box: the contacts of its busiest
/// particle come out of the store, exactly those involving it; then every
/// other particle's, leaving the store empty. With the storage reversed
/// and the lists built from a fresh store into which those contacts are
/// put, the store holds the same contacts as before, and 1500 more steps
/// agree bit for bit with a run left alone (checked every 50). A third
/// run that loses the busiest particle's contacts diverges (the histories
/// matter to this check).
#[test]
fn contacts_taken_out_and_put_into_a_fresh_store_keep_the_trajectory() {
    let mut a = frictional_run(1e-3, 0);
    let mut b = frictional_run(1e-3, 0);
    let mut c = frictional_run(1e-3, 0);
    for _ in 0..4000 {
        a.step();
        b.step();
        c.step();
    }
    let before = b.state.nl.contacts();
    let ids = b.state.particles.id.clone();
    let count = |id: u32| before.iter().filter(|k| k.key.involves(id)).count();
    let busy = *ids.iter().max_by_key(|&&id| count(id)).unwrap();
    let walls = |v: &[scree::neighbor::Contact]| {
        (v.iter())
            .filter(|k| matches!(k.key, ContactKey::Wall { .. }))
            .count()
    };
    assert!(
        count(busy) >= 3,
        "busiest particle has {} contacts",
        count(busy)
    );
    assert!(walls(&before) > 5, "{} wall contacts", walls(&before));
    let mut out = b.state.nl.take_contacts(busy);
    assert_eq!(out.len(), count(busy));
    assert!(out.iter().all(|k| k.key.involves(busy) && k.hist.started));
    let rest = b.state.nl.contacts();
    assert_eq!(rest.len() + out.len(), before.len());
    assert!(rest.iter().all(|k| !k.key.involves(busy)));
    for &id in &ids {
        out.extend(b.state.nl.take_contacts(id));
    }
    assert!(
        b.state.nl.contacts().is_empty(),
        "contacts left in the store"
    );
    assert_eq!(out.len(), before.len());

    let reversed: Vec<usize> = (0..b.state.particles.len()).rev().collect();
    b.apply_order(&reversed);
    let mut fresh = NeighborList::new(b.state.nl.skin());
    fresh.put_contacts(&b.state.particles, &b.state.walls, &out);
    b.state.nl = fresh;
    assert_eq!(
        b.state.nl.contacts(),
        before,
        "the store holds what it held"
    );
    c.state.nl.take_contacts(busy);
    for step in 1..=1500 {
        a.step();
        b.step();
        c.step();
        if step % CHECK_EVERY == 0 {
            assert_same_bits(
                &state_bits(&a),
                &state_bits(&b),
                &format!("diverged by step {step} after the contacts were put back"),
            );
        }
    }
    assert_ne!(
        state_bits(&a),
        state_bits(&c),
        "dropping a particle's histories changed nothing"
    );
}
