//! A run directory with its simulation: started from a scenario or resumed
//! from a checkpoint, then advanced to its end with a summary.

use super::lock::RunLock;
use super::{Control, Outcome, Plan, advance_with, control_for, pick_checkpoint, scenario_text};
use crate::checkpoint;
use crate::error::{Error, failed, input};
use crate::output::summary::FlowTotals;
use crate::output::{OutputDir, Summary};
use crate::scenario::Loaded;
use crate::sim::Simulation;
use crate::walls::WallSet;
use rayon::ThreadPool;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A run being written into its directory.
pub struct Run {
    /// The scenario it runs.
    pub loaded: Loaded,
    /// The simulation being advanced.
    pub sim: Simulation,
    /// The output files being written.
    pub out: OutputDir,
    /// The run directory.
    pub dir: PathBuf,
    /// Output cadence in steps.
    pub plan: Plan,
    /// The resolved scenario text of `DIR/scenario.toml` and the checkpoints.
    pub scenario_text: String,
    /// Held while the run exists: no second writer in its directory.
    _lock: RunLock,
}

/// This process's command line, for the lock's record (arguments that are
/// not UTF-8 shown with replacement characters).
fn command_line() -> String {
    let args: Vec<_> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    args.join(" ")
}

/// How [`Run::resume`] continues a run.
#[derive(Clone, Debug, Default)]
pub struct ResumeOptions {
    /// The checkpoint: a file name in `DIR/checkpoints` or a path; `None`:
    /// the newest.
    pub from: Option<PathBuf>,
    /// The end of the run (s); `None`: the scenario's `run.duration`.
    pub until: Option<f64>,
    /// Resume even if the rest of the run is estimated to exceed the
    /// machine's memory or the free disk of the run directory.
    pub allow_large: bool,
    /// Mesh files that have moved since the run started: `(wall name, new
    /// path)`. Each must hold the mesh the checkpoint was taken with (its
    /// CRC32); `DIR/scenario.toml` is then rewritten with the new paths.
    pub moved_meshes: Vec<(String, PathBuf)>,
}

/// Where a resumed run starts.
#[derive(Clone, Debug)]
pub struct Resumed {
    /// The checkpoint file.
    pub path: PathBuf,
    /// The step the checkpoint was taken at.
    pub step: u64,
    /// Simulated time (s) the checkpoint was taken at.
    pub time: f64,
}

impl Run {
    /// A fresh run of `sim` (prepared from `loaded`) into `dir`: creates the
    /// output directory and writes `scenario.toml`.
    pub fn create(loaded: Loaded, sim: Simulation, dir: &Path, force: bool) -> Result<Run, Error> {
        // refused before anything is written: a directory in the way, then
        // another writer holding it
        if OutputDir::check_target(dir, force).map_err(input)? {
            OutputDir::check_inputs(dir, &loaded.inputs()).map_err(input)?;
        }
        let lock = RunLock::acquire(dir, &command_line())?;
        let out = OutputDir::create(dir, force, loaded.scenario.output.plane_display_half)
            .map_err(input)?;
        let text = scenario_text(&loaded);
        out.write_scenario(&text).map_err(input)?;
        Ok(Run {
            plan: Plan::new(&loaded),
            loaded,
            sim,
            out,
            dir: dir.to_path_buf(),
            scenario_text: text,
            _lock: lock,
        })
    }

    /// The run in `dir` continued as `opts` says ([`ResumeOptions`]):
    /// refused before the outputs are cut back if the rest of the run needs
    /// more memory or disk than there is, unless `opts.allow_large`.
    pub fn resume(dir: &Path, opts: &ResumeOptions) -> Result<(Run, Resumed), Error> {
        let (from, until, allow_large) = (opts.from.as_deref(), opts.until, opts.allow_large);
        let moved = &opts.moved_meshes[..];
        let spath = dir.join("scenario.toml");
        let text = crate::files::read_text(&spath, crate::files::SCENARIO_CAP).map_err(|e| {
            input(format!(
                "cannot read {}: {e} (is {} a scree run directory?)",
                spath.display(),
                dir.display()
            ))
        })?;
        let text = super::meshes::relocate(&spath, &text, moved)?;
        // before the checkpoint is read and the outputs cut back to it
        let lock = RunLock::acquire(dir, &command_line())?;
        let loaded = Loaded::from_text(&spath.display().to_string(), &text, &[])?;
        let (path, mut ck) = pick_checkpoint(dir, from)?;
        if let Err(e) = ck.check_scenario(&text) {
            return Err(input(format!(
                "checkpoint {} does not belong to {}: {e}",
                path.display(),
                spath.display()
            )));
        }
        let plan = resume_plan(&loaded, until, &ck, dir, allow_large)?;
        let sim = restore(&loaded, &path, &mut ck)?;
        let out = OutputDir::resume(
            dir,
            loaded.scenario.output.plane_display_half,
            &ck.body.outputs,
            &crate::output::series::Layout::of(&sim),
        )
        .map_err(input)?;
        let at = Resumed {
            path,
            step: ck.meta.step,
            time: ck.meta.time,
        };
        if !moved.is_empty() {
            // the checkpoint and the meshes are verified: later resumes
            // find the meshes where they are now
            out.write_scenario(&text).map_err(input)?;
        }
        let run = Run {
            loaded,
            sim,
            out,
            dir: dir.to_path_buf(),
            plan,
            scenario_text: text,
            _lock: lock,
        };
        Ok((run, at))
    }

