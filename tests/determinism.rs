//! Thread-count independence: every particle adds its contributions in a
//! fixed order whichever thread evaluates them (pairs across two threads'
//! particle ranges are evaluated by both), so the state after N steps must
//! be bit-identical whatever the rayon pool size.
//!
//! Facts checked, all to the bit (state, contacts, list builds, wall
//! loads): 1 against 2 and 3 threads, ranges handed out dynamically, the
//! packed against the scalar pair kernel for three laws, near lists on
//! against off (and in use), spans of steps against single steps, the
//! stepper's workspace dropped against kept, and the tuned thread count
//! against the pool's.

mod support;

use scree::contact::ContactLaw;
use scree::sim::Simulation;
use support::*;

/// 600 spheres (thousands of pairs, many across the threads' ranges)
/// falling into a box with the full frictional law, cell re-ordering on.
/// Final state bits, contacts, list builds, wall-load bits.
type Outcome = (Vec<(u32, [u64; 9])>, usize, u64, Vec<[u64; 9]>);

fn run(threads: usize) -> Outcome {
    run_in(threads, 0)
}

/// [`run`] in spans of `chunk` steps (0: single steps).
fn run_in(threads: usize, chunk: usize) -> Outcome {
    let law = ContactLaw::default();
    run_with(threads, law, true, 5000, usize::MAX, NEAR, chunk).0
}

/// The default near fraction (`Tuning::near_fraction`), tuned as by
/// default (`Tuning::near_tuned`).
const NEAR: (f64, bool) = (scree::forces::NEAR_FRACTION, true);

/// The bits of the total force and both torques on each wall.
fn wall_bits(sim: &Simulation) -> Vec<[u64; 9]> {
    (sim.last.wall_force.iter().zip(&sim.last.wall_torque))
        .zip(&sim.last.wall_torque_model)
        .map(|((f, t), m)| {
            let b = |v: f64| v.to_bits();
            [
                b(f.x),
                b(f.y),
                b(f.z),
                b(t.x),
                b(t.y),
                b(t.z),
                b(m.x),
                b(m.y),
                b(m.z),
            ]
        })
        .collect()
}

fn run_with(
    threads: usize,
    law: ContactLaw,
    batch: bool,
    steps: usize,
    share_min: usize,
    (near, tuned): (f64, bool),
    chunk: usize,
) -> (Outcome, f64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = falling_box().law(law).build();
        // the force pass split over the threads whenever there is more than one
        sim.tuning.parallel_min_pairs = 0;
        sim.tuning.batch_pairs = batch;
        sim.tuning.share_min = share_min;
        sim.tuning.near_fraction = near;
        sim.tuning.near_tuned = tuned;
        let (mut tested, mut listed) = (0, 0);
        if chunk == 0 {
            for _ in 0..steps {
                sim.step();
                tested += sim.pairs_tested();
                listed += sim.state.nl.pairs().len();
            }
        } else {
            // spans of `chunk` steps, each also stopped early by its callback
            // every 97 steps (the drift done ahead is then dropped)
            let mut done = 0;
            while done < steps {
                let span = (steps - done).min(chunk) as u64;
                done += sim.steps_while(span, |s| {
                    tested += s.pairs_tested();
                    listed += s.state.nl.pairs().len();
                    !s.state.step.is_multiple_of(97)
                }) as usize;
            }
        }
        let outcome = (
            state_bits(&sim),
            sim.last.contacts,
            sim.state.nl.builds(),
            wall_bits(&sim),
        );
        (outcome, tested as f64 / listed as f64)
    })
}

/// The falling box with the contact law reading synchronized velocities
/// (`run.velocity_at_force`), the force pass split whenever there are
/// threads: final state, contacts, builds, wall loads.
fn run_synchronized(threads: usize) -> Outcome {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = falling_box().build();
        sim.tuning.parallel_min_pairs = 0;
        sim.params.velocity_at_force = scree::integrate::VelocityAtForce::Synchronized;
        for _ in 0..3000 {
            sim.step();
        }
        (
            state_bits(&sim),
            sim.last.contacts,
            sim.state.nl.builds(),
            wall_bits(&sim),
        )
    })
}

