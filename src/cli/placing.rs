//! Placing the particles of `run` and `check`: a progress bar with the
//! count and an ETA for a large placement, and a clean stop by SIGINT or
//! SIGTERM (exit 128 + signal, nothing written).

use crate::error::Error;
use crate::scenario::{Loaded, Prepared};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Placements of at least this many particles show a progress bar.
const BAR_FROM: u64 = 100_000;

/// Places `loaded`'s particles (`total` expected) and prepares its run.
pub(super) fn prepare(loaded: &Loaded, total: u64, quiet: bool) -> Result<Prepared, Error> {
    // the run's own handling: the first signal asks to stop, a second ends
    // the process at once; without handlers a signal ends it anyway
    let stop = crate::driver::install_signals().unwrap_or_else(|| Arc::new(AtomicUsize::new(0)));
    let bar = (!quiet && total >= BAR_FROM).then(|| {
        let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "placing {pos}/{len} particles [{bar:30}] {percent}% ETA {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    });
    let mut progress = |placed: u64| {
        if let Some(b) = &bar {
            b.set_position(placed);
        }
        stop.load(Ordering::Relaxed) == 0
    };
    let out = loaded.prepare_with(&mut progress);
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    match (out, stop.load(Ordering::Relaxed)) {
        (Err(_), sig) if sig != 0 => Err(Error::Stopped {
            signal: sig as i32,
            what: format!("while placing the particles ({total} asked)"),
        }),
        (out, _) => out.map_err(Error::from),
    }
}