    /// Steps the run to its last step on `pool` with checkpoints, blow-up
    /// checks and SIGINT/SIGTERM handling, calling `progress` every 64
    /// steps; writes `summary.json` at the end and returns it.
    pub fn advance(
        &mut self,
        pool: &ThreadPool,
        progress: impl FnMut(&Simulation) + Send,
    ) -> Result<Summary, Error> {
        let ctl = control_for(&self.loaded, &self.dir, &self.scenario_text, &self.sim);
        self.advance_under(pool, &ctl, progress)
    }

    /// [`Self::advance`] under the given control (for a caller with its
    /// own stop flag instead of signal handlers: [`super::control_unsignalled`]).
    pub fn advance_under(
        &mut self,
        pool: &ThreadPool,
        ctl: &Control,
        progress: impl FnMut(&Simulation) + Send,
    ) -> Result<Summary, Error> {
        let start_step = self.sim.state.step;
        let particle_steps_before = self.sim.state.particle_steps;
        let stages_before = self.sim.stage_seconds;
        // the step's team as large as the pool
        self.sim.tuning.threads = Some(pool.current_num_threads());
        let t0 = Instant::now();
        let (sim, out, plan) = (&mut self.sim, &mut self.out, self.plan);
        let outcome = pool.install(|| advance_with(sim, plan, out, ctl, progress))?;
        let wall = t0.elapsed().as_secs_f64();
        if let Outcome::Interrupted { signal } = outcome {
            return Err(Error::Interrupted {
                signal,
                step: self.sim.state.step,
                time: self.sim.time(),
                checkpoint: checkpoint::dir_of(&self.dir)
                    .join(checkpoint::file_name(self.sim.state.step)),
                dir: self.dir.clone(),
            });
        }
        let scenario =
            serde_json::to_value(&self.loaded.resolved).unwrap_or(serde_json::Value::Null);
        let mut summary = Summary::new(
            self.sim.state.particles.len(),
            self.sim.state.step,
            self.sim.time(),
            wall,
            pool.current_num_threads(),
            scenario,
        );
        if wall > 0.0 {
            // the count changes with inflows and outflows
            summary.particle_steps_per_second =
                (self.sim.state.particle_steps - particle_steps_before) as f64 / wall;
        }
        summary.resumed_from_step = start_step;
        summary.stage_seconds = self.sim.stage_seconds.since(&stages_before);
        summary.flow = Some(flow_totals(&self.sim));
        self.out.write_summary(&summary).map_err(failed)?;
        Ok(summary)
    }
}

/// The ledger's totals and the mass in the run now.
pub fn flow_totals(sim: &Simulation) -> FlowTotals {
    let l = &sim.state.flow.ledger;
    let (mass, by) = sim.mass_in_system();
    FlowTotals {
        particles_inserted: l.inserted,
        particles_deleted: l.deleted,
        particles_in_system: sim.state.particles.len() as u64,
        mass_inserted: l.mass_inserted,
        mass_deleted: l.mass_deleted,
        mass_in_system: mass,
        mass_in_system_by_material: sim
            .state
            .flow
            .material_names
            .iter()
            .cloned()
            .zip(by)
            .collect(),
    }
}

