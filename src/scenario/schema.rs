//! The scenario file's schema: every key, its unit and its default.
//!
//! Sections map one-to-one onto TOML tables; docs/scenario.md documents each
//! key. Shapes and distributions are flat tables with a `kind` (or
//! `distribution`) string, so every error can name the exact key. The
//! contact models' defaults are those of [`ContactLaw::default`].

use crate::contact::ContactLaw;
use serde::{Deserialize, Serialize};

/// A whole scenario.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[run]`: time stepping (duration, time step, seed, gravity).
    pub run: Run,
    /// `[neighbor]`: the neighbour search.
    #[serde(default)]
    pub neighbor: Neighbor,
    /// `[contact]`: the contact law and its coefficients.
    pub contact: Contact,
    /// `[output]`: what is written and how often.
    #[serde(default)]
    pub output: Output,
    /// `[[particles]]`: the groups placed at the start.
    #[serde(default)]
    pub particles: Vec<Insert>,
    /// `[[walls]]`: the rigid walls.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// The materials that particle groups, inflows and walls name.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<MaterialSpec>,
    /// Particles added during the run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inflows: Vec<InflowSpec>,
    /// Where particles leave the run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outflows: Vec<OutflowSpec>,
    /// `[checkpoint]`: when the run saves its complete state.
    #[serde(default)]
    pub checkpoint: CheckpointSpec,
    /// `[checks]`: blow-up detection in the run loop.
    #[serde(default)]
    pub checks: Checks,
    /// `[furnace]`: a blast furnace's throat, chute and charging program,
    /// which add walls and inflows (docs/furnace.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub furnace: Option<crate::furnace::FurnaceSpec>,
}

/// `[checkpoint]`: when a run saves its complete state (docs/checkpoints.md).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CheckpointSpec {
    /// Simulated time between checkpoints (s); 0: none by simulated time.
    #[serde(default)]
    pub interval: f64,
    /// Wall-clock time between checkpoints (s); 0: none by wall-clock time.
    #[serde(default = "default_wall_interval")]
    pub wall_interval: f64,
    /// Regular checkpoints kept (the newest ones).
    #[serde(default = "default_keep")]
    pub keep: u64,
}

impl Default for CheckpointSpec {
    fn default() -> Self {
        CheckpointSpec {
            interval: 0.0,
            wall_interval: default_wall_interval(),
            keep: default_keep(),
        }
    }
}

/// `[checks]`: blow-up detection in the run loop.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Checks {
    /// Stop when an overlap exceeds this fraction of the smaller radius.
    #[serde(default = "default_max_overlap")]
    pub max_overlap_ratio: f64,
    /// Undamped runs only: stop when the mechanical energy grows by more
    /// than this fraction of the largest kinetic + spring energy seen.
    #[serde(default = "default_energy_growth")]
    pub energy_growth: f64,
    /// Scan every position and velocity for non-finite values every this many steps.
    #[serde(default = "default_scan_interval")]
    pub scan_interval: u64,
}

impl Default for Checks {
    fn default() -> Self {
        Checks {
            max_overlap_ratio: default_max_overlap(),
            energy_growth: default_energy_growth(),
            scan_interval: default_scan_interval(),
        }
    }
}

fn default_wall_interval() -> f64 {
    600.0
}
fn default_keep() -> u64 {
    2
}
fn default_max_overlap() -> f64 {
    0.5
}
fn default_energy_growth() -> f64 {
    0.05
}
fn default_scan_interval() -> u64 {
    16
}

/// `[run]`: time stepping.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Simulated time (s).
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// Seed of the insertion random number generator.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Gravitational acceleration (m/s^2).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Largest allowed `dt / t_c` (t_c: shortest contact duration).
    #[serde(default = "default_max_dt_fraction")]
    pub max_dt_fraction: f64,
    /// Run even if `dt` exceeds `max_dt_fraction * t_c`.
    #[serde(default)]
    pub allow_large_dt: bool,
    /// Impact speed (m/s) used to estimate the Hertzian contact duration.
    #[serde(default = "default_reference_speed")]
    pub reference_speed: f64,
    /// The velocity the contact law reads: "half-step" or "synchronized"
    /// ([`crate::integrate::VelocityAtForce`]).
    #[serde(default = "default_velocity_at_force")]
    pub velocity_at_force: String,
}

