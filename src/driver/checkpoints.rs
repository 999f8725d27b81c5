//! Choosing the checkpoint a run resumes from.

use crate::checkpoint::{self, Checkpoint, CheckpointError};
use crate::error::{Error, input};
use std::path::{Path, PathBuf};

/// Picks and verifies the checkpoint to resume from; on damage names the
/// newest valid older one.
pub fn pick_checkpoint(dir: &Path, from: Option<&Path>) -> Result<(PathBuf, Checkpoint), Error> {
    let cdir = checkpoint::dir_of(dir);
    let path = match from {
        Some(f) if f.components().count() == 1 && !f.exists() => cdir.join(f),
        Some(f) => f.to_path_buf(),
        None => match checkpoint::list(&cdir).first() {
            Some((_, p)) => p.clone(),
            None => {
                return Err(input(format!(
                    "no checkpoint in {} (checkpoint-<step>.bin); nothing to resume",
                    cdir.display()
                )));
            }
        },
    };
    if let Some(f) = from
        && !path.exists()
    {
        let there: Vec<_> = checkpoint::list(&cdir)
            .iter()
            .map(|(step, p)| {
                format!(
                    "{} (step {step})",
                    p.file_name().unwrap_or_default().to_string_lossy()
                )
            })
            .collect();
        return Err(input(format!(
            "--from {}: no such checkpoint, in {} or as a path; {}",
            f.display(),
            cdir.display(),
            if there.is_empty() {
                "that folder holds none".to_string()
            } else {
                format!(
                    "it holds {}; `scree resume {}` takes the newest",
                    there.join(", "),
                    dir.display()
                )
            }
        )));
    }
    match Checkpoint::read(&path) {
        Ok(ck) => Ok((path, ck)),
        Err(e @ CheckpointError::Damaged(_)) | Err(e @ CheckpointError::Io(_)) => {
            let other = checkpoint::list(&cdir)
                .into_iter()
                .filter(|(_, p)| *p != path)
                .find(|(_, p)| Checkpoint::read(p).is_ok());
            // newest first: with no --from, every other one is older
            let which = if from.is_none() {
                "older"
            } else {
                "newest valid"
            };
            let offer = match other {
                Some((step, p)) => format!(
                    "; the {which} checkpoint {} (step {step}) is valid: resume from it with `scree resume {} --from {}`",
                    p.display(),
                    dir.display(),
                    p.file_name().unwrap_or_default().to_string_lossy()
                ),
                None => format!("; no {which} checkpoint"),
            };
            Err(input(format!(
                "checkpoint {} cannot be used: {e}{offer}",
                path.display()
            )))
        }
        Err(e) => Err(input(format!(
            "checkpoint {} cannot be used: {e}",
            path.display()
        ))),
    }
}
