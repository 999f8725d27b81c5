//! The paper's model matrix (Holmes et al.): its cases with their built-in
//! scenarios, the combinations of damping, bending and twisting, and the
//! analysed outcome of each; the findings checked on them (`findings`) and
//! the report's text written from them (`report`), and the runs of the
//! matrix (`matrix`). The figures, and the whole report with them, are
//! the `render` module's.

mod findings;
mod matrix;
mod report;

pub use findings::{Finding, findings};
pub use matrix::{Job, Matrix, MatrixOptions, run_matrix};
pub use report::{Report, write_text};
pub(crate) use report::{overrides_note, write};

use super::{Metrics, RunDir};
use crate::scenario::Loaded;
use serde_json::Value;
use std::path::Path;

/// The paper's cases, with their built-in scenarios: its drum at 60 and
/// 100 rpm and its ledge, and the furnace charging its introduction is
/// about (`scenarios/furnace-lab.toml`).
pub const CASES: [(&str, &str); 4] = [
    ("drum-60", include_str!("../../../scenarios/drum-60.toml")),
    ("drum-100", include_str!("../../../scenarios/drum-100.toml")),
    ("ledge", include_str!("../../../scenarios/ledge.toml")),
    (
        "furnace",
        include_str!("../../../scenarios/furnace-lab.toml"),
    ),
];

/// The seeds of each bending model's furnace runs: the run-to-run spread
/// that a model's effect is measured against.
pub const FURNACE_SEEDS: [u64; 3] = [1, 2, 3];

/// One model combination.
#[derive(Clone, Debug, PartialEq)]
pub struct Combo {
    /// Directory name, e.g. `nrd-ssr-twist`.
    pub name: String,
    /// As in the paper's captions, e.g. `NRD SSR Twist`.
    pub label: String,
    /// `nrd` or `rd`.
    pub damping: &'static str,
    /// `ssr`, `rsr` or `objective`.
    pub bending: &'static str,
    /// Twisting friction on.
    pub twisting: bool,
    /// Rolling and twisting coefficients halved (the ledge's Fig. 4e).
    pub halved: bool,
    /// `run.seed`, where the case repeats a combination over seeds; `None`:
    /// the scenario's.
    pub seed: Option<u64>,
}

/// The combinations of a case: damping x bending x twisting in the paper's
/// figure order, and for the ledge Fig. 4e (RD SSR Twist, mu_r and mu_t
/// halved); for the furnace, NRD with twisting under each bending model
/// (SSR, RSR, objective) on each of [`FURNACE_SEEDS`].
pub fn combos(case: &str) -> Vec<Combo> {
    let mut out = Vec::new();
    if case == "furnace" {
        for bending in ["ssr", "rsr", "objective"] {
            for seed in FURNACE_SEEDS {
                out.push(Combo {
                    name: format!("nrd-{bending}-twist-seed{seed}"),
                    label: format!("NRD {} Twist, seed {seed}", bending.to_uppercase()),
                    damping: "nrd",
                    bending,
                    twisting: true,
                    halved: false,
                    seed: Some(seed),
                });
            }
        }
        return out;
    }
    for damping in ["nrd", "rd"] {
        for bending in ["ssr", "rsr"] {
            for twisting in [true, false] {
                out.push(Combo {
                    name: format!(
                        "{damping}-{bending}-{}",
                        if twisting { "twist" } else { "notwist" }
                    ),
                    label: format!(
                        "{} {} {}",
                        damping.to_uppercase(),
                        bending.to_uppercase(),
                        if twisting { "Twist" } else { "No Twist" }
                    ),
                    damping,
                    bending,
                    twisting,
                    halved: false,
                    seed: None,
                });
            }
        }
    }
    if case == "ledge" {
        out.push(Combo {
            name: "rd-ssr-twist-half".into(),
            label: "RD SSR Twist (coefficients/2)".into(),
            damping: "rd",
            bending: "ssr",
            twisting: true,
            halved: true,
            seed: None,
        });
    }
    out
}

/// The `--set` overrides of one combination on top of `base` (the case's
/// scenario with the user's overrides).
pub fn combo_sets(base: &Loaded, c: &Combo) -> Vec<String> {
    let mut s = vec![
        format!("contact.damping={}", c.damping),
        format!("contact.bending={}", c.bending),
        format!("contact.twisting={}", c.twisting),
    ];
    if let Some(seed) = c.seed {
        s.push(format!("run.seed={seed}"));
    }
    if c.halved {
        let k = &base.scenario.contact;
        for (kind, p) in [("pp", &k.pp), ("wp", &k.wp)] {
            s.push(format!("contact.{kind}.mu_r={:?}", 0.5 * p.mu_r));
            s.push(format!("contact.{kind}.mu_t={:?}", 0.5 * p.mu_t));
        }
    }
    s
}

