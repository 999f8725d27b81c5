//! `scree reproduce`: the paper's model matrix for one case, run as
//! parallel jobs, then the report of [`crate::analysis::paper`].
//!
//! Each combination is a full run directory `DIR/<name>/` made by the
//! driver of `scree run` ([`Run`]); every job steps its own simulation in
//! its own one-thread rayon pool, so the results do not depend on `--jobs`.

use super::ReproduceArgs;
use crate::analysis::paper::{self, CASES, Combo, Outcome, Report};
use crate::driver::{self, Run, lock};
use crate::error::{Error, failed, input};
use crate::scenario::{Loaded, ScenarioErrors};
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

struct Job {
    combo: Combo,
    loaded: Loaded,
    dir: PathBuf,
}

pub fn reproduce(a: &ReproduceArgs) -> Result<(), Error> {
    if let Some(n) = a.jobs {
        crate::driver::check_threads(n, "--jobs")?;
    }
    let (base, jobs) = load_jobs(a)?;
    let mut walls = vec![f64::NAN; jobs.len()];
    if !a.report_only {
        if let Ok(mut d) = std::fs::read_dir(&a.out)
            && d.next().is_some()
            && !a.force
        {
            return Err(input(format!(
                "output directory {} already exists and is not empty; pass --force to replace the runs in it, or --report-only to redo only the report",
                a.out.display()
            )));
        }
        walls = run_all(a, &base, &jobs)?;
    } else {
        for job in &jobs {
            if let Some(h) = lock::holder(&job.dir) {
                eprintln!(
                    "note: the run in {} is still going ({h}); the report is of its outputs so far",
                    job.dir.display()
                );
            }
        }
    }
    let outcomes = jobs
        .iter()
        .zip(walls)
        .map(|(job, wall)| Outcome::open(&job.combo, &job.dir, wall))
        .collect::<Result<Vec<_>, _>>()?;
    let report = Report {
        case: &a.case,
        out: &a.out,
        duration: base.setup.duration,
        overrides: &a.set,
        times: &a.times,
    };
    paper::write_report(&report, &outcomes)?;
    if !a.quiet {
        eprintln!("report: {}", a.out.join("report.md").display());
    }
    Ok(())
}

/// The case's scenario with the user's overrides, and one job per combination.
fn load_jobs(a: &ReproduceArgs) -> Result<(Loaded, Vec<Job>), Error> {
    let Some(builtin) = CASES.iter().find(|c| c.0 == a.case) else {
        return Err(input(format!(
            "unknown case `{}`; allowed: drum-60, drum-100, ledge",
            a.case
        )));
    };
    let (name, text) = match &a.scenario {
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
    let mut user_sets = a.set.clone();
    if let Some(d) = a.duration {
        user_sets.push(format!("run.duration={d:?}"));
    }
    let base = Loaded::from_text(&name, &text, &user_sets)?;
    let mut jobs = Vec::new();
    for c in paper::combos(&a.case) {
        let mut sets = user_sets.clone();
        sets.extend(paper::combo_sets(&base, &c));
        let loaded = Loaded::from_text(&name, &text, &sets).map_err(|e| named(&c.name, e))?;
        jobs.push(Job {
            dir: a.out.join(&c.name),
            combo: c,
            loaded,
        });
    }
    Ok((base, jobs))
}

/// The scenario errors of one combination, each located with its name.
fn named(name: &str, e: ScenarioErrors) -> Error {
    Error::Scenario(e.in_job(name))
}

/// Runs the jobs, `--jobs` at once; returns the wall seconds of each.
fn run_all(a: &ReproduceArgs, base: &Loaded, jobs: &[Job]) -> Result<Vec<f64>, Error> {
    let n_jobs = a.jobs.unwrap_or(1).clamp(1, jobs.len());
    if !a.quiet {
        eprintln!(
            "reproducing {} ({} combinations, {} s simulated each) with {n_jobs} job(s) into {}",
            a.case,
            jobs.len(),
            base.setup.duration,
            a.out.display()
        );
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
                    if !a.quiet {
                        eprintln!("[{name}] started");
                    }
                    let r = run_job(&jobs[k], a.force, a.quiet);
                    if !a.quiet {
                        match &r {
                            Ok(w) => eprintln!("[{name}] done in {w:.1} s"),
                            Err(e) => eprintln!("[{name}] failed: {e}"),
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
fn run_job(job: &Job, force: bool, quiet: bool) -> Result<f64, Error> {
    let prep = job.loaded.prepare()?;
    // the same machinery as `scree run`: scenario.toml, checkpoints, blow-up
    // checks, so that every combination can be inspected and resumed
    let mut run = Run::create(job.loaded.clone(), prep.sim, &job.dir, force)?;
    let pool = driver::pool(Some(1))?;
    let t0 = Instant::now();
    let mut last = Instant::now();
    let name = &job.combo.name;
    let duration = job.loaded.setup.duration;
    let done = run.advance(&pool, |sim| {
        if !quiet && last.elapsed().as_secs_f64() > 30.0 {
            last = Instant::now();
            eprintln!(
                "[{name}] t = {:.3} s of {duration} s ({:.0} s elapsed)",
                sim.time(),
                t0.elapsed().as_secs_f64()
            );
        }
    });
    match done {
        Ok(f) => Ok(f.wall_seconds),
        Err(Error::Interrupted { .. }) => Err(failed(format!(
            "interrupted; continue this combination with: scree resume {}",
            job.dir.display()
        ))),
        Err(e) => Err(e),
    }
}
