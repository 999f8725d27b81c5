//! The run driver: steps a [`Simulation`] to the end of its run with the
//! outputs, checkpoints, blow-up checks and stop requests that `scree run`,
//! `scree resume` and `scree reproduce` share (see docs/checkpoints.md).
//!
//! - [`advance_with`] (in `run_loop`): the loop itself;
//! - [`checks`]: the blow-up checks and their messages, and the [`Monitor`]
//!   of a caller stepping a simulation itself;
//! - `control`: a run's [`Control`] from its scenario, and the signal handlers;
//! - `checkpoints`: choosing the checkpoint to resume from;
//! - `meshes`: where a resumed run finds its mesh files;
//! - [`Run`] (in `job`): a run directory with its simulation, started or resumed;
//! - [`admit`]: the estimate's gate before anything is placed or written.

mod checkpoints;
pub mod checks;
mod control;
pub mod estimate;
mod job;
pub mod lock;
mod meshes;
mod run_loop;
mod signals;

#[cfg(feature = "cli")]
pub(crate) use signals::install_signals;

pub use crate::machine::{THREADS_PER_CORE, check_threads, pool, pool_for};
pub use checkpoints::pick_checkpoint;
pub use checks::{Check, Monitor, Tripped, checks_only};
pub use control::{control_for, control_unsignalled, scenario_text};
pub use job::{ResumeOptions, Resumed, Run, open_checkpoint, restore};
pub use meshes::{parse_moved, relocate};
pub use run_loop::advance_with;

use crate::error::Error;
use crate::scenario::Loaded;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

#[cfg(doc)]
use crate::sim::Simulation;

/// The gate every start of a run passes before anything is placed or
/// written (`scree run`, `scree check`, Python's `run` and
/// `Scenario.check`): refuses `loaded` when its estimate `e`
/// ([`estimate::estimate`]) needs more memory than this machine has
/// available or, for a run writing into `out`, more disk than there is
/// free, unless `allow_large`. A check (`out` `None`) says that nothing
/// was placed.
pub fn admit(
    loaded: &Loaded,
    e: &estimate::Estimate,
    out: Option<&Path>,
    allow_large: bool,
) -> Result<(), Error> {
    if allow_large {
        return Ok(());
    }
    let why = estimate::refusals(loaded, e, out);
    if why.is_empty() {
        return Ok(());
    }
    let why = why.join("\n");
    Err(Error::Input(match out {
        Some(_) => why,
        None => format!("{why} (nothing placed)"),
    }))
}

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

/// Most steps a run takes: 2^53, below which every step count is a whole
/// `f64`, so that `step * dt` is the time of exactly that step. (At a
/// billion steps a second it is 104 days of computing.)
pub const MAX_STEPS: u64 = 1 << 53;

/// The steps of `dt` in `t` seconds, rounded; `None` when that is not a
/// finite number from 0 to [`MAX_STEPS`].
pub fn steps_in(t: f64, dt: f64) -> Option<u64> {
    let n = (t / dt).round();
    (n.is_finite() && (0.0..=MAX_STEPS as f64).contains(&n)).then_some(n as u64)
}

/// The steps between outputs every `t` seconds: at least 1, and
/// `u64::MAX` (never within a run) for an interval beyond [`MAX_STEPS`].
pub fn interval_steps(t: f64, dt: f64) -> u64 {
    steps_in(t, dt).map_or(u64::MAX, |n| n.max(1))
}

impl Plan {
    /// The plan of `loaded`'s whole run; its step count fits (validation
    /// refuses a `run.duration` of more than [`MAX_STEPS`] steps).
    pub fn new(loaded: &Loaded) -> Self {
        let dt = loaded.setup.params.dt;
        let o = &loaded.scenario.output;
        Plan {
            total_steps: steps_in(loaded.setup.duration, dt).unwrap_or(MAX_STEPS),
            series_every: interval_steps(o.series_interval, dt),
            frame_every: if o.frame_interval > 0.0 {
                interval_steps(o.frame_interval, dt)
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
    /// dt is within `run.max_dt_fraction` of the critical time: a deep
    /// overlap is then blamed on the impact speed where that explains it
    /// (`checks::impact_note`), not on dt.
    pub dt_resolved: bool,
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
            dt_resolved: false,
        }
    }
}

/// How a run loop ended without error.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Reached the plan's last step.
    Finished,
    /// Stopped by this signal after a checkpoint at the current step.
    Interrupted {
        /// The signal's number (e.g. 2 for SIGINT).
        signal: i32,
    },
}

/// Why a run loop stopped early.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Failure {
    /// Writing an output or checkpoint failed.
    #[error("{0}")]
    Output(String),
    /// The state became unphysical; the message names step, time, particles and cause.
    #[error("{0}")]
    BlowUp(String),
}

impl From<Failure> for crate::error::Error {
    fn from(f: Failure) -> Self {
        match f {
            Failure::Output(m) => crate::error::Error::Failed(m),
            Failure::BlowUp(m) => crate::error::Error::BlowUp(m),
        }
    }
}
