//! The files scree writes in a run directory, known by name, so that
//! `--force` removes exactly those and a run never replaces its own input.
//!
//! ```text
//! DIR/particles.pvd, walls.pvd, series.csv, summary.json, scenario.toml
//! DIR/hopper-discharge.png                  (written by `scree analyze`)
//! DIR/frames/particles_NNNNNN.vtu, walls_NNNNNN.vtu    (six digits or more)
//! DIR/checkpoints/checkpoint-NNNNNNNNNNNN.bin, blowup-NNNNNNNNNNNN.bin
//! ```
//!
//! and each one's `.tmp` leftover of an interrupted atomic write. Anything
//! else, in `DIR` or in its `frames/` and `checkpoints/`, is the user's.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// The files scree writes at the top of a run directory.
pub const TOP_FILES: [&str; 6] = [
    "particles.pvd",
    "walls.pvd",
    "series.csv",
    "summary.json",
    "scenario.toml",
    "hopper-discharge.png",
];

/// `name` without a `.tmp` suffix of an atomic write, if it has one.
fn untemp(name: &str) -> &str {
    name.strip_suffix(".tmp").unwrap_or(name)
}

/// Whether `rest` is `digits` or more ASCII digits followed by `suffix`.
fn numbered(rest: &str, digits: usize, suffix: &str) -> bool {
    rest.strip_suffix(suffix)
        .is_some_and(|n| n.len() >= digits && n.bytes().all(|b| b.is_ascii_digit()))
}

/// The frame number of a frame file scree writes (`particles_000012.vtu`,
/// `walls_000012.vtu`); `None` for any other name.
pub fn frame_number(name: &str) -> Option<usize> {
    let rest = name
        .strip_prefix("particles_")
        .or_else(|| name.strip_prefix("walls_"))?;
    if !numbered(rest, 6, ".vtu") {
        return None;
    }
    rest.strip_suffix(".vtu")?.parse().ok()
}

/// Whether `name` in `DIR/frames` is a frame file scree writes, or its
/// `.tmp` leftover.
pub fn is_frame(name: &str) -> bool {
    frame_number(untemp(name)).is_some()
}

/// Whether `name` in `DIR/checkpoints` is a checkpoint scree writes
/// (regular or the state saved at a blow-up), or its `.tmp` leftover.
pub fn is_checkpoint(name: &str) -> bool {
    let name = untemp(name);
    ["checkpoint-", "blowup-"].iter().any(|p| {
        name.strip_prefix(p)
            .is_some_and(|r| numbered(r, 12, ".bin"))
    })
}

/// Whether `name` at the top of a run directory is a file scree writes,
/// or its `.tmp` leftover.
pub fn is_top(name: &str) -> bool {
    TOP_FILES.contains(&untemp(name))
}

/// The files of scree's in `dir` now: the top-level names, frames and
/// checkpoints, by the patterns above (regular files and links only;
/// a directory with one of those names is the user's and is left alone).
pub fn files_in(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut scan = |d: &Path, own: fn(&str) -> bool| -> io::Result<()> {
        let entries = match fs::read_dir(d) {
            Ok(e) => e,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
            Err(e) if e.kind() == io::ErrorKind::NotADirectory => return Ok(()),
            Err(e) => return Err(e),
        };
        for e in entries {
            let e = e?;
            let name = e.file_name();
            let is_dir = e.file_type()?.is_dir();
            if !is_dir && name.to_str().is_some_and(own) {
                out.push(e.path());
            }
        }
        Ok(())
    };
    scan(dir, is_top)?;
    scan(&dir.join("frames"), is_frame)?;
    scan(&dir.join("checkpoints"), is_checkpoint)?;
    out.sort();
    Ok(out)
}

/// Whether two paths name the same existing file (the same device and
/// inode on Unix, so hard and symbolic links count; the same canonical
/// path elsewhere).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (fs::metadata(a), fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        ma.dev() == mb.dev() && ma.ino() == mb.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (ma, mb);
        matches!((fs::canonicalize(a), fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_scree_writes_and_names_it_does_not() {
        for n in [
            "particles_000000.vtu",
            "walls_001234.vtu",
            "particles_1234567.vtu",
            "walls_000003.vtu.tmp",
        ] {
            assert!(is_frame(n), "{n}");
        }
        for n in [
            "particles_12.vtu",
            "particles_old.vtu",
            "walls_000001.vtk",
            "mine.vtu",
            "particles_000001.vtu.bak",
            "notes.txt",
        ] {
            assert!(!is_frame(n), "{n}");
        }
        assert_eq!(frame_number("walls_000042.vtu"), Some(42));
        assert_eq!(frame_number("walls_+00042.vtu"), None);
        for n in [
            "checkpoint-000000001000.bin",
            "blowup-000000000017.bin",
            "checkpoint-000000001000.bin.tmp",
        ] {
            assert!(is_checkpoint(n), "{n}");
        }
        for n in [
            "checkpoint-5.bin",
            "my-checkpoint.bin",
            "checkpoint-000000001000.bak",
        ] {
            assert!(!is_checkpoint(n), "{n}");
        }
        assert!(is_top("series.csv") && is_top("summary.json.tmp"));
        assert!(!is_top("notes.md") && !is_top("series.csv.orig"));
    }

    #[test]
    fn lists_only_scree_files_and_knows_links() {
        let dir = crate::output::test_dir("own_files");
        fs::create_dir_all(dir.join("frames")).unwrap();
        fs::create_dir_all(dir.join("checkpoints")).unwrap();
        for f in [
            "series.csv",
            "notes.txt",
            "frames/walls_000000.vtu",
            "frames/my-view.pvsm",
            "checkpoints/checkpoint-000000000010.bin",
            "checkpoints/keep.bin",
        ] {
            fs::write(dir.join(f), "x").unwrap();
        }
        let got: Vec<_> = files_in(&dir)
            .unwrap()
            .iter()
            .map(|p| p.strip_prefix(&dir).unwrap().display().to_string())
            .collect();
        assert_eq!(
            got,
            [
                "checkpoints/checkpoint-000000000010.bin",
                "frames/walls_000000.vtu",
                "series.csv"
            ]
        );
        let link = dir.join("link.csv");
        #[cfg(unix)]
        std::os::unix::fs::symlink(dir.join("series.csv"), &link).unwrap();
        #[cfg(unix)]
        assert!(same_file(&link, &dir.join("series.csv")));
        assert!(!same_file(&dir.join("notes.txt"), &dir.join("series.csv")));
        assert!(!same_file(&dir.join("absent"), &dir.join("absent")));
    }
}
