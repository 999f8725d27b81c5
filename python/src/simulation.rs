//! `Simulation`: a scenario's simulation stepped from Python, its state as
//! numpy arrays, its contacts, and checkpoints.

use crate::blocking::run_blocking;
use crate::errors::{BlowUpError, failed, input, scenario_error, to_py};
use crate::scenario::Scenario;
use crate::views::{self, Field, View};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::ThreadPool;
use scree::checkpoint::{self, OutputState};
use scree::driver;
use scree::scenario::Loaded;
use scree::sim::Simulation as Sim;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};

/// A running simulation of a scenario: `Simulation(scenario, threads=2)`
/// places the particles (as `scree run` does) and evaluates the initial
/// forces. Step it with `step(n)` or `run(until=t)`; the GIL is released
/// while it steps, and Ctrl-C stops it at the end of a step with
/// `KeyboardInterrupt` (the state stays consistent: it can step on).
///
/// Its particle arrays (`positions`, `velocities`, ...) are read-only numpy
/// views of its memory, in storage order (which re-ordering changes: match
/// particles by `ids`). A view shows the state of when it was taken: one
/// still referenced when the simulation steps is detached from it (keeps
/// its memory, the simulation goes on with a copy), so take the attribute
/// again after stepping, and use `.copy()` for an array you will write to.
///
/// Stepping here writes no outputs; `step(n, checked=True)` and
/// `run(until, checked=True)` run the blow-up checks of `scree run` and
/// raise `BlowUpError` at the first that fails. For a run directory as
/// `scree run` writes it, use `scree.run`.
#[pyclass(module = "scree._scree")]
pub struct Simulation {
    /// Behind a lock only because a Python object must be `Sync`, which
    /// the step's thread team is not; `&mut self` reaches it without locking.
    sim: Mutex<Sim>,
    loaded: Loaded,
    /// The resolved scenario text, stored in (and hashed into) checkpoints.
    text: String,
    pool: ThreadPool,
    views: Vec<View>,
    /// The blow-up checks of checked stepping, made at its first use.
    checks: Option<(driver::Monitor, driver::Control)>,
}

impl Drop for Simulation {
    fn drop(&mut self) {
        let sim = self.sim.get_mut().unwrap_or_else(|e| e.into_inner());
        Python::with_gil(|py| views::detach(py, &mut self.views, &mut sim.state.particles, true));
    }
}

/// Steps `sim` `max` steps on `pool`, fewer when Ctrl-C stops it after a
/// step (then the handler's exception) or, with `checks`, when a blow-up
/// check fails (then a `BlowUpError` naming the check and the step);
/// returns the steps done.
fn advance(
    py: Python<'_>,
    sim: &mut Sim,
    pool: &ThreadPool,
    max: u64,
    checks: Option<&mut (driver::Monitor, driver::Control)>,
) -> PyResult<u64> {
    let stop = AtomicBool::new(false);
    let end = sim.state.step.saturating_add(max);
    let mut tripped = None;
    let (done, raised) = run_blocking(
        py,
        || {
            pool.install(|| match checks {
                None => sim.steps_while(max, |_| !stop.load(Ordering::Relaxed)),
                Some((mon, ctl)) => sim.steps_while(max, |sim| {
                    if let Err(t) = mon.after_step(sim, ctl, sim.state.step == end) {
                        tripped = Some(BlowUp::of(sim, ctl, mon, t));
                        return false;
                    }
                    !stop.load(Ordering::Relaxed)
                }),
            })
        },
        || stop.store(true, Ordering::Relaxed),
    );
    match (raised, tripped) {
        (Some(e), _) => Err(e),
        (None, Some(b)) => Err(b.into_py_err(py)),
        (None, None) => Ok(done),
    }
}

/// A failed check of checked stepping, as the `BlowUpError` will tell it.
struct BlowUp {
    message: String,
    check: &'static str,
    step: u64,
    time: f64,
}

impl BlowUp {
    /// The failure `t` in `sim`: the run driver's message, with the step
    /// of the last state that passed every check.
    fn of(sim: &Sim, ctl: &driver::Control, mon: &driver::Monitor, t: driver::Tripped) -> Self {
        let note = format!(
            "the last state that passed every check was at step {}",
            mon.good_step()
        );
        BlowUp {
            message: t.message(sim, ctl, &[note]),
            check: t.check.name(),
            step: sim.state.step,
            time: sim.time(),
        }
    }

    /// The `BlowUpError`, with the attributes `check` (the check's name:
    /// `max_overlap_ratio`, `non_finite` or `energy_growth`), `step` and
    /// `time` (s) of the step it failed at.
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let err = BlowUpError::new_err(self.message);
        let v = err.value(py);
        // attributes are a convenience: a failure to set them leaves the message
        let _ = v.setattr("check", self.check);
        let _ = v.setattr("step", self.step);
        let _ = v.setattr("time", self.time);
        err
    }
}

