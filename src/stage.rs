//! The stages of a step, named in one place, and the seconds each took.
//!
//! A step ([`crate::sim::Simulation::steps_while`]) runs them in this
//! order, most of them inside the one parallel force pass
//! ([`crate::forces`]); the driver's writing of series, frames and
//! checkpoints is the last. [`StageSeconds`] counts each stage's wall
//! time; inside the force pass the parallel region's wall time is split
//! between `pairs`, `walls`, `meshes` and `integrate` in proportion to the
//! time its threads spent on each (summed over the threads), so that the
//! stages add up to no more than the time the steps took. Timing reads the
//! clock only and never changes a bit of the trajectory.

use std::time::Instant;

/// One stage of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The neighbour lists: the rebuild test, builds, appends and cell
    /// re-ordering; in the force pass, the partition into ranges and the
    /// near lists' choice.
    Lists,
    /// The particle pairs' contacts, and their histories kept after the pass.
    Pairs,
    /// Contacts with plane-like walls, the walls' motion and their loads.
    Walls,
    /// Contacts with triangle-mesh walls.
    Meshes,
    /// Inflows and outflows.
    Flow,
    /// Velocity Verlet's kicks and drifts (those fused into the force pass
    /// included), gravity, and the energy audit's sums.
    Integrate,
    /// The driver's output: series rows, frames and checkpoints.
    Output,
}

impl Stage {
    /// Every stage, in step order.
    pub const ALL: [Stage; 7] = [
        Stage::Lists,
        Stage::Pairs,
        Stage::Walls,
        Stage::Meshes,
        Stage::Flow,
        Stage::Integrate,
        Stage::Output,
    ];

    /// The stage's name, as `summary.json` and `scree bench --json` key it.
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Lists => "lists",
            Stage::Pairs => "pairs",
            Stage::Walls => "walls",
            Stage::Meshes => "meshes",
            Stage::Flow => "flow",
            Stage::Integrate => "integrate",
            Stage::Output => "output",
        }
    }
}

/// Seconds (wall time) spent in each stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageSeconds([f64; Stage::ALL.len()]);

impl StageSeconds {
    /// The seconds of `stage`.
    pub fn get(&self, stage: Stage) -> f64 {
        self.0[stage as usize]
    }

    /// Adds `seconds` to `stage`.
    pub fn add(&mut self, stage: Stage, seconds: f64) {
        self.0[stage as usize] += seconds;
    }

    /// The seconds of every stage.
    pub fn total(&self) -> f64 {
        self.0.iter().sum()
    }

    /// Every stage with its seconds, in step order.
    pub fn iter(&self) -> impl Iterator<Item = (Stage, f64)> + '_ {
        Stage::ALL.iter().map(|&s| (s, self.get(s)))
    }

    /// What was spent since `before` (an earlier reading of the same counters).
    pub fn since(&self, before: &StageSeconds) -> StageSeconds {
        StageSeconds(std::array::from_fn(|i| self.0[i] - before.0[i]))
    }
}

impl std::ops::AddAssign for StageSeconds {
    fn add_assign(&mut self, o: StageSeconds) {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a += b;
        }
    }
}

/// An object keyed by [`Stage::name`], seconds as values.
impl serde::Serialize for StageSeconds {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(Stage::ALL.len()))?;
        for (stage, secs) in self.iter() {
            m.serialize_entry(stage.name(), &secs)?;
        }
        m.end()
    }
}

/// The object [`StageSeconds`] serializes to; a stage it lacks is 0 and a
/// key that names none is ignored.
impl<'de> serde::Deserialize<'de> for StageSeconds {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let m = std::collections::BTreeMap::<String, f64>::deserialize(d)?;
        let mut out = StageSeconds::default();
        for stage in Stage::ALL {
            out.add(stage, m.get(stage.name()).copied().unwrap_or(0.0));
        }
        Ok(out)
    }
}

/// A stopwatch that hands the time since its last lap to a stage.
#[derive(Clone, Copy, Debug)]
pub struct Lap(Instant);

impl Lap {
    /// Starts timing now.
    pub fn start() -> Self {
        Lap(Instant::now())
    }

    /// Adds the seconds since the last lap (or the start) to `stage` in
    /// `to` and starts the next lap.
    pub fn lap(&mut self, to: &mut StageSeconds, stage: Stage) {
        to.add(stage, self.take());
    }

    /// The seconds since the last lap (or the start); starts the next lap.
    pub fn take(&mut self) -> f64 {
        let now = Instant::now();
        let secs = (now - self.0).as_secs_f64();
        self.0 = now;
        secs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_seconds_round_trip_by_name() {
        let mut s = StageSeconds::default();
        s.add(Stage::Pairs, 1.5);
        s.add(Stage::Output, 0.25);
        let j = serde_json::to_value(s).unwrap();
        let names: Vec<_> = j.as_object().unwrap().keys().cloned().collect();
        assert_eq!(names.len(), Stage::ALL.len());
        assert_eq!(j["pairs"], 1.5);
        assert_eq!(j["output"], 0.25);
        assert_eq!(j["lists"], 0.0);
        let back: StageSeconds = serde_json::from_value(j).unwrap();
        assert_eq!(back, s);
        assert_eq!(s.total(), 1.75);
    }
}
