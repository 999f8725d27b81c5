//! The runs of the paper's model matrix for one case, as parallel jobs
//! (`scree reproduce`, Python's `scree.reproduce`).
//!
//! Each combination is a full run directory `OUT/<name>/` made by the run
//! driver ([`Run`]), so that every combination can be inspected and
//! resumed; every job steps its own simulation in its own one-thread
//! rayon pool, so the results do not depend on the number of jobs.

use super::{CASES, Combo, Outcome, combo_sets, combos};
use crate::driver::{self, Run, lock};
use crate::error::{Error, failed, input};
use crate::scenario::{Loaded, ScenarioErrors};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What a reproduction runs: the arguments of `scree reproduce`.
#[derive(Clone, Debug, Default)]
pub struct MatrixOptions {
    /// The case: `drum-60`, `drum-100`, `ledge` or `furnace`.
    pub case: String,
    /// The directory of the run directories and the report.
    pub out: PathBuf,
    /// Simulated seconds per combination; `None`: the scenario's.
    pub duration: Option<f64>,
    /// Combinations run at once (at least 1; default 1).
    pub jobs: Option<usize>,
    /// `KEY=VALUE` overrides for every combination.
    pub set: Vec<String>,
    /// A scenario file instead of the built-in `scenarios/CASE.toml`.
    pub scenario: Option<PathBuf>,
    /// Run nothing: open the run directories already in `out`.
    pub report_only: bool,
    /// Replace scree's own files in existing run directories.
    pub force: bool,
    /// Tell no progress (notes about runs still going are told anyway).
    pub quiet: bool,
}

/// One combination to run, with its scenario and run directory.
pub struct Job {
    /// The combination.
    pub combo: Combo,
    /// The case's scenario with the user's and the combination's overrides.
    pub loaded: Loaded,
    /// `OUT/<combination name>`.
    pub dir: PathBuf,
}

/// A case's matrix: its scenario with the user's overrides, and one job
/// per combination.
pub struct Matrix {
    /// The case's scenario with the user's overrides.
    pub base: Loaded,
    /// The combinations, in the paper's figure order.
    pub jobs: Vec<Job>,
}

impl Matrix {
    /// The matrix of `o.case`, every combination's scenario loaded and
    /// checked (a problem is located with the combination's name).
    pub fn load(o: &MatrixOptions) -> Result<Matrix, Error> {
        let Some(builtin) = CASES.iter().find(|c| c.0 == o.case) else {
            return Err(input(format!(
                "unknown case `{}`; allowed: drum-60, drum-100, ledge, furnace",
                o.case
            )));
        };
        let (name, text) = match &o.scenario {
            Some(p) => match crate::files::read_text(p, crate::files::SCENARIO_CAP) {
                Ok(t) => (p.display().to_string(), t),
                Err(source) => {
                    return Err(Error::Io {
                        action: "read",
                        path: p.clone(),
                        source,
                    });
                }
            },
            None => (
                format!("scenarios/{}.toml (built in)", builtin.0),
                builtin.1.to_string(),
            ),
        };
        let mut user_sets = o.set.clone();
        if let Some(d) = o.duration {
            user_sets.push(format!("run.duration={d:?}"));
        }
        let base = Loaded::from_text(&name, &text, &user_sets)?;
        let mut jobs = Vec::new();
        for c in combos(&o.case) {
            let mut sets = user_sets.clone();
            sets.extend(combo_sets(&base, &c));
            let loaded = Loaded::from_text(&name, &text, &sets).map_err(|e| named(&c.name, e))?;
            jobs.push(Job {
                dir: o.out.join(&c.name),
                combo: c,
                loaded,
            });
        }
        Ok(Matrix { base, jobs })
    }
}

/// The scenario errors of one combination, each located with its name.
fn named(name: &str, e: ScenarioErrors) -> Error {
    Error::Scenario(e.in_job(name))
}

