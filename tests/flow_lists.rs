//! Particles an inflow adds between list builds are appended to the
//! neighbour lists: the run keeps the bits of one whose lists are built
//! anew at every insertion, on plane and moving mesh walls and on one or
//! two threads, and it builds its lists only when they are due.

mod support;

use scree::scenario::Loaded;
use scree::sim::Simulation;

/// A stream of 3,000 particles/s from a disk face onto a floor, with an
/// outflow taking what rolls past x = 0.05 m.
const CHUTE: &str = r#"[run]
duration = 0.3
dt = 1.5e-5
seed = 5

[contact]
kn = 2000.0
ks = 1000.0

[contact.pp]
restitution = 0.5
mu_s = 0.5
mu_r = 0.1

[contact.wp]
restitution = 0.5
mu_s = 0.5

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[inflows]]
name = "feed"
density = 2500.0
particle_rate = 3000.0
velocity = [0.0, 0.0, -1.0]
velocity_spread = 0.2
radius = { distribution = "uniform", min = 0.002, max = 0.0025 }
face = { kind = "disk", center = [0.0, 0.0, 0.06], normal = [0.0, 0.0, -1.0], radius = 0.03 }

[[outflows]]
name = "edge"
region = { kind = "box", min = [0.05, -1.0, -1.0], max = [1.0, 1.0, 1.0] }
"#;

/// The meshed drum of `scenarios/drum-60-mesh.toml` turning at 60 rpm
/// from the start, fed 3,000 particles/s at its centre on top of 300.
fn drum() -> String {
    let mesh = format!(
        "{}/scenarios/meshes/drum-60.stl",
        env!("CARGO_MANIFEST_DIR")
    );
    format!(
        r#"[run]
duration = 0.15
dt = 1.0e-5
seed = 2

[contact]
kn = 16000.0
ks = 6154.0

[contact.pp]
restitution = 0.02
mu_s = 0.8
mu_r = 0.2

[contact.wp]
restitution = 0.02
mu_s = 0.8

[[particles]]
count = 300
density = 4500.0
radius = {{ distribution = "uniform", min = 0.006, max = 0.008 }}
region = {{ kind = "cylinder", center = [0.0, 0.0, -0.08], axis = [0.0, 1.0, 0.0], radius = 0.06, length = 0.19 }}

[[walls]]
name = "drum"
kind = "mesh"
file = {mesh:?}
rotation = {{ rpm = 60.0, axis = [0.0, -1.0, 0.0], point = [0.0, 0.0, 0.0], start = 0.0, ramp = 0.0 }}

[[inflows]]
name = "feed"
density = 4500.0
particle_rate = 3000.0
velocity = [0.0, 0.0, -1.0]
radius = {{ distribution = "uniform", min = 0.006, max = 0.008 }}
face = {{ kind = "rectangle", center = [0.0, 0.0, 0.05], normal = [0.0, 0.0, -1.0], size = [0.1, 0.15], u = [1.0, 0.0, 0.0] }}
"#
    )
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
        sim.append_lists = append;
        sim.parallel_min_pairs = 0;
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
    assert!(a.flow.ledger.inserted > 200, "{:?}", a.flow.ledger);
    assert_eq!(a.flow.ledger, b.flow.ledger);
    assert_eq!(a.particles, b.particles);
    let (ha, hb) = (a.nl.histories(), b.nl.histories());
    assert!(ha.pairs.len() >= contacts, "{} contacts", ha.pairs.len());
    assert_eq!(ha, hb, "contact histories differ");
    assert!(
        fewer * a.nl.builds < b.nl.builds,
        "{} builds appending, {} building",
        a.nl.builds,
        b.nl.builds
    );
}

#[test]
fn appending_to_the_lists_keeps_the_bits_on_a_chute() {
    // the falling stream's own motion builds the lists every few steps
    for threads in [1, 2] {
        appended_lists_keep_the_bits(CHUTE, threads, 10, 1);
    }
}

#[test]
fn appending_to_the_lists_keeps_the_bits_in_a_turning_mesh_drum() {
    let text = drum();
    appended_lists_keep_the_bits(&text, 2, 100, 2);
    let a = run(&text, 1, true);
    let meshes = a.nl.histories().meshes.len();
    assert!(meshes > 50, "{meshes} mesh contacts");
}
