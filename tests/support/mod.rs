//! Shared support of the integration tests: set-up builders, analytic
//! closed forms, scenario texts and the `scree` binary runner.
//!
//! - [`sim`]: [`SimBuilder`] (a `Simulation` from defaults and chained
//!   setters), contact laws and friction coefficients, walls, sphere packs,
//!   state bits for bit-identity checks;
//! - [`impact`]: [`ImpactBuilder`] (one sphere onto the floor, or two
//!   spheres head-on), [`run_impact`] and its [`Impact`] record, Hertz
//!   closed forms and materials;
//! - [`scenarios`]: the box scenario text and checked edits of it;
//! - [`binary`]: running the `scree` binary, scratch directories.
//!
//! Every test crate includes this module with `mod support;` and uses only
//! part of it; the allowance keeps the parts one crate leaves unused from
//! warning in that crate.
#![allow(dead_code)]

pub mod binary;
pub mod impact;
pub mod scenarios;
pub mod sim;

// a crate that uses no impact (or no builder) would warn of the unused
// re-export, as of unused items
#[allow(unused_imports)]
pub use impact::*;
#[allow(unused_imports)]
pub use sim::*;

use scree::state::Particles;

/// Standard gravity (m/s^2).
pub const G: f64 = 9.81;
/// Default sphere radius (m) and density (kg/m^3) of the single-particle tests.
pub const RADIUS: f64 = 0.005;
pub const DENSITY: f64 = 2500.0;

/// Mass (kg) of a solid sphere of radius `r` (m) and density `rho` (kg/m^3).
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// Relative error `|measured - expected| / |expected|`.
pub fn rel_err(measured: f64, expected: f64) -> f64 {
    (measured - expected).abs() / expected.abs()
}

/// Total kinetic energy (J), translational plus rotational.
pub fn ke(p: &Particles) -> f64 {
    p.kinetic_translational() + p.kinetic_rotational()
}

/// Largest particle speed (m/s).
pub fn max_speed(p: &Particles) -> f64 {
    p.v.iter().map(|v| v.length()).fold(0.0, f64::max)
}