/// Runs the matrix `m` of `o` (unless `o.report_only`) and returns the
/// analysed outcome of every combination, in order. Refuses a non-empty
/// `o.out` unless `o.force`. Progress and notes go to `log`, a line each.
/// `stop`: a flag that, set to a signal number, stops every job after a
/// checkpoint, for a caller that owns the process's signals; `None`: the
/// jobs install SIGINT/SIGTERM handlers, as `scree run` does.
pub fn run_matrix(
    o: &MatrixOptions,
    m: &Matrix,
    stop: Option<Arc<AtomicUsize>>,
    log: &(dyn Fn(&str) + Sync),
) -> Result<Vec<Outcome>, Error> {
    let mut walls = vec![f64::NAN; m.jobs.len()];
    if !o.report_only {
        if let Ok(mut d) = std::fs::read_dir(&o.out)
            && d.next().is_some()
            && !o.force
        {
            return Err(input(format!(
                "output directory {} already exists and is not empty; pass --force to replace the runs in it, or --report-only to redo only the report",
                o.out.display()
            )));
        }
        walls = run_all(o, m, stop.as_ref(), log)?;
    } else {
        for job in &m.jobs {
            if let Some(h) = lock::holder(&job.dir) {
                log(&format!(
                    "note: the run in {} is still going ({h}); the report is of its outputs so far",
                    job.dir.display()
                ));
            }
        }
    }
    m.jobs
        .iter()
        .zip(walls)
        .map(|(job, wall)| Outcome::open(&job.combo, &job.dir, wall))
        .collect::<Result<Vec<_>, _>>()
        .map_err(failed)
}

/// Runs the jobs, `o.jobs` at once; returns the wall seconds of each.
fn run_all(
    o: &MatrixOptions,
    m: &Matrix,
    stop: Option<&Arc<AtomicUsize>>,
    log: &(dyn Fn(&str) + Sync),
) -> Result<Vec<f64>, Error> {
    let jobs = &m.jobs;
    let n_jobs = o.jobs.unwrap_or(1).clamp(1, jobs.len());
    if !o.quiet {
        log(&format!(
            "reproducing {} ({} combinations, {} s simulated each) with {n_jobs} job(s) into {}",
            o.case,
            jobs.len(),
            m.base.setup.duration,
            o.out.display()
        ));
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<f64, Error>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..n_jobs {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    if k >= jobs.len() {
                        break;
                    }
                    let name = &jobs[k].combo.name;
                    if !o.quiet {
                        log(&format!("[{name}] started"));
                    }
                    let r = run_job(&jobs[k], o, stop, log);
                    if !o.quiet {
                        match &r {
                            Ok(w) => log(&format!("[{name}] done in {w:.1} s")),
                            Err(e) => log(&format!("[{name}] failed: {e}")),
                        }
                    }
                    results.lock().expect("no panics while held")[k] = Some(r);
                }
            });
        }
    });
    let results = results.into_inner().expect("threads joined");
    let mut walls = Vec::new();
    let mut failures = Vec::new();
    for (job, r) in jobs.iter().zip(results) {
        match r {
            Some(Ok(w)) => walls.push(w),
            Some(Err(e)) => failures.push((job.combo.name.clone(), e)),
            None => failures.push((job.combo.name.clone(), failed("did not run"))),
        }
    }
    if failures.is_empty() {
        Ok(walls)
    } else {
        Err(Error::Jobs(failures))
    }
}

/// Runs one combination into its directory; returns the wall seconds.
fn run_job(
    job: &Job,
    o: &MatrixOptions,
    stop: Option<&Arc<AtomicUsize>>,
    log: &(dyn Fn(&str) + Sync),
) -> Result<f64, Error> {
    let prep = job.loaded.prepare()?;
    // the same machinery as `scree run`: scenario.toml, checkpoints, blow-up
    // checks, so that every combination can be inspected and resumed
    let mut run = Run::create(job.loaded.clone(), prep.sim, &job.dir, o.force)?;
    let pool = driver::pool(Some(1))?;
    let t0 = Instant::now();
    let mut last = Instant::now();
    let name = &job.combo.name;
    let duration = job.loaded.setup.duration;
    let quiet = o.quiet;
    let progress = |sim: &crate::sim::Simulation| {
        if !quiet && last.elapsed().as_secs_f64() > 30.0 {
            last = Instant::now();
            log(&format!(
                "[{name}] t = {:.3} s of {duration} s ({:.0} s elapsed)",
                sim.time(),
                t0.elapsed().as_secs_f64()
            ));
        }
    };
    let done = match stop {
        None => run.advance(&pool, progress),
        Some(flag) => {
            let mut ctl =
                driver::control_unsignalled(&run.loaded, &run.dir, &run.scenario_text, &run.sim);
            ctl.stop = Some(Arc::clone(flag));
            run.advance_under(&pool, &ctl, progress)
        }
    };
    // an interruption names this combination's directory, which the
    // caller says how to continue
    done.map(|f| f.wall_seconds)
}