/// `[neighbor]`: neighbour search.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Neighbor {
    /// Verlet skin (m); default: half the smallest particle radius.
    pub skin: Option<f64>,
    /// Re-order particles in cell order every this many steps (0: never).
    #[serde(default = "default_reorder")]
    pub reorder_interval: u64,
}

impl Default for Neighbor {
    fn default() -> Self {
        Neighbor {
            skin: None,
            reorder_interval: default_reorder(),
        }
    }
}

/// `[contact]`: the contact law and its coefficients.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// `hooke` or `hertz`.
    #[serde(default = "default_normal")]
    pub normal: String,
    /// `rd` or `nrd`.
    #[serde(default = "default_damping")]
    pub damping: String,
    /// `epsd`, `cdt`, `viscous` or `none`.
    #[serde(default = "default_rolling")]
    pub rolling: String,
    /// `rsr`, `ssr` or `objective`.
    #[serde(default = "default_bending")]
    pub bending: String,
    /// Elastic-plastic twisting friction on or off.
    #[serde(default = "default_twisting")]
    pub twisting: bool,
    /// Normal stiffness k_n (N/m), Hooke.
    pub kn: Option<f64>,
    /// Tangential stiffness k_s (N/m), Hooke.
    pub ks: Option<f64>,
    /// Rolling stiffness k_r (N/m); default: the tangential stiffness.
    pub kr: Option<f64>,
    /// Twisting stiffness k_t (N m/rad); default: tangential stiffness times R_r^2.
    pub kt: Option<f64>,
    /// Rolling and twisting damping ratio eta_r (dimensionless).
    #[serde(default)]
    pub eta_r: f64,
    /// CDT switches off below this relative angular speed (rad/s).
    #[serde(default = "default_cdt_threshold")]
    pub cdt_threshold: f64,
    /// Particle Young's modulus (Pa), Hertz.
    pub youngs_modulus: Option<f64>,
    /// Particle Poisson ratio, Hertz.
    pub poisson_ratio: Option<f64>,
    /// Wall Young's modulus (Pa), Hertz; default: the particles'.
    pub wall_youngs_modulus: Option<f64>,
    /// Wall Poisson ratio, Hertz; default: the particles'.
    pub wall_poisson_ratio: Option<f64>,
    /// Particle-particle coefficients.
    pub pp: PairKind,
    /// Wall-particle coefficients.
    pub wp: PairKind,
    /// `[[contact.pairs]]`: the coefficients of given material pairs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pairs: Vec<MaterialPair>,
}

/// `[[contact.pairs]]`: the coefficients of the contacts between two
/// materials (particle-particle, and particle-wall for a wall of one of
/// them), with the keys and defaults of `[contact.pp]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialPair {
    /// The two `[[materials]]` names (the same name twice for a material
    /// with itself).
    pub materials: [String; 2],
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Sliding friction mu_s.
    #[serde(default)]
    pub mu_s: f64,
    /// Rolling friction mu_r.
    #[serde(default)]
    pub mu_r: f64,
    /// Twisting friction mu_t.
    #[serde(default)]
    pub mu_t: f64,
    /// Viscous rolling coefficient mu_v (s/m).
    #[serde(default)]
    pub mu_v: f64,
}

/// `[contact.pp]` / `[contact.wp]`: coefficients of one pair kind.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PairKind {
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Sliding friction mu_s.
    #[serde(default)]
    pub mu_s: f64,
    /// Rolling friction mu_r.
    #[serde(default)]
    pub mu_r: f64,
    /// Twisting friction mu_t.
    #[serde(default)]
    pub mu_t: f64,
    /// Viscous rolling coefficient mu_v (s/m).
    #[serde(default)]
    pub mu_v: f64,
}

