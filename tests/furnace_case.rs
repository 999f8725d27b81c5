//! The furnace case as a scenario: the `[furnace]` table expands into a
//! chute that turns about the furnace axis and tilts ring by ring about
//! its hinge, batches whose mass is all accounted for per material, the
//! same bits on one and two threads and across a resume in mid-charge, and
//! bad keys refused by name.

mod support;

use glam::DVec3;
use scree::scenario::Loaded;
use std::path::{Path, PathBuf};
use support::binary::*;
use support::scenarios::{FURNACE, edit};

/// Runs `scenario` into `NAME` beside it on `threads`, with `--set`s.
fn run(scenario: &Path, name: &str, threads: &str, sets: &[&str]) -> PathBuf {
    let out = scenario.with_file_name(name);
    let mut args = vec![
        "run",
        arg(scenario),
        "--out",
        arg(&out),
        "-q",
        "--threads",
        threads,
    ];
    for s in sets {
        args.extend(["--set", s]);
    }
    scree_ok(&args);
    out
}

/// A file of a run directory.
fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap()
}

fn loaded(text: &str, sets: &[&str]) -> Loaded {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Loaded::from_text("furnace.toml", text, &sets).expect("the scenario is valid")
}

/// The chute's tip, the end of its trough's axis, is where the program
/// puts it: `pivot + L (sin a cos psi, sin a sin psi, -cos a)` with the
/// tilt `a` of the ring and the azimuth `psi = psi_0 + omega t`, to
/// rounding, at times inside two rings and during a move between them.
#[test]
fn the_chute_turns_about_the_axis_and_tilts_about_its_hinge() {
    let l = loaded(FURNACE, &[]);
    let layout = scree::furnace::layout(&l).expect("a furnace");
    let mut walls = scree::walls::WallSet::new(l.setup.walls.clone());
    let k = walls.walls.iter().position(|w| w.name == "chute").unwrap();
    let s = walls
        .meshes
        .iter()
        .position(|s| s.wall as usize == k)
        .unwrap();
    let (zp, len) = (layout.pivot.z, layout.chute_length);
    assert!((zp - 0.16).abs() < 1e-15);
    let omega = 120.0 * std::f64::consts::TAU / 60.0;
    let ring = |b: usize, j: usize| &layout.batches[b].rings[j];
    // 0.5 s into the first ring; halfway through the move from 40 to 30
    // degrees (100 degrees/s); inside the ore's second ring
    let mid_move = 0.5 * (ring(0, 0).end + ring(0, 1).start);
    for (t, tilt) in [
        (ring(0, 0).start + 0.1, 40.0),
        (mid_move, 35.0),
        (0.5 * (ring(1, 1).start + ring(1, 1).end), 25.0),
    ] {
        walls.update(t);
        let m = &walls.meshes[s].shape;
        let tip = m.to_world(DVec3::new(0.0, 0.0, zp - len));
        let (a, psi) = (f64::to_radians(tilt), 30f64.to_radians() + omega * t);
        let want = DVec3::new(0.0, 0.0, zp)
            + len * DVec3::new(a.sin() * psi.cos(), a.sin() * psi.sin(), -a.cos());
        assert!(
            (tip - want).length() < 1e-12,
            "t = {t}: tip {tip}, want {want}"
        );
    }
}

/// Every kilogram charged is in the furnace, per material, exactly: each
/// material's particles, summed in id order (the order they came in),
/// give the ledger's charged mass to the bit, and each batch charged its
/// mass to within one particle.
#[test]
fn the_mass_charged_is_in_the_furnace_per_material() {
    let l = loaded(FURNACE, &[]);
    let mut sim = l.prepare().unwrap().sim;
    let steps = (1.5 / sim.params.dt).round() as u64;
    sim.steps_while(steps, |_| true);
    let p = &sim.state.particles;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&k| p.id[k]);
    let led = &sim.state.flow.ledger;
    assert_eq!(led.deleted, 0);
    for (m, batch, mass, r_max) in [(0u16, "coke", 0.03, 0.0035), (1, "ore", 0.05, 0.003)] {
        let in_furnace = order
            .iter()
            .filter(|&&k| p.material[k] == m)
            .fold(0.0, |a, &k| a + p.mass[k]);
        assert_eq!(in_furnace, led.material_inserted[m as usize], "{batch}");
        let density = if m == 0 { 1050.0 } else { 3500.0 };
        let one = support::sphere_mass(r_max, density);
        assert!(
            in_furnace <= mass && mass - in_furnace < one,
            "{batch}: {in_furnace} kg charged of {mass} kg"
        );
        // nothing escaped the throat: every particle is above the stock level
        assert!(order.iter().all(|&k| p.x[k].z > 0.0));
    }
}

