//! Run output: particle and wall frames for ParaView, a time series of
//! global quantities, and a run summary, all in one directory:
//!
//! ```text
//! DIR/particles.pvd      index of the particle frames, with times
//! DIR/walls.pvd          index of the wall frames
//! DIR/frames/particles_NNNNNN.vtu, DIR/frames/walls_NNNNNN.vtu
//! DIR/series.csv         one row per write_series_row
//! DIR/summary.json       written at the end
//! ```
//!
//! Everything but `series.csv` (append-only, whole lines) is replaced
//! atomically, so a viewer or script may read the directory during a run.

pub mod atomic;
pub mod lammps;
pub mod own;
pub mod pvd;
pub mod series;
pub mod summary;
pub mod vtu;

pub use pvd::Pvd;
pub use series::Series;
pub use summary::Summary;

use crate::sim::Simulation;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// The run lock of a directory (`crate::driver::lock`): not an output,
/// never removed, ignored when a directory is tested for being empty.
pub const LOCK_FILE: &str = ".scree.lock";

/// What the output files held when a checkpoint was taken: what a resumed
/// run cuts its directory back to ([`OutputDir::resume`]).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OutputState {
    /// Data rows in `series.csv`.
    pub series_rows: u64,
    /// Time (s) of every frame written, in order (frame k is `frames/*_k.vtu`).
    pub frame_times: Vec<f64>,
}

/// Why the output could not be written; every message names the path.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output directory holds files and `--force` was not given.
    #[error("output directory {} already exists and is not empty ; pass --force to replace scree's own files in it (other files are kept)", path.display())]
    NotEmpty {
        /// The output directory.
        path: PathBuf,
    },
    /// `--force` would overwrite one of the run's own inputs.
    #[error("--force would replace {}, which is {what} of this run; copy it out of {} or write to another --out", file.display(), dir.display())]
    WouldReplaceInput {
        /// The run directory.
        dir: PathBuf,
        /// scree's file there that is also an input.
        file: PathBuf,
        /// Which input, in words: "the scenario file", "the mesh of wall `silo`".
        what: String,
    },
    /// The output path exists and is not a directory.
    #[error("output path {} exists and is not a directory", path.display())]
    NotADirectory {
        /// The output path.
        path: PathBuf,
    },
    /// An I/O operation on a path failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done, in words ("create", "write").
        action: &'static str,
        /// The path it was done on.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
}

/// Attaches the action and path to an I/O error.
fn ctx<T>(r: io::Result<T>, action: &'static str, path: &Path) -> Result<T, OutputError> {
    r.map_err(|source| OutputError::Io {
        action,
        path: path.to_path_buf(),
        source,
    })
}

/// An output directory being filled by a run.
pub struct OutputDir {
    dir: PathBuf,
    plane_half: f64,
    frames: usize,
    particles_pvd: Pvd,
    walls_pvd: Pvd,
    series: Option<Series>,
}

impl OutputDir {
    /// Prepares `dir` (created if missing). An existing non-empty directory
    /// is refused unless `force`, which removes only the files scree writes
    /// ([`own`]) and keeps anything else, in `frames/` and `checkpoints/`
    /// too. `plane_half` (m) is the half side of the square drawn for each
    /// infinite plane.
    pub fn create(dir: &Path, force: bool, plane_half: f64) -> Result<Self, OutputError> {
        if Self::check_target(dir, force)? {
            for path in ctx(own::files_in(dir), "read directory", dir)? {
                remove(&path)?;
            }
            // gone if it held only scree's checkpoints; a user's files keep it
            let _ = fs::remove_dir(dir.join("checkpoints"));
        }
        let frames = dir.join("frames");
        ctx(fs::create_dir_all(&frames), "create directory", &frames)?;
        Ok(OutputDir {
            particles_pvd: Pvd::new(&dir.join("particles.pvd")),
            walls_pvd: Pvd::new(&dir.join("walls.pvd")),
            dir: dir.to_path_buf(),
            plane_half,
            frames: 0,
            series: None,
        })
    }

