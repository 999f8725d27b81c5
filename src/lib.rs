//! scree: a soft-sphere discrete element method (DEM) simulator.
//!
//! The crate follows the stages of a time step; each module touches only
//! its own stage:
//!
//! - [`state`]: particles as a structure of arrays, addressed by global id;
//! - [`insert`]: placing particles in regions from size distributions;
//! - [`neighbor`]: cell grid, Verlet lists and the id-keyed contact histories;
//! - [`contact`]: the contact law (normal, damping, sliding, rolling, twisting)
//!   as pure functions over plain data;
//! - [`walls`]: rigid walls with prescribed rotation and removal;
//! - [`forces`]: the force pass (pairs, walls, gravity), serial or split by
//!   particle ranges over threads;
//! - [`integrate`]: velocity Verlet;
//! - [`sim`]: the step loop tying them together;
//! - [`driver`]: a run to its end: outputs, checkpoints, blow-up checks, signals;
//! - [`scenario`]: TOML input, overrides and validation;
//! - [`output`]: ParaView (VTU/PVD), CSV series, JSON summary;
//! - [`checkpoint`]: complete run state for `scree resume`;
//! - [`analysis`]: metrics of finished runs (drum, ledge);
//! - [`render`]: pictures of particle frames and plots;
//! - [`bench`](mod@bench): the fixed benchmark cases and their timing;
//! - [`error`]: what commands fail with, their messages and exit statuses;
//! - [`cli`]: the `scree` command line.

pub mod analysis;
pub mod bench;
pub mod checkpoint;
pub mod cli;
pub mod contact;
pub mod driver;
pub mod error;
pub mod forces;
pub mod insert;
pub mod integrate;
pub mod neighbor;
pub mod output;
pub mod render;
pub mod scenario;
pub mod sim;
pub mod state;
pub mod team;
pub mod walls;
