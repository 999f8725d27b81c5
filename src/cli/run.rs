//! `scree run` and `scree resume`: run a scenario to its duration, writing
//! the series, ParaView frames, checkpoints and summary into the output
//! directory; stop well on SIGINT/SIGTERM and on a blow-up.

use super::{ResumeArgs, RunArgs};
use crate::checkpoint::{self, Checkpoint, CheckpointError};
use crate::output::{OutputDir, OutputError, Summary};
use crate::scenario::Loaded;
use crate::sim::Simulation;
use crate::state::Particles;
use crate::walls::WallSet;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

/// Exit status of a run stopped by a blow-up.
pub const EXIT_BLOW_UP: i32 = 3;

/// Output cadence in steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Plan {
    /// Last step of the run.
    pub total_steps: u64,
    /// A series row every this many steps.
    pub series_every: u64,
    /// A frame every this many steps (0: first and last only).
    pub frame_every: u64,
}

impl Plan {
    pub fn new(loaded: &Loaded) -> Self {
        let dt = loaded.setup.params.dt;
        let o = &loaded.scenario.output;
        let steps = |t: f64| ((t / dt).round() as u64).max(1);
        Plan {
            total_steps: (loaded.setup.duration / dt).round() as u64,
            series_every: steps(o.series_interval),
            frame_every: if o.frame_interval > 0.0 {
                steps(o.frame_interval)
            } else {
                0
            },
        }
    }
}

/// Checkpoints, stop requests and blow-up checks of a run (see docs/checkpoints.md).
#[derive(Clone, Debug)]
pub struct Control {
    /// `DIR/checkpoints`; `None`: no checkpoints are written.
    pub checkpoint_dir: Option<PathBuf>,
    /// A checkpoint every this many steps (0: none by step count).
    pub checkpoint_every: u64,
    /// A checkpoint after this many wall-clock seconds since the last (0: never).
    pub checkpoint_wall: f64,
    /// Regular checkpoints kept.
    pub keep: usize,
    /// The resolved scenario text stored in (and hashed into) checkpoints.
    pub scenario: String,
    /// Stop when an overlap exceeds this fraction of the smaller radius.
    pub max_overlap_ratio: f64,
    /// Undamped run: the relative energy growth that stops it; `None` when damped.
    pub energy_growth: Option<f64>,
    /// Scan positions and velocities every this many steps.
    pub scan_interval: u64,
    /// Set by a signal handler to the signal number; checked every step.
    pub stop: Option<Arc<AtomicUsize>>,
    /// The time-step numbers for a blow-up message.
    pub dt_note: String,
}

impl Default for Control {
    fn default() -> Self {
        Control {
            checkpoint_dir: None,
            checkpoint_every: 0,
            checkpoint_wall: 0.0,
            keep: 2,
            scenario: String::new(),
            max_overlap_ratio: 0.5,
            energy_growth: None,
            scan_interval: 16,
            stop: None,
            dt_note: String::new(),
        }
    }
}

/// How a run loop ended without error.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Reached the plan's last step.
    Finished,
    /// Stopped by this signal after a checkpoint at the current step.
    Interrupted { signal: i32 },
}

/// Why a run loop stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// Writing an output or checkpoint failed.
    Output(String),
    /// The state became unphysical; the message names step, time, particles and cause.
    BlowUp(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Output(m) | Failure::BlowUp(m) => write!(f, "{m}"),
        }
    }
}

/// The state kept for blow-up detection: energy baseline and the last
/// scanned-good particles.
struct Monitor {
    e0: Option<f64>,
    scale: f64,
    good: Particles,
    good_step: u64,
    last_frame_step: Option<u64>,
}

