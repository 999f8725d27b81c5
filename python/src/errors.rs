//! Library errors as Python exceptions, with the command line's messages
//! (without its `error: ` prefix).
//!
//! - [`ScenarioError`] (a `ValueError`): the scenario or an override is
//!   wrong; carries `key`, `value`, `location`, `file`, `line`, `column`
//!   of the first problem and `errors`, all of them;
//! - `ValueError`: another input the call names cannot be used (an output
//!   directory in the way, a checkpoint of another scenario);
//! - [`RunError`] (a `RuntimeError`): something failed while working;
//! - [`BlowUpError`] (a `RunError`): a run's state became unphysical.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use scree::error::Error;
use scree::scenario::load::parse_path;
use scree::scenario::{Override, ScenarioErrors};

create_exception!(
    scree,
    ScenarioError,
    PyValueError,
    "The scenario or an override is wrong: `str()` is the command line's message \
     (one problem a line); `key`, `value`, `location`, `file`, `line` and `column` \
     describe the first problem, `errors` lists all as dicts."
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

/// The Python exception of a library error. Scenario errors need the
/// scenario's text and overrides for their values: use [`scenario_error`].
pub(crate) fn to_py(e: Error) -> PyErr {
    match e {
        Error::Scenario(s) => scenario_error(&s, ""),
        Error::Input(m) => input(m),
        Error::BlowUp(m) => BlowUpError::new_err(m),
        Error::Interrupted { .. } | Error::Stopped { .. } => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string())
        }
        other => failed(other),
    }
}

/// `file.toml:12:5` as `(file, line, column)`; `None` for `--set ...` or a
/// bare name.
fn position(location: &str) -> (Option<String>, Option<usize>, Option<usize>) {
    if location.starts_with("--set ") {
        return (None, None, None);
    }
    let mut parts = location.rsplitn(3, ':');
    let (c, l, f) = (parts.next(), parts.next(), parts.next());
    match (
        f,
        l.and_then(|l| l.parse().ok()),
        c.and_then(|c| c.parse().ok()),
    ) {
        (Some(f), Some(l), Some(c)) => (Some(f.to_string()), Some(l), Some(c)),
        _ => (Some(location.to_string()), None, None),
    }
}

/// The value a problem is about: the override's, or the file's at `key`.
fn value_of(key: &str, location: &str, text: &str) -> Option<toml::Value> {
    if let Some(raw) = location.strip_prefix("--set ") {
        let o = Override::parse(raw).ok()?;
        // the override's value, or the part of it below its key
        let path = parse_path(key).ok()?;
        let rest = path.strip_prefix(o.path.as_slice()).unwrap_or(&[]);
        return lookup(&o.value, rest).cloned();
    }
    if key.is_empty() {
        return None;
    }
    let table: toml::Table = toml::from_str(text).ok()?;
    lookup(&toml::Value::Table(table), &parse_path(key).ok()?).cloned()
}

fn lookup<'a>(v: &'a toml::Value, path: &[scree::scenario::load::Seg]) -> Option<&'a toml::Value> {
    use scree::scenario::load::Seg;
    let Some((seg, rest)) = path.split_first() else {
        return Some(v);
    };
    let next = match (seg, v) {
        (Seg::Key(k), toml::Value::Table(t)) => t.get(k),
        (Seg::Key(k), toml::Value::Array(a)) => a
            .iter()
            .find(|e| e.get("name").and_then(toml::Value::as_str) == Some(k.as_str())),
        (Seg::Index(i), toml::Value::Array(a)) => a.get(*i),
        _ => None,
    }?;
    lookup(next, rest)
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

/// A [`ScenarioError`] of `errs`, found in the scenario `text`.
pub(crate) fn scenario_error(errs: &ScenarioErrors, text: &str) -> PyErr {
    let message = errs
        .0
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("\n");
    let err = ScenarioError::new_err(message);
    Python::with_gil(|py| {
        // attributes are a convenience: a failure to set them leaves the message
        let _ = fill(py, &err, errs, text);
    });
    err
}

fn fill(py: Python<'_>, err: &PyErr, errs: &ScenarioErrors, text: &str) -> PyResult<()> {
    let mut all = Vec::new();
    for e in &errs.0 {
        let d = PyDict::new(py);
        let (file, line, column) = position(&e.location);
        let value = match value_of(&e.key, &e.location, text) {
            Some(v) => Some(toml_to_py(py, &v)?),
            None => None,
        };
        d.set_item("key", (!e.key.is_empty()).then_some(e.key.as_str()))?;
        d.set_item("value", value)?;
        d.set_item("location", &e.location)?;
        d.set_item("file", file)?;
        d.set_item("line", line)?;
        d.set_item("column", column)?;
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
