//! Stop requests by SIGINT/SIGTERM.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize};

/// Installs SIGINT/SIGTERM handlers that set `flag` to the signal number; a
/// second signal ends the process at once (exit 128 + signal).
pub(crate) fn install_signals() -> Option<Arc<AtomicUsize>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = Arc::new(AtomicUsize::new(0));
    let armed = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&armed))
            .ok()?;
        signal_hook::flag::register(sig, Arc::clone(&armed)).ok()?;
        signal_hook::flag::register_usize(sig, Arc::clone(&flag), sig as usize).ok()?;
    }
    Some(flag)
}