/// `[output]`: what is written and how often.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Interval between `series.csv` rows (s).
    #[serde(default = "default_series_interval")]
    pub series_interval: f64,
    /// Interval between ParaView frames (s); 0 writes only the first and last.
    #[serde(default = "default_frame_interval")]
    pub frame_interval: f64,
    /// Half size (m) of the square drawn for an infinite plane.
    #[serde(default = "default_plane_display")]
    pub plane_display_half: f64,
    /// Keep the energy audit and write its columns to `series.csv`.
    #[serde(default = "default_energy_audit")]
    pub energy_audit: bool,
}

fn default_energy_audit() -> bool {
    false
}

impl Default for Output {
    fn default() -> Self {
        Output {
            series_interval: default_series_interval(),
            frame_interval: default_frame_interval(),
            plane_display_half: default_plane_display(),
            energy_audit: default_energy_audit(),
        }
    }
}

/// `[[particles]]`: one insertion group.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Insert {
    /// Number of particles (give this or `mass`).
    pub count: Option<u64>,
    /// Target total mass (kg): particles are added until it is reached.
    pub mass: Option<f64>,
    /// Density (kg/m^3); give this or `material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// The particles' material (a `[[materials]]` name), which gives the
    /// density; default: the first material (or the one implicit material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// The radius distribution (m).
    pub radius: RadiusSpec,
    /// Where the particles are placed.
    pub region: RegionSpec,
    /// Placement tries per particle before giving up.
    #[serde(default = "default_attempts")]
    pub max_attempts: u64,
}

/// `[particles.radius]`: a radius distribution (m).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RadiusSpec {
    /// `fixed`, `uniform`, `normal` or `lognormal`.
    pub distribution: String,
    /// Radius of `fixed` (m).
    pub value: Option<f64>,
    /// Lower bound (m): `uniform`, truncation of `normal`/`lognormal`.
    pub min: Option<f64>,
    /// Upper bound (m): `uniform`, truncation of `normal`/`lognormal`.
    pub max: Option<f64>,
    /// Mean radius of `normal` (m).
    pub mean: Option<f64>,
    /// Standard deviation of `normal` (m).
    pub std: Option<f64>,
    /// Median radius of `lognormal` (m).
    pub median: Option<f64>,
    /// Standard deviation of ln(radius) of `lognormal`.
    pub sigma: Option<f64>,
}

/// `[particles.region]`: where particles are placed.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// `box` or `cylinder`.
    pub kind: String,
    /// Box corner with the smallest coordinates (m).
    pub min: Option<[f64; 3]>,
    /// Box corner with the largest coordinates (m).
    pub max: Option<[f64; 3]>,
    /// Cylinder centre (m).
    pub center: Option<[f64; 3]>,
    /// Cylinder axis (any length).
    pub axis: Option<[f64; 3]>,
    /// Cylinder radius (m).
    pub radius: Option<f64>,
    /// Cylinder length (m).
    pub length: Option<f64>,
}

