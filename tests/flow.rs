//! Inflows and outflows: the ledger balances to the particle, the inflow
//! follows its rate to within one particle at every step without overlaps,
//! new particles fall freely from the step they appear, the bits do not
//! depend on the thread count or on a resume, and a deletion leaves the
//! survivors' trajectories and histories untouched.

mod support;

use glam::DVec3;
use scree::scenario::Loaded;
use scree::sim::Simulation;
use std::collections::{HashMap, HashSet};
use support::binary::*;
use support::scenarios::{FEED, box_with, edit};
use support::*;

fn prepared(text: &str, sets: &[&str]) -> Simulation {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = Loaded::from_text("feed.toml", text, &sets).expect("the scenario is valid");
    loaded.prepare().expect("it prepares").sim
}

/// Largest particle mass of the feed (kg).
fn m_max() -> f64 {
    sphere_mass(0.0025, 2500.0)
}

/// Every step of a run with inflow and outflow: the counts balance
/// exactly, the masses to rounding; the inserted mass stays within one
/// particle of `rate * t`; ids are unique and never reused; no particle
/// is placed overlapping another or the floor.
#[test]
fn ledger_balances_and_inflow_follows_its_rate_at_every_step() {
    let mut sim = prepared(FEED, &["run.duration=0.4"]);
    assert_eq!(sim.state.particles.len(), 0, "the scenario starts empty");
    let steps = (0.4 / sim.params.dt).round() as u64;
    let mut seen: HashSet<u32> = HashSet::new();
    let mut last_next = 0;
    let (mut deleted_seen, mut worst_lag) = (0u64, 0.0f64);
    for _ in 0..steps {
        let known: HashSet<u32> = sim.state.particles.id.iter().copied().collect();
        sim.step();
        let l = &sim.state.flow.ledger;
        assert_eq!(
            l.inserted,
            sim.state.particles.len() as u64 + l.deleted,
            "count balance at step {}",
            sim.state.step
        );
        let (in_system, _) = sim.mass_in_system();
        let balance = l.mass_inserted - in_system - l.mass_deleted;
        assert!(
            balance.abs() <= 1e-12 * l.mass_inserted.max(1e-30),
            "mass balance off by {balance} kg at step {}",
            sim.state.step
        );
        let f = &sim.state.flow.inflows[0];
        let lag = f.target(sim.time()) - l.mass_inserted;
        worst_lag = worst_lag.max(lag.abs());
        assert!(
            lag.abs() < m_max(),
            "inserted mass {} kg is {lag} kg from the target at t = {}",
            l.mass_inserted,
            sim.time()
        );
        assert_eq!(f.state.blocked_steps, 0, "the face is never blocked here");
        assert!(l.next_id >= last_next);
        last_next = l.next_id;
        // the new particles: fresh ids, clear of everything
        let p = &sim.state.particles;
        for k in (0..p.len()).filter(|&k| !known.contains(&p.id[k])) {
            assert!(seen.insert(p.id[k]), "id {} reused", p.id[k]);
            assert!(p.x[k].z - p.radius[k] >= -1e-9, "new particle in the floor");
            for j in (0..p.len()).filter(|&j| j != k) {
                let gap = (p.x[j] - p.x[k]).length() - p.radius[j] - p.radius[k];
                assert!(
                    gap >= -1e-9,
                    "new particle {} overlaps {} by {gap} m",
                    p.id[k],
                    p.id[j]
                );
            }
        }
        deleted_seen = l.deleted;
    }
    // at 0.4 s the inflow has stopped at 0.3 s: 0.15 kg put in
    let l = &sim.state.flow.ledger;
    assert!(
        (l.mass_inserted - 0.15).abs() < m_max(),
        "{}",
        l.mass_inserted
    );
    assert!(deleted_seen > 0, "the outflow took particles");
    assert!(worst_lag > 0.0);
}

