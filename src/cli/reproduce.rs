//! `scree reproduce`: the paper's model matrix for one case
//! ([`crate::analysis::paper::run_matrix`]), then its report with the
//! figures ([`crate::render::write_report`]).

use super::ReproduceArgs;
use crate::analysis::paper::{Matrix, MatrixOptions, Report, run_matrix};
use crate::error::{Error, failed};

pub(crate) fn reproduce(a: &ReproduceArgs) -> Result<(), Error> {
    if let Some(n) = a.jobs {
        crate::driver::check_threads(n, "--jobs")?;
    }
    let o = MatrixOptions {
        case: a.case.clone(),
        out: a.out.clone(),
        duration: a.duration,
        jobs: a.jobs,
        set: a.set.clone(),
        scenario: a.scenario.clone(),
        report_only: a.report_only,
        force: a.force,
        quiet: a.quiet,
    };
    let m = Matrix::load(&o)?;
    let outcomes = run_matrix(&o, &m, None, &|l: &str| eprintln!("{l}"))?;
    let report = Report {
        case: &a.case,
        out: &a.out,
        duration: m.base.setup.duration,
        overrides: &a.set,
        times: &a.times,
    };
    crate::render::write_report(&report, &outcomes).map_err(failed)?;
    if !a.quiet {
        eprintln!("report: {}", a.out.join("report.md").display());
    }
    Ok(())
}
