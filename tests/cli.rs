//! The command line: scenario errors, overrides, refusing to overwrite, and
//! the files a run leaves.

//!
//! Facts checked: `check` prints the drum's particle count, Froude number
//! and critical speed (eq. 28), and its JSON the RD and NRD contact
//! durations; a misspelt key is named with a suggestion and its place; an
//! out-of-range value with key, value, range and place; `--set` overrides
//! are checked like the file; too large a dt, too small a region and too
//! many particles are refused with the fix; `run` writes the series,
//! summary and frames, refuses to overwrite and `--force` keeps the user's
//! files; the same seed gives the same bits on 1 and 2 threads; `bench
//! --lammps-data` writes its prepared state and keeps existing files; a
//! negative or non-finite near fraction is refused; `summary.json` and
//! `bench --json` give every stage's seconds, none negative, summing to no
//! more than the wall time, the pair stage's positive.

mod support;

use std::path::PathBuf;
use support::binary::{arg, failed_with, scree, scree_ok, stderr, stdout, write};
use support::scenarios::{BOX, box_with};

fn tmpdir(tag: &str) -> PathBuf {
    support::binary::tmpdir("cli", tag)
}

#[test]
fn check_prints_drum_quantities() {
    let o = scree_ok(&["check", "scenarios/drum-60.toml"]);
    let s = stdout(&o);
    assert!(s.contains("placed 1606 particles"), "{s}");
    // eq. 28 with R = 0.1485 m and the mean radius ~7 mm: ~79.5 rpm; Fr = w^2 R / g = 0.598
    let w = 2.0 * std::f64::consts::PI;
    let fr = w * w * 0.1485 / 9.81;
    assert!(s.contains(&format!("Froude number {fr:.3}")), "{s}");
    let nc = 60.0 * (9.81f64 / (0.1485 - 0.007)).sqrt() / (2.0 * std::f64::consts::PI);
    let line = s.lines().find(|l| l.contains("critical speed")).unwrap();
    let got: f64 = line
        .split("(eq. 28) ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((got - nc).abs() < 0.1, "critical speed {got} vs {nc}");
}

#[test]
fn check_json_has_contact_duration() {
    // smallest pair of the drum: w0 = sqrt(k_n / m*), beta(0.02) = 0.7795, s = sqrt(1 - beta^2)
    let beta = scree::contact::damping::beta_from_restitution(0.02);
    let s = (1.0 - beta * beta).sqrt();
    for (damping, form) in [("rd", 0), ("nrd", 1)] {
        let o = scree_ok(&[
            "check",
            "scenarios/drum-60.toml",
            "--json",
            "--set",
            &format!("contact.damping={damping}"),
        ]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["particles"].as_u64(), Some(1606));
        let m =
            4500.0 * 4.0 / 3.0 * std::f64::consts::PI * v["radius_min"].as_f64().unwrap().powi(3);
        let w0 = (16000.0 / (0.5 * m)).sqrt();
        // RD: pi / (w0 s); NRD: damped approach atan(s/beta)/(w0 s), free return pi/(2 w0)
        let tc = if form == 0 {
            std::f64::consts::PI / (w0 * s)
        } else {
            (s / beta).atan() / (w0 * s) + std::f64::consts::PI / (2.0 * w0)
        };
        let got = v["contact_duration"].as_f64().unwrap();
        assert!((got / tc - 1.0).abs() < 1e-9, "{damping}: {got} vs {tc}");
    }
}

#[test]
fn misspelt_key_is_named_with_suggestion_and_location() {
    let d = tmpdir("typo");
    let f = write(
        &d,
        "s.toml",
        &box_with(&[(
            "restitution = 0.5\nmu_s = 0.5\nmu_r",
            "restitution = 0.5\nmu_ss = 0.5\nmu_r",
        )]),
    );
    let o = scree(&["check", arg(&f)]);
    let e = failed_with(&o, 2);
    assert!(e.contains("s.toml:12:1:"), "{e}");
    assert!(
        e.contains("`contact.pp.mu_ss`") && e.contains("did you mean `mu_s`"),
        "{e}"
    );
}

#[test]
fn out_of_range_value_names_key_value_range_and_line() {
    let d = tmpdir("range");
    let f = write(
        &d,
        "s.toml",
        &box_with(&[(
            "restitution = 0.5\nmu_s = 0.5\nmu_r",
            "restitution = 1.5\nmu_s = 0.5\nmu_r",
        )]),
    );
    let o = scree(&["check", arg(&f)]);
    let e = failed_with(&o, 2);
    assert!(
        e.contains("s.toml:11:15")
            && e.contains("`contact.pp.restitution`")
            && e.contains("1.5")
            && e.contains("(0, 1]"),
        "{e}"
    );
}

#[test]
fn set_overrides_are_checked_like_the_file() {
    let o = scree(&[
        "check",
        "scenarios/drum-60.toml",
        "--set",
        "contact.damping=xx",
    ]);
    let e = failed_with(&o, 2);
    assert!(
        e.contains("--set contact.damping=xx") && e.contains("\"rd\", \"nrd\""),
        "{e}"
    );
    let o = scree_ok(&[
        "check",
        "scenarios/drum-60.toml",
        "--set",
        "walls.drum.rotation.rpm=100",
        "--set",
        "contact.damping=rd",
    ]);
    let s = stdout(&o);
    assert!(s.contains("100.00 rpm") && s.contains("damping Rd"), "{s}");
}

#[test]
fn too_large_dt_is_refused_with_the_fix() {
    let o = scree(&["check", "scenarios/drum-60.toml", "--set", "run.dt=1e-3"]);
    let e = failed_with(&o, 2);
    assert!(
        e.contains("`run.dt`") && e.contains("set run.dt <=") && e.contains("allow_large_dt"),
        "{e}"
    );
    scree_ok(&[
        "check",
        "scenarios/drum-60.toml",
        "--set",
        "run.dt=1e-3",
        "--set",
        "run.allow_large_dt=true",
    ]);
}

#[test]
fn region_too_small_fails_clearly() {
    let o = scree(&[
        "check",
        "scenarios/drum-60.toml",
        "--set",
        "particles.0.count=9000",
    ]);
    let e = failed_with(&o, 2);
    assert!(
        e.contains("could hold only") && e.contains("of the 9000 particles asked"),
        "{e}"
    );
    // beyond the densest packing: refused before any placement, with the largest count
    let o = scree(&[
        "check",
        "scenarios/drum-60.toml",
        "--set",
        "particles.0.count=100000",
    ]);
    let e = failed_with(&o, 2);
    assert!(
        e.contains("densest packing") && e.contains("allowed: at most 9877"),
        "{e}"
    );
}

#[test]
fn run_writes_outputs_and_refuses_to_overwrite() {
    let d = tmpdir("run");
    let f = write(&d, "s.toml", BOX);
    let out = d.join("out");
    scree_ok(&[
        "run",
        arg(&f),
        "--out",
        arg(&out),
        "--quiet",
        "--threads",
        "1",
    ]);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let mut lines = series.lines();
    assert!(lines.next().unwrap().starts_with(
        "time,ke_translational,ke_rotational,ke_total,contacts,max_overlap_ratio,particles,particles_inserted,particles_deleted,mass_inserted,mass_deleted,mass_in_system,floor_fx"
    ));
    // rows at t = 0, 0.005, ..., 0.02
    assert_eq!(lines.count(), 5);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["particles"].as_u64(), Some(40));
    assert_eq!(summary["steps"].as_u64(), Some(1000));
    assert_eq!(summary["threads"].as_u64(), Some(1));
    assert!(out.join("particles.pvd").exists() && out.join("walls.pvd").exists());

    // a second run into the same directory is refused and leaves it untouched
    let o = scree(&[
        "run",
        arg(&f),
        "--out",
        arg(&out),
        "--quiet",
        "--set",
        "run.duration=0.01",
    ]);
    assert!(failed_with(&o, 2).contains("--force"));
    assert_eq!(
        std::fs::read_to_string(out.join("series.csv")).unwrap(),
        series
    );

    // --force replaces scree's files, keeps the user's
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    scree_ok(&[
        "run",
        arg(&f),
        "--out",
        arg(&out),
        "--quiet",
        "--force",
        "--set",
        "run.duration=0.01",
    ]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"].as_u64(), Some(500));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn same_seed_same_bits_any_thread_count() {
    let d = tmpdir("det");
    let f = write(&d, "s.toml", BOX);
    let mut series = Vec::new();
    for t in ["1", "2"] {
        let out = d.join(format!("out{t}"));
        scree_ok(&[
            "run",
            arg(&f),
            "--out",
            arg(&out),
            "--quiet",
            "--threads",
            t,
        ]);
        series.push(std::fs::read_to_string(out.join("series.csv")).unwrap());
    }
    assert_eq!(series[0], series[1]);
}

#[test]
fn bench_writes_lammps_data_of_its_prepared_state_and_keeps_existing_files() {
    let dir = tmpdir("lammps-data");
    let out = dir.join("data");
    let d = arg(&out);
    // the bench's drum case with 40 particles: prepared to t = 0.6 s in a second
    let args = [
        "bench",
        "--case",
        "drum",
        "--set",
        "particles.0.count=40",
        "--lammps-data",
        d,
    ];
    let o = scree_ok(&args);
    let path = out.join("drum.data");
    assert!(stderr(&o).contains("-var halflen 0.1"), "{}", stderr(&o));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\n40 atoms\n"), "{text}");
    let range = |axis: &str| -> (f64, f64) {
        let l = text
            .lines()
            .find(|l| l.ends_with(&format!("{axis}lo {axis}hi")));
        let v: Vec<f64> = l
            .unwrap()
            .split_whitespace()
            .take(2)
            .map(|t| t.parse().unwrap())
            .collect();
        (v[0], v[1])
    };
    let (bx, by, bz) = (range("x"), range("y"), range("z"));
    // the box takes in the drum shell (radius 0.1485 m, length 0.2 m)
    assert!(bx.0 < -0.1485 && bx.1 > 0.1485 && bz.0 < -0.1485 && bz.1 > 0.1485);
    assert!(by.0 < -0.1 && by.1 > 0.1);
    let atoms: Vec<Vec<f64>> = text
        .lines()
        .skip_while(|l| *l != "Atoms # sphere")
        .skip(2)
        .take_while(|l| !l.is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    let mut ids: Vec<u32> = atoms.iter().map(|a| a[0] as u32).collect();
    ids.sort();
    assert_eq!(ids, (1..=40).collect::<Vec<_>>());
    for a in &atoms {
        let (dia, rho, x, y, z) = (a[2], a[3], a[4], a[5], a[6]);
        assert!((0.012..=0.016).contains(&dia), "diameter {dia}");
        assert!((rho / 4500.0 - 1.0).abs() < 1e-12, "density {rho}");
        // settled inside the drum: within the shell, below the axis
        assert!(
            x.hypot(z) < 0.1485 - 0.5 * dia + 1e-3 && y.abs() < 0.1,
            "{a:?}"
        );
        assert!(z < 0.0, "{a:?}");
    }
    // a second export refuses, names the file, and leaves it as it was
    let o = scree(&args);
    let e = failed_with(&o, 1);
    assert!(e.contains("drum.data exists"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
}

#[test]
fn bench_refuses_a_negative_near_fraction() {
    for bad in ["-0.1", "NaN", "inf"] {
        let arg = format!("--near-fraction={bad}");
        let o = scree(&["bench", "--case", "drum", &arg]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("--near-fraction") && e.contains(">= 0"), "{e}");
    }
}

/// The stages of a step by name (`scree::stage::Stage::name`), as
/// `summary.json` and `scree bench --json` key their seconds.
const STAGES: [&str; 7] = [
    "lists",
    "pairs",
    "walls",
    "meshes",
    "flow",
    "integrate",
    "output",
];

/// The seconds per stage of `v` (an object keyed by stage): each present,
/// finite and non-negative, and their sum at most `wall` (s).
fn stage_seconds(v: &serde_json::Value, wall: f64) -> serde_json::Map<String, serde_json::Value> {
    let m = v.as_object().expect("stage_seconds is an object").clone();
    let mut sum = 0.0;
    for s in STAGES {
        let secs = m.get(s).and_then(|x| x.as_f64());
        let secs = secs.unwrap_or_else(|| panic!("stage {s} missing: {v}"));
        assert!(secs.is_finite() && secs >= 0.0, "{s}: {secs}");
        sum += secs;
    }
    assert_eq!(m.len(), STAGES.len(), "{v}");
    // every stage is timed inside the wall-clock window
    assert!(sum <= wall + 1e-4, "stages {sum} s > wall {wall} s: {v}");
    m
}

#[test]
fn summary_has_the_seconds_of_every_stage() {
    let d = tmpdir("stages");
    let f = write(&d, "s.toml", BOX);
    let out = d.join("out");
    // 200 spheres fall onto the floor, bounce and meet
    scree_ok(&[
        "run",
        arg(&f),
        "--out",
        arg(&out),
        "--quiet",
        "--threads",
        "2",
        "--set",
        "run.duration=0.2",
        "--set",
        "particles.0.count=200",
    ]);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let last = series.lines().last().unwrap();
    let contacts: f64 = last.split(',').nth(4).unwrap().parse().unwrap();
    assert!(contacts > 0.0, "a run with contacts: {contacts}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let wall = summary["wall_seconds"].as_f64().unwrap();
    let m = stage_seconds(&summary["stage_seconds"], wall);
    for s in ["pairs", "walls", "integrate", "output"] {
        assert!(m[s].as_f64().unwrap() > 0.0, "{s}: {m:?}");
    }
    // no mesh walls, no inflows: nothing but the clock's read
    assert!(m["meshes"].as_f64().unwrap() < 0.1 * m["pairs"].as_f64().unwrap());
}

#[test]
fn bench_json_has_the_seconds_of_every_stage() {
    let o = scree_ok(&[
        "bench",
        "--case",
        "drum",
        "--set",
        "particles.0.count=40",
        "--threads",
        "1",
        "--steps",
        "300",
        "--json",
    ]);
    let rows: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let row = &rows[0];
    let wall = row["wall_seconds"].as_f64().unwrap();
    let m = stage_seconds(&row["stage_seconds"], wall);
    assert!(m["pairs"].as_f64().unwrap() > 0.0, "{m:?}");
    // the bench writes nothing
    assert_eq!(m["output"].as_f64(), Some(0.0));
}
