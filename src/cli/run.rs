//! `scree run`: the main job. Runs a scenario to its duration and writes
//! the series, ParaView frames and summary into the output directory.

use super::RunArgs;
use crate::output::{OutputDir, Summary};
use crate::scenario::Loaded;
use crate::sim::Simulation;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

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

/// Steps `sim` to `plan.total_steps`, writing outputs on the plan's cadence
/// (and at the start when `sim.step == 0`).
pub fn advance(
    sim: &mut Simulation,
    plan: Plan,
    out: &mut OutputDir,
    mut progress: impl FnMut(&Simulation),
) -> Result<(), String> {
    let err = |e: crate::output::OutputError| e.to_string();
    if sim.step == 0 {
        out.write_series_row(sim).map_err(err)?;
        out.write_frame(sim).map_err(err)?;
    }
    while sim.step < plan.total_steps {
        sim.step();
        let s = sim.step;
        if s.is_multiple_of(plan.series_every) || s == plan.total_steps {
            out.write_series_row(sim).map_err(err)?;
        }
        if (plan.frame_every > 0 && s.is_multiple_of(plan.frame_every)) || s == plan.total_steps {
            out.write_frame(sim).map_err(err)?;
        }
        if s.is_multiple_of(64) {
            progress(sim);
        }
    }
    Ok(())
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
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!(
                "error: cannot start {} threads: {e}",
                a.threads.unwrap_or(0)
            );
            return 1;
        }
    };
    let threads = pool.current_num_threads();
    let plan = Plan::new(&loaded);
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
        eprintln!(
            "running {} particles for {} steps ({} s) on {threads} thread(s) into {}",
            prep.sim.particles.len(),
            plan.total_steps,
            loaded.setup.duration,
            a.out.display()
        );
    }
    let bar = ProgressBar::new(plan.total_steps);
    if a.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} t = {msg} | {elapsed_precise} elapsed, ETA {eta_precise}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let n = prep.sim.particles.len() as f64;
    let start_step = prep.sim.step;
    let t0 = Instant::now();
    let result = pool.install(|| {
        advance(&mut prep.sim, plan, &mut out, |sim| {
            let rate = (sim.step - start_step) as f64 * n / t0.elapsed().as_secs_f64().max(1e-9);
            bar.set_position(sim.step);
            bar.set_message(format!(
                "{:.4} s of {} s | {:.3e} particle-steps/s",
                sim.time(),
                loaded.setup.duration,
                rate
            ));
        })
    });
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    if let Err(e) = result {
        eprintln!("error: {e}");
        return 1;
    }
    let scenario = serde_json::to_value(&loaded.resolved).unwrap_or(serde_json::Value::Null);
    let summary = Summary::new(
        prep.sim.particles.len(),
        prep.sim.step - start_step,
        prep.sim.time(),
        wall,
        threads,
        scenario,
    );
    if let Err(e) = out.write_summary(&summary) {
        eprintln!("error: {e}");
        return 1;
    }
    if !a.quiet {
        eprintln!(
            "done: {} steps in {:.1} s, {:.3e} particle-steps/s; results in {}",
            summary.steps,
            wall,
            summary.particle_steps_per_second,
            a.out.display()
        );
    }
    0
}