/// A particle appears at its placed centre with its initial velocity at
/// the end of its first step, and falls freely from then: its velocity
/// after k more steps is `v0 + k g dt` to rounding.
#[test]
fn new_particles_fall_freely_from_their_first_step() {
    let mut sim = prepared(FEED, &[]);
    let g = sim.params.gravity;
    let dt = sim.params.dt;
    while sim.state.particles.is_empty() {
        sim.step();
    }
    let id = sim.state.particles.id[0];
    let v0 = DVec3::new(0.0, 0.0, -1.0);
    assert!(
        (sim.state.particles.v[0] - v0).length() < 1e-12,
        "{}",
        sim.state.particles.v[0]
    );
    let x0 = sim.state.particles.x[0];
    for k in 1..=20u32 {
        sim.step();
        let i = sim
            .state
            .particles
            .id
            .iter()
            .position(|&i| i == id)
            .unwrap();
        let v = v0 + g * (k as f64 * dt);
        assert!((sim.state.particles.v[i] - v).length() < 1e-12, "step {k}");
        // velocity Verlet in free fall is exact: x0 + v0 t + g t^2 / 2
        let t = k as f64 * dt;
        let x = x0 + v0 * t + g * (0.5 * t * t);
        assert!((sim.state.particles.x[i] - x).length() < 1e-12, "step {k}");
    }
}

/// The same bits on one and on two threads, with particles coming and going.
#[test]
fn inflow_and_outflow_bits_do_not_depend_on_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = prepared(FEED, &["run.duration=0.35", "inflows.0.mass_rate=2.0"]);
            sim.tuning.parallel_min_pairs = 0;
            let steps = (0.35 / sim.params.dt).round() as u64;
            sim.steps_while(steps, |_| true);
            (sim.state.particles, sim.state.flow.ledger)
        })
    };
    let (a, la) = run(1);
    let (b, lb) = run(2);
    assert!(la.deleted > 0 && la.inserted > 1000);
    assert_eq!(la, lb);
    assert_eq!(a, b);
}

/// Deleting particles far from a resting bed changes nothing of the bed:
/// its positions, velocities and contact histories keep their bits.
#[test]
fn deletion_leaves_survivors_untouched() {
    // a heap of 200 on the floor, and 40 more falling onto it 2 m away,
    // which an outflow takes once their centres are below 3 cm
    let text = box_with(&[
        ("duration = 0.02", "duration = 0.3"),
        ("count = 40", "count = 200"),
        ("max = [0.1, 0.1, 0.1]", "max = [0.06, 0.06, 0.3]"),
        (
            "[[walls]]",
            "[[particles]]\ncount = 40\ndensity = 2500.0\nradius = { distribution = \"uniform\", min = 0.004, max = 0.005 }\nregion = { kind = \"box\", min = [2.0, 0.0, 0.0], max = [2.1, 0.1, 0.1] }\n\n[[walls]]",
        ),
    ]);
    let drained = format!(
        "{text}\n[[outflows]]\nname = \"far\"\nregion = {{ kind = \"box\", min = [1.9, -1.0, -1.0], max = [2.2, 1.0, 0.03] }}\n"
    );
    let mut a = prepared(&text, &[]);
    let mut b = prepared(&drained, &[]);
    let steps = (0.3 / a.params.dt).round() as u64;
    a.steps_while(steps, |_| true);
    b.steps_while(steps, |_| true);
    assert!(b.state.flow.ledger.deleted > 0, "the outflow took some");
    let of = |s: &Simulation| -> HashMap<u32, (DVec3, DVec3, DVec3)> {
        let p = &s.state.particles;
        (0..p.len())
            .filter(|&k| p.x[k].x < 1.0)
            .map(|k| (p.id[k], (p.x[k], p.v[k], p.w[k])))
            .collect()
    };
    let (sa, sb) = (of(&a), of(&b));
    assert_eq!(sa.len(), 200);
    assert_eq!(sa, sb, "the bed's state differs");
    let hist = |s: &Simulation| {
        let h = s.state.nl.histories();
        let ids: HashSet<u32> = of(s).keys().copied().collect();
        let mut pairs: Vec<_> = h
            .pairs
            .into_iter()
            .filter(|(k, _)| ids.contains(&((k >> 32) as u32)) && ids.contains(&(*k as u32)))
            .collect();
        pairs.sort_by_key(|p| p.0);
        pairs
    };
    let (ha, hb) = (hist(&a), hist(&b));
    assert!(!ha.is_empty(), "the bed has contacts");
    assert_eq!(ha, hb, "the bed's contact histories differ");
}