/// Steps `sim` to `plan.total_steps` with outputs, checkpoints (on the
/// control's cadence, at a stop request and at the end), and blow-up
/// checks: every step the last evaluation's largest overlap ratio (a
/// scalar the force pass computes anyway); every `scan_interval` steps and
/// before every output a scan of positions and velocities for non-finite
/// values; in an undamped run, the mechanical energy at every series row.
pub fn advance_with(
    sim: &mut Simulation,
    plan: Plan,
    out: &mut OutputDir,
    ctl: &Control,
    mut progress: impl FnMut(&Simulation),
) -> Result<Outcome, Failure> {
    let err = |e: OutputError| Failure::Output(e.to_string());
    let mut mon = Monitor {
        e0: None,
        scale: 0.0,
        good: sim.particles.clone(),
        good_step: sim.step,
        last_frame_step: None,
    };
    if sim.step == 0 {
        check(sim, ctl, &mut mon, true, true).map_err(|m| blow_up(sim, out, ctl, &mon, m))?;
        out.write_series_row(sim).map_err(err)?;
        out.write_frame(sim).map_err(err)?;
        mon.last_frame_step = Some(0);
    }
    let mut since = Instant::now();
    let scan = ctl.scan_interval.max(1);
    let mut stop = None;
    // one span of steps (each force pass drifts the next step ahead, the
    // same bits as single steps), the outputs and checks after every step
    sim.steps_while(plan.total_steps.saturating_sub(sim.step), |sim| {
        let s = sim.step;
        let after = (|| {
            let series_now = s.is_multiple_of(plan.series_every) || s == plan.total_steps;
            let frame_now = (plan.frame_every > 0 && s.is_multiple_of(plan.frame_every))
                || s == plan.total_steps;
            let full = s.is_multiple_of(scan) || series_now || frame_now;
            check(sim, ctl, &mut mon, full, series_now)
                .map_err(|m| blow_up(sim, out, ctl, &mon, m))?;
            if series_now {
                out.write_series_row(sim).map_err(err)?;
            }
            if frame_now {
                out.write_frame(sim).map_err(err)?;
                mon.last_frame_step = Some(s);
            }
            if s.is_multiple_of(64) {
                progress(sim);
            }
            let by_step = ctl.checkpoint_every > 0 && s.is_multiple_of(ctl.checkpoint_every);
            let by_wall = ctl.checkpoint_wall > 0.0
                && s.is_multiple_of(64)
                && since.elapsed().as_secs_f64() >= ctl.checkpoint_wall;
            let signal = ctl
                .stop
                .as_ref()
                .map_or(0, |f| f.load(Ordering::Relaxed) as i32);
            if by_step || by_wall || signal != 0 || s == plan.total_steps {
                write_checkpoint(sim, out, ctl)?;
                since = Instant::now();
            }
            if signal != 0 {
                return Ok(Some(Outcome::Interrupted { signal }));
            }
            Ok(None)
        })();
        match after {
            Ok(None) => true,
            done => {
                stop = done.transpose();
                false
            }
        }
    });
    if let Some(done) = stop {
        return done;
    }
    if let Some(dir) = &ctl.checkpoint_dir
        && sim.step == plan.total_steps
        && !dir.join(checkpoint::file_name(sim.step)).is_file()
    {
        write_checkpoint(sim, out, ctl)?;
    }
    Ok(Outcome::Finished)
}

fn write_checkpoint(sim: &Simulation, out: &OutputDir, ctl: &Control) -> Result<(), Failure> {
    let Some(dir) = &ctl.checkpoint_dir else {
        return Ok(());
    };
    let snap = checkpoint::Snapshot::of(sim, out.state(), &ctl.scenario);
    checkpoint::write_rotating(dir, &snap, ctl.keep)
        .map(|_| ())
        .map_err(|e| {
            Failure::Output(format!(
                "cannot write checkpoint {}: {e} (older checkpoints are untouched)",
                dir.join(checkpoint::file_name(sim.step)).display()
            ))
        })
}