/// The synchronized correction is per particle: 1 thread vs 2 and 3,
/// identical bits; and it is a different trajectory from the half-step
/// one (the key is read).
#[test]
fn synchronized_velocities_agree_bit_for_bit() {
    let (s1, c1, b1, w1) = run_synchronized(1);
    for threads in [2, 3] {
        let (s, c, b, w) = run_synchronized(threads);
        assert_eq!((c1, b1), (c, b), "{threads} threads");
        assert_eq!(w1, w, "wall loads, {threads} threads");
        assert_same_bits(&s1, &s, &format!("synchronized, 1 vs {threads} threads"));
    }
    let half = run_with(1, ContactLaw::default(), true, 3000, usize::MAX, NEAR, 0).0;
    assert_ne!(half.0, s1, "the synchronized velocities changed nothing");
}

/// 1 thread vs 2 and 3 threads (an uneven split, and re-balanced from
/// measured times, so not the same split twice): identical bits of the
/// state and of the loads on the walls. Tolerance: zero.
#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    let (s1, c1, b1, w1) = run(1);
    println!("threads: contacts {c1}, builds {b1}");
    assert!(c1 > 300, "too few contacts ({c1})");
    // the bed rests on the floor: a load to compare
    assert!(w1.iter().any(|w| w[2] != 0), "no wall load");
    for threads in [2, 3] {
        let (s, c, b, w) = run(threads);
        assert_eq!((c1, b1), (c, b), "{threads} threads");
        assert_eq!(w1, w, "wall loads, {threads} threads");
        assert_same_bits(&s1, &s, &format!("1 vs {threads} threads"));
    }
}

/// The pass cut into four ranges per thread and handed out dynamically
/// (as for large cases), 2 and 3 threads against 1: identical bits.
/// Tolerance: zero.
#[test]
fn ranges_handed_out_dynamically_agree_bit_for_bit() {
    let (s1, c1, b1, w1) = run(1);
    for threads in [2, 3] {
        let (s, c, b, w) = run_with(threads, ContactLaw::default(), true, 5000, 0, NEAR, 0).0;
        assert_eq!((c1, b1), (c, b), "{threads} threads");
        assert_eq!(w1, w, "wall loads, {threads} threads");
        assert_same_bits(&s1, &s, &format!("1 vs {threads} threads, shared ranges"));
    }
}

/// The packed pair kernel (eight contacts per instruction) against the
/// scalar one over whole trajectories, for every law it covers: identical
/// bits. Tolerance: zero.
#[test]
fn packed_and_scalar_kernels_agree_bit_for_bit() {
    use scree::contact::{Bending, Damping, Rolling};
    for (damping, bending, rolling, twisting) in [
        (Damping::Rd, Bending::Rsr, Rolling::Epsd, true),
        (Damping::Nrd, Bending::Objective, Rolling::Epsd, false),
        (Damping::Rd, Bending::Ssr, Rolling::None, true),
    ] {
        let law = ContactLaw {
            damping,
            bending,
            rolling,
            twisting,
            ..ContactLaw::default()
        };
        let (a, ca, _, _) = run_with(1, law, true, 5000, usize::MAX, NEAR, 0).0;
        let (b, cb, _, _) = run_with(1, law, false, 5000, usize::MAX, NEAR, 0).0;
        assert!(ca > 300, "too few contacts ({ca})");
        assert_eq!(ca, cb);
        assert_same_bits(&a, &b, &format!("packed vs scalar kernel, {law:?}"));
    }
}

