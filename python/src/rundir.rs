//! Runs with outputs through the run driver (`scree run`, `scree resume`)
//! and reading run directories back (`scree analyze`).

use crate::blocking::run_blocking;
use crate::errors::{failed, input, scenario_error, to_py};
use crate::scenario::Scenario;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use scree::analysis::{RunDir, frames};
use scree::driver::{self, Run, estimate};
use scree::error::Error;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Advances `run` to its end under the driver (outputs, checkpoints,
/// blow-up checks, `summary.json`), with Ctrl-C asking it to stop as
/// SIGINT asks `scree run`: a checkpoint, then `KeyboardInterrupt` with
/// the command line's message.
fn advance(py: Python<'_>, run: &mut Run, pool: &rayon::ThreadPool) -> PyResult<()> {
    let flag = Arc::new(AtomicUsize::new(0));
    let mut ctl = driver::control_unsignalled(&run.loaded, &run.dir, &run.scenario_text, &run.sim);
    ctl.stop = Some(Arc::clone(&flag));
    let (out, raised) = run_blocking(
        py,
        || run.advance_under(pool, &ctl, |_| {}),
        || flag.store(2, Ordering::Relaxed),
    );
    match (out, raised) {
        // the stop asked for: the library's message, on the handler's exception
        (Err(e @ Error::Interrupted { .. }), Some(raised)) => {
            if raised.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) {
                Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
                    e.to_string(),
                ))
            } else {
                Err(raised)
            }
        }
        (_, Some(raised)) => Err(raised),
        (Err(e), None) => Err(to_py(e)),
        (Ok(_), None) => Ok(()),
    }
}

/// Runs `scenario` to its end into the run directory `out`, as `scree run
/// --out OUT` does (`series.csv`, frames, `particles.pvd`, checkpoints,
/// `summary.json`, `scenario.toml`); the same bits as the command line.
/// `force` replaces scree's files in a non-empty `out`; `allow_large` runs
/// even if the estimate exceeds this machine's memory or disk.
#[pyfunction]
#[pyo3(signature = (scenario, out, threads=None, force=false, allow_large=false))]
pub fn run(
    py: Python<'_>,
    scenario: &Scenario,
    out: PathBuf,
    threads: Option<usize>,
    force: bool,
    allow_large: bool,
) -> PyResult<()> {
    // its threads start before anything is written
    let pool = driver::pool(threads).map_err(to_py)?;
    let loaded = scenario.loaded.clone();
    let e = estimate::estimate(&loaded);
    driver::admit(&loaded, &e, Some(&out), allow_large).map_err(to_py)?;
    let prep = py
        .allow_threads(|| loaded.prepare())
        .map_err(|e| scenario_error(&e))?;
    let mut run = Run::create(loaded, prep.sim, &out, force).map_err(to_py)?;
    advance(py, &mut run, &pool)
}

/// Continues the run in `dir` from its newest checkpoint (or `from_`, a
/// file name in `dir/checkpoints` or a path) to `until` seconds (default:
/// the scenario's duration), as `scree resume` does; `allow_large`
/// resumes even if the rest of the run's estimate exceeds this machine's
/// memory or the disk of `dir`; `meshes` maps a mesh wall's name to the
/// file its mesh has moved to (`--mesh WALL=PATH`).
#[pyfunction]
#[pyo3(signature = (dir, until=None, from_=None, threads=None, allow_large=false, meshes=None))]
pub fn resume(
    py: Python<'_>,
    dir: PathBuf,
    until: Option<f64>,
    from_: Option<PathBuf>,
    threads: Option<usize>,
    allow_large: bool,
    meshes: Option<std::collections::BTreeMap<String, PathBuf>>,
) -> PyResult<()> {
    let pool = driver::pool(threads).map_err(to_py)?;
    let opts = driver::ResumeOptions {
        from: from_,
        until,
        allow_large,
        moved_meshes: meshes.unwrap_or_default().into_iter().collect(),
    };
    let (mut run, _) = py
        .allow_threads(|| Run::resume(&dir, &opts))
        .map_err(to_py)?;
    advance(py, &mut run, &pool)
}

/// `dir/series.csv` as `(names, {name: float64 array})`.
#[pyfunction]
pub fn read_series<'py>(
    py: Python<'py>,
    dir: PathBuf,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let t = scree::analysis::Table::read(&dir.join("series.csv")).map_err(input)?;
    let d = PyDict::new(py);
    for (name, col) in t.names.iter().zip(t.columns) {
        d.set_item(name, PyArray1::from_vec(py, col))?;
    }
    Ok((t.names, d))
}

/// `(time, path)` of every particle frame listed in `dir/particles.pvd`.
#[pyfunction]
pub fn frame_index(py: Python<'_>, dir: PathBuf) -> PyResult<Vec<(f64, PathBuf)>> {
    py.allow_threads(|| frames::frame_index(&dir))
        .map_err(input)
}

/// One particle frame (a VTU file scree wrote) as a dict of new arrays:
/// `ids` (N,) uint32, `positions`, `velocities`, `angular_velocities`
/// (N, 3) float64, `radii` (N,) float64, in file order.
#[pyfunction]
pub fn read_frame<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let f = py
        .allow_threads(|| frames::read_particles(Path::new(&path)))
        .map_err(input)?;
    let n = f.len();
    let flat = |v: &[glam::DVec3]| v.iter().flat_map(|x| x.to_array()).collect::<Vec<f64>>();
    let d = PyDict::new(py);
    d.set_item("ids", PyArray1::from_vec(py, f.id))?;
    d.set_item(
        "positions",
        PyArray1::from_vec(py, flat(&f.x)).reshape([n, 3])?,
    )?;
    d.set_item(
        "velocities",
        PyArray1::from_vec(py, flat(&f.v)).reshape([n, 3])?,
    )?;
    d.set_item(
        "angular_velocities",
        PyArray1::from_vec(py, flat(&f.w)).reshape([n, 3])?,
    )?;
    d.set_item("radii", PyArray1::from_vec(py, f.radius))?;
    Ok(d)
}

/// The metrics of the finished run in `dir`, as `scree analyze --json`
/// prints them (with `case`).
#[pyfunction]
pub fn analyze<'py>(py: Python<'py>, dir: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let m = py.allow_threads(|| {
        let run = RunDir::open(&dir).map_err(input)?;
        run.metrics().map_err(failed)
    })?;
    let v = serde_json::to_value(&m).map_err(failed)?;
    crate::json_to_py(py, &v)
}
