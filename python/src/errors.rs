//! Library errors as Python exceptions, with the command line's messages
//! (without its `error: ` prefix and its advice on what to type next).
//!
//! - [`ScenarioError`] (a `ValueError`): the scenario or an override is
//!   wrong; carries `key`, `value`, `location`, `file`, `line`, `column`,
//!   `job` and `message` of the first problem (from the library's typed
//!   [`scree::scenario::ScenarioError`]) and `errors`, all of them;
//! - `ValueError`: another input the call names cannot be used (an output
//!   directory in the way, a checkpoint of another scenario);
//! - [`RunError`] (a `RuntimeError`): something failed while working;
//! - [`BlowUpError`] (a `RunError`): a run's state became unphysical.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use scree::error::Error;
use scree::scenario::{Location, ScenarioErrors};

create_exception!(
    scree,
    ScenarioError,
    PyValueError,
    "The scenario or an override is wrong: `str()` is the command line's message \
     (one problem a line); `key`, `value`, `location`, `file`, `line`, `column`, `job` \
     and `message` describe the first problem, `errors` lists all as dicts."
);
create_exception!(
    scree,
    RunError,
    PyRuntimeError,
    "A run failed while working (writing an output or checkpoint, reading a run)."
);
create_exception!(
    scree,
    BlowUpError,
    RunError,
    "A run's state became unphysical; the message names step, time, particles and cause."
);

/// A `RunError` with message `m`.
pub(crate) fn failed(m: impl std::fmt::Display) -> PyErr {
    RunError::new_err(m.to_string())
}

/// A `ValueError` with message `m`.
pub(crate) fn input(m: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(m.to_string())
}

/// The Python exception of a library error.
pub(crate) fn to_py(e: Error) -> PyErr {
    match e {
        Error::Scenario(s) => scenario_error(&s),
        Error::Io { .. } | Error::Toml { .. } | Error::Input(_) => input(e),
        Error::Analysis(a) if a.is_input() => input(a),
        Error::BlowUp(m) => BlowUpError::new_err(m),
        // the library's message: the facts, without the command line's advice
        Error::Interrupted { .. } | Error::Stopped { .. } => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string())
        }
        other => failed(other),
    }
}

/// A TOML value as a Python object.
pub(crate) fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|e| toml_to_py(py, e))
                .collect::<PyResult<Vec<_>>>()?;
            pyo3::types::PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, e) in t {
                d.set_item(k, toml_to_py(py, e)?)?;
            }
            d.into_any()
        }
    })
}

/// A [`ScenarioError`] of `errs`, with the attributes of the first and
/// the list of all.
pub(crate) fn scenario_error(errs: &ScenarioErrors) -> PyErr {
    let err = ScenarioError::new_err(errs.lines());
    Python::with_gil(|py| {
        // attributes are a convenience: a failure to set them leaves the message
        let _ = fill(py, &err, errs);
    });
    err
}

fn fill(py: Python<'_>, err: &PyErr, errs: &ScenarioErrors) -> PyResult<()> {
    let mut all = Vec::new();
    for e in &errs.0 {
        let d = PyDict::new(py);
        let (file, line, column) = match e.location.in_file() {
            Some((f, l, c)) => (Some(f), l, c),
            None => (None, None, None),
        };
        let job = match &e.location {
            Location::Job { job, .. } => Some(job.as_str()),
            _ => None,
        };
        let value = match &e.value {
            Some(v) => Some(toml_to_py(py, v)?),
            None => None,
        };
        d.set_item("key", (!e.key.is_empty()).then_some(e.key.as_str()))?;
        d.set_item("value", value)?;
        d.set_item("location", e.location.to_string())?;
        d.set_item("file", file)?;
        d.set_item("line", line)?;
        d.set_item("column", column)?;
        d.set_item("job", job)?;
        d.set_item("message", &e.message)?;
        all.push(d);
    }
    let v = err.value(py);
    if let Some(first) = all.first() {
        for (k, x) in first.iter() {
            v.setattr(k.extract::<String>()?, x)?;
        }
    }
    v.setattr("errors", all)?;
    Ok(())
}