/// The same bits on one and two threads, and a resume from a checkpoint
/// in the middle of the ore batch continues to the same series and frames.
#[test]
fn furnace_bits_do_not_depend_on_threads_or_a_resume() {
    let dir = tmpdir("furnace", "bits");
    let scenario = write(&dir, "furnace.toml", FURNACE);
    let sets = ["checkpoint.interval=0.5", "checkpoint.keep=5"];
    let (a, b) = (
        run(&scenario, "a", "2", &sets),
        run(&scenario, "b", "1", &sets),
    );
    assert_eq!(read(&a, "series.csv"), read(&b, "series.csv"));
    for k in 0..=6 {
        let f = format!("frames/particles_{k:06}.vtu");
        assert_eq!(read(&a, &f), read(&b, &f), "{f}");
    }
    analysed_as_a_furnace(&a);
    // t = 1.0 s: the ore's second ring is being charged
    let from = "checkpoint-000000125000.bin";
    std::fs::remove_file(b.join("frames/particles_000006.vtu")).unwrap();
    scree_ok(&["resume", arg(&b), "--from", from, "-q", "--threads", "2"]);
    assert_eq!(read(&a, "series.csv"), read(&b, "series.csv"));
    for k in 4..=6 {
        let f = format!("frames/particles_{k:06}.vtu");
        assert_eq!(read(&a, &f), read(&b, &f), "{f} after the resume");
    }
}