/// The blow-up checks; `full` adds the array scan, `energy` the energy balance.
fn check(
    sim: &Simulation,
    ctl: &Control,
    mon: &mut Monitor,
    full: bool,
    energy: bool,
) -> Result<(), String> {
    let r = sim.max_overlap_ratio;
    if r.is_nan() || r > ctl.max_overlap_ratio {
        return Err(format!(
            "overlap of {r:.4} times the smaller radius (limit checks.max_overlap_ratio = {}): {}",
            ctl.max_overlap_ratio,
            worst_overlap(sim)
        ));
    }
    if !full {
        return Ok(());
    }
    let p = &sim.particles;
    let bad: Vec<usize> = (0..p.len())
        .filter(|&k| !(p.x[k].is_finite() && p.v[k].is_finite() && p.w[k].is_finite()))
        .collect();
    if !bad.is_empty() {
        let list: Vec<String> = bad
            .iter()
            .take(5)
            .map(|&k| {
                format!(
                    "particle {} at {:?} with velocity {:?}",
                    p.id[k],
                    p.x[k].to_array(),
                    p.v[k].to_array()
                )
            })
            .collect();
        return Err(format!(
            "non-finite position or velocity of {} particle(s): {}",
            bad.len(),
            list.join("; ")
        ));
    }
    if energy && let Some(limit) = ctl.energy_growth {
        let kin = p.kinetic_translational() + p.kinetic_rotational();
        let spring = sim.spring_energy();
        let g = sim.params.gravity;
        let pot: f64 = p.x.iter().zip(&p.mass).map(|(x, m)| -m * g.dot(*x)).sum();
        let e = kin + spring + pot;
        mon.scale = mon.scale.max(kin + spring);
        let e0 = *mon.e0.get_or_insert(e);
        if e - e0 > limit * mon.scale && mon.scale > 0.0 {
            return Err(format!(
                "the energy of this undamped run grew by {:.4e} J from {e0:.4e} J, more than checks.energy_growth = {limit} of the largest kinetic + spring energy {:.4e} J",
                e - e0,
                mon.scale
            ));
        }
    }
    // the inspection snapshot is kept at series rows only: a copy of every
    // particle each scan would cost O(N) memory traffic every few steps
    if energy {
        mon.good.clone_from(&sim.particles);
        mon.good_step = sim.step;
    }
    Ok(())
}

/// The deepest contact of the last evaluation, described with ids and positions.
fn worst_overlap(sim: &Simulation) -> String {
    let p = &sim.particles;
    let mut best = (f64::NEG_INFINITY, String::new());
    for pr in &sim.nl.pairs {
        let (a, b) = (pr[0] as usize, pr[1] as usize);
        let d = p.radius[a] + p.radius[b] - (p.x[b] - p.x[a]).length();
        let r = d / p.radius[a].min(p.radius[b]);
        if r > best.0 || r.is_nan() {
            best = (
                r,
                format!(
                    "particles {} at {:?} and {} at {:?}",
                    p.id[a],
                    p.x[a].to_array(),
                    p.id[b],
                    p.x[b].to_array()
                ),
            );
        }
    }
    for c in &sim.nl.walls {
        let k = c.particle as usize;
        let s = &sim.walls.surfaces[c.surface as usize];
        if let Some(hit) = s.shape.hit(p.x[k], p.radius[k], 0.0).filter(|_| s.active) {
            let r = hit.overlap / p.radius[k];
            if r > best.0 {
                let wall = &sim.walls.walls[s.wall as usize].name;
                best = (
                    r,
                    format!(
                        "particle {} at {:?} against wall `{wall}`{}",
                        p.id[k],
                        p.x[k].to_array(),
                        if sim.step <= 10 {
                            " (so early that the particle was probably inserted inside or behind the wall)"
                        } else {
                            ""
                        }
                    ),
                );
            }
        }
    }
    best.1
}