/// The checks of checked stepping (made at the first checked call, so
/// that the energy baseline carries over between calls), or `None`.
fn checks<'a>(
    slot: &'a mut Option<(driver::Monitor, driver::Control)>,
    loaded: &Loaded,
    sim: &Sim,
    checked: bool,
) -> Option<&'a mut (driver::Monitor, driver::Control)> {
    if !checked {
        return None;
    }
    Some(slot.get_or_insert_with(|| (driver::Monitor::new(sim), driver::checks_only(loaded, sim))))
}

impl Simulation {
    fn of(loaded: Loaded, mut sim: Sim, threads: Option<usize>) -> PyResult<Self> {
        let pool = driver::pool(threads).map_err(to_py)?;
        sim.tuning.threads = Some(pool.current_num_threads());
        Ok(Simulation {
            text: driver::scenario_text(&loaded),
            sim: Mutex::new(sim),
            loaded,
            pool,
            views: Vec::new(),
            checks: None,
        })
    }

    fn view<'py>(slf: &Bound<'py, Self>, field: Field) -> PyResult<Bound<'py, PyAny>> {
        let mut me = slf.borrow_mut();
        let me = &mut *me;
        let sim = me.sim.get_mut().unwrap_or_else(|e| e.into_inner());
        views::view(slf.py(), &mut me.views, &sim.state.particles, field)
    }

    fn sim(&self) -> MutexGuard<'_, Sim> {
        self.sim.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[pymethods]
impl Simulation {
    /// Places the scenario's particles and sets the simulation up, on
    /// `threads` worker threads (default: all cores; the results do not
    /// depend on it).
    #[new]
    #[pyo3(signature = (scenario, threads=None))]
    fn new(py: Python<'_>, scenario: &Scenario, threads: Option<usize>) -> PyResult<Self> {
        let loaded = scenario.loaded.clone();
        let prep = py
            .allow_threads(|| loaded.prepare())
            .map_err(|e| scenario_error(&e))?;
        Self::of(loaded, prep.sim, threads)
    }

    /// Continues the simulation saved in checkpoint `path` (by
    /// `Simulation.checkpoint` or a run's `checkpoints/`), which holds its
    /// scenario; the same bits as if it had not stopped.
    /// `meshes`, `{wall name: path}`: mesh files that have moved since
    /// (each must hold the same mesh, as the checkpoint's CRC32 tells).
    #[staticmethod]
    #[pyo3(signature = (path, threads=None, meshes=None))]
    fn resume(
        py: Python<'_>,
        path: PathBuf,
        threads: Option<usize>,
        meshes: Option<std::collections::BTreeMap<String, PathBuf>>,
    ) -> PyResult<Self> {
        let moved: Vec<(String, PathBuf)> = meshes.unwrap_or_default().into_iter().collect();
        let (loaded, sim) = py
            .allow_threads(|| driver::open_checkpoint(&path, &moved))
            .map_err(to_py)?;
        Self::of(loaded, sim, threads)
    }

    /// Advances `n` steps; returns the steps done (`n` unless interrupted).
    /// `checked`: run the blow-up checks of `scree run` after every step
    /// (see `run`).
    #[pyo3(signature = (n=1, checked=false))]
    fn step(slf: &Bound<'_, Self>, n: u64, checked: bool) -> PyResult<u64> {
        let py = slf.py();
        let mut me = slf.borrow_mut();
        let me = &mut *me;
        let sim = me.sim.get_mut().unwrap_or_else(|e| e.into_inner());
        views::detach(py, &mut me.views, &mut sim.state.particles, false);
        let checks = checks(&mut me.checks, &me.loaded, sim, checked);
        advance(py, sim, &me.pool, n, checks)
    }

    /// Steps until the simulated time is `until` (s; rounded to a whole
    /// step, default: the scenario's `run.duration`); returns the steps done.
    /// `checked`: run the blow-up checks of `scree run` after every step
    /// (the overlap every step, non-finite positions and velocities every
    /// `checks.scan_interval` steps and at the end, the energy of an
    /// undamped run at the end), stopping at the first that fails with
    /// `BlowUpError`, whose `check`, `step` and `time` name it.
    #[pyo3(signature = (until=None, checked=false))]
    fn run(slf: &Bound<'_, Self>, until: Option<f64>, checked: bool) -> PyResult<u64> {
        let py = slf.py();
        let mut me = slf.borrow_mut();
        let me = &mut *me;
        let sim = me.sim.get_mut().unwrap_or_else(|e| e.into_inner());
        let dt = sim.params.dt;
        let until = until.unwrap_or(me.loaded.setup.duration);
        // a time the run can reach: 0 (the start) to MAX_STEPS steps
        let target = (until >= 0.0)
            .then(|| scree::driver::steps_in(until, dt))
            .flatten()
            .ok_or_else(|| {
                input(format!(
                    "until = {until}: must be a time in seconds from 0 to {:.4e} ({} steps of dt = {dt} s)",
                    scree::driver::MAX_STEPS as f64 * dt,
                    scree::driver::MAX_STEPS
                ))
            })?;
        views::detach(py, &mut me.views, &mut sim.state.particles, false);
        let n = target.saturating_sub(sim.state.step);
        let checks = checks(&mut me.checks, &me.loaded, sim, checked);
        advance(py, sim, &me.pool, n, checks)
    }

