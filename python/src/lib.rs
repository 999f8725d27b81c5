//! `scree._scree`: the native part of the Python package `scree`.
//!
//! A thin layer over the library, as the command line is: scenarios are
//! loaded and checked by [`scree::scenario::Loaded`], runs with outputs
//! go through [`scree::driver::Run`], run directories are read by
//! [`scree::analysis`]. The Python package (`python/scree/__init__.py`)
//! adds the pure-Python conveniences (the lazy frame sequence, pandas).
//!
//! - `errors`: library errors as Python exceptions;
//! - `scenario`: `Scenario` (load with overrides, check);
//! - `simulation`: `Simulation` (step, state, contacts, checkpoints);
//! - `views`: the state as numpy arrays without copies, and their safety;
//! - `blocking`: stepping with the GIL released and Ctrl-C honoured;
//! - `rundir`: `run`, `resume` and reading run directories;
//! - `reproduce`: the paper's model matrix with its report.

mod blocking;
mod errors;
mod reproduce;
mod rundir;
mod scenario;
mod simulation;
mod views;

use pyo3::prelude::*;

/// A `serde_json` value as the Python object `json.loads` makes of it.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| errors::failed(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

#[pymodule]
fn _scree(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add("BlowUpError", py.get_type::<errors::BlowUpError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<views::Keeper>()?;
    m.add_function(wrap_pyfunction!(rundir::run, m)?)?;
    m.add_function(wrap_pyfunction!(rundir::resume, m)?)?;
    m.add_function(wrap_pyfunction!(rundir::read_series, m)?)?;
    m.add_function(wrap_pyfunction!(rundir::frame_index, m)?)?;
    m.add_function(wrap_pyfunction!(rundir::read_frame, m)?)?;
    m.add_function(wrap_pyfunction!(rundir::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce::reproduce, m)?)?;
    Ok(())
}
