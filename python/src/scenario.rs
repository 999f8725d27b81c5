//! `Scenario`: a scenario file read with overrides and checked, as
//! `scree check` reads it.

use crate::errors::{input, scenario_error, to_py};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use scree::driver::{self, estimate};
use scree::scenario::Loaded;
use std::path::PathBuf;

/// A scenario read from a TOML file with overrides, validated like the
/// command line's (`scree check`). Load it with `Scenario.load`.
#[pyclass(module = "scree._scree", frozen)]
pub struct Scenario {
    pub(crate) loaded: Loaded,
    /// The overrides as `KEY=VALUE`, as `--set` takes them.
    pub(crate) sets: Vec<String>,
}

/// A Python value as the text of a `--set KEY=VALUE` value: a `str` as it
/// is (the command line reads it as TOML, else as a bare string), a bool,
/// number or list as its TOML literal.
fn set_value(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    literal(v)
}

/// A Python value as a TOML literal (a `str` quoted).
fn literal(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml::Value::String(s).to_string());
    }
    if let Ok(b) = v.extract::<bool>() {
        return Ok(if b { "true" } else { "false" }.to_string());
    }
    // an int, or numpy's, but not a float with an integer value
    if !v.is_instance_of::<pyo3::types::PyFloat>()
        && let Ok(i) = v.extract::<i64>()
    {
        return Ok(i.to_string());
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f).to_string());
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .map(|e| literal(&e?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    Err(input(format!(
        "override value {}: expected a str, bool, number or list",
        v.repr()?
    )))
}

/// Overrides as `KEY=VALUE` strings from a dict `{"KEY": value}`, a list
/// of `"KEY=VALUE"` strings or one such string (as `--set KEY=VALUE`).
pub(crate) fn sets_of(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let mut sets = Vec::new();
    if let Some(set) = set {
        if let Ok(one) = set.downcast::<PyString>() {
            // one "KEY=VALUE", not a sequence of one-letter overrides
            sets.push(one.extract::<String>()?);
        } else if let Ok(d) = set.downcast::<PyDict>() {
            for (k, v) in d.iter() {
                sets.push(format!("{}={}", k.extract::<String>()?, set_value(&v)?));
            }
        } else {
            for s in set.try_iter()? {
                sets.push(s?.extract::<String>()?);
            }
        }
    }
    Ok(sets)
}

#[pymethods]
impl Scenario {
    /// Reads the scenario file `path` with overrides `set` (a dict
    /// `{"KEY": value}`, a list of `"KEY=VALUE"` strings or one such string, as
    /// `--set KEY=VALUE` on the command line) and checks it. Raises
    /// `ScenarioError` with the command line's message.
    #[staticmethod]
    #[pyo3(signature = (path, set=None))]
    fn load(py: Python<'_>, path: PathBuf, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let sets = sets_of(set)?;
        let loaded = py.allow_threads(|| Loaded::from_file(&path, &sets));
        match loaded {
            Ok(loaded) => Ok(Scenario { loaded, sets }),
            Err(e) => Err(scenario_error(&e)),
        }
    }

    /// The scenario file's path as given.
    #[getter]
    fn path(&self) -> &str {
        &self.loaded.name
    }

    /// The overrides, as `KEY=VALUE` strings.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The scenario after overrides, as a dict (what a run directory's
    /// `scenario.toml` holds).
    #[getter]
    fn resolved<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::errors::toml_to_py(py, &toml::Value::Table(self.loaded.resolved.clone()))
    }

    /// The resolved scenario as TOML text.
    fn to_toml(&self) -> String {
        scree::driver::scenario_text(&self.loaded)
    }

    /// Places the particles and returns the derived quantities as a dict:
    /// what `scree check --json` prints (particles, radii, contact
    /// duration, critical time and dt margin, drums, meshes, and the
    /// `estimate` of memory and disk). Refuses a run too large for this
    /// machine unless `allow_large`.
    #[pyo3(signature = (allow_large=false))]
    fn check<'py>(&self, py: Python<'py>, allow_large: bool) -> PyResult<Bound<'py, PyAny>> {
        let loaded = &self.loaded;
        let v = py.allow_threads(|| {
            let e = estimate::estimate(loaded);
            driver::admit(loaded, &e, None, allow_large)?;
            let prep = loaded.prepare()?;
            Ok::<_, scree::error::Error>(scree::scenario::report::json(&prep, &e))
        });
        let v = v.map_err(to_py)?;
        crate::json_to_py(py, &v)
    }

    fn __repr__(&self) -> String {
        if self.sets.is_empty() {
            format!("Scenario.load({:?})", self.loaded.name)
        } else {
            format!("Scenario.load({:?}, set={:?})", self.loaded.name, self.sets)
        }
    }
}
