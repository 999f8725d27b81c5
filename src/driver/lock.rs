//! One writer per run directory: an exclusive OS lock on `DIR/.scree.lock`,
//! held by `run`, `resume` and each `reproduce` job for as long as they
//! write there.
//!
//! The OS releases the lock when its process ends, however it ends, so a
//! lock is never left held by a dead process. What the holder wrote into the
//! file (pid, command, start time) names it to a refused second writer;
//! a holder that ends normally empties the file, so finding it non-empty
//! when taking the lock means the last holder was killed: the lock is taken
//! over with a note.

use crate::error::{Error, input};
pub use crate::output::LOCK_FILE;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// A held lock on a run directory; released when dropped.
#[derive(Debug)]
pub struct RunLock {
    file: File,
    path: PathBuf,
}

impl RunLock {
    /// Takes the lock of `dir` (created if missing) for this process, the
    /// command line `command` (for the message another writer gets).
    /// Refused, with exit status 2, while another process holds it;
    /// `--force` does not change that.
    pub fn acquire(dir: &Path, command: &str) -> Result<RunLock, Error> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            action: "create directory",
            path: dir.to_path_buf(),
            source,
        })?;
        let path = dir.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|source| Error::Io {
                action: "open",
                path: path.clone(),
                source,
            })?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let holder = read_holder(&mut file);
                return Err(input(format!(
                    "{} is in use: {}; wait for it to end or stop it, or write elsewhere (--force does not override a run that is going)",
                    dir.display(),
                    holder.map_or_else(
                        || "another scree process writes there".to_string(),
                        |h| h.describe()
                    )
                )));
            }
            Err(TryLockError::Error(e)) => {
                return Err(Error::Io {
                    action: "lock",
                    path,
                    source: e,
                });
            }
        }
        if let Some(h) = read_holder(&mut file) {
            eprintln!(
                "note: taking over the lock of {} left by {}, which did not end normally",
                dir.display(),
                h.describe()
            );
        }
        let record = Holder {
            pid: std::process::id(),
            command: command.to_string(),
            since: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
        };
        let written = file
            .set_len(0)
            .and_then(|_| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(record.to_text().as_bytes()))
            .and_then(|_| file.sync_data());
        written.map_err(|source| Error::Io {
            action: "write",
            path: path.clone(),
            source,
        })?;
        Ok(RunLock { file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // an empty file tells the next holder that this one ended normally
        let _ = self.file.set_len(0);
        let _ = self.file.unlock();
    }
}

/// Who holds the lock of `dir` now, if a process does: for readers
/// (`analyze`, `reproduce --report-only`) to say that the run is going.
pub fn holder(dir: &Path) -> Option<String> {
    let mut file = File::options()
        .read(true)
        .write(true)
        .open(dir.join(LOCK_FILE))
        .ok()?;
    match file.try_lock_shared() {
        Ok(()) => {
            let _ = file.unlock();
            None
        }
        Err(TryLockError::WouldBlock) => Some(
            read_holder(&mut file)
                .map_or_else(|| "another scree process".to_string(), |h| h.describe()),
        ),
        Err(TryLockError::Error(_)) => None,
    }
}

/// What a holder writes into the lock file.
#[derive(Clone, Debug, PartialEq)]
struct Holder {
    pid: u32,
    command: String,
    /// Unix time (s) it took the lock.
    since: u64,
}

impl Holder {
    fn to_text(&self) -> String {
        format!(
            "pid = {}\ncommand = {}\nsince = {}\n",
            self.pid, self.command, self.since
        )
    }

    fn parse(text: &str) -> Option<Holder> {
        let field = |k: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(k)?.strip_prefix(" = "))
                .map(str::to_string)
        };
        Some(Holder {
            pid: field("pid")?.parse().ok()?,
            command: field("command").unwrap_or_default(),
            since: field("since").and_then(|s| s.parse().ok()).unwrap_or(0),
        })
    }

    fn describe(&self) -> String {
        let ago = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs())
            .saturating_sub(self.since);
        format!("pid {} (`{}`, started {ago} s ago)", self.pid, self.command)
    }
}

fn read_holder(file: &mut File) -> Option<Holder> {
    let mut text = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.take(4096).read_to_string(&mut text).ok()?;
    Holder::parse(&text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_and_the_lock_is_free_after_drop() {
        let dir = crate::output::test_dir("lock");
        let a = RunLock::acquire(&dir, "scree run a.toml").unwrap();
        let e = RunLock::acquire(&dir, "scree run b.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("is in use") && e.contains(&format!("pid {}", std::process::id())),
            "{e}"
        );
        assert!(e.contains("scree run a.toml"), "{e}");
        assert!(holder(&dir).unwrap().contains("scree run a.toml"));
        drop(a);
        assert_eq!(holder(&dir), None);
        assert_eq!(std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap(), "");
        let b = RunLock::acquire(&dir, "scree run b.toml").unwrap();
        assert!(b.path().ends_with(LOCK_FILE));
    }

    #[test]
    fn holder_records_read_back() {
        let h = Holder {
            pid: 42,
            command: "scree resume out".into(),
            since: 7,
        };
        assert_eq!(Holder::parse(&h.to_text()), Some(h));
        assert_eq!(Holder::parse(""), None);
        assert_eq!(Holder::parse("garbage\n"), None);
    }
}
