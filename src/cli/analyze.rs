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
    let m = run.metrics()?;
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
