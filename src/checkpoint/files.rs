//! The checkpoint files of a run directory: names, listing, rotation.

use super::Snapshot;
use std::path::{Path, PathBuf};

/// `DIR/checkpoints`.
pub fn dir_of(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints")
}

/// `checkpoint-<step, 12 digits>.bin`.
pub fn file_name(step: u64) -> String {
    format!("checkpoint-{step:012}.bin")
}

/// The regular checkpoints in `dir` (a `checkpoints` folder), newest first:
/// only names scree writes ([`crate::output::own::is_checkpoint`]), so
/// that a user's `checkpoint-5.bin` is neither resumed from nor rotated
/// away.
pub fn list(dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut out: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            if !crate::output::own::is_checkpoint(&name) {
                return None;
            }
            let step = name
                .strip_prefix("checkpoint-")?
                .strip_suffix(".bin")?
                .parse()
                .ok()?;
            Some((step, e.path()))
        })
        .collect();
    out.sort_by_key(|e| std::cmp::Reverse(e.0));
    out
}

/// Writes `ckpt` as `dir/checkpoint-<step>.bin` atomically (temp file,
/// fsync, rename), then deletes all but the newest `keep` regular
/// checkpoints. On error nothing older is touched.
pub fn write_rotating(dir: &Path, snap: &Snapshot, keep: usize) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(file_name(snap.meta.step));
    snap.save(&path)?;
    for (_, old) in list(dir).into_iter().skip(keep.max(1)) {
        let _ = std::fs::remove_file(old);
    }
    Ok(path)
}
