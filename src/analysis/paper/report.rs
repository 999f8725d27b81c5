//! The report of a reproduced case: `report.json` (metrics of every
//! combination, findings, figure and picture paths) and `report.md` (the
//! same as a table and lists), next to the figures in `plots/` and
//! `pictures/`.

use super::{Finding, Outcome, columns, findings, metric};
use crate::analysis::AnalysisError;
use crate::output::atomic::write_atomic;
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::Path;

/// What a report is about, besides the outcomes.
pub struct Report<'a> {
    /// `drum-60`, `drum-100`, `ledge` or `furnace`.
    pub case: &'a str,
    /// The directory the runs are in and the report goes to.
    pub out: &'a Path,
    /// Simulated seconds per combination.
    pub duration: f64,
    /// The user's `--set` overrides.
    pub overrides: &'a [String],
    /// Times (s) of the extra pictures.
    pub times: &'a [f64],
}

/// Writes `report.json` and `report.md` into `r.out`, listing the figures
/// `figs` (`(path relative to r.out, caption)`) and pictures `pics`
/// (paths relative to `r.out`) already drawn there.
pub fn write_text(
    r: &Report,
    outcomes: &[Outcome],
    figs: &[(String, String)],
    pics: &[String],
) -> Result<(), AnalysisError> {
    let fs = findings(r.case, outcomes);
    let mut text = serde_json::to_vec_pretty(&json_report(r, outcomes, &fs, figs, pics))
        .map_err(AnalysisError::Json)?;
    text.push(b'\n');
    write(&r.out.join("report.json"), &text)?;
    let md = markdown(r, outcomes, &fs, figs, pics);
    write(&r.out.join("report.md"), md.as_bytes())
}

/// Writes `bytes` to `path` atomically.
pub(crate) fn write(path: &Path, bytes: &[u8]) -> Result<(), AnalysisError> {
    write_atomic(path, bytes).map_err(|source| AnalysisError::Io {
        action: "write",
        path: path.to_path_buf(),
        source,
    })
}

/// The metrics of a combination with its name, switches and run time.
fn combo_json(o: &Outcome) -> Value {
    let mut v = serde_json::to_value(&o.metrics).unwrap_or(Value::Null);
    if let Some(m) = v.as_object_mut() {
        m.insert("name".into(), json!(o.combo.name));
        m.insert("label".into(), json!(o.combo.label));
        m.insert("damping".into(), json!(o.combo.damping));
        m.insert("bending".into(), json!(o.combo.bending));
        m.insert("twisting".into(), json!(o.combo.twisting));
        m.insert("halved_coefficients".into(), json!(o.combo.halved));
        m.insert("wall_seconds".into(), json!(o.wall_seconds));
        m.insert("dir".into(), json!(o.combo.name));
    }
    v
}

fn json_report(
    r: &Report,
    outcomes: &[Outcome],
    fs: &[Finding],
    figs: &[(String, String)],
    pics: &[String],
) -> Value {
    let combos: Vec<Value> = outcomes.iter().map(combo_json).collect();
    json!({
        "case": r.case,
        "duration": r.duration,
        "overrides": r.overrides,
        "version": env!("CARGO_PKG_VERSION"),
        "combinations": combos,
        "findings": fs,
        "plots": figs.iter().map(|f| f.0.clone()).collect::<Vec<_>>(),
        "pictures": pics,
    })
}

fn markdown(
    r: &Report,
    outcomes: &[Outcome],
    fs: &[Finding],
    figs: &[(String, String)],
    pics: &[String],
) -> String {
    let mut md = String::new();
    md_head(&mut md, r);
    md_table(&mut md, r.case, outcomes);
    let _ = writeln!(md, "\n## The paper's findings in this run\n");
    for f in fs {
        let _ = writeln!(
            md,
            "- **{}** — {}.\n  Criterion: {}.\n  Numbers: {}.",
            f.statement, f.verdict, f.criterion, f.numbers
        );
    }
    let _ = writeln!(md, "\n## Figures\n");
    for (file, caption) in figs {
        let _ = writeln!(md, "- [{file}]({file}): {caption}");
    }
    let _ = writeln!(md, "\n## Pictures (front view, coloured by W)\n");
    for p in pics {
        let _ = writeln!(md, "- [{p}]({p})");
    }
    md
}

/// The title, the run's parameters and, for a shortened or changed run, the warning.
fn md_head(md: &mut String, r: &Report) {
    let case = r.case;
    let _ = writeln!(md, "# scree reproduce {case}\n");
    let _ = writeln!(
        md,
        "scree {}; {} s simulated per combination{}; metrics as defined in docs/reproduce.md.\n",
        env!("CARGO_PKG_VERSION"),
        r.duration,
        overrides_note(r)
    );
    // Table 1's durations
    let full = match case {
        "drum-60" => 6.0,
        "drum-100" => 4.4,
        _ => 60.0,
    };
    if r.duration < full || !r.overrides.is_empty() {
        let _ = writeln!(
            md,
            "**Not the paper's run:** the duration or the scenario differs from Table 1 (full length {full} s), so the findings below say little about the paper.\n"
        );
    }
}

/// One row per combination: the case's columns and the run time.
fn md_table(md: &mut String, case: &str, outcomes: &[Outcome]) {
    let cols = columns(case);
    let _ = write!(md, "| combination |");
    for c in &cols {
        let _ = write!(md, " {} |", c.1);
    }
    let _ = writeln!(md, " run time (s) |");
    let _ = writeln!(md, "|---|{}---|", "---|".repeat(cols.len()));
    for o in outcomes {
        let _ = write!(md, "| {} (`{}`) |", o.combo.label, o.combo.name);
        for c in &cols {
            let v = metric(o, c.0);
            if v.is_finite() {
                let _ = write!(md, " {:.*} |", c.2, v);
            } else {
                let _ = write!(md, " n/a |");
            }
        }
        let _ = writeln!(md, " {:.1} |", o.wall_seconds);
    }
}

/// `; overrides: `A` `B`` for the report's header, or nothing.
pub(crate) fn overrides_note(r: &Report) -> String {
    if r.overrides.is_empty() {
        String::new()
    } else {
        format!("; overrides: `{}`", r.overrides.join("` `"))
    }
}
