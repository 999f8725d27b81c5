//! Metrics of finished runs, for `scree analyze` and `scree reproduce`.
//!
//! A run directory is read back as written by `scree run`: `summary.json`
//! (the resolved scenario: geometry, gravity, densities), `series.csv` and
//! the particle frames listed in `particles.pvd`. The case is told from the
//! scenario: a `[furnace]` table makes a furnace; an outflow with an
//! `orifice_diameter` a hopper; then from the walls: a rotating wall makes
//! a drum, a fixed horizontal plate a ledge.
//! Definitions: docs/reproduce.md, and docs/furnace.md for the furnace.

pub mod drum;
pub mod error;
pub mod frames;
pub mod furnace;
pub mod hopper;
pub mod ledge;
pub mod paper;
pub mod series;
pub mod stats;

pub use drum::{DrumGeometry, DrumMetrics};
pub use error::AnalysisError;
pub use frames::Frame;
pub use furnace::FurnaceMetrics;
pub use hopper::{HopperGeometry, HopperMetrics};
pub use ledge::{LedgeGeometry, LedgeMetrics};
pub use series::Table;

use crate::scenario::Loaded;
use crate::walls::Shape;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Frames averaged for the drum metrics: the last this many seconds.
pub const DRUM_FRAME_SPAN: f64 = 1.0;

/// What kind of test a run is.
#[derive(Clone, Debug, PartialEq)]
pub enum Case {
    /// A drum: its wall's name and geometry.
    Drum {
        /// The drum wall's name.
        wall: String,
        /// Its geometry.
        geometry: DrumGeometry,
    },
    /// A ledge: the fixed section's geometry.
    Ledge {
        /// The fixed section's geometry.
        geometry: LedgeGeometry,
    },
    /// A hopper discharging through an orifice into an outflow.
    Hopper {
        /// What the hopper metrics need from the scenario.
        geometry: HopperGeometry,
    },
    /// A blast furnace charged through a rotating chute.
    Furnace {
        /// The furnace's throat, chute and charging program.
        layout: crate::furnace::Layout,
    },
}

/// The metrics of one run, tagged by case (`"case": "drum"`, `"ledge"`,
/// `"hopper"` or `"furnace"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "case", rename_all = "lowercase")]
pub enum Metrics {
    /// A drum's metrics.
    Drum(DrumMetrics),
    /// A ledge's metrics.
    Ledge(LedgeMetrics),
    /// A hopper's metrics.
    Hopper(HopperMetrics),
    /// A furnace's metrics, per batch.
    Furnace(FurnaceMetrics),
}

/// A finished run directory.
pub struct RunDir {
    /// The run directory.
    pub dir: PathBuf,
    /// The scenario as it was run (from `summary.json`).
    pub loaded: Loaded,
    /// `(time, path)` of the particle frames.
    pub frames: Vec<(f64, PathBuf)>,
    /// Its `series.csv`.
    pub series: Table,
}

