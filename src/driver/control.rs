//! A run's [`Control`] from its scenario.

use super::Control;
use super::checks::{dt_note, dt_resolved};
use super::signals::install_signals;
use crate::checkpoint;
use crate::scenario::Loaded;
use crate::sim::Simulation;
use std::path::Path;

/// The control of a run writing into `dir`: checkpoints on the scenario's
/// cadence, the blow-up checks, and SIGINT/SIGTERM handling.
pub fn control_for(loaded: &Loaded, dir: &Path, scenario_text: &str, sim: &Simulation) -> Control {
    Control {
        stop: install_signals(),
        ..control_unsignalled(loaded, dir, scenario_text, sim)
    }
}

/// [`control_for`] without signal handlers (`stop` is `None`), for a
/// caller that owns the process's signals (the Python module) and sets
/// its own stop flag.
pub fn control_unsignalled(
    loaded: &Loaded,
    dir: &Path,
    scenario_text: &str,
    sim: &Simulation,
) -> Control {
    let s = &loaded.scenario;
    let dt = loaded.setup.params.dt;
    let c = &s.contact;
    // a moving wall does work on the particles: energy is then not conserved
    let undamped = [&c.pp, &c.wp].iter().all(|k| {
        k.restitution == 1.0 && k.mu_s == 0.0 && k.mu_r == 0.0 && k.mu_t == 0.0 && k.mu_v == 0.0
    }) && s
        .walls
        .iter()
        .all(|w| w.rotation.is_none() && w.motion.is_empty());
    Control {
        checkpoint_dir: Some(checkpoint::dir_of(dir)),
        checkpoint_every: if s.checkpoint.interval > 0.0 {
            super::interval_steps(s.checkpoint.interval, dt)
        } else {
            0
        },
        checkpoint_wall: s.checkpoint.wall_interval,
        keep: s.checkpoint.keep as usize,
        scenario: scenario_text.to_string(),
        max_overlap_ratio: s.checks.max_overlap_ratio,
        energy_growth: undamped.then_some(s.checks.energy_growth),
        scan_interval: s.checks.scan_interval,
        stop: None,
        dt_note: dt_note(loaded, sim),
        dt_resolved: dt_resolved(loaded, sim),
    }
}

/// The resolved scenario as the TOML text stored in `DIR/scenario.toml` and checkpoints.
pub fn scenario_text(loaded: &Loaded) -> String {
    toml::to_string(&loaded.resolved).unwrap_or_default()
}