/// `[[walls]]`: one rigid wall.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name used in output columns (letters, digits, `_`, `-`).
    pub name: String,
    /// `plane`, `plate`, `cylinder` or `mesh`.
    pub kind: String,
    /// Mesh: the STL (binary or ASCII) or OBJ file, relative to the
    /// scenario file.
    pub file: Option<String>,
    /// Mesh: metres per file unit (0.001 for a file in mm); default 1.
    pub scale: Option<f64>,
    /// Mesh: axis of a rotation applied after `scale`; default none.
    pub rotate_axis: Option<[f64; 3]>,
    /// Mesh: angle of that rotation (degrees).
    pub rotate_degrees: Option<f64>,
    /// Mesh: translation applied last (m); default none.
    pub translate: Option<[f64; 3]>,
    /// Mesh: contacts whose normals differ by less than this angle
    /// (degrees) are one contact; default 5.
    pub smooth_angle: Option<f64>,
    /// Plane: a point on it (m).
    pub point: Option<[f64; 3]>,
    /// Plane: normal into the domain; plate: face normal.
    pub normal: Option<[f64; 3]>,
    /// Plate, cylinder: centre (m).
    pub center: Option<[f64; 3]>,
    /// Plate: in-plane direction of the first side.
    pub u: Option<[f64; 3]>,
    /// Plate: side lengths along `u` and `normal x u` (m).
    pub size: Option<[f64; 2]>,
    /// Cylinder: axis direction.
    pub axis: Option<[f64; 3]>,
    /// Cylinder: inner radius (m).
    pub radius: Option<f64>,
    /// Cylinder: axial length (m).
    pub length: Option<f64>,
    /// Cylinder: flat end caps moving with the shell.
    #[serde(default)]
    pub caps: bool,
    /// Prescribed rotation.
    pub rotation: Option<RotationSpec>,
    /// Programmed motion, composed in order, each later one in the frame
    /// of the earlier ones (instead of `rotation`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub motion: Vec<MotionSpec>,
    /// Time (s) from which the wall is removed.
    pub remove_at: Option<f64>,
    /// The wall's material (a `[[materials]]` name); default: none, the
    /// coefficients of `[contact.wp]` and the wall's elastic constants
    /// of `[contact]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// A mesh generated in place of a `file` (triangles in m, before the
    /// placement keys), for the walls a `[furnace]` table adds; never read
    /// from or written to a scenario file.
    #[serde(skip)]
    pub triangles: Option<std::sync::Arc<Vec<[glam::DVec3; 3]>>>,
}

/// `[walls.rotation]`: rotation about a fixed axis.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// Rotation speed (rev/min); positive is anticlockwise looking against `axis`.
    pub rpm: f64,
    /// Axis direction; default: the cylinder's axis.
    pub axis: Option<[f64; 3]>,
    /// A point on the axis (m); default: the wall's centre.
    pub point: Option<[f64; 3]>,
    /// Time the rotation starts (s).
    #[serde(default)]
    pub start: f64,
    /// Duration of the linear ramp up to `rpm` (s).
    #[serde(default)]
    pub ramp: f64,
}

/// `[[walls.motion]]`: one programmed motion.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// `spin`, `angles`, `velocity` or `path`.
    pub kind: String,
    /// Spin: speed (rev/min).
    pub rpm: Option<f64>,
    /// Spin, angles: axis direction; default: the cylinder's axis (the
    /// plane's or plate's normal, z for a mesh).
    pub axis: Option<[f64; 3]>,
    /// Spin, angles: a point on the axis (m); default: the wall's centre.
    pub point: Option<[f64; 3]>,
    /// Spin, velocity: start time (s); default 0.
    pub start: Option<f64>,
    /// Spin: duration of the linear ramp up to `rpm` (s); default 0.
    pub ramp: Option<f64>,
    /// Angles: the program `[[time (s), angle (degrees)], ...]`, times
    /// increasing; the angle is held before the first and after the last.
    pub angles: Option<Vec<[f64; 2]>>,
    /// Velocity: the translation velocity (m/s).
    pub velocity: Option<[f64; 3]>,
    /// Velocity: stop time (s); default: never.
    pub stop: Option<f64>,
    /// Path: the displacement program `[[time (s), x, y, z (m)], ...]`,
    /// times increasing; held before the first and after the last.
    pub path: Option<Vec<[f64; 4]>>,
}

