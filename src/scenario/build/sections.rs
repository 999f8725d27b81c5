//! The validators of the small sections: `[run]`, `[neighbor]`, `[output]`,
//! `[checkpoint]` and `[checks]`.

use super::check::{Check, p};
use super::{KEEP, SCAN_INTERVAL};
use crate::integrate::VelocityAtForce;
use crate::scenario::schema;
use glam::DVec3;

/// What `[run]` gives the simulation.
pub(super) struct RunValues {
    pub duration: f64,
    pub dt: f64,
    pub gravity: DVec3,
    pub velocity_at_force: VelocityAtForce,
}

/// `[run]`: positive duration and step, the step within the duration, at
/// most [`crate::driver::MAX_STEPS`] steps in all.
pub(super) fn run(c: &mut Check, r: &schema::Run) -> RunValues {
    let duration = c.positive(p(&["run", "duration"]), r.duration, " s");
    let dt = c.positive(p(&["run", "dt"]), r.dt, " s");
    if dt.is_finite() && duration.is_finite() && dt > duration && duration > 0.0 {
        c.bad(
            p(&["run", "dt"]),
            format!("value {dt} exceeds run.duration = {duration}"),
        );
    }
    if dt > 0.0
        && duration > 0.0
        && dt.is_finite()
        && duration.is_finite()
        && crate::driver::steps_in(duration, dt).is_none()
    {
        c.bad(
            p(&["run", "duration"]),
            format!(
                "value {duration:e} s is {:.4e} steps of run.dt = {dt:?} s; allowed: at most 2^53 = {} steps. Fix: lower run.duration or raise run.dt",
                duration / dt,
                crate::driver::MAX_STEPS
            ),
        );
    }
    let gravity = c.vec3(p(&["run", "gravity"]), r.gravity);
    c.range(
        p(&["run", "max_dt_fraction"]),
        r.max_dt_fraction,
        0.0,
        true,
        1.0,
        "",
    );
    c.positive(p(&["run", "reference_speed"]), r.reference_speed, " m/s");
    let velocity_at_force = c
        .choice(p(&["run", "velocity_at_force"]), &r.velocity_at_force)
        .unwrap_or_default();
    RunValues {
        duration,
        dt,
        gravity,
        velocity_at_force,
    }
}

/// `[neighbor]`: a given skin is positive.
pub(super) fn neighbor(c: &mut Check, n: &schema::Neighbor) {
    if let Some(skin) = n.skin {
        c.positive(p(&["neighbor", "skin"]), skin, " m");
    }
}

/// `[output]`: positive intervals (0 frames: only the first and last).
pub(super) fn output(c: &mut Check, o: &schema::Output) {
    c.positive(p(&["output", "series_interval"]), o.series_interval, " s");
    c.non_negative(p(&["output", "frame_interval"]), o.frame_interval, " s");
    c.positive(
        p(&["output", "plane_display_half"]),
        o.plane_display_half,
        " m",
    );
}

/// `[checkpoint]`: non-negative intervals, a bounded number kept.
pub(super) fn checkpoint(c: &mut Check, ck: &schema::CheckpointSpec) {
    c.non_negative(p(&["checkpoint", "interval"]), ck.interval, " s");
    c.non_negative(p(&["checkpoint", "wall_interval"]), ck.wall_interval, " s");
    c.int(p(&["checkpoint", "keep"]), ck.keep, KEEP);
}

/// `[checks]`: the blow-up thresholds and the scan interval.
pub(super) fn checks(c: &mut Check, ch: &schema::Checks) {
    c.range(
        p(&["checks", "max_overlap_ratio"]),
        ch.max_overlap_ratio,
        0.0,
        true,
        2.0,
        "",
    );
    c.positive(p(&["checks", "energy_growth"]), ch.energy_growth, "");
    c.int(
        p(&["checks", "scan_interval"]),
        ch.scan_interval,
        SCAN_INTERVAL,
    );
}