/// The simulation saved in checkpoint `ck` (read from `path`, named in
/// messages) of a run of `loaded`: refused unless its walls, particles,
/// energy audit and meshes match the scenario's. Takes the particles out
/// of `ck`.
pub fn restore(
    loaded: &Loaded,
    path: &Path,
    ck: &mut checkpoint::Checkpoint,
) -> Result<Simulation, Error> {
    let setup = &loaded.setup;
    let walls = WallSet::new(setup.walls.clone());
    let b = &ck.body;
    if b.last.wall_force.len() != walls.walls.len()
        || b.last.wall_torque_model.len() != walls.walls.len()
        || b.last.energy.is_some() != setup.params.energy_audit
        || b.last
            .energy
            .as_ref()
            .is_some_and(|a| a.work_walls.len() != walls.walls.len())
        || b.particles.id.iter().any(|&i| i >= b.flow.ledger.next_id)
        || b.particles.len() as u64 + b.flow.ledger.deleted != b.flow.ledger.inserted
        || b.particles
            .material
            .iter()
            .any(|&m| m as usize >= setup.tables.materials())
    {
        return Err(input(format!(
            "checkpoint {} does not match the scenario's walls, particles, materials or output.energy_audit",
            path.display()
        )));
    }
    let digests = crate::checkpoint::mesh_digests(&walls);
    if let Some(k) = (0..walls.walls.len()).find(|&k| b.mesh_digests.get(k) != Some(&digests[k])) {
        let w = &walls.walls[k];
        let source = w.mesh.as_ref().map_or("no mesh", |m| m.source.as_str());
        return Err(input(format!(
            "checkpoint {} was taken with another mesh for wall \"{}\" than its file now holds ({source}): a run resumes only on the meshes it started with; put the original file back, or point `--mesh {}=PATH` (Python: `meshes=`) at a copy of it",
            path.display(),
            w.name,
            w.name
        )));
    }
    let mut sim = Simulation::restore(
        setup.params,
        setup.law,
        setup.tables.clone(),
        std::mem::take(&mut ck.body.particles),
        walls,
        ck.meta.step,
        &ck.body.pair_hist,
        &ck.body.wall_hist,
        &ck.body.mesh_hist,
        ck.body.last.clone(),
    );
    sim.state.flow = loaded.flow_of(&sim.state.particles);
    sim.state
        .flow
        .restore(std::mem::take(&mut ck.body.flow))
        .map_err(|e| input(format!("checkpoint {}: {e}", path.display())))?;
    Ok(sim)
}

/// The simulation saved in the checkpoint file `path`, with the scenario
/// it holds, outside any run directory (Python's `Simulation.resume`):
/// read and verified, its mesh files found where `moved` (`(wall name,
/// new path)`) says they are now, then restored by [`restore`].
pub fn open_checkpoint(
    path: &Path,
    moved: &[(String, PathBuf)],
) -> Result<(Loaded, Simulation), Error> {
    let mut ck = checkpoint::Checkpoint::read(path)
        .map_err(|e| input(format!("checkpoint {} cannot be used: {e}", path.display())))?;
    let text = super::meshes::relocate(path, &ck.body.scenario, moved)?;
    let name = format!("{}, the scenario it holds", path.display());
    let loaded = Loaded::from_text(&name, &text, &[]).map_err(|e| e.located_at(&name))?;
    let sim = restore(&loaded, path, &mut ck)?;
    Ok((loaded, sim))
}

/// The plan of a resumed run in `dir`: to `until` if given, never behind
/// the checkpoint, of at most [`super::MAX_STEPS`] steps, and (unless
/// `allow_large`) within the memory and the free space of `dir`.
fn resume_plan(
    loaded: &Loaded,
    until: Option<f64>,
    ck: &checkpoint::Checkpoint,
    dir: &Path,
    allow_large: bool,
) -> Result<Plan, Error> {
    let dt = loaded.setup.params.dt;
    let mut plan = Plan::new(loaded);
    if let Some(until) = until {
        if !until.is_finite() || until <= 0.0 {
            return Err(input(format!(
                "--until {until}: must be a positive number of seconds"
            )));
        }
        plan.total_steps = super::steps_in(until, dt).ok_or_else(|| {
            input(format!(
                "--until {until:e} s: {:.4e} steps of run.dt = {dt:?} s; a run takes at most 2^53 = {} steps",
                until / dt,
                super::MAX_STEPS
            ))
        })?;
    }
    if plan.total_steps < ck.meta.step {
        let end = crate::sim::time_of(plan.total_steps, dt);
        return Err(input(match until {
            Some(u) => format!(
                "--until {u}: the checkpoint is at t = {} s, later than that; pass a later time to go further",
                ck.meta.time
            ),
            None => format!(
                "the checkpoint is at t = {} s, past the end {end} s; pass --until to go further",
                ck.meta.time
            ),
        }));
    }
    if !allow_large && plan.total_steps > ck.meta.step {
        let e = super::estimate::remaining(loaded, ck.meta.step, &plan);
        let end = crate::sim::time_of(plan.total_steps, dt);
        let why = super::estimate::resume_refusals(loaded, &e, dir, end);
        if !why.is_empty() {
            return Err(input(why.join("\n")));
        }
    }
    Ok(plan)
}
