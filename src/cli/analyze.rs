//! `scree analyze`: the case's metrics of a finished run directory (and,
//! for a hopper, its flow-rate figure, `DIR/hopper-discharge.png`; for a
//! furnace, its profile, ore/coke and particle figures, `DIR/furnace-*.png`).

use super::AnalyzeArgs;
use crate::analysis::{Metrics, RunDir};
use crate::driver::lock;
use crate::error::Error;

/// Human-readable lines of the metrics.
pub fn text(m: &Metrics) -> String {
    if let Metrics::Furnace(f) = m {
        return crate::analysis::furnace::table(f);
    }
    let v = serde_json::to_value(m).unwrap_or_default();
    let mut out = String::new();
    if let Some(obj) = v.as_object() {
        let width = obj.keys().map(|k| k.len()).max().unwrap_or(0);
        for (k, v) in obj {
            let s = match v {
                serde_json::Value::Number(n) => {
                    let x = n.as_f64().unwrap_or(f64::NAN);
                    if n.is_f64() {
                        format!("{x:.6}")
                    } else {
                        n.to_string()
                    }
                }
                serde_json::Value::Null => "n/a".into(),
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            out.push_str(&format!("{k:width$}  {s}\n"));
        }
    }
    out
}

pub(crate) fn analyze(a: &AnalyzeArgs) -> Result<(), Error> {
    let run = RunDir::open(&a.dir)?;
    if let Some(h) = lock::holder(&a.dir) {
        eprintln!(
            "note: the run in {} is still going ({h}); these metrics are of its outputs so far",
            a.dir.display()
        );
    }
    let m = run.metrics_with(&furnace_options(a, &run)?)?;
    if let Metrics::Hopper(h) = &m {
        // the flow-rate figure beside the run's own outputs
        let fig = a.dir.join("hopper-discharge.png");
        crate::render::figures::hopper_discharge(&fig, &run.series, h)?;
        eprintln!("figure: {}", fig.display());
    }
    if let Metrics::Furnace(f) = &m {
        for fig in crate::render::furnace::figures(&run, f, &a.dir)? {
            eprintln!("figure: {}", fig.display());
        }
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&m).unwrap_or_default());
    } else {
        print!("{}", text(&m));
    }
    Ok(())
}

/// The furnace choices of `a`, refused where out of range or given for a
/// run that is not a furnace.
fn furnace_options(
    a: &AnalyzeArgs,
    run: &RunDir,
) -> Result<crate::analysis::furnace::Options, Error> {
    let mut o = crate::analysis::furnace::Options::default();
    let given = a.bin_width.is_some() || a.sectors.is_some() || !a.coke.is_empty();
    if !given {
        return Ok(o);
    }
    if crate::furnace::layout(&run.loaded).is_none() {
        return Err(crate::error::input(
            "--bin-width, --sectors and --coke are for a furnace run (a scenario with [furnace]); this run is not one",
        ));
    }
    if let Some(w) = a.bin_width {
        if !(w.is_finite() && w > 0.0) {
            return Err(crate::error::input(format!(
                "--bin-width {w}: must be a positive width in m"
            )));
        }
        o.bin_width = Some(w);
    }
    if let Some(n) = a.sectors {
        if !(1..=360).contains(&n) {
            return Err(crate::error::input(format!(
                "--sectors {n}: allowed 1 to 360"
            )));
        }
        o.sectors = n;
    }
    if !a.coke.is_empty() {
        let names: Vec<&str> = run
            .loaded
            .scenario
            .materials
            .iter()
            .map(|m| m.name.as_str())
            .collect();
        if let Some(bad) = a.coke.iter().find(|c| !names.contains(&c.as_str())) {
            return Err(crate::error::input(format!(
                "--coke {bad}: not a material of the run; allowed: {}",
                names.join(", ")
            )));
        }
        o.coke_materials = Some(a.coke.clone());
    }
    Ok(o)
}
