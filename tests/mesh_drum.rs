//! The meshed drum (`scenarios/drum-60-mesh.toml`: 128 facets and two
//! end caps) against the analytic drum (`scenarios/drum-60.toml`), at 60
//! and 100 rpm, SSR and RSR, on a shortened protocol: the drum starts
//! turning at 0.6 s and runs to 2.1 s; `scree analyze` averages the last
//! second. Tolerances: upper-half fraction within 0.03, bed angle within 2
//! degrees (not for a charge riding round the wall), mean particle spin
//! within 5 %. The full 6 s (4.4 s) runs: README, "Mesh walls".

mod support;

use std::path::Path;
use support::binary::{arg, scree_ok, stdout, tmpdir};

/// `scree analyze --json` of a run of `scenario` with `sets`.
fn metrics(dir: &Path, scenario: &str, tag: &str, sets: &[&str]) -> serde_json::Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = dir.join(tag);
    let sc = root.join("scenarios").join(scenario);
    let mut args = vec!["run", arg(&sc), "--out", arg(&out), "--threads", "1", "-q"];
    let common = [
        "walls.drum.rotation.start=0.6",
        "run.duration=2.1",
        "output.frame_interval=0.05",
    ];
    for s in common.iter().chain(sets) {
        args.extend(["--set", s]);
    }
    scree_ok(&args);
    let o = scree_ok(&["analyze", arg(&out), "--json"]);
    serde_json::from_str(&stdout(&o)).expect("analyze --json")
}

/// Compares the two drums; `ring`: the charge rides round the wall (100
/// rpm, SSR), its centre of mass near the axis, so its bed angle carries
/// no information (the analytic drum's variants give -7 to 58 degrees)
/// and is not compared.
fn compare(rpm: &str, bending: &str, ring: bool) {
    let dir = tmpdir("mesh_drum", &format!("{rpm}-{bending}"));
    let sets = [rpm, bending];
    let a = metrics(&dir, "drum-60.toml", "analytic", &sets);
    let m = metrics(&dir, "drum-60-mesh.toml", "mesh", &sets);
    let get =
        |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"));
    let what = format!("{rpm} {bending}");
    let (ua, um) = (
        get(&a, "upper_half_fraction"),
        get(&m, "upper_half_fraction"),
    );
    assert!(
        (ua - um).abs() < 0.03,
        "{what}: upper half {um} against {ua}"
    );
    let (ba, bm) = (get(&a, "bed_angle_deg"), get(&m, "bed_angle_deg"));
    assert!(
        ring || (ba - bm).abs() < 2.0,
        "{what}: bed angle {bm} against {ba}"
    );
    // a ring: most of the charge in the upper half
    assert!(!ring || um > 0.4, "{what}: upper half {um}: not a ring");
    let (wa, wm) = (get(&a, "mean_w"), get(&m, "mean_w"));
    assert!(
        ((wa - wm) / wa).abs() < 0.05,
        "{what}: mean spin {wm} against {wa}"
    );
}

#[test]
fn meshed_drum_at_60_rpm_ssr_matches_the_analytic_drum() {
    compare("walls.drum.rotation.rpm=60", "contact.bending=ssr", false);
}

#[test]
fn meshed_drum_at_60_rpm_rsr_matches_the_analytic_drum() {
    compare("walls.drum.rotation.rpm=60", "contact.bending=rsr", false);
}

#[test]
fn meshed_drum_at_100_rpm_ssr_matches_the_analytic_drum() {
    compare("walls.drum.rotation.rpm=100", "contact.bending=ssr", true);
}

#[test]
fn meshed_drum_at_100_rpm_rsr_matches_the_analytic_drum() {
    compare("walls.drum.rotation.rpm=100", "contact.bending=rsr", false);
}
