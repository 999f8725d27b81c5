//! `scree reproduce` and `scree analyze` end to end on shortened cases: a
//! 300-particle drum turning from 0.05 s to 0.35 s (eight combinations,
//! two jobs) and the ledge's nine combinations for 0.02 s. Checks the
//! report files, the PNGs, the report.json keys and the analyze keys, with
//! finite values, and that --jobs does not change the results.

//!
//! Facts checked: the drum report names its combinations and every finding
//! holds or does not; report.json has eight combinations with finite
//! measures, three findings and PNG plots and pictures; `analyze` gives the
//! same keys; `--jobs 1` gives the same numbers as `--jobs 2`; a second run
//! into the directory is refused and `--report-only` redoes the report; the
//! ledge has nine combinations, the halved one with half the coefficients;
//! the shipped scenarios check, the ledge with 1670 particles.

mod support;

use serde_json::Value;
use std::path::{Path, PathBuf};
use support::binary::{failed_with, scree, scree_ok};

fn tmpdir(tag: &str) -> PathBuf {
    support::binary::scratch("repro", tag)
}

fn assert_png(path: &Path) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        b.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{} is not a PNG",
        path.display()
    );
    assert!(
        b.len() > 5000,
        "{} is only {} bytes",
        path.display(),
        b.len()
    );
}