/// Near lists (between their builds only the listed pairs that were
/// closer than a fraction of the skin are tested) against testing every
/// listed pair every step: identical bits on 1, 2 and 3 threads, with the
/// default near skin tuned as it goes, and with fixed ones, one so thin
/// that the lists are rebuilt almost every step. Tolerance: zero.
#[test]
fn near_lists_change_no_bit() {
    let law = ContactLaw::default();
    let ((s0, c0, b0, w0), all) = run_with(1, law, true, 5000, usize::MAX, (0.0, false), 0);
    assert_eq!(all, 1.0, "near lists off: every listed pair tested");
    let fixed = |f: f64| (f, false);
    let cases = [
        (1, NEAR),
        (1, fixed(0.05)),
        (2, NEAR),
        (3, fixed(0.05)),
        (2, fixed(0.1)),
    ];
    for (threads, near) in cases {
        let ((s, c, b, w), tested) = run_with(threads, law, true, 5000, usize::MAX, near, 0);
        println!("{threads} threads, near {near:?}: {tested:.3} of the listed pairs tested");
        // the lists are in use: fewer pairs tested (on more threads a
        // cross-range pair counts twice against once in the list)
        assert!(tested < 0.9, "{threads} threads, near {near:?}: {tested}");
        assert_eq!((c0, b0), (c, b), "{threads} threads, near {near:?}");
        assert_eq!(w0, w, "wall loads, {threads} threads, near {near:?}");
        assert_same_bits(
            &s0,
            &s,
            &format!("near lists off vs {near:?} on {threads} threads"),
        );
    }
}

/// Steps run as spans (`Simulation::steps_while`: each force pass also
/// drifts the next step ahead) against single steps, on 1 and 2 threads:
/// identical bits, the same list builds.
#[test]
fn spans_of_steps_agree_with_single_steps_bit_for_bit() {
    let (s1, c1, b1, w1) = run(1);
    for threads in [1, 2] {
        let (s, c, b, w) = run_in(threads, 64);
        assert_eq!(c, c1, "contacts, {threads} threads in spans");
        assert_eq!(b, b1, "list builds, {threads} threads in spans");
        assert!(s == s1, "state bits differ, {threads} threads in spans");
        assert!(w == w1, "wall load bits differ, {threads} threads in spans");
    }
}

/// Dropping the stepper's workspace (`Simulation::drop_workspace`: the
/// force pass's partition, near lists and scratch, and the worker
/// threads) every 250 steps of a span-stepped run on 2 threads: the same
/// bits as the run that keeps it.
#[test]
fn dropping_the_workspace_changes_no_bit() {
    let (s1, c1, b1, w1) = run(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let (s, c, b, w) = pool.install(|| {
        let mut sim = falling_box().build();
        sim.tuning.parallel_min_pairs = 0;
        for _ in 0..20 {
            sim.steps_while(250, |_| true);
            sim.drop_workspace();
        }
        (
            state_bits(&sim),
            sim.last.contacts,
            sim.state.nl.builds(),
            wall_bits(&sim),
        )
    });
    assert_eq!((c, b), (c1, b1), "contacts, list builds");
    assert!(w == w1, "wall load bits differ");
    assert_same_bits(&s1, &s, "workspace dropped every 250 steps");
}

/// The step's thread count is `Tuning::threads`, not the pool's: in a
/// one-thread pool, two asked for split the force pass (a pair across the
/// two ranges is tested by both, so more tests than listed pairs), none
/// asked for take the pool's one (every listed pair tested once); the
/// same bits either way.
#[test]
fn the_tuned_thread_count_is_the_one_used() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let run = |threads: Option<usize>| {
        pool.install(|| {
            let mut sim = falling_box().build();
            sim.tuning.parallel_min_pairs = 0;
            sim.tuning.near_fraction = 0.0;
            sim.tuning.threads = threads;
            let (mut tested, mut listed) = (0, 0);
            sim.steps_while(2000, |s| {
                tested += s.pairs_tested();
                listed += s.state.nl.pairs().len();
                true
            });
            (state_bits(&sim), tested, listed)
        })
    };
    let (s0, tested0, listed0) = run(None);
    let (s2, tested2, listed2) = run(Some(2));
    assert_eq!(tested0, listed0, "one thread: each listed pair tested once");
    assert!(
        tested2 > listed2,
        "two threads: cross-range pairs tested twice"
    );
    assert_same_bits(&s0, &s2, "1 vs 2 tuned threads");
}
