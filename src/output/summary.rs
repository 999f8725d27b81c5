//! `summary.json`: what was run and how fast, for benchmarks and records.

use super::atomic::write_atomic;
use crate::stage::StageSeconds;
use serde::{Deserialize, Serialize};
use std::io;
use std::path::Path;

/// Run totals, written once at the end of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Particles at the end of the run.
    pub particles: usize,
    /// Steps of the run from its start, those before a resume included.
    pub steps: u64,
    /// The step this process started from: 0 for a fresh run, the
    /// checkpoint's step for a resumed one (`wall_seconds` timed the rest).
    #[serde(default)]
    pub resumed_from_step: u64,
    /// Simulated time (s).
    pub simulated_time: f64,
    /// Elapsed real time of the step loop (s).
    pub wall_seconds: f64,
    /// `particles * steps / wall_seconds`; 0 when no time elapsed (JSON has no infinity).
    pub particle_steps_per_second: f64,
    /// Worker threads used.
    pub threads: usize,
    /// Seconds of `wall_seconds` spent in each stage of the steps
    /// ([`crate::stage`]), the writing of output included.
    #[serde(default)]
    pub stage_seconds: StageSeconds,
    /// scree's version.
    pub version: String,
    /// The scenario as run, for reproduction.
    pub scenario: serde_json::Value,
    /// What entered and left the run, and what is in it at the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<FlowTotals>,
}

/// The flow's totals at the end of a run: particles and mass (kg) put in
/// (placed at the start and by inflows), deleted by outflows, in the run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FlowTotals {
    /// Particles put in, at the start and by inflows.
    pub particles_inserted: u64,
    /// Particles deleted by outflows.
    pub particles_deleted: u64,
    /// Particles in the run at the end.
    pub particles_in_system: u64,
    /// Mass put in (kg), at the start and by inflows.
    pub mass_inserted: f64,
    /// Mass deleted by outflows (kg).
    pub mass_deleted: f64,
    /// Mass in the run at the end (kg).
    pub mass_in_system: f64,
    /// Per material (kg), by name; empty without `[[materials]]`.
    pub mass_in_system_by_material: std::collections::BTreeMap<String, f64>,
}

impl Summary {
    /// Fills in the derived rate and the crate version.
    pub fn new(
        particles: usize,
        steps: u64,
        simulated_time: f64,
        wall_seconds: f64,
        threads: usize,
        scenario: serde_json::Value,
    ) -> Self {
        let rate = if wall_seconds > 0.0 {
            particles as f64 * steps as f64 / wall_seconds
        } else {
            0.0
        };
        Summary {
            particles,
            steps,
            resumed_from_step: 0,
            simulated_time,
            wall_seconds,
            particle_steps_per_second: rate,
            threads,
            stage_seconds: StageSeconds::default(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            scenario,
            flow: None,
        }
    }

    /// Writes pretty JSON to `path` atomically.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        let mut text = serde_json::to_vec_pretty(self).map_err(io::Error::other)?;
        text.push(b'\n');
        write_atomic(path, &text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::test_dir;

    #[test]
    fn round_trips_through_json() {
        let s = Summary::new(1000, 500, 0.005, 2.0, 2, serde_json::json!({"dt": 1e-5}));
        assert_eq!(s.particle_steps_per_second, 250000.0);
        assert_eq!(s.version, env!("CARGO_PKG_VERSION"));
        let path = test_dir("summary").join("summary.json");
        s.write(&path).unwrap();
        let back: Summary = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(back, s);
        assert_eq!(
            Summary::new(1, 1, 0.0, 0.0, 1, serde_json::Value::Null).particle_steps_per_second,
            0.0
        );
    }
}