/// The analysed result of one combination.
pub struct Outcome {
    /// The combination.
    pub combo: Combo,
    /// Its run directory.
    pub run: RunDir,
    /// Its metrics.
    pub metrics: Metrics,
    /// Wall-clock time of its run (s); NaN when not known.
    pub wall_seconds: f64,
}

impl Outcome {
    /// Reads and analyses the run of `combo` in `dir`; `wall_seconds` NaN:
    /// the wall seconds its `summary.json` records.
    pub fn open(
        combo: &Combo,
        dir: &Path,
        wall_seconds: f64,
    ) -> Result<Outcome, crate::analysis::AnalysisError> {
        let run = RunDir::open(dir)?;
        let metrics = run
            .metrics()
            .map_err(|e| crate::analysis::AnalysisError::Job {
                job: combo.name.clone(),
                source: Box::new(e),
            })?;
        Ok(Outcome {
            combo: combo.clone(),
            run,
            metrics,
            wall_seconds: if wall_seconds.is_finite() {
                wall_seconds
            } else {
                read_wall_seconds(dir)
            },
        })
    }
}

/// The wall seconds a finished run's `summary.json` records (NaN if unreadable).
fn read_wall_seconds(dir: &Path) -> f64 {
    crate::files::read_text(&dir.join("summary.json"), crate::files::SUMMARY_CAP)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["wall_seconds"].as_f64())
        .unwrap_or(f64::NAN)
}

/// A metric of an outcome by its JSON key (NaN if missing or null).
pub fn metric(o: &Outcome, key: &str) -> f64 {
    serde_json::to_value(&o.metrics)
        .ok()
        .and_then(|v| v[key].as_f64())
        .unwrap_or(f64::NAN)
}

/// The metric a case's bending/damping/twisting effects are compared on.
pub fn primary_metric(case: &str) -> &'static str {
    match case {
        "drum-100" => "upper_half_fraction",
        "drum-60" => "bed_angle_deg",
        _ => "repose_angle_mean_deg",
    }
}

/// Columns of the report table: `(JSON key, heading, decimals)`.
pub fn columns(case: &str) -> Vec<(&'static str, &'static str, usize)> {
    if case == "ledge" {
        vec![
            ("repose_angle_left_deg", "left angle (deg)", 2),
            ("repose_angle_left_se_deg", "± se", 2),
            ("repose_angle_right_deg", "right angle (deg)", 2),
            ("repose_angle_right_se_deg", "± se", 2),
            ("repose_angle_mean_deg", "mean angle (deg)", 2),
            ("mass_on_ledge_kg", "mass on ledge (kg)", 4),
            ("particles_on_ledge", "particles on ledge", 0),
            ("pile_height", "pile height (m)", 4),
        ]
    } else {
        vec![
            ("upper_half_fraction", "upper half fraction", 3),
            ("bed_angle_deg", "bed angle (deg)", 1),
            ("mean_w", "mean W (rad/s)", 2),
            ("ke_mean", "KE mean (J)", 4),
            ("ke_amplitude", "KE amplitude (J)", 4),
            ("ke_relative_amplitude", "KE amplitude / mean", 3),
            ("drum_torque", "torque (N m)", 3),
            ("drum_model_torque", "model torque (N m)", 3),
            ("drum_power", "power (W)", 3),
            ("drum_model_power", "model power (W)", 3),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_and_their_overrides() {
        let c = combos("drum-60");
        assert_eq!(c.len(), 8);
        assert_eq!(c[0].name, "nrd-ssr-twist");
        assert_eq!(c[3].label, "NRD RSR No Twist");
        assert_eq!(c[7].name, "rd-rsr-notwist");
        let l = combos("ledge");
        assert_eq!(l.len(), 9);
        assert!(l[8].halved);
        let base = Loaded::from_text("ledge", CASES[2].1, &[]).unwrap();
        let s = combo_sets(&base, &l[8]);
        assert!(s.contains(&"contact.pp.mu_r=0.05".to_string()), "{s:?}");
        assert!(s.contains(&"contact.wp.mu_t=0.025".to_string()), "{s:?}");
        let mut sets = s.clone();
        sets.push("run.duration=0.01".into());
        let half = Loaded::from_text("ledge", CASES[2].1, &sets).unwrap();
        assert_eq!(half.scenario.contact.pp.mu_r, 0.05);
        assert_eq!(half.scenario.contact.damping, "rd");
    }
}
