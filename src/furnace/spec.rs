//! The `[furnace]` table of a scenario: the throat, the chute, the feeder
//! tube and the charging program (docs/furnace.md). Every length in m,
//! every angle in degrees, every time in s.

use crate::scenario::schema::RadiusSpec;
use serde::{Deserialize, Serialize};

/// `[furnace]`: a bell-less top about the z axis, charged through a
/// rotating, tilting chute.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FurnaceSpec {
    /// Radius of the throat wall, a cylinder about the z axis (m).
    pub throat_radius: f64,
    /// Height of the throat wall above the stock level (m).
    pub throat_height: f64,
    /// Height of the flat burden surface at the start, the stock level (m).
    #[serde(default)]
    pub stock_level: f64,
    /// Material of the throat, the stock-level floor and the feeder tube
    /// (a `[[materials]]` name); default none (`[contact.wp]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// `[furnace.chute]`.
    pub chute: ChuteSpec,
    /// `[furnace.feeder]`.
    pub feeder: FeederSpec,
    /// `[[furnace.batches]]`, in charging order.
    pub batches: Vec<BatchSpec>,
}

/// `[furnace.chute]`: a trough hung from a hinge on the furnace axis,
/// turning about the axis and tilting about the hinge.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ChuteSpec {
    /// Length of the trough along its axis (m).
    pub length: f64,
    /// Width of the trough (m): the semicircle's diameter or the
    /// rectangle's floor width.
    pub width: f64,
    /// Cross-section: `"semicircle"` or `"rectangle"`.
    #[serde(default = "default_profile")]
    pub profile: String,
    /// Height of a rectangular trough's side walls (m); default half the width.
    pub depth: Option<f64>,
    /// Distance along the chute from the hinge to the trough's upper end (m).
    #[serde(default)]
    pub offset: f64,
    /// Height of the hinge above the stock level (m).
    pub pivot_height: f64,
    /// Rotation speed about +z (rev/min; positive is anticlockwise seen from above).
    pub rpm: f64,
    /// Azimuth the chute points to at t = 0 (degrees from +x towards +y).
    #[serde(default)]
    pub azimuth: f64,
    /// How fast the chute tilts from one ring's angle to the next (degrees/s).
    #[serde(default = "default_tilt_speed")]
    pub tilt_speed: f64,
    /// The chute's material (a `[[materials]]` name); default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Facets across the trough's profile.
    #[serde(default = "default_segments")]
    pub segments: u64,
}

/// `[furnace.feeder]`: the central feeder tube above the hinge, through
/// whose top the batches enter.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FeederSpec {
    /// Inner radius of the tube (m).
    pub radius: f64,
    /// Length of the tube (m).
    pub length: f64,
    /// Height of the tube's lower end above the hinge (m).
    #[serde(default)]
    pub gap: f64,
    /// Downward speed of the particles as they enter at the tube's top (m/s).
    #[serde(default = "default_feed_speed")]
    pub speed: f64,
}

/// `[[furnace.batches]]`: one batch of the charging program.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BatchSpec {
    /// The batch's name: its inflow's name in messages and `series.csv`.
    pub name: String,
    /// Its material (a `[[materials]]` name).
    pub material: String,
    /// Mass charged (kg).
    pub mass: f64,
    /// The particles' radius distribution, as for `[[particles]]`.
    pub radius: RadiusSpec,
    /// Time the feed starts (s); default: when the previous batch's feed
    /// ended, plus `gap`.
    pub start: Option<f64>,
    /// Pause after the previous batch's feed (s), when `start` is not given.
    #[serde(default)]
    pub gap: f64,
    /// The rings: the chute's tilts and the rotations at each, in order.
    pub rings: Vec<RingSpec>,
}

/// One ring of a batch: `{ tilt = degrees from the vertical, rotations = n }`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RingSpec {
    /// The chute's tilt from the vertical (degrees).
    pub tilt: f64,
    /// Rotations of the chute at this tilt.
    pub rotations: f64,
}

fn default_profile() -> String {
    "semicircle".into()
}

fn default_tilt_speed() -> f64 {
    10.0
}

fn default_segments() -> u64 {
    16
}

fn default_feed_speed() -> f64 {
    1.0
}
