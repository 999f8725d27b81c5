//! The force pass compiled for each instruction set this CPU runs
//! ([`scree::isa`]: the baseline, AVX2) gives the same bits: runs with the
//! energy audit on, with the pass and its kicks in one set and in another,
//! end in the same state, histories and energies, to the bit.
//!
//! Facts checked: the falling box (pairs and plane walls, packed and
//! scalar lanes, the fused kicks) and the meshed drum (mesh contacts) in
//! every set against the baseline: particle state bits, contact counts,
//! and the bytes of a checkpoint of each (every particle array, every
//! pair, wall and mesh history, the last evaluation's energy).
//!
//! One test in this file: the instruction set is the process's choice.

mod support;

use scree::checkpoint::{Checkpoint, OutputState};
use scree::isa::{self, Isa};
use scree::scenario::Loaded;
use scree::sim::Simulation;
use support::*;

/// What a run ends with: state bits, contacts, checkpoint bytes.
type Outcome = (Vec<(u32, [u64; 9])>, usize, Vec<u8>);

/// A case: its name, its start, the steps it runs and the fewest contacts
/// it must end with.
type Case = (&'static str, fn() -> Simulation, usize, usize);

/// `steps` steps of `sim` with the force pass in `isa`.
fn run(mut sim: Simulation, steps: usize, isa: Isa) -> Outcome {
    isa::choose(isa).expect("a set this CPU runs");
    for _ in 0..steps {
        sim.step();
    }
    assert_eq!(isa::chosen(), isa);
    let bytes = Checkpoint::capture(&sim, OutputState::default(), "").encode();
    (state_bits(&sim), sim.last.contacts, bytes)
}

/// `scenarios/drum-60-mesh.toml` (1,606 spheres in a meshed drum) under a
/// stronger gravity, so that the bed packs against the mesh within the
/// test's steps.
fn meshed_drum() -> Simulation {
    let path = format!("{}/scenarios/drum-60-mesh.toml", env!("CARGO_MANIFEST_DIR"));
    let sets = ["run.gravity=[0.0, 0.0, -400.0]", "output.energy_audit=true"];
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = Loaded::from_file(std::path::Path::new(&path), &sets).expect("the scenario");
    loaded.prepare().expect("placed").sim
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let here = Isa::here();
    println!("instruction sets run here: {here:?}");
    assert_eq!(here[0], Isa::Baseline);
    let cases: [Case; 2] = [
        ("falling box", || falling_box().audit().build(), 5000, 300),
        ("meshed drum", meshed_drum, 1500, 300),
    ];
    for (name, make, steps, contacts) in cases {
        let (s0, c0, b0) = run(make(), steps, Isa::Baseline);
        println!("{name}: {c0} contacts");
        assert!(c0 > contacts, "{name}: too few contacts ({c0})");
        for &other in &here[1..] {
            let (s, c, b) = run(make(), steps, other);
            assert_same_bits(&s0, &s, &format!("{name}: baseline vs {other}"));
            assert_eq!(c0, c, "{name}: contacts, baseline vs {other}");
            assert!(b0 == b, "{name}: checkpoints differ, baseline vs {other}");
        }
    }
}