/// Writes the last good frame and an inspection checkpoint; builds the message.
fn blow_up(
    sim: &Simulation,
    out: &mut OutputDir,
    ctl: &Control,
    mon: &Monitor,
    what: String,
) -> Failure {
    let mut notes = Vec::new();
    if mon.last_frame_step != Some(mon.good_step) {
        let t = crate::sim::time_of(mon.good_step, sim.params.dt);
        let mut walls = WallSet::new(sim.walls.walls.clone());
        walls.update(t);
        match out.write_frame_of(t, &mon.good, &walls) {
            Ok(()) => notes.push(format!(
                "the last good state (step {}, t = {t} s) is frame {}",
                mon.good_step,
                out.frames_written() - 1
            )),
            Err(e) => notes.push(format!("could not write the last good frame: {e}")),
        }
    }
    if let Some(dir) = &ctl.checkpoint_dir {
        let path = dir.join(format!("blowup-{:012}.bin", sim.step));
        let snap = checkpoint::Snapshot::of(sim, out.state(), &ctl.scenario);
        let r = std::fs::create_dir_all(dir).and_then(|_| snap.save(&path));
        match r {
            Ok(()) => notes.push(format!(
                "the state at detection is in {} for inspection",
                path.display()
            )),
            Err(e) => notes.push(format!("could not write {}: {e}", path.display())),
        }
    }
    Failure::BlowUp(format!(
        "blow-up at step {} (t = {} s): {what}. Likely cause: {}. {}",
        sim.step,
        sim.time(),
        if ctl.dt_note.is_empty() {
            "dt too large for the stiffness and the smallest mass".to_string()
        } else {
            ctl.dt_note.clone()
        },
        notes.join("; ")
    ))
}

/// The numbers behind "dt too large" for a blow-up message.
fn dt_note(loaded: &Loaded, sim: &Simulation) -> String {
    let p = &sim.particles;
    let mmin = p.mass.iter().cloned().fold(f64::INFINITY, f64::min);
    let d = crate::scenario::derived::derive(
        &loaded.setup,
        p,
        loaded.scenario.run.max_dt_fraction,
        loaded.scenario.run.reference_speed,
    );
    let stiff = match loaded.setup.law.normal {
        crate::contact::NormalModel::Hooke => format!("k_n = {} N/m", sim.pp.kn),
        crate::contact::NormalModel::Hertz => format!("E* = {:.4e} Pa", sim.pp.e_star),
    };
    format!(
        "dt too large: dt = {} s is {:.3} of the critical time {:.4e} s ({stiff}, smallest mass {mmin:.4e} kg); \
         keep dt below {:.4e} s (run.max_dt_fraction = {}); or a particle inserted inside a wall",
        sim.params.dt,
        d.dt_fraction,
        d.critical_time,
        d.dt_max,
        loaded.scenario.run.max_dt_fraction
    )
}

/// Installs SIGINT/SIGTERM handlers that set `flag` to the signal number; a
/// second signal ends the process at once (exit 128 + signal).
fn install_signals() -> Option<Arc<AtomicUsize>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = Arc::new(AtomicUsize::new(0));
    let armed = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&armed))
            .ok()?;
        signal_hook::flag::register(sig, Arc::clone(&armed)).ok()?;
        signal_hook::flag::register_usize(sig, Arc::clone(&flag), sig as usize).ok()?;
    }
    Some(flag)
}

/// What `run` and `resume` share: the stepping, the report and the exit status.
struct Job<'a> {
    loaded: &'a Loaded,
    dir: &'a Path,
    threads: Option<usize>,
    quiet: bool,
    plan: Plan,
    scenario_text: String,
}

