//! The blast-furnace charging case: bell-less top charging through a
//! rotating, tilting chute (the paper's introduction and Fig. 18).
//!
//! The furnace's axis is the z axis through the origin, up is +z (a
//! furnace scenario's gravity points along -z). A scenario's `[furnace]`
//! table ([`spec`]) names the throat, the chute, the feeder tube and the
//! charging program; the scenario's validator turns it into ordinary walls
//! and inflows, with the chute's triangles generated from its parameters
//! ([`geometry`]) and the chute's tilt program and the batches' feed times
//! from the rings ([`program`]), so a user changes a number, not a CAD
//! file. [`Layout`] is what the analysis reads back. [`trajectory`] is the
//! point-mass model of a particle's path down the chute and through the
//! air. docs/furnace.md states the conventions and every metric.

pub mod geometry;
pub mod program;
pub mod spec;
pub mod trajectory;

pub use spec::FurnaceSpec;

use glam::DVec3;

/// A furnace scenario as the analysis needs it, resolved from its
/// `[furnace]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Height (m) of the initial, flat burden surface (the stock level).
    pub stock_level: f64,
    /// Radius (m) of the throat wall.
    pub throat_radius: f64,
    /// The chute's hinge point (m), on the furnace axis.
    pub pivot: DVec3,
    /// Length (m) of the chute's trough along its axis.
    pub chute_length: f64,
    /// The chute wall's name (its `series.csv` columns).
    pub chute_wall: String,
    /// The chute's rotation speed about +z (rev/min, signed).
    pub rpm: f64,
    /// The batches in charging order.
    pub batches: Vec<BatchInfo>,
}

/// One batch of a charging program, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchInfo {
    /// The batch's name (its inflow's name, `series.csv` columns).
    pub name: String,
    /// Index of its material (the particle frames' `material`).
    pub material: u16,
    /// The material's name.
    pub material_name: String,
    /// Mass charged (kg).
    pub mass: f64,
    /// Time (s) the feed starts at the feeder's top.
    pub feed_start: f64,
    /// Time (s) the feed ends.
    pub feed_end: f64,
    /// The rings, in order.
    pub rings: Vec<Ring>,
}

/// One ring of a batch: the chute at one tilt for a number of rotations.
#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    /// The chute's tilt from the vertical (degrees).
    pub tilt_deg: f64,
    /// Chute rotations at this tilt.
    pub rotations: f64,
    /// Time (s) the chute reaches this tilt.
    pub start: f64,
    /// Time (s) the chute leaves it.
    pub end: f64,
}

/// The furnace of a scenario that has a valid `[furnace]` table.
pub fn layout(loaded: &crate::scenario::Loaded) -> Option<Layout> {
    let f = loaded.scenario.furnace.as_ref()?;
    let r = crate::scenario::build::furnace::resolve(&loaded.scenario)?;
    let batches = (f.batches.iter().zip(r.timeline.batches))
        .map(|(b, t)| BatchInfo {
            name: b.name.clone(),
            material: loaded.setup.material_index(&b.material).unwrap_or(0),
            material_name: b.material.clone(),
            mass: b.mass,
            feed_start: t.feed_start,
            feed_end: t.feed_end,
            rings: t.rings,
        })
        .collect();
    Some(Layout {
        stock_level: f.stock_level,
        throat_radius: f.throat_radius,
        pivot: DVec3::new(0.0, 0.0, r.pivot_z),
        chute_length: f.chute.length,
        chute_wall: crate::scenario::build::furnace::WALLS[3].to_string(),
        rpm: f.chute.rpm,
        batches,
    })
}

/// The charging program in words, a line per batch and per ring, as
/// `scree check` prints it.
pub fn program_lines(f: &Layout) -> Vec<String> {
    let mut out = vec![format!(
        "furnace: throat radius {} m, stock level z = {} m, chute `{}` {} m long hinged at z = {} m, {} rpm",
        f.throat_radius, f.stock_level, f.chute_wall, f.chute_length, f.pivot.z, f.rpm
    )];
    for b in &f.batches {
        out.push(format!(
            "batch `{}`: {} kg of {}, fed from {:.3} s to {:.3} s at {:.4} kg/s",
            b.name,
            b.mass,
            b.material_name,
            b.feed_start,
            b.feed_end,
            b.mass / (b.feed_end - b.feed_start)
        ));
        for r in &b.rings {
            out.push(format!(
                "  ring: tilt {} degrees, {} rotations, from {:.3} s to {:.3} s at the chute",
                r.tilt_deg, r.rotations, r.start, r.end
            ));
        }
    }
    out
}
