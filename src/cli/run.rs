//! `scree run` and `scree resume`: the arguments, the progress bar and the
//! report; the run itself is [`crate::driver::Run`].

use super::{ResumeArgs, RunArgs};
use crate::driver::{self, Run, estimate};
use crate::error::Error;
use crate::scenario::Loaded;
use crate::sim::Simulation;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// `scree run`: places the particles and runs the scenario into its directory.
pub(crate) fn run(a: &RunArgs) -> Result<(), Error> {
    // its threads start before anything is written
    let pool = driver::pool_for(a.threads, "--threads")?;
    let loaded = Loaded::from_file(&a.scenario.scenario, &a.scenario.set)?;
    // before anything is placed or written
    let e = estimate::estimate(&loaded);
    driver::admit(&loaded, &e, Some(&a.out), a.allow_large)?;
    if !a.quiet {
        for l in estimate::lines(&e) {
            eprintln!("{l}");
        }
    }
    let prep = super::placing::prepare(&loaded, e.particles, a.quiet)?;
    // warnings go to stderr with --quiet too, as a compiler's do
    for w in prep.warnings(&loaded) {
        eprintln!("warning: {w}");
    }
    let reports = prep.reports;
    let mut run = Run::create(loaded, prep.sim, &a.out, a.force)?;
    if !a.quiet {
        for (k, r) in reports.iter().enumerate() {
            eprintln!(
                "particles[{k}]: placed {} particles, {:.4} kg",
                r.placed, r.mass
            );
        }
    }
    go(&mut run, &pool, a.quiet)
}

/// `scree resume`: continues a run from one of its checkpoints.
pub(crate) fn resume(a: &ResumeArgs) -> Result<(), Error> {
    let moved_meshes = a
        .mesh
        .iter()
        .map(|m| driver::parse_moved(m))
        .collect::<Result<Vec<_>, _>>()?;
    let pool = driver::pool_for(a.threads, "--threads")?;
    let opts = driver::ResumeOptions {
        from: a.from.clone(),
        until: a.until,
        allow_large: a.allow_large,
        moved_meshes,
    };
    let (mut run, at) = Run::resume(&a.dir, &opts)?;
    if !a.quiet {
        eprintln!(
            "resuming from {} (step {}, t = {} s)",
            at.path.display(),
            at.step,
            at.time
        );
    }
    go(&mut run, &pool, a.quiet)
}

/// What `run` and `resume` share: the stepping on `pool` with a progress
/// bar and the report.
fn go(run: &mut Run, pool: &rayon::ThreadPool, quiet: bool) -> Result<(), Error> {
    let plan = run.plan;
    let duration = crate::sim::time_of(plan.total_steps, run.sim.params.dt);
    if !quiet {
        eprintln!(
            "running {} particles from step {} to {} ({} s) on {} thread(s) into {}",
            run.sim.state.particles.len(),
            run.sim.state.step,
            plan.total_steps,
            duration,
            pool.current_num_threads(),
            run.dir.display()
        );
    }
    let bar = progress_bar(plan.total_steps, quiet);
    let start = run.sim.state.particle_steps;
    let t0 = Instant::now();
    let mut blocked: Vec<bool> = run
        .sim
        .state
        .flow
        .inflows
        .iter()
        .map(|f| f.state.blocked)
        .collect();
    let result = run.advance(pool, |sim: &Simulation| {
        let rate = (sim.state.particle_steps - start) as f64 / t0.elapsed().as_secs_f64().max(1e-9);
        bar.set_position(sim.state.step);
        let mut msg = format!(
            "{:.4} s of {} s | {} particles | {:.3e} particle-steps/s",
            sim.time(),
            duration,
            sim.state.particles.len(),
            rate
        );
        for (f, was) in sim.state.flow.inflows.iter().zip(&mut blocked) {
            let t = sim.time();
            if f.state.blocked {
                msg += &format!(" | inflow {} blocked", f.spec.name);
            }
            // a change of state is a line of its own, terminal or log file
            if f.state.blocked != *was && !quiet {
                bar.suspend(|| {
                    if f.state.blocked {
                        eprintln!(
                            "t = {t:.4} s: inflow `{}` is blocked: no free place in its region or face, {:.4e} kg behind its rate",
                            f.spec.name,
                            f.backlog_kg(t)
                        )
                    } else {
                        eprintln!("t = {t:.4} s: inflow `{}` places particles again", f.spec.name)
                    }
                });
            }
            *was = f.state.blocked;
        }
        bar.set_message(msg);
    });
    bar.finish_and_clear();
    let done = result?;
    if !quiet {
        eprintln!(
            "done: {} steps in {:.1} s, {:.3e} particle-steps/s; results in {}",
            done.steps,
            done.wall_seconds,
            done.particle_steps_per_second,
            run.dir.display()
        );
    }
    Ok(())
}

/// A bar on a terminal, hidden when quiet or when stderr is not one.
fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} t = {msg} | {elapsed_precise} elapsed, ETA {eta_precise}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}