impl RunDir {
    /// Reads `summary.json`, `series.csv` and `particles.pvd` of `dir`.
    pub fn open(dir: &Path) -> Result<Self, AnalysisError> {
        let sp = dir.join("summary.json");
        let text = crate::files::read_text(&sp, crate::files::SUMMARY_CAP).map_err(|source| {
            AnalysisError::NoRun {
                dir: dir.to_path_buf(),
                summary: sp.clone(),
                source,
            }
        })?;
        let summary: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| AnalysisError::Json(e).in_file(&sp))?;
        let table: toml::Table = serde_json::from_value(summary["scenario"].clone())
            .map_err(|e| AnalysisError::Format(format!("`scenario`: {e}")).in_file(&sp))?;
        let toml_text = toml::to_string(&table)
            .map_err(|e| AnalysisError::Format(e.to_string()).in_file(&sp))?;
        let place = format!("{}, its `scenario` table", sp.display());
        let loaded = Loaded::from_text(&place, &toml_text, &[])
            .map_err(|e| AnalysisError::Scenario(e.located_at(&place)))?;
        Ok(RunDir {
            frames: frames::frame_index(dir)?,
            series: Table::read(&dir.join("series.csv"))?,
            dir: dir.to_path_buf(),
            loaded,
        })
    }

    /// The case, from the walls.
    pub fn case(&self) -> Result<Case, AnalysisError> {
        case_of(&self.loaded)
    }

    /// Mean particle density (kg/m^3) over the insertion groups.
    pub fn density(&self) -> f64 {
        let g = &self.loaded.setup.groups;
        g.iter().map(|g| g.density).sum::<f64>() / g.len().max(1) as f64
    }

    /// Reads the frame with index `k`.
    pub fn frame(&self, k: usize) -> Result<Frame, AnalysisError> {
        let (t, p) = &self.frames[k];
        frames::read_frame(*t, p)
    }

    /// The index of the frame nearest to time `t` (s).
    pub fn frame_near(&self, t: f64) -> Option<usize> {
        (0..self.frames.len()).min_by(|&a, &b| {
            (self.frames[a].0 - t)
                .abs()
                .total_cmp(&(self.frames[b].0 - t).abs())
        })
    }

    /// The case's metrics.
    pub fn metrics(&self) -> Result<Metrics, AnalysisError> {
        self.metrics_with(&furnace::Options::default())
    }

    /// The case's metrics, a furnace's with the choices `o`.
    pub fn metrics_with(&self, o: &furnace::Options) -> Result<Metrics, AnalysisError> {
        if self.frames.is_empty() {
            return Err(AnalysisError::unfit(format!(
                "{}: no particle frames",
                self.dir.display()
            )));
        }
        match self.case()? {
            Case::Drum { wall, geometry } => {
                let ks = drum::window(&self.frames, DRUM_FRAME_SPAN, geometry.start);
                let fs = ks
                    .into_iter()
                    .map(|k| self.frame(k))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Metrics::Drum(drum::metrics(
                    &geometry,
                    &fs,
                    &self.series,
                    &wall,
                )))
            }
            Case::Ledge { geometry } => {
                let f = self.frame(self.frames.len() - 1)?;
                Ok(Metrics::Ledge(ledge::metrics(
                    &geometry,
                    &f,
                    self.density(),
                )))
            }
            Case::Hopper { geometry } => {
                let at = |t: f64| {
                    let k = (0..self.frames.len())
                        .rfind(|&k| self.frames[k].0 <= t + 1e-9)
                        .unwrap_or(0);
                    self.frame(k)
                };
                hopper::metrics(&geometry, &self.series, at, self.density()).map(Metrics::Hopper)
            }
            Case::Furnace { layout } => furnace::of_run(self, &layout, o).map(Metrics::Furnace),
        }
    }
}

/// Tells the case from a scenario: a `[furnace]` table makes a furnace
/// (before any other rule: its chute spins, but it is no drum); the first
/// outflow with an `orifice_diameter` a hopper; otherwise, from the walls,
/// the first spinning wall makes a drum, or the first horizontal plate
/// that is never removed a ledge.
pub fn case_of(loaded: &Loaded) -> Result<Case, AnalysisError> {
    if let Some(layout) = crate::furnace::layout(loaded) {
        return Ok(Case::Furnace { layout });
    }
    let g = loaded.setup.params.gravity;
    let down = g.normalize_or_zero();
    if down == glam::DVec3::ZERO {
        return Err(AnalysisError::unfit(
            "the scenario has no gravity: cannot tell up from down",
        ));
    }
    let walls = &loaded.setup.walls;
    let outflows = &loaded.scenario.outflows;
    if let Some((o, d)) = outflows
        .iter()
        .find_map(|o| o.orifice_diameter.map(|d| (o, d)))
    {
        return Ok(Case::Hopper {
            geometry: HopperGeometry {
                outflow: o.name.clone(),
                orifice_diameter: d,
                up: -down,
                g: g.length(),
                removals: walls.iter().filter_map(|w| w.remove_at).collect(),
            },
        });
    }
    if let Some((w, r)) = walls.iter().find_map(|w| w.spin().map(|r| (w, r))) {
        let spin = if r.omega < 0.0 { -r.axis } else { r.axis };
        return Ok(Case::Drum {
            wall: w.name.clone(),
            geometry: DrumGeometry {
                center: r.point,
                spin,
                down,
                start: r.start,
            },
        });
    }
    for w in walls.iter().filter(|w| w.remove_at.is_none()) {
        for s in &w.shapes {
            if let Shape::Plate(p) = s
                && p.normal.cross(down).length() < 1e-9
            {
                return Ok(Case::Ledge {
                    geometry: LedgeGeometry {
                        center: p.center,
                        u: p.u,
                        v: p.v(),
                        up: -down,
                        half: p.half,
                    },
                });
            }
        }
    }
    Err(AnalysisError::unfit(
        "not a drum (no rotating wall) nor a ledge (no fixed horizontal plate)",
    ))
}