/// The control of a run writing into `dir`: checkpoints on the scenario's
/// cadence, the blow-up checks, and SIGINT/SIGTERM handling.
pub fn control_for(loaded: &Loaded, dir: &Path, scenario_text: &str, sim: &Simulation) -> Control {
    let s = &loaded.scenario;
    let dt = loaded.setup.params.dt;
    let c = &s.contact;
    // a turning wall does work on the particles: energy is then not conserved
    let undamped = [&c.pp, &c.wp].iter().all(|k| {
        k.restitution == 1.0 && k.mu_s == 0.0 && k.mu_r == 0.0 && k.mu_t == 0.0 && k.mu_v == 0.0
    }) && s.walls.iter().all(|w| w.rotation.is_none());
    Control {
        checkpoint_dir: Some(checkpoint::dir_of(dir)),
        checkpoint_every: if s.checkpoint.interval > 0.0 {
            ((s.checkpoint.interval / dt).round() as u64).max(1)
        } else {
            0
        },
        checkpoint_wall: s.checkpoint.wall_interval,
        keep: s.checkpoint.keep as usize,
        scenario: scenario_text.to_string(),
        max_overlap_ratio: s.checks.max_overlap_ratio,
        energy_growth: undamped.then_some(s.checks.energy_growth),
        scan_interval: s.checks.scan_interval,
        stop: install_signals(),
        dt_note: dt_note(loaded, sim),
    }
}

impl Job<'_> {
    fn control(&self, sim: &Simulation) -> Control {
        control_for(self.loaded, self.dir, &self.scenario_text, sim)
    }

    fn go(&self, sim: &mut Simulation, out: &mut OutputDir) -> i32 {
        let pool = match rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads.unwrap_or(0))
            .build()
        {
            Ok(p) => p,
            Err(e) => {
                eprintln!(
                    "error: cannot start {} threads: {e}",
                    self.threads.unwrap_or(0)
                );
                return 1;
            }
        };
        let threads = pool.current_num_threads();
        let plan = self.plan;
        let duration = crate::sim::time_of(plan.total_steps, sim.params.dt);
        if !self.quiet {
            eprintln!(
                "running {} particles from step {} to {} ({} s) on {threads} thread(s) into {}",
                sim.particles.len(),
                sim.step,
                plan.total_steps,
                duration,
                self.dir.display()
            );
        }
        let ctl = self.control(sim);
        let bar = ProgressBar::new(plan.total_steps);
        if self.quiet || !std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        }
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30} t = {msg} | {elapsed_precise} elapsed, ETA {eta_precise}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        let n = sim.particles.len() as f64;
        let start_step = sim.step;
        let t0 = Instant::now();
        let result = pool.install(|| {
            advance_with(sim, plan, out, &ctl, |sim| {
                let rate =
                    (sim.step - start_step) as f64 * n / t0.elapsed().as_secs_f64().max(1e-9);
                bar.set_position(sim.step);
                bar.set_message(format!(
                    "{:.4} s of {} s | {:.3e} particle-steps/s",
                    sim.time(),
                    duration,
                    rate
                ));
            })
        });
        bar.finish_and_clear();
        let wall = t0.elapsed().as_secs_f64();
        match result {
            Err(Failure::Output(e)) => {
                eprintln!("error: {e}");
                return 1;
            }
            Err(Failure::BlowUp(e)) => {
                eprintln!("error: {e}");
                return EXIT_BLOW_UP;
            }
            Ok(Outcome::Interrupted { signal }) => {
                let name = if signal == signal_hook::consts::SIGINT {
                    "SIGINT"
                } else {
                    "SIGTERM"
                };
                eprintln!(
                    "stopped by {name} at step {} (t = {} s); checkpoint written to {}; continue with: scree resume {}",
                    sim.step,
                    sim.time(),
                    checkpoint::dir_of(self.dir)
                        .join(checkpoint::file_name(sim.step))
                        .display(),
                    self.dir.display()
                );
                return 128 + signal;
            }
            Ok(Outcome::Finished) => {}
        }
        let scenario =
            serde_json::to_value(&self.loaded.resolved).unwrap_or(serde_json::Value::Null);
        let summary = Summary::new(
            sim.particles.len(),
            sim.step - start_step,
            sim.time(),
            wall,
            threads,
            scenario,
        );
        if let Err(e) = out.write_summary(&summary) {
            eprintln!("error: {e}");
            return 1;
        }
        if !self.quiet {
            eprintln!(
                "done: {} steps in {:.1} s, {:.3e} particle-steps/s; results in {}",
                summary.steps,
                wall,
                summary.particle_steps_per_second,
                self.dir.display()
            );
        }
        0
    }
}

