//! scree: a soft-sphere discrete element method (DEM) simulator.
//!
//! A time step ([`sim::Simulation::steps_while`]) is the opening kick and
//! drift, the walls' motion, the neighbour lists' rebuild test, the
//! inflows and outflows where they are due, the lists' build (or the new
//! particles appended to them), then the force pass, which ends with the
//! closing kick. The
//! modules by what they hold:
//!
//! - [`state`]: particles as a structure of arrays, addressed by global id;
//! - [`insert`]: placing particles in regions from size distributions;
//! - [`flow`]: inflows and outflows during a run, and their ledger;
//! - [`neighbor`]: cell grid, Verlet lists and the id-keyed contact histories;
//! - [`contact`]: the contact law (normal, damping, sliding, rolling, twisting)
//!   as pure functions over plain data, scalar and packed;
//! - [`contact_list`]: a simulation's pair contacts as plain data;
//! - [`walls`]: rigid walls with prescribed rotation and removal;
//! - [`forces`]: the force pass, where the stages meet: per range of
//!   particles, on the step's thread team, it walks the neighbour lists
//!   and writes their contact histories, evaluates the contact law for
//!   pairs and walls, adds gravity, and ends with the closing kick and, in
//!   a span of steps, the next step's opening kick and drift (from
//!   [`integrate`]), so that a step is one parallel region;
//! - [`isa`]: the instruction set the force pass runs in, chosen at run time;
//! - [`integrate`]: velocity Verlet: the kick and drift passes, and the
//!   fused kicks the force pass runs per range;
//! - [`team`]: the persistent worker threads of a step's parallel regions;
//! - [`sim`]: the step loop tying them together;
//! - [`stage`]: the step's stages by name, and the seconds each took;
//! - [`energy`]: the energy audit's sums over a run;
//! - [`driver`]: a run to its end: outputs, checkpoints, blow-up checks, signals;
//! - [`scenario`]: TOML input, overrides and validation;
//! - [`output`]: ParaView (VTU/PVD), CSV series, JSON summary;
//! - [`checkpoint`]: complete run state for `scree resume`;
//! - [`analysis`]: metrics of finished runs (drum, ledge);
//! - [`render`]: pictures of particle frames and plots;
//! - [`bench`](mod@bench): the fixed benchmark cases and their timing;
//! - [`machine`]: worker thread pools and the clock probe;
//! - [`files`]: reading the files a user names: regular files only, capped;
//! - [`error`]: what commands fail with, their messages and exit statuses;
//! - `cli`: the `scree` command line (the default cargo feature `cli`).

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod analysis;
pub mod bench;
pub mod checkpoint;
#[cfg(feature = "cli")]
pub mod cli;
pub mod contact;
pub mod contact_list;
pub mod driver;
pub mod energy;
pub mod error;
pub mod files;
pub mod flow;
pub mod forces;
pub mod furnace;
pub mod insert;
pub mod integrate;
pub mod isa;
pub mod machine;
pub mod neighbor;
pub mod output;
pub mod render;
pub mod scenario;
pub mod sim;
pub mod stage;
pub mod state;
pub mod team;
pub mod walls;