fn default_seed() -> u64 {
    1
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
fn default_max_dt_fraction() -> f64 {
    0.05
}
fn default_reference_speed() -> f64 {
    1.0
}
fn default_reorder() -> u64 {
    1000
}
fn default_normal() -> String {
    super::names::name_of(&ContactLaw::default().normal)
}
fn default_velocity_at_force() -> String {
    super::names::name_of(&crate::integrate::VelocityAtForce::default())
}
fn default_damping() -> String {
    super::names::name_of(&ContactLaw::default().damping)
}
fn default_rolling() -> String {
    super::names::name_of(&ContactLaw::default().rolling)
}
fn default_bending() -> String {
    super::names::name_of(&ContactLaw::default().bending)
}
fn default_twisting() -> bool {
    ContactLaw::default().twisting
}
fn default_cdt_threshold() -> f64 {
    crate::contact::DEFAULT_CDT_THRESHOLD
}
fn default_series_interval() -> f64 {
    0.01
}
fn default_frame_interval() -> f64 {
    0.1
}
fn default_plane_display() -> f64 {
    0.25
}
fn default_attempts() -> u64 {
    2000
}

/// `[[materials]]`: one material.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name used by `material = "NAME"` and in output columns (letters,
    /// digits, `_`, `-`).
    pub name: String,
    /// Density (kg/m^3); required for a material that particles use.
    pub density: Option<f64>,
    /// Young's modulus (Pa), Hertz; default: `[contact].youngs_modulus`.
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio, Hertz; default: `[contact].poisson_ratio`.
    pub poisson_ratio: Option<f64>,
}

/// `[[inflows]]`: particles added during the run at a steady rate.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InflowSpec {
    /// Name used in output columns and messages.
    pub name: String,
    /// The material of the particles (a `[[materials]]` name).
    pub material: Option<String>,
    /// Density (kg/m^3) when the scenario has no `[[materials]]`.
    pub density: Option<f64>,
    /// Mass rate (kg/s); give this or `particle_rate`.
    pub mass_rate: Option<f64>,
    /// Particle rate (1/s); give this or `mass_rate`.
    pub particle_rate: Option<f64>,
    /// Time the inflow starts (s); default 0.
    #[serde(default)]
    pub start: f64,
    /// Time the inflow stops (s); give this or `total_mass`, or neither
    /// for an inflow that runs to the end.
    pub stop: Option<f64>,
    /// Mass after which the inflow stops (kg).
    pub total_mass: Option<f64>,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Each velocity component gets a uniform random addition in
    /// `[-spread, spread]` (m/s); default 0.
    #[serde(default)]
    pub velocity_spread: f64,
    /// The radius distribution of its particles (m).
    pub radius: RadiusSpec,
    /// A volume in which particles are placed (as for `[[particles]]`).
    pub region: Option<RegionSpec>,
    /// A face from which particles enter, moving along its normal.
    pub face: Option<FaceSpec>,
    /// Placement tries per particle and step before the inflow counts as
    /// blocked for that step.
    #[serde(default = "default_inflow_attempts")]
    pub max_attempts: u64,
}

/// `[inflows.face]`: a disk or a rectangle that particles enter through.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FaceSpec {
    /// `disk` or `rectangle`.
    pub kind: String,
    /// Centre of the face (m).
    pub center: [f64; 3],
    /// Normal: the side particles enter on (any length).
    pub normal: [f64; 3],
    /// Disk: radius (m).
    pub radius: Option<f64>,
    /// Rectangle: in-plane direction of the first side.
    pub u: Option<[f64; 3]>,
    /// Rectangle: side lengths along `u` and `normal x u` (m).
    pub size: Option<[f64; 2]>,
}

/// `[[outflows]]`: particles whose centre enters it are deleted.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutflowSpec {
    /// Name used in output columns and messages.
    pub name: String,
    /// A volume (as for `[[particles]]`).
    pub region: Option<RegionSpec>,
    /// A plane: particles whose centre is behind it (against `normal`).
    pub below: Option<PlaneSpec>,
    /// The orifice this outflow drains (m), for the Beverloo comparison of
    /// `scree analyze`.
    pub orifice_diameter: Option<f64>,
}

/// `[outflows.below]`: a plane.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    /// A point on the plane (m).
    pub point: [f64; 3],
    /// Normal towards the side that is kept.
    pub normal: [f64; 3],
}

fn default_inflow_attempts() -> u64 {
    200
}