    /// Writes a checkpoint of the complete state to `path` (atomically);
    /// `Simulation.resume(path)` continues it.
    fn checkpoint(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let (sim, text) = (&self.sim, &self.text);
        py.allow_threads(|| {
            let sim = sim.lock().unwrap_or_else(|e| e.into_inner());
            checkpoint::Snapshot::of(&sim, OutputState::default(), text).save(&path)
        })
        .map_err(|e| failed(format!("cannot write checkpoint {}: {e}", path.display())))
    }

    /// The scenario it runs.
    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario {
            loaded: self.loaded.clone(),
            sets: self
                .loaded
                .overrides
                .iter()
                .map(|o| o.raw.clone())
                .collect(),
        }
    }

    /// Simulated time (s): `steps * dt`, rounded as the outputs round it.
    #[getter]
    fn time(&self) -> f64 {
        self.sim().time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim().state.step
    }

    /// Time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.sim().params.dt
    }

    /// Number of particles.
    fn __len__(&self) -> usize {
        self.sim().state.particles.len()
    }

    /// Worker threads.
    #[getter]
    fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Contacts (pairs and walls) at the last force evaluation.
    #[getter]
    fn contact_count(&self) -> usize {
        self.sim().last.contacts
    }

    /// Largest overlap / smaller radius at the last force evaluation.
    #[getter]
    fn max_overlap_ratio(&self) -> f64 {
        self.sim().last.max_overlap_ratio
    }

    /// Translational plus rotational kinetic energy (J).
    #[getter]
    fn kinetic_energy(&self) -> f64 {
        let sim = self.sim();
        let p = &sim.state.particles;
        p.kinetic_translational() + p.kinetic_rotational()
    }

    /// Centres (m), `(N, 3)` float64, read-only view.
    #[getter]
    fn positions<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Positions)
    }

    /// Velocities (m/s), `(N, 3)` float64, read-only view.
    #[getter]
    fn velocities<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Velocities)
    }

    /// Angular velocities (rad/s), `(N, 3)` float64, read-only view.
    #[getter]
    fn angular_velocities<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::AngularVelocities)
    }

    /// Total forces (N) of the last force evaluation, gravity included,
    /// `(N, 3)` float64, read-only view.
    #[getter]
    fn forces<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Forces)
    }

    /// Total torques (N m) of the last force evaluation, `(N, 3)` float64,
    /// read-only view.
    #[getter]
    fn torques<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Torques)
    }

    /// Radii (m), `(N,)` float64, read-only view.
    #[getter]
    fn radii<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Radii)
    }

    /// Masses (kg), `(N,)` float64, read-only view.
    #[getter]
    fn masses<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Masses)
    }

    /// Global ids, stable for a particle's life, `(N,)` uint32, read-only view.
    #[getter]
    fn ids<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Self::view(slf, Field::Ids)
    }

    /// The particle pairs in contact, as a dict of new arrays (M rows):
    /// `ids` `(M, 2)` uint32 (lower id first, body i), `overlap` `(M,)` (m),
    /// `normal` `(M, 3)` (unit, from i to j), `force` `(M, 3)` (N): the
    /// springs' force on i (normal elastic plus the tangential spring; the
    /// dashpots are not included), j receiving the opposite.
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = &self.sim;
        let cs = py.allow_threads(|| {
            let sim = sim.lock().unwrap_or_else(|e| e.into_inner());
            sim.pair_contacts()
        });
        let m = cs.len();
        let ids: Vec<u32> = cs.iter().flat_map(|c| c.ids).collect();
        let overlap: Vec<f64> = cs.iter().map(|c| c.overlap).collect();
        let normal: Vec<f64> = cs.iter().flat_map(|c| c.normal.to_array()).collect();
        let force: Vec<f64> = cs.iter().flat_map(|c| c.force.to_array()).collect();
        let d = PyDict::new(py);
        d.set_item("ids", PyArray1::from_vec(py, ids).reshape([m, 2])?)?;
        d.set_item("overlap", PyArray1::from_vec(py, overlap))?;
        d.set_item("normal", PyArray1::from_vec(py, normal).reshape([m, 3])?)?;
        d.set_item("force", PyArray1::from_vec(py, force).reshape([m, 3])?)?;
        Ok(d)
    }

    /// The load on each wall at the last force evaluation: `{name: force}`,
    /// force (N) as a `(3,)` float64 array.
    fn wall_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (w, f) in self
            .loaded
            .setup
            .walls
            .iter()
            .zip(&self.sim().last.wall_force)
        {
            d.set_item(&w.name, PyArray1::from_vec(py, f.to_array().to_vec()))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let sim = self.sim();
        format!(
            "<scree.Simulation of {}: {} particles, step {}, t = {} s>",
            self.loaded.name,
            sim.state.particles.len(),
            sim.state.step,
            sim.time()
        )
    }
}