    /// Whether [`Self::create`] may write into `dir`, without writing:
    /// refused if it is not a directory, or holds anything but the run lock
    /// ([`LOCK_FILE`]) and `force` is not given. Returns whether it holds
    /// something (then `force` was given).
    pub fn check_target(dir: &Path, force: bool) -> Result<bool, OutputError> {
        match fs::metadata(dir) {
            Ok(m) if !m.is_dir() => Err(OutputError::NotADirectory {
                path: dir.to_path_buf(),
            }),
            Ok(_) => {
                let entries = ctx(fs::read_dir(dir), "read directory", dir)?;
                let held = entries
                    .flatten()
                    .any(|e| e.file_name() != std::ffi::OsStr::new(LOCK_FILE));
                if held && !force {
                    return Err(OutputError::NotEmpty {
                        path: dir.to_path_buf(),
                    });
                }
                Ok(held)
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
            Err(e) => ctx(Err(e), "inspect", dir),
        }
    }

    /// Refuses a `--force` run into `dir` that would replace one of its
    /// own inputs (`(path, what)`: the scenario file, the meshes), each
    /// compared with scree's files there as a file, links included.
    pub fn check_inputs(dir: &Path, inputs: &[(PathBuf, String)]) -> Result<(), OutputError> {
        let own = ctx(own::files_in(dir), "read directory", dir)?;
        for file in own {
            if let Some((_, what)) = inputs.iter().find(|(p, _)| own::same_file(p, &file)) {
                return Err(OutputError::WouldReplaceInput {
                    dir: dir.to_path_buf(),
                    file,
                    what: what.clone(),
                });
            }
        }
        Ok(())
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.frames
    }

    /// Writes the particles and walls of the current state as the next
    /// frame and lists both in their `.pvd` at `sim.time()` (s).
    pub fn write_frame(&mut self, sim: &Simulation) -> Result<(), OutputError> {
        self.write_frame_of(sim.time(), &sim.state.particles, &sim.state.walls)
    }

    /// Writes `particles` and `walls` (posed for time `t`, s) as the next frame.
    pub fn write_frame_of(
        &mut self,
        t: f64,
        particles: &crate::state::Particles,
        walls: &crate::walls::WallSet,
    ) -> Result<(), OutputError> {
        let p_rel = format!("frames/particles_{:06}.vtu", self.frames);
        let w_rel = format!("frames/walls_{:06}.vtu", self.frames);
        let p_path = self.dir.join(&p_rel);
        let w_path = self.dir.join(&w_rel);
        ctx(vtu::write_particles(&p_path, particles), "write", &p_path)?;
        let meshes = walls.drawn(self.plane_half);
        ctx(vtu::write_walls(&w_path, &meshes), "write", &w_path)?;
        self.frames += 1;
        ctx(
            self.particles_pvd.add(t, &p_rel),
            "write",
            self.particles_pvd.path(),
        )?;
        ctx(
            self.walls_pvd.add(t, &w_rel),
            "write",
            self.walls_pvd.path(),
        )?;
        Ok(())
    }

    /// Appends a row to `series.csv`, creating it with its header (from the
    /// wall names) on the first call.
    pub fn write_series_row(&mut self, sim: &Simulation) -> Result<(), OutputError> {
        let path = self.dir.join("series.csv");
        if self.series.is_none() {
            let layout = series::Layout::of(sim);
            self.series = Some(ctx(Series::create(&path, &layout), "create", &path)?);
        }
        let series = self.series.as_mut().expect("opened above");
        ctx(series.write_row(sim), "write", &path)
    }

    /// Reopens a run directory to continue it from a checkpoint: keeps the
    /// header and the first `state.series_rows` rows of `series.csv`
    /// (rows written after the checkpoint are cut off), lists exactly the
    /// checkpoint's frames in the `.pvd` files and removes frame files
    /// numbered beyond them.
    pub fn resume(
        dir: &Path,
        plane_half: f64,
        state: &OutputState,
        layout: &series::Layout,
    ) -> Result<Self, OutputError> {
        // a series.csv that cannot be read refuses the resume before any
        // frame or index is cut back
        let path = dir.join("series.csv");
        if fs::symlink_metadata(&path).is_ok() {
            ctx(crate::files::open(&path).map(|_| ()), "resume", &path)?;
        }
        let mut particles_pvd = Pvd::new(&dir.join("particles.pvd"));
        let mut walls_pvd = Pvd::new(&dir.join("walls.pvd"));
        let n = state.frame_times.len();
        for (k, &t) in state.frame_times.iter().enumerate() {
            particles_pvd.push(t, &format!("frames/particles_{k:06}.vtu"));
            walls_pvd.push(t, &format!("frames/walls_{k:06}.vtu"));
        }
        let frames = dir.join("frames");
        ctx(fs::create_dir_all(&frames), "create directory", &frames)?;
        for e in ctx(fs::read_dir(&frames), "read directory", &frames)?.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if own::frame_number(&name).is_some_and(|k| k >= n) {
                remove(&e.path())?;
            }
        }
        ctx(particles_pvd.write(), "write", particles_pvd.path())?;
        ctx(walls_pvd.write(), "write", walls_pvd.path())?;
        let series = ctx(
            Series::resume(&path, layout, state.series_rows),
            "resume",
            &path,
        )?;
        Ok(OutputDir {
            particles_pvd,
            walls_pvd,
            dir: dir.to_path_buf(),
            plane_half,
            frames: n,
            series: Some(series),
        })
    }

    /// What the files hold now, for a checkpoint.
    pub fn state(&self) -> OutputState {
        OutputState {
            series_rows: self.series.as_ref().map_or(0, |s| s.rows()),
            frame_times: self.particles_pvd.entries().iter().map(|e| e.0).collect(),
        }
    }

