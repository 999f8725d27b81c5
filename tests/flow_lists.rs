//! Particles an inflow adds between list builds are appended to the
//! neighbour lists: the run keeps the bits of one whose lists are built
//! anew at every insertion, on plane and moving mesh walls and on one or
//! two threads, and it builds its lists only when they are due.

mod support;

use scree::scenario::Loaded;
use scree::sim::Simulation;
use support::scenarios::{FEED, edit};

const DRUM_MESH: &str = include_str!("../scenarios/drum-60-mesh.toml");

/// [`FEED`]'s chute fed 3,000 particles/s from 6 cm up, with rolling
/// friction between particles.
fn chute() -> String {
    [
        ("seed = 3", "seed = 5"),
        ("duration = 0.5", "duration = 0.3"),
        ("mu_s = 0.5\n", "mu_s = 0.5\nmu_r = 0.1\n"),
        (
            "mass_rate = 0.5\nstart = 0.0\nstop = 0.3",
            "particle_rate = 3000.0\nvelocity_spread = 0.2",
        ),
        ("center = [0.0, 0.0, 0.1]", "center = [0.0, 0.0, 0.06]"),
    ]
    .iter()
    .fold(FEED.to_string(), |t, (from, to)| edit(&t, from, to))
}

/// `scenarios/drum-60-mesh.toml` for 0.15 s with 300 particles, turning
/// from the start, fed 3,000 particles/s at its centre.
fn drum() -> String {
    let mesh = format!(
        "{}/scenarios/meshes/drum-60.stl",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = [
        ("duration = 6.0", "duration = 0.15"),
        ("seed = 1", "seed = 2"),
        ("count = 1606", "count = 300"),
        (
            "center = [0.0, 0.0, 0.0], axis = [0.0, 1.0, 0.0], radius = 0.14",
            "center = [0.0, 0.0, -0.08], axis = [0.0, 1.0, 0.0], radius = 0.06",
        ),
        ("\"meshes/drum-60.stl\"", &format!("{mesh:?}")),
        ("start = 2.0", "start = 0.0"),
    ]
    .iter()
    .fold(DRUM_MESH.to_string(), |t, (from, to)| edit(&t, from, to));
    text + r#"
[[inflows]]
name = "feed"
density = 4500.0
particle_rate = 3000.0
velocity = [0.0, 0.0, -1.0]
radius = { distribution = "uniform", min = 0.006, max = 0.008 }
face = { kind = "rectangle", center = [0.0, 0.0, 0.05], normal = [0.0, 0.0, -1.0], size = [0.1, 0.15], u = [1.0, 0.0, 0.0] }
"#
}

/// Runs `text` to its end on `threads` threads, appending the inflow's
/// particles to the lists or not; returns the simulation.
fn run(text: &str, threads: usize, append: bool) -> Simulation {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let loaded = Loaded::from_text("feed.toml", text, &[]).expect("the scenario is valid");
        let mut sim = loaded.prepare().expect("it prepares").sim;
        sim.tuning.append_lists = append;
        sim.tuning.parallel_min_pairs = 0;
        let steps = (loaded.scenario.run.duration / sim.params.dt).round() as u64;
        sim.steps_while(steps, |_| true);
        sim
    })
}

/// The same state, ledger and contact histories (at least `contacts`
/// pairs), whether the lists are appended to or built anew at each
/// insertion; and the lists appended to are built less often, by at
/// least `fewer` times.
fn appended_lists_keep_the_bits(text: &str, threads: usize, contacts: usize, fewer: u64) {
    let (a, b) = (run(text, threads, true), run(text, threads, false));
    assert!(
        a.state.flow.ledger.inserted > 200,
        "{:?}",
        a.state.flow.ledger
    );
    assert_eq!(a.state.flow.ledger, b.state.flow.ledger);
    assert_eq!(a.state.particles, b.state.particles);
    let (ha, hb) = (a.state.nl.histories(), b.state.nl.histories());
    assert!(ha.pairs.len() >= contacts, "{} contacts", ha.pairs.len());
    assert_eq!(ha, hb, "contact histories differ");
    assert!(
        fewer * a.state.nl.builds() < b.state.nl.builds(),
        "{} builds appending, {} building",
        a.state.nl.builds(),
        b.state.nl.builds()
    );
}

#[test]
fn appending_to_the_lists_keeps_the_bits_on_a_chute() {
    // the falling stream's own motion builds the lists every few steps
    for threads in [1, 2] {
        appended_lists_keep_the_bits(&chute(), threads, 10, 1);
    }
}

#[test]
fn appending_to_the_lists_keeps_the_bits_in_a_turning_mesh_drum() {
    let text = drum();
    appended_lists_keep_the_bits(&text, 2, 100, 2);
    let a = run(&text, 1, true);
    let meshes = a.state.nl.histories().meshes.len();
    assert!(meshes > 50, "{meshes} mesh contacts");
}
