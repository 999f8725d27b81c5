//! The run loop: stepping with outputs, checkpoints and blow-up checks.

use super::checks::{Monitor, blow_up, check};
use super::{Control, Failure, Outcome, Plan};
use crate::checkpoint;
use crate::output::{OutputDir, OutputError};
use crate::sim::Simulation;
use crate::stage::Stage;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// The run loop's clocks: since the last checkpoint, for the wall-time
/// cadence, and the seconds spent writing output, for [`Stage::Output`].
struct Clocks {
    since_checkpoint: Instant,
    output: f64,
}

impl Clocks {
    /// Runs `write`, counting its time as output.
    fn writing<T>(&mut self, write: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let r = write();
        self.output += t0.elapsed().as_secs_f64();
        r
    }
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
    let mut mon = Monitor::new(sim);
    let mut clocks = Clocks {
        since_checkpoint: Instant::now(),
        output: 0.0,
    };
    if sim.state.step == 0 {
        check(sim, ctl, &mut mon, true, true).map_err(|m| blow_up(sim, out, ctl, &mon, m))?;
        clocks
            .writing(|| {
                out.write_series_row(sim)?;
                out.write_frame(sim)
            })
            .map_err(output)?;
        mon.last_frame_step = Some(0);
    }
    let mut stop = None;
    // one span of steps (each force pass drifts the next step ahead, the
    // same bits as single steps), the outputs and checks after every step
    sim.steps_while(
        plan.total_steps.saturating_sub(sim.state.step),
        |sim| match after_step(sim, plan, out, ctl, &mut mon, &mut clocks, &mut progress) {
            Ok(None) => true,
            done => {
                stop = done.transpose();
                false
            }
        },
    );
    let done = stop.unwrap_or_else(|| {
        if let Some(dir) = &ctl.checkpoint_dir
            && sim.state.step == plan.total_steps
            && !dir.join(checkpoint::file_name(sim.state.step)).is_file()
        {
            clocks.writing(|| write_checkpoint(sim, out, ctl))?;
        }
        Ok(Outcome::Finished)
    });
    sim.stage_seconds.add(Stage::Output, clocks.output);
    done
}

fn output(e: OutputError) -> Failure {
    Failure::Output(e.to_string())
}

/// The checks, outputs, progress call and checkpoint due after a step;
/// `Some` ends the loop.
fn after_step(
    sim: &Simulation,
    plan: Plan,
    out: &mut OutputDir,
    ctl: &Control,
    mon: &mut Monitor,
    clocks: &mut Clocks,
    progress: &mut impl FnMut(&Simulation),
) -> Result<Option<Outcome>, Failure> {
    let s = sim.state.step;
    let scan = ctl.scan_interval.max(1);
    let series_now = s.is_multiple_of(plan.series_every) || s == plan.total_steps;
    let frame_now =
        (plan.frame_every > 0 && s.is_multiple_of(plan.frame_every)) || s == plan.total_steps;
    let full = s.is_multiple_of(scan) || series_now || frame_now;
    check(sim, ctl, mon, full, series_now).map_err(|m| blow_up(sim, out, ctl, mon, m))?;
    if series_now {
        clocks
            .writing(|| out.write_series_row(sim))
            .map_err(output)?;
    }
    if frame_now {
        clocks.writing(|| out.write_frame(sim)).map_err(output)?;
        mon.last_frame_step = Some(s);
    }
    if s.is_multiple_of(64) {
        progress(sim);
    }
    let by_step = ctl.checkpoint_every > 0 && s.is_multiple_of(ctl.checkpoint_every);
    let by_wall = ctl.checkpoint_wall > 0.0
        && s.is_multiple_of(64)
        && clocks.since_checkpoint.elapsed().as_secs_f64() >= ctl.checkpoint_wall;
    let signal = ctl
        .stop
        .as_ref()
        .map_or(0, |f| f.load(Ordering::Relaxed) as i32);
    if by_step || by_wall || signal != 0 || s == plan.total_steps {
        clocks.writing(|| write_checkpoint(sim, out, ctl))?;
        clocks.since_checkpoint = Instant::now();
    }
    if signal != 0 {
        return Ok(Some(Outcome::Interrupted { signal }));
    }
    Ok(None)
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
                dir.join(checkpoint::file_name(sim.state.step)).display()
            ))
        })
}
