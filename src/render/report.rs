//! The whole report of a reproduced case: the figures and pictures drawn
//! into `plots/` and `pictures/`, then `report.json` and `report.md`
//! listing them ([`crate::analysis::paper::write_text`]); the furnace's
//! comparison of bending models has its own ([`super::furnace_report`]).

use super::figures::{draw_pictures, figures};
use crate::analysis::AnalysisError;
use crate::analysis::paper::{Outcome, Report, write_text};

/// Draws the figures and pictures and writes `report.json` and `report.md`.
pub fn write_report(r: &Report, outcomes: &[Outcome]) -> Result<(), AnalysisError> {
    if r.case == "furnace" {
        return super::furnace_report::write(r, outcomes);
    }
    let plots = r.out.join("plots");
    let pictures = r.out.join("pictures");
    for d in [&plots, &pictures] {
        std::fs::create_dir_all(d).map_err(|source| AnalysisError::Io {
            action: "create",
            path: d.clone(),
            source,
        })?;
    }
    let figs = figures(r.case, outcomes, &plots)?;
    let pics = draw_pictures(outcomes, r.times, &pictures)?;
    write_text(r, outcomes, &figs, &pics)
}
