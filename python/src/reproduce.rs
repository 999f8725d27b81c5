//! `reproduce`: the paper's model matrix for one case with its report, as
//! `scree reproduce` runs it.

use crate::blocking::run_blocking;
use crate::errors::{failed, to_py};
use crate::scenario::sets_of;
use pyo3::prelude::*;
use scree::analysis::paper::{Matrix, MatrixOptions, Report, run_matrix};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs the paper's model matrix of `case` (`drum-60`, `drum-100`,
/// `ledge` or `furnace`) into `out` and writes its report (`report.md`,
/// `report.json`, `plots/`, and `pictures/` but for the furnace), as `scree reproduce CASE --out OUT` does: the
/// same files, the same bits. `duration` (s), `jobs`, `set`, `scenario`,
/// `times`, `report_only` and `force` are the command line's options;
/// `quiet=False` tells the progress on stderr. Ctrl-C stops every
/// combination after a checkpoint and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (case, out, duration=None, jobs=None, set=None, scenario=None, times=None, report_only=false, force=false, quiet=true))]
#[allow(clippy::too_many_arguments)]
pub fn reproduce(
    py: Python<'_>,
    case: String,
    out: PathBuf,
    duration: Option<f64>,
    jobs: Option<usize>,
    set: Option<&Bound<'_, PyAny>>,
    scenario: Option<PathBuf>,
    times: Option<Vec<f64>>,
    report_only: bool,
    force: bool,
    quiet: bool,
) -> PyResult<()> {
    if let Some(n) = jobs {
        scree::driver::check_threads(n, "jobs").map_err(to_py)?;
    }
    let o = MatrixOptions {
        case,
        out,
        duration,
        jobs,
        set: sets_of(set)?,
        scenario,
        report_only,
        force,
        quiet,
    };
    let times = times.unwrap_or_default();
    let m = py.allow_threads(|| Matrix::load(&o)).map_err(to_py)?;
    let flag = Arc::new(AtomicUsize::new(0));
    let stop = Arc::clone(&flag);
    let (outcomes, raised) = run_blocking(
        py,
        || run_matrix(&o, &m, Some(stop), &|l: &str| eprintln!("{l}")),
        // as SIGINT asks `scree reproduce`
        || flag.store(2, Ordering::Relaxed),
    );
    if let Some(e) = raised {
        return Err(e);
    }
    let outcomes = outcomes.map_err(to_py)?;
    let report = Report {
        case: &o.case,
        out: &o.out,
        duration: m.base.setup.duration,
        overrides: &o.set,
        times: &times,
    };
    py.allow_threads(|| scree::render::write_report(&report, &outcomes))
        .map_err(failed)
}