/// The resolved scenario as the TOML text stored in `DIR/scenario.toml` and checkpoints.
pub fn scenario_text(loaded: &Loaded) -> String {
    toml::to_string(&loaded.resolved).unwrap_or_default()
}

pub fn run(a: &RunArgs) -> i32 {
    let loaded = match Loaded::from_file(&a.scenario.scenario, &a.scenario.set) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let mut prep = match loaded.prepare() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let mut out =
        match OutputDir::create(&a.out, a.force, loaded.scenario.output.plane_display_half) {
            Ok(o) => o,
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        };
    let text = scenario_text(&loaded);
    if let Err(e) = out.write_scenario(&text) {
        eprintln!("error: {e}");
        return 2;
    }
    if !a.quiet {
        for (k, r) in prep.reports.iter().enumerate() {
            eprintln!(
                "particles[{k}]: placed {} particles, {:.4} kg",
                r.placed, r.mass
            );
        }
        if let Some(w) = &prep.dt_warning {
            eprintln!("warning: run.dt: {w}");
        }
    }
    let job = Job {
        loaded: &loaded,
        dir: &a.out,
        threads: a.threads,
        quiet: a.quiet,
        plan: Plan::new(&loaded),
        scenario_text: text,
    };
    job.go(&mut prep.sim, &mut out)
}

/// Picks and verifies the checkpoint to resume from; on damage names the
/// newest valid older one.
fn pick_checkpoint(dir: &Path, from: Option<&Path>) -> Result<(PathBuf, Checkpoint), String> {
    let cdir = checkpoint::dir_of(dir);
    let path = match from {
        Some(f) if f.components().count() == 1 && !f.exists() => cdir.join(f),
        Some(f) => f.to_path_buf(),
        None => match checkpoint::list(&cdir).first() {
            Some((_, p)) => p.clone(),
            None => {
                return Err(format!(
                    "no checkpoint in {} (checkpoint-<step>.bin); nothing to resume",
                    cdir.display()
                ));
            }
        },
    };
    match Checkpoint::read(&path) {
        Ok(ck) => Ok((path, ck)),
        Err(e @ CheckpointError::Damaged(_)) | Err(e @ CheckpointError::Io(_)) => {
            let older = checkpoint::list(&cdir)
                .into_iter()
                .filter(|(_, p)| *p != path)
                .find(|(_, p)| Checkpoint::read(p).is_ok());
            let offer = match older {
                Some((step, p)) => format!(
                    "; the older checkpoint {} (step {step}) is valid: resume from it with `scree resume {} --from {}`",
                    p.display(),
                    dir.display(),
                    p.file_name().unwrap_or_default().to_string_lossy()
                ),
                None => "; no older valid checkpoint".to_string(),
            };
            Err(format!(
                "checkpoint {} cannot be used: {e}{offer}",
                path.display()
            ))
        }
        Err(e) => Err(format!("checkpoint {} cannot be used: {e}", path.display())),
    }
}