fn finite(v: &Value, key: &str) -> f64 {
    let x = v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` missing or not a number in {v}"));
    assert!(x.is_finite(), "`{key}` = {x}");
    x
}

const DRUM_SETS: [&str; 8] = [
    "--set",
    "walls.drum.rotation.start=0.05",
    "--set",
    "particles.0.count=300",
    "--set",
    "output.frame_interval=0.05",
    "--duration",
    "0.35",
];

const DRUM_KEYS: [&str; 10] = [
    "upper_half_fraction",
    "bed_angle_deg",
    "mean_w",
    "ke_mean",
    "ke_amplitude",
    "ke_relative_amplitude",
    "drum_torque",
    "drum_power",
    "drum_model_torque",
    "drum_model_power",
];

#[test]
fn drum_reproduction_end_to_end() {
    let out = tmpdir("drum");
    let o = out.to_str().unwrap();
    let mut args = vec![
        "reproduce",
        "drum-60",
        "--out",
        o,
        "--jobs",
        "2",
        "--times",
        "0.1",
        "-q",
    ];
    args.extend(DRUM_SETS);
    scree_ok(&args);

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| NRD SSR Twist (`nrd-ssr-twist`) |"), "{md}");
    assert!(md.contains("SSR lifts the bed higher"), "{md}");
    for verdict in md.lines().filter(|l| l.starts_with("- **")) {
        assert!(
            verdict.contains("— holds") || verdict.contains("— does not hold"),
            "{verdict}"
        );
    }

    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(r["case"], "drum-60");
    let combos = r["combinations"].as_array().unwrap();
    assert_eq!(combos.len(), 8);
    for c in combos {
        for k in DRUM_KEYS {
            finite(c, k);
        }
        assert!(c["damping"].is_string() && c["bending"].is_string() && c["twisting"].is_boolean());
        let f = finite(c, "upper_half_fraction");
        assert!((0.0..=1.0).contains(&f));
    }
    // the paper's two drum-60 findings, the wall's angular-momentum
    // balance and the comparison of the three switches
    let findings = r["findings"].as_array().unwrap();
    assert_eq!(findings.len(), 4);
    assert!(
        findings[2]["statement"]
            .as_str()
            .unwrap()
            .contains("do not balance angular momentum"),
        "{}",
        findings[2]
    );
    for c in combos {
        let (b, m) = (finite(c, "drum_torque"), finite(c, "drum_model_torque"));
        if c["bending"] == "ssr" && c["twisting"] == true {
            assert!(
                (m - b).abs() > 0.05 * b.abs(),
                "SSR's model torque {m} vs {b}"
            );
        }
    }
    for p in r["plots"]
        .as_array()
        .unwrap()
        .iter()
        .chain(r["pictures"].as_array().unwrap())
    {
        assert_png(&out.join(p.as_str().unwrap()));
    }
    for f in [
        "ke_all",
        "ke_bending",
        "ke_twisting",
        "ke_damping",
        "hist_w",
        "hist_radial_velocity",
    ] {
        assert_png(&out.join("plots").join(format!("{f}.png")));
    }
    assert_png(&out.join("pictures/rd-rsr-notwist_end.png"));
    assert_png(&out.join("pictures/nrd-ssr-twist_t0.10.png"));

    // analyze on one of the run directories
    let a = scree_ok(&[
        "analyze",
        out.join("nrd-rsr-twist").to_str().unwrap(),
        "--json",
    ]);
    let m: Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(m["case"], "drum");
    for k in DRUM_KEYS {
        finite(&m, k);
    }
    let text = scree_ok(&["analyze", out.join("nrd-rsr-twist").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("bed_angle_deg"));

    // --jobs 1 gives the same numbers for a combination
    let one = tmpdir("drum-jobs1");
    let o1 = one.to_str().unwrap();
    let mut args = vec!["reproduce", "drum-60", "--out", o1, "--jobs", "1", "-q"];
    args.extend(DRUM_SETS);
    scree_ok(&args);
    let r1: Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("report.json")).unwrap()).unwrap();
    for (a, b) in combos.iter().zip(r1["combinations"].as_array().unwrap()) {
        for k in DRUM_KEYS {
            assert_eq!(a[k], b[k], "{} {k}", a["name"]);
        }
    }

    // a second run into the same directory is refused; --report-only redoes the report
    let again = scree(&["reproduce", "drum-60", "--out", o, "-q"]);
    failed_with(&again, 2);
    std::fs::remove_file(out.join("report.md")).unwrap();
    let mut args = vec!["reproduce", "drum-60", "--out", o, "--report-only", "-q"];
    args.extend(DRUM_SETS);
    scree_ok(&args);
    assert!(out.join("report.md").is_file());
}

#[test]
fn ledge_reproduction_end_to_end() {
    let out = tmpdir("ledge");
    let o = out.to_str().unwrap();
    scree_ok(&[
        "reproduce",
        "ledge",
        "--out",
        o,
        "--jobs",
        "2",
        "-q",
        "--duration",
        "0.02",
        "--set",
        "output.frame_interval=0.01",
    ]);
    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let combos = r["combinations"].as_array().unwrap();
    assert_eq!(combos.len(), 9);
    assert_eq!(combos[8]["name"], "rd-ssr-twist-half");
    assert_eq!(combos[8]["halved_coefficients"], true);
    for c in combos {
        for k in [
            "repose_angle_left_deg",
            "repose_angle_right_deg",
            "mass_on_ledge_kg",
        ] {
            assert!(c.get(k).is_some(), "{k} in {c}");
        }
        finite(c, "mass_on_ledge_kg");
    }
    for f in ["ke_all", "ke_halved", "hist_w", "ledge_profiles"] {
        assert_png(&out.join("plots").join(format!("{f}.png")));
    }
    assert_png(&out.join("pictures/rd-ssr-twist-half_end.png"));
    // the halved run really ran with half the rolling and twisting coefficients
    let s: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("rd-ssr-twist-half/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["scenario"]["contact"]["pp"]["mu_r"], 0.05);
    assert_eq!(s["scenario"]["contact"]["wp"]["mu_t"], 0.025);
    let a = scree_ok(&[
        "analyze",
        out.join("nrd-ssr-twist").to_str().unwrap(),
        "--json",
    ]);
    let m: Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(m["case"], "ledge");
    for k in [
        "repose_angle_left_deg",
        "repose_angle_right_deg",
        "mass_on_ledge_kg",
    ] {
        assert!(m.get(k).is_some(), "{k}");
    }
}

#[test]
fn scenarios_check() {
    for s in [
        "scenarios/drum-60.toml",
        "scenarios/drum-100.toml",
        "scenarios/ledge.toml",
    ] {
        scree_ok(&["check", s]);
    }
    let c = scree_ok(&["check", "scenarios/ledge.toml", "--json"]);
    let d: Value = serde_json::from_slice(&c.stdout).unwrap();
    assert_eq!(d["particles"], 1670);
}
