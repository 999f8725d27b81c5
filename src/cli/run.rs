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

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let loaded = Loaded::from_file(&a.scenario.scenario, &a.scenario.set)?;
    // before anything is placed or written
    let e = estimate::estimate(&loaded);
    if !a.allow_large {
        let why = estimate::refusals(&loaded, &e, Some(&a.out));
        if !why.is_empty() {
            return Err(Error::Input(why.join("\n")));
        }
    }
    if !a.quiet {
        for l in estimate::lines(&e) {
            eprintln!("{l}");
        }
    }
    let prep = super::placing::prepare(&loaded, e.particles, a.quiet)?;
    let (reports, dt_warning) = (prep.reports, prep.dt_warning);
    let mut run = Run::create(loaded, prep.sim, &a.out, a.force)?;
    if !a.quiet {
        for (k, r) in reports.iter().enumerate() {
            eprintln!(
                "particles[{k}]: placed {} particles, {:.4} kg",
                r.placed, r.mass
            );
        }
        if let Some(w) = &dt_warning {
            eprintln!("warning: run.dt: {w}");
        }
    }
    go(&mut run, a.threads, a.quiet)
}

pub fn resume(a: &ResumeArgs) -> Result<(), Error> {
    let (mut run, at) = Run::resume(&a.dir, a.from.as_deref(), a.until)?;
    if !a.quiet {
        eprintln!(
            "resuming from {} (step {}, t = {} s)",
            at.path.display(),
            at.step,
            at.time
        );
    }
    go(&mut run, a.threads, a.quiet)
}

/// What `run` and `resume` share: the stepping with a progress bar and the report.
fn go(run: &mut Run, threads: Option<usize>, quiet: bool) -> Result<(), Error> {
    let pool = driver::pool(threads)?;
    let plan = run.plan;
    let duration = crate::sim::time_of(plan.total_steps, run.sim.params.dt);
    if !quiet {
        eprintln!(
            "running {} particles from step {} to {} ({} s) on {} thread(s) into {}",
            run.sim.particles.len(),
            run.sim.step,
            plan.total_steps,
            duration,
            pool.current_num_threads(),
            run.dir.display()
        );
    }
    let bar = progress_bar(plan.total_steps, quiet);
    let n = run.sim.particles.len() as f64;
    let start_step = run.sim.step;
    let t0 = Instant::now();
    let result = run.advance(&pool, |sim: &Simulation| {
        let rate = (sim.step - start_step) as f64 * n / t0.elapsed().as_secs_f64().max(1e-9);
        bar.set_position(sim.step);
        bar.set_message(format!(
            "{:.4} s of {} s | {:.3e} particle-steps/s",
            sim.time(),
            duration,
            rate
        ));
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