    /// Writes `scenario.toml` (the resolved scenario, read by `scree resume`).
    pub fn write_scenario(&self, text: &str) -> Result<(), OutputError> {
        let path = self.dir.join("scenario.toml");
        ctx(atomic::write_atomic(&path, text.as_bytes()), "write", &path)
    }

    /// Writes `summary.json`.
    pub fn write_summary(&self, summary: &Summary) -> Result<(), OutputError> {
        let path = self.dir.join("summary.json");
        ctx(summary.write(&path), "write", &path)
    }
}

/// Removes a file (or a link, not what it points to) if it exists; never
/// a directory, which is the user's.
fn remove(path: &Path) -> Result<(), OutputError> {
    let r = match fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => return Ok(()),
        Ok(_) => fs::remove_file(path),
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => Err(e),
    };
    ctx(r, "remove", path)
}

/// A fresh, empty directory for one unit test.
#[cfg(test)]
pub(crate) fn test_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scree-test-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{ContactLaw, PairCoeffs};
    use crate::sim::SimParams;
    use crate::state::Particles;
    use crate::walls::{Plane, Shape, Wall, WallSet};
    use glam::DVec3;

    fn sim() -> Simulation {
        let mut p = Particles::default();
        for k in 0..4 {
            let x = DVec3::new(0.003 * k as f64, 0.0, 0.002);
            p.push_sphere(k, x, DVec3::ZERO, DVec3::ZERO, 0.001, 2500.0);
        }
        let floor = Wall {
            name: "floor".into(),
            shapes: vec![Shape::Plane(Plane {
                point: DVec3::ZERO,
                normal: DVec3::Z,
            })],
            motion: Vec::new(),
            mesh: None,
            remove_at: None,
        };
        let c = PairCoeffs::hooke(1e4, 3e3, 0.5);
        Simulation::new(
            SimParams::default(),
            ContactLaw::default(),
            c,
            c,
            p,
            WallSet::new(vec![floor]),
        )
    }

    #[test]
    fn writes_frames_indices_series_and_summary() {
        let dir = test_dir("outdir").join("run");
        let mut out = OutputDir::create(&dir, false, 0.05).unwrap();
        let mut s = sim();
        for _ in 0..3 {
            out.write_frame(&s).unwrap();
            out.write_series_row(&s).unwrap();
            for _ in 0..10 {
                s.step();
            }
        }
        out.write_summary(&Summary::new(
            4,
            30,
            s.time(),
            1.0,
            1,
            serde_json::Value::Null,
        ))
        .unwrap();
        assert_eq!(out.frames_written(), 3);
        for f in ["particles_000002.vtu", "walls_000002.vtu"] {
            assert!(dir.join("frames").join(f).is_file(), "{f}");
        }
        let pvd = fs::read_to_string(dir.join("walls.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 3);
        assert!(pvd.contains("file=\"frames/walls_000001.vtu\""));
        let csv = fs::read_to_string(dir.join("series.csv")).unwrap();
        assert_eq!(csv.lines().count(), 4);
        assert!(csv.starts_with(
            "time,ke_translational,ke_rotational,ke_total,contacts,max_overlap_ratio,particles,particles_inserted,particles_deleted,mass_inserted,mass_deleted,mass_in_system,floor_fx,"
        ));
        assert!(dir.join("summary.json").is_file());
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .chain(fs::read_dir(dir.join("frames")).unwrap())
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn refuses_non_empty_unless_forced_and_keeps_foreign_files() {
        let dir = test_dir("outdir_force");
        fs::write(dir.join("notes.txt"), "mine").unwrap();
        let err = OutputDir::create(&dir, false, 0.05).err().unwrap();
        assert!(matches!(err, OutputError::NotEmpty { .. }));
        assert!(err.to_string().contains(&dir.display().to_string()));

        let mut out = OutputDir::create(&dir, true, 0.05).unwrap();
        let s = sim();
        out.write_frame(&s).unwrap();
        out.write_frame(&s).unwrap();
        out.write_series_row(&s).unwrap();
        fs::write(dir.join("frames").join("stray.vtu"), "x").unwrap();

        let mut out = OutputDir::create(&dir, true, 0.05).unwrap();
        assert!(dir.join("notes.txt").is_file());
        assert!(!dir.join("series.csv").exists());
        assert!(!dir.join("particles.pvd").exists());
        // the user's file in frames/ stays, scree's frames go
        let left: Vec<_> = fs::read_dir(dir.join("frames"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, ["stray.vtu"]);
        out.write_frame(&s).unwrap();
        let pvd = fs::read_to_string(dir.join("particles.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 1);
    }

    #[test]
    fn empty_existing_directory_and_file_path() {
        let dir = test_dir("outdir_empty");
        OutputDir::create(&dir, false, 1.0).unwrap();
        let file = dir.join("a_file");
        fs::write(&file, "").unwrap();
        let err = OutputDir::create(&file, true, 1.0).err().unwrap();
        assert!(matches!(err, OutputError::NotADirectory { .. }), "{err}");
    }
}