pub fn resume(a: &ResumeArgs) -> i32 {
    let spath = a.dir.join("scenario.toml");
    let text = match std::fs::read_to_string(&spath) {
        Ok(t) => t,
        Err(e) => {
            eprintln!(
                "error: cannot read {}: {e} (is {} a scree run directory?)",
                spath.display(),
                a.dir.display()
            );
            return 2;
        }
    };
    let loaded = match Loaded::from_text(&spath.display().to_string(), &text, &[]) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let (path, mut ck) = match pick_checkpoint(&a.dir, a.from.as_deref()) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    if let Err(e) = ck.check_scenario(&text) {
        eprintln!(
            "error: checkpoint {} does not belong to {}: {e}",
            path.display(),
            spath.display()
        );
        return 2;
    }
    let setup = &loaded.setup;
    let mut plan = Plan::new(&loaded);
    if let Some(until) = a.until {
        if !until.is_finite() || until <= 0.0 {
            eprintln!("error: --until {until}: must be a positive number of seconds");
            return 2;
        }
        plan.total_steps = (until / setup.params.dt).round() as u64;
    }
    if plan.total_steps < ck.meta.step {
        eprintln!(
            "error: the checkpoint is at t = {} s, past the end {} s; pass --until to go further",
            ck.meta.time,
            crate::sim::time_of(plan.total_steps, setup.params.dt)
        );
        return 2;
    }
    let walls = WallSet::new(setup.walls.clone());
    if ck.body.last.wall_force.len() != walls.walls.len()
        || ck
            .body
            .particles
            .id
            .iter()
            .any(|&i| i as usize >= ck.body.particles.len())
    {
        eprintln!(
            "error: checkpoint {} does not match the scenario's walls or particles",
            path.display()
        );
        return 2;
    }
    let mut sim = Simulation::restore(
        setup.params,
        setup.law,
        setup.pp,
        setup.wp,
        std::mem::take(&mut ck.body.particles),
        walls,
        ck.meta.step,
        &ck.body.pair_hist,
        &ck.body.wall_hist,
        ck.body.last.clone(),
    );
    let names: Vec<&str> = setup.walls.iter().map(|w| w.name.as_str()).collect();
    let mut out = match OutputDir::resume(
        &a.dir,
        loaded.scenario.output.plane_display_half,
        &ck.body.outputs,
        &names,
    ) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    if !a.quiet {
        eprintln!(
            "resuming from {} (step {}, t = {} s)",
            path.display(),
            ck.meta.step,
            ck.meta.time
        );
    }
    let job = Job {
        loaded: &loaded,
        dir: &a.dir,
        threads: a.threads,
        quiet: a.quiet,
        plan,
        scenario_text: text,
    };
    job.go(&mut sim, &mut out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An undamped, frictionless box: the energy check accepts the run as it
    /// is and stops it once its mechanical energy grows by more than the limit.
    #[test]
    fn energy_growth_in_an_undamped_run_is_a_blow_up() {
        let text = r#"[run]
duration = 0.1
dt = 1e-5
[contact]
kn = 1e4
ks = 3e3
[contact.pp]
restitution = 1.0
[contact.wp]
restitution = 1.0
[[particles]]
count = 30
density = 2500.0
radius = { distribution = "fixed", value = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.0], max = [0.06, 0.06, 0.06] }
[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;
        let loaded = Loaded::from_text("s.toml", text, &[]).unwrap();
        let mut sim = loaded.prepare().unwrap().sim;
        let ctl = Control {
            energy_growth: Some(0.05),
            ..Control::default()
        };
        let mut mon = Monitor {
            e0: None,
            scale: 0.0,
            good: sim.particles.clone(),
            good_step: 0,
            last_frame_step: None,
        };
        for _ in 0..2000 {
            sim.step();
        }
        check(&sim, &ctl, &mut mon, true, true).expect("baseline");
        for _ in 0..2000 {
            sim.step();
        }
        // free fall and elastic bounces conserve kinetic + spring + potential energy
        check(&sim, &ctl, &mut mon, true, true).expect("conserved within 5 %");
        assert_eq!(mon.good_step, 4000, "snapshot taken at the passing check");
        // 20 % more speed: the kinetic energy grows by 44 %
        for v in sim.particles.v.iter_mut() {
            *v *= 1.2;
        }
        let e = check(&sim, &ctl, &mut mon, true, true).unwrap_err();
        assert!(e.contains("energy of this undamped run grew"), "{e}");
        assert_eq!(mon.good_step, 4000, "the last good state is kept");
    }
}