/// A resume from a checkpoint in the middle of the inflow, with the
/// outflow taking particles, continues bit-identically, from whichever
/// checkpoint it starts (the flow's steps do not depend on when the lists
/// were last built).
#[test]
fn resume_mid_inflow_is_bit_identical() {
    let dir = tmpdir("flow", "resume");
    let scenario = write(&dir, "feed.toml", FEED);
    let a = dir.join("a");
    scree_ok(&[
        "run",
        arg(&scenario),
        "--out",
        arg(&a),
        "-q",
        "--threads",
        "2",
        "--set",
        "checkpoint.interval=0.1",
        "--set",
        "checkpoint.keep=5",
        "--set",
        "run.duration=0.4",
    ]);
    let read = |d: &std::path::Path, f: &str| std::fs::read(d.join(f)).unwrap();
    for (from, threads) in [
        ("checkpoint-000000006667.bin", "1"),
        ("checkpoint-000000013334.bin", "2"),
    ] {
        let b = dir.join(&from[11..23]);
        copy_dir(&a, &b);
        scree_ok(&[
            "resume",
            arg(&b),
            "--from",
            from,
            "-q",
            "--threads",
            threads,
        ]);
        let series = String::from_utf8(read(&a, "series.csv")).unwrap();
        let last = series.lines().last().unwrap().to_string();
        assert!(last.starts_with("0.4"), "{last}");
        assert_eq!(
            read(&a, "series.csv"),
            read(&b, "series.csv"),
            "from {from}"
        );
        for k in 0..3 {
            let f = format!("frames/particles_{k:06}.vtu");
            assert_eq!(read(&a, &f), read(&b, &f), "{f} from {from}");
        }
        let summary: serde_json::Value = serde_json::from_slice(&read(&b, "summary.json")).unwrap();
        let flow = &summary["flow"];
        assert_eq!(
            flow["particles_inserted"].as_u64().unwrap(),
            flow["particles_in_system"].as_u64().unwrap()
                + flow["particles_deleted"].as_u64().unwrap()
        );
    }
}

fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// A face that cannot take the rate is reported blocked in the series and
/// the backlog grows; the run goes on.
#[test]
fn blocked_inflow_is_reported() {
    let dir = tmpdir("flow", "blocked");
    let scenario = write(&dir, "feed.toml", FEED);
    let out = dir.join("out");
    let o = scree_ok(&[
        "run",
        arg(&scenario),
        "--out",
        arg(&out),
        "--set",
        "run.duration=0.05",
        "--set",
        "inflows.0.mass_rate=20",
    ]);
    assert!(
        stderr(&o).contains("inflow `feed` is blocked"),
        "{}",
        stderr(&o)
    );
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let head: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|c| *c == name).unwrap();
    let last: Vec<&str> = series.lines().last().unwrap().split(',').collect();
    let blocked: u64 = last[col("inflow_blocked_feed")].parse().unwrap();
    let backlog: f64 = last[col("inflow_backlog_feed")].parse().unwrap();
    assert!(blocked > 100, "{blocked}");
    assert!(backlog > 10.0 * m_max(), "{backlog}");
}

