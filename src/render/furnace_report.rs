//! The report of `scree reproduce furnace`: what each bending model
//! changes against SSR, on the landing radius per ring, the burden profile
//! and the ore/coke ratio, measured against the seed-to-seed spread
//! ([`crate::analysis::furnace::compare`]); `report.json`, `report.md` and
//! three figures in `plots/`.

use super::plots::{Curve, line_plot};
use crate::analysis::furnace::compare::{self, Quantity, Run};
use crate::analysis::paper::{self, Outcome, Report, overrides_note};
use crate::analysis::{AnalysisError, Metrics};
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;

/// Writes the comparison's report and figures into `r.out`.
pub fn write(r: &Report, outcomes: &[Outcome]) -> Result<(), AnalysisError> {
    let mut runs = Vec::new();
    for o in outcomes {
        let Metrics::Furnace(m) = &o.metrics else {
            return Err(AnalysisError::unfit(format!(
                "{}: not a furnace run",
                o.combo.name
            )));
        };
        runs.push(Run {
            bending: o.combo.bending,
            seed: o.combo.seed.unwrap_or(0),
            metrics: m,
        });
    }
    let qs = compare::compare(&runs);
    let plots = r.out.join("plots");
    std::fs::create_dir_all(&plots).map_err(|source| AnalysisError::Io {
        action: "create",
        path: plots.clone(),
        source,
    })?;
    let figs = figures(&qs, &runs, &plots)?;
    let combos: Vec<_> = outcomes
        .iter()
        .map(|o| {
            json!({
                "name": o.combo.name,
                "label": o.combo.label,
                "bending": o.combo.bending,
                "seed": o.combo.seed,
                "wall_seconds": o.wall_seconds,
                "dir": o.combo.name,
            })
        })
        .collect();
    let report = json!({
        "case": r.case,
        "duration": r.duration,
        "overrides": r.overrides,
        "version": env!("CARGO_PKG_VERSION"),
        "combinations": combos,
        "quantities": qs,
        "plots": figs.iter().map(|f| f.0.clone()).collect::<Vec<_>>(),
    });
    let mut text = serde_json::to_vec_pretty(&report).map_err(AnalysisError::Json)?;
    text.push(b'\n');
    paper::write(&r.out.join("report.json"), &text)?;
    paper::write(&r.out.join("report.md"), markdown(r, &qs, &figs).as_bytes())
}

/// What each effect says, in a sentence.
fn verdict(q: &str, e: &compare::Effect) -> String {
    let unit = if q == "oc_mass_ratio" { "" } else { " m" };
    let what = match q {
        "landing_radius_m" => "the landing radius of the rings",
        "profile_height_m" => "the burden profile h(r)",
        _ => "the ore/coke mass ratio against radius",
    };
    format!(
        "{} {} {what}: rms difference {:.4}{unit} (largest {:.4}{unit}) against a standard error of {:.4}{unit} from the seeds, {:.1} times, over {} points with a value in every run",
        e.bending.to_uppercase(),
        if e.changes {
            "changes"
        } else {
            "does not change, beyond the run-to-run spread,"
        },
        e.rms_difference,
        e.max_difference,
        e.rms_standard_error,
        e.ratio,
        e.points
    )
}

fn markdown(r: &Report, qs: &[Quantity], figs: &[(String, String)]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# scree reproduce furnace\n");
    let _ = writeln!(
        md,
        "scree {}; {} s simulated per run{}; each bending model on seeds {:?}, against {}; metrics as defined in docs/furnace.md.\n",
        env!("CARGO_PKG_VERSION"),
        r.duration,
        overrides_note(r),
        crate::analysis::paper::FURNACE_SEEDS,
        qs.first()
            .and_then(|q| q.models.first())
            .map_or("SSR".to_string(), |m| m.bending.to_uppercase())
    );
    let _ = writeln!(md, "## What the bending model changes\n");
    for q in qs {
        for e in &q.effects {
            let _ = writeln!(md, "- {}.", verdict(&q.quantity, e));
        }
    }
    let _ = writeln!(
        md,
        "\nA model changes a result where the rms difference of the means exceeds twice the rms standard error of that difference from the seeds.\n"
    );
    if let Some(q) = qs.first() {
        let _ = writeln!(
            md,
            "## Landing radius per ring (m, mean ± sd over the seeds)\n"
        );
        let _ = write!(md, "| ring |");
        for m in &q.models {
            let _ = write!(md, " {} |", m.bending.to_uppercase());
        }
        let _ = writeln!(md, "\n|---|{}", "---|".repeat(q.models.len()));
        for (p, label) in q.points.iter().enumerate() {
            let _ = write!(md, "| {label} |");
            for m in &q.models {
                match (m.mean[p], m.std[p]) {
                    (Some(x), Some(s)) => {
                        let _ = write!(md, " {x:.4} ± {s:.4} |");
                    }
                    (Some(x), None) => {
                        let _ = write!(md, " {x:.4} |");
                    }
                    _ => {
                        let _ = write!(md, " n/a |");
                    }
                }
            }
            let _ = writeln!(md);
        }
    }
    let _ = writeln!(md, "\n## Figures\n");
    for (file, caption) in figs {
        let _ = writeln!(md, "- [{file}]({file}): {caption}");
    }
    md
}

/// The landing radius per ring, the last batch's profile and the O/C ratio,
/// each model's mean over its seeds.
fn figures(
    qs: &[Quantity],
    runs: &[Run],
    plots: &Path,
) -> Result<Vec<(String, String)>, AnalysisError> {
    let mut out = Vec::new();
    let Some(first) = runs.first() else {
        return Ok(out);
    };
    let bins = &first.metrics.bin_radius_m;
    let batches = first.metrics.batches.len().max(1);
    for (q, file, title, x_label, y_label) in [
        (
            0,
            "furnace-landing.png",
            "Landing radius per ring",
            "ring",
            "landing radius (m)",
        ),
        (
            1,
            "furnace-profile.png",
            "Burden profile after the last batch",
            "r (m)",
            "h (m)",
        ),
        (
            2,
            "furnace-oc.png",
            "Ore/coke mass ratio",
            "r (m)",
            "O/C (kg/kg)",
        ),
    ] {
        let Some(quantity) = qs.get(q) else { continue };
        let names: Vec<String> = quantity
            .models
            .iter()
            .map(|m| m.bending.to_uppercase())
            .collect();
        let curves: Vec<Curve> = (quantity.models.iter().zip(&names).enumerate())
            .map(|(k, (m, name))| {
                let points = match q {
                    0 => (m.mean.iter().enumerate())
                        .filter_map(|(i, v)| v.map(|v| ((i + 1) as f64, v)))
                        .collect(),
                    // the last batch's bins
                    1 => {
                        let per = m.mean.len() / batches;
                        (bins.iter().zip(&m.mean[per * (batches - 1)..]))
                            .filter_map(|(r, v)| v.map(|v| (*r, v)))
                            .collect()
                    }
                    _ => (bins.iter().zip(&m.mean))
                        .filter_map(|(r, v)| v.map(|v| (*r, v)))
                        .collect(),
                };
                Curve {
                    name,
                    points,
                    color: k,
                }
            })
            .collect();
        line_plot(&plots.join(file), title, x_label, y_label, &curves)?;
        out.push((
            format!("plots/{file}"),
            format!("{title}, each bending model's mean over its seeds"),
        ));
    }
    Ok(out)
}