/// A bad `[furnace]` value is refused on its key with its line, and
/// `scree check` exits with status 2.
#[test]
fn bad_furnace_keys_are_named() {
    let dir = tmpdir("furnace", "keys");
    for (from, to, expect) in [
        (
            "width = 0.045",
            "width = 0.045\nprofile = \"vee\"",
            "`furnace.chute.profile`: value \"vee\" is not allowed; allowed: \"semicircle\", \"rectangle\"",
        ),
        (
            "radius = 0.018",
            "radius = 0.03",
            "`furnace.feeder.radius`: value 0.03 m must be below half the chute's width",
        ),
        (
            "throat_radius = 0.1",
            "throat_radius = 0.06",
            "`furnace.batches[0].rings[0].tilt`: the chute's tip would reach 0.0687 m from the axis",
        ),
        (
            "gap = 0.05",
            "start = 0.3",
            "`furnace.batches[1].start`: value 0.3 s comes before the previous batch's feed ends",
        ),
        (
            "material = \"ore\"\nmass",
            "material = \"sinter\"\nmass",
            "`furnace.batches[1].material`: value \"sinter\" is not a [[materials]] name",
        ),
        (
            "material = \"ore\"\nmass",
            "material = \"steel\"\nmass",
            "`furnace.batches[1].material`: value \"steel\": the material has no density",
        ),
        (
            "rpm = 120.0",
            "rpm = 0.0",
            "`furnace.chute.rpm`: value 0 is not allowed",
        ),
        (
            "seed = 2",
            "seed = 2\ngravity = [0.0, -9.81, 0.0]",
            "`run.gravity`: value [0.0, -9.81, 0.0]: a [furnace] needs gravity along -z",
        ),
    ] {
        let text = edit(FURNACE, from, to);
        let f = write(&dir, "bad.toml", &text);
        let o = scree(&["check", arg(&f)]);
        assert_eq!(o.status.code(), Some(2), "{to}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(expect), "{to}: {e}");
        assert!(e.contains("bad.toml:"), "the message names the place: {e}");
    }
    let clash = format!(
        "{FURNACE}\n[[walls]]\nname = \"chute\"\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
    );
    let f = write(&dir, "clash.toml", &clash);
    let e = failed_with(&scree(&["check", arg(&f)]), 2);
    assert!(e.contains("walls[0] is also named \"chute\""), "{e}");
}

/// `scree analyze` takes a run with a `[furnace]` for a furnace, not for a
/// drum (its chute turns): both batches, every particle charged assigned
/// to its batch, each ring's stream landing inside the throat.
fn analysed_as_a_furnace(dir: &Path) {
    let o = scree_ok(&["analyze", arg(dir), "--json"]);
    let m: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(m["case"], "furnace", "{m}");
    let summary: serde_json::Value = serde_json::from_slice(&read(dir, "summary.json")).unwrap();
    let batches = m["batches"].as_array().unwrap();
    let names: Vec<&str> = batches
        .iter()
        .map(|b| b["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["coke", "ore"]);
    let charged: u64 = batches
        .iter()
        .map(|b| b["particles_charged"].as_u64().unwrap())
        .sum();
    assert_eq!(
        charged,
        summary["flow"]["particles_inserted"].as_u64().unwrap()
    );
    assert_eq!(m["unassigned_particles"], 0);
    for b in batches {
        for r in b["rings"].as_array().unwrap() {
            let landed = r["landing_radius_mean_m"].as_f64().unwrap();
            assert!(landed > 0.0 && landed < 0.1, "{r}");
        }
    }
    // the sectors and bins asked for; out of range refused
    let o = scree_ok(&[
        "analyze",
        arg(dir),
        "--json",
        "--sectors",
        "4",
        "--bin-width",
        "0.025",
    ]);
    let m: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(
        m["batches"][1]["sector_mass_kg"].as_array().unwrap().len(),
        4
    );
    assert_eq!(m["bin_width_m"], 0.025);
    assert_eq!(m["bin_radius_m"].as_array().unwrap().len(), 4);
    let e = failed_with(&scree(&["analyze", arg(dir), "--sectors", "0"]), 2);
    assert!(e.contains("--sectors 0: allowed 1 to 360"), "{e}");
}

/// `scree reproduce furnace` runs each bending model on three seeds and
/// compares them: the seeds give different runs (a non-zero spread), and
/// each model's mean landing radius per ring is the mean of its runs'
/// own `scree analyze`.
#[test]
fn reproduce_furnace_compares_bending_models_against_the_seeds() {
    let dir = tmpdir("furnace", "reproduce");
    let scenario = write(&dir, "furnace.toml", FURNACE);
    let out = dir.join("out");
    scree_ok(&[
        "reproduce",
        "furnace",
        "--scenario",
        arg(&scenario),
        "--out",
        arg(&out),
        "--jobs",
        "2",
        "--quiet",
    ]);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let combos = report["combinations"].as_array().unwrap();
    assert_eq!(combos.len(), 9);
    let qs = report["quantities"].as_array().unwrap();
    let names: Vec<&str> = qs.iter().map(|q| q["quantity"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["landing_radius_m", "profile_height_m", "oc_mass_ratio"]
    );
    let landing = &qs[0];
    for (m, bending) in
        landing["models"]
            .as_array()
            .unwrap()
            .iter()
            .zip(["ssr", "rsr", "objective"])
    {
        assert_eq!(m["bending"], bending);
        assert_eq!(m["seeds"], serde_json::json!([1, 2, 3]));
        let runs: Vec<serde_json::Value> = (1..=3)
            .map(|seed| {
                let d = out.join(format!("nrd-{bending}-twist-seed{seed}"));
                let o = scree_ok(&["analyze", arg(&d), "--json"]);
                serde_json::from_str(&stdout(&o)).unwrap()
            })
            .collect();
        let ring = |r: &serde_json::Value, b: usize, j: usize| {
            r["batches"][b]["rings"][j]["landing_radius_mean_m"]
                .as_f64()
                .unwrap()
        };
        for (p, (b, j)) in [(0, 0), (0, 1), (1, 0), (1, 1)].into_iter().enumerate() {
            let mean = runs.iter().map(|r| ring(r, b, j)).sum::<f64>() / 3.0;
            let got = m["mean"][p].as_f64().unwrap();
            assert!(
                (got - mean).abs() < 1e-12,
                "{bending} point {p}: {got} vs {mean}"
            );
            assert!(m["std"][p].as_f64().unwrap() > 0.0, "the seeds differ");
        }
    }
    for e in landing["effects"].as_array().unwrap() {
        assert_eq!(e["reference"], "ssr");
        assert!(e["rms_standard_error"].as_f64().unwrap() > 0.0);
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## What the bending model changes"), "{md}");
    assert!(out.join("plots/furnace-landing.png").exists());
}

/// The shipped laboratory case itself, over its first 0.4 s (the coke's
/// first ring): the same bits on one and two threads, and across a resume
/// from a checkpoint in mid-charge at 0.2 s.
#[test]
fn the_lab_case_keeps_its_bits_on_threads_and_a_resume() {
    let dir = tmpdir("furnace", "lab");
    let scenario = write(
        &dir,
        "furnace-lab.toml",
        include_str!("../scenarios/furnace-lab.toml"),
    );
    let sets = ["run.duration=0.4", "checkpoint.interval=0.2"];
    let (a, b) = (
        run(&scenario, "a", "2", &sets),
        run(&scenario, "b", "1", &sets),
    );
    let last = "frames/particles_000008.vtu";
    assert_eq!(read(&a, "series.csv"), read(&b, "series.csv"));
    assert_eq!(read(&a, last), read(&b, last));
    let from = "checkpoint-000000028986.bin";
    std::fs::remove_file(b.join(last)).unwrap();
    scree_ok(&["resume", arg(&b), "--from", from, "-q", "--threads", "2"]);
    assert_eq!(read(&a, "series.csv"), read(&b, "series.csv"));
    assert_eq!(read(&a, last), read(&b, last), "after the resume");
    let summary: serde_json::Value = serde_json::from_slice(&read(&a, "summary.json")).unwrap();
    assert!(summary["flow"]["particles_inserted"].as_u64().unwrap() > 100);
}