/// Bad inflow and outflow keys are errors naming the key.
#[test]
fn bad_flow_keys_are_named() {
    let cases: [(&str, &str, &str); 5] = [
        (
            "mass_rate = 0.5",
            "mass_rate = 0.5\nparticle_rate = 10.0",
            "inflows[0].mass_rate",
        ),
        (
            "velocity = [0.0, 0.0, -1.0]",
            "velocity = [0.0, 0.0, 1.0]",
            "inflows[0].velocity",
        ),
        (
            "density = 2500.0\nmass_rate",
            "material = \"coke\"\nmass_rate",
            "inflows[0].material",
        ),
        ("stop = 0.3", "stop = -0.3", "inflows[0].stop"),
        (
            "region = { kind = \"box\", min = [0.05, -1.0, -1.0], max = [1.0, 1.0, 1.0] }",
            "",
            "outflows[0].region",
        ),
    ];
    let dir = tmpdir("flow", "errors");
    for (k, (from, to, key)) in cases.iter().enumerate() {
        let text = edit(FEED, from, to);
        let path = write(&dir, &format!("bad{k}.toml"), &text);
        let o = scree(&["check", arg(&path)]);
        let msg = failed_with(&o, 2);
        assert!(msg.contains(key), "case {k}: {msg}");
    }
}

/// With particles coming and going, the energy audit still closes: what
/// the inflow brings and the outflow takes is in `energy_flow`.
#[test]
fn energy_audit_closes_with_inflow_and_outflow() {
    let mut sim = prepared(FEED, &["output.energy_audit=true", "run.duration=0.4"]);
    let steps = (0.4 / sim.params.dt).round() as u64;
    sim.steps_while(steps, |_| true);
    assert!(sim.state.flow.ledger.deleted > 0);
    let a = sim.last.energy.as_ref().unwrap();
    let kinetic =
        sim.state.particles.kinetic_translational() + sim.state.particles.kinetic_rotational();
    let closure = a.closure(kinetic, sim.potential_energy());
    let turned = a.dissipated_total() + a.flow.abs();
    assert!(
        closure.abs() < 1e-3 * turned,
        "closure {closure} J of {turned} J turned over (flow {} J)",
        a.flow
    );
    // without the flow term it would not close
    assert!(a.flow.abs() > 100.0 * closure.abs());
}

/// An inflow of a second material: its particles carry it, the ledger and
/// the series account per material, and `material` with `density` is an
/// error.
#[test]
fn inflow_of_a_named_material_is_accounted_per_material() {
    let light = edit(FEED, "dt = 1.5e-5", "dt = 1e-5");
    let text = edit(
        &light,
        "density = 2500.0\nmass_rate",
        "material = \"coke\"\nmass_rate",
    ) + "\n[[materials]]\nname = \"sinter\"\ndensity = 3500.0\n\n[[materials]]\nname = \"coke\"\ndensity = 1100.0\n";
    let mut sim = prepared(&text, &["run.duration=0.1"]);
    let steps = (0.1 / sim.params.dt).round() as u64;
    sim.steps_while(steps, |_| true);
    let p = &sim.state.particles;
    assert!(p.len() > 50);
    assert!(
        p.material.iter().all(|&m| m == 1),
        "coke is the second material"
    );
    let k = 0;
    let density = p.mass[k] / (4.0 / 3.0 * std::f64::consts::PI * p.radius[k].powi(3));
    assert!((density - 1100.0).abs() < 1e-9, "{density}");
    let (total, by) = sim.mass_in_system();
    assert_eq!(by[0], 0.0);
    assert_eq!(by[1], total);
    let l = &sim.state.flow.ledger;
    assert!((l.material_inserted[1] - l.mass_inserted).abs() < 1e-15);
    // the series names the materials' columns
    let dir = tmpdir("flow", "materials");
    let scenario = write(&dir, "feed.toml", &text);
    let out = dir.join("out");
    scree_ok(&[
        "run",
        arg(&scenario),
        "--out",
        arg(&out),
        "-q",
        "--set",
        "run.duration=0.02",
    ]);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let head = series.lines().next().unwrap();
    assert!(
        head.contains(
            ",mass_in_system,mass_in_system_sinter,mass_in_system_coke,inflow_backlog_feed,"
        ),
        "{head}"
    );
    let both = edit(
        &text,
        "material = \"coke\"",
        "material = \"coke\"\ndensity = 1100.0",
    );
    let path = write(&dir, "both.toml", &both);
    let msg = failed_with(&scree(&["check", arg(&path)]), 2);
    assert!(msg.contains("inflows[0].density"), "{msg}");
}
