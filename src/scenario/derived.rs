//! Quantities derived from a scenario: contact duration and the time-step
//! margin, particle inventory, each drum's critical speed (eq. 28) and
//! each mesh's extent.

use super::build::{MaterialInfo, PairRow, Setup};
use crate::contact::PairCoeffs;
use crate::state::Particles;
use crate::walls::Shape;
use serde::Serialize;
use std::f64::consts::PI;

/// A rotating cylinder's regime numbers.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DrumInfo {
    /// The wall's name in the scenario.
    pub wall: String,
    /// Prescribed speed (rev/min).
    pub rpm: f64,
    /// Critical speed `N_c = sqrt(g/(R - r)) / (2 pi)` (eq. 28), in rev/min, with r the mean particle radius.
    pub critical_rpm: f64,
    /// Froude number `w^2 R / g`.
    pub froude: f64,
}

/// A mesh wall's triangles as read (m, after scale and placement).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MeshInfo {
    /// The wall's name in the scenario.
    pub wall: String,
    /// The mesh file as the scenario names it.
    pub file: String,
    /// Triangles after cleaning.
    pub triangles: usize,
    /// What the cleaning did and found, the area (m^2) and box (m).
    #[serde(flatten)]
    pub report: crate::walls::trimesh::MeshReport,
    /// Warnings on the mesh (its size against the particles, pieces far
    /// from the rest).
    pub warnings: Vec<String>,
}

/// What `scree check` prints.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Derived {
    /// Particles placed at the start.
    pub particles: usize,
    /// Total particle mass (kg).
    pub total_mass: f64,
    /// Smallest particle radius (m), inflows included.
    pub radius_min: f64,
    /// Largest particle radius (m), inflows included.
    pub radius_max: f64,
    /// Mean radius (m) of the particles placed at the start.
    pub radius_mean: f64,
    /// Normal contact duration (s) of the two smallest particles, the
    /// shortest over every material pair and wall kind
    /// ([`crate::contact::NormalModel::contact_duration`]): Hooke `w0 =
    /// sqrt(k_n / m*)`, `s = sqrt(1 - beta^2)`: RD `pi / (w0 s)`; NRD
    /// `atan(s/beta)/(w0 s) + pi/(2 w0)` (damped approach, free return); Hertz
    /// `2.868 (m*^2 / (R* E*^2 v))^(1/5)` at `run.reference_speed`.
    pub contact_duration: f64,
    /// Shortest spring half-period (s) that limits dt, of the same contacts
    /// ([`crate::contact::NormalModel::critical_time`]): Hooke the undamped
    /// normal `pi sqrt(m*/k_n)` and tangential `pi sqrt((2/7) m*/k_s)`;
    /// Hertz the contact duration.
    pub critical_time: f64,
    /// `dt / critical_time`.
    pub dt_fraction: f64,
    /// Largest allowed `dt` (s): `run.max_dt_fraction * critical_time`.
    pub dt_max: f64,
    /// Neighbour list skin (m).
    pub skin: f64,
    /// Each rotating cylinder's regime numbers.
    pub drums: Vec<DrumInfo>,
    /// Each mesh wall's triangles and the checks on them.
    pub meshes: Vec<MeshInfo>,
    /// The `[[materials]]` (name, density in kg/m^3; none without them), and
    /// the restitution and sliding friction of each pair of bodies (`-` the
    /// one material of a scenario without them, `wall` a wall without one),
    /// with where they come from (`given`, `mixed`, `default`).
    pub materials: Vec<MaterialInfo>,
    /// The restitution and sliding friction of each pair of bodies.
    pub pairs: Vec<PairRow>,
    /// Notes on the model combination.
    pub notes: Vec<String>,
}

/// What `scree check` prints for `setup` with particles `p` placed;
/// `reference_speed` (m/s) sets the Hertz contact duration.
pub(crate) fn derive(
    setup: &Setup,
    p: &Particles,
    max_dt_fraction: f64,
    reference_speed: f64,
) -> Derived {
    let n = p.len();
    // the inflows' smallest and largest particles count as well
    let sphere = |r: f64, density: f64| density * 4.0 / 3.0 * PI * r.powi(3);
    let fed = || setup.inflows.iter().map(|f| (f.radius.bounds(), f.density));
    let mmin = p
        .mass
        .iter()
        .cloned()
        .chain(fed().map(|((lo, _), d)| sphere(lo, d)))
        .fold(f64::INFINITY, f64::min);
    let rmin = p
        .radius
        .iter()
        .cloned()
        .chain(fed().map(|((lo, _), _)| lo))
        .fold(f64::INFINITY, f64::min);
    let rmax = p
        .radius
        .iter()
        .cloned()
        .chain(fed().map(|((_, hi), _)| hi))
        .fold(0.0, f64::max);
    let rmean = if n > 0 {
        p.radius.iter().sum::<f64>() / n as f64
    } else {
        0.0
    };
    // the two smallest particles, against every particle pair and wall table
    let (m_eff, r_eff) = (0.5 * mmin, 0.5 * rmin);
    let t = &setup.tables;
    let all = || t.all_pp().chain(t.all_wp());
    let (law, v) = (setup.law, reference_speed);
    let shortest = |f: &dyn Fn(&PairCoeffs) -> f64| all().map(f).fold(f64::INFINITY, f64::min);
    let contact_duration =
        shortest(&|c| (law.normal).contact_duration(law.damping, c, m_eff, r_eff, v));
    let critical_time = shortest(&|c| law.normal.critical_time(c, m_eff, r_eff, v));
    let g = setup.params.gravity.length();
    let mut drums = Vec::new();
    for w in &setup.walls {
        if let (Some(rot), Some(Shape::Cylinder(cyl))) = (w.spin(), w.shapes.first()) {
            drums.push(DrumInfo {
                wall: w.name.clone(),
                rpm: rot.omega * 60.0 / (2.0 * PI),
                critical_rpm: 60.0 * (g / (cyl.radius - rmean)).sqrt() / (2.0 * PI),
                froude: rot.omega * rot.omega * cyl.radius / g,
            });
        }
    }
    let mut notes = Vec::new();
    if setup.law.rolling == crate::contact::Rolling::Cdt {
        notes.push(format!(
            "contact.rolling = \"cdt\" acts on w_i - w_j (eq. 5): contact.bending = \"{}\" does not apply to it",
            super::names::name_of(&setup.law.bending)
        ));
    }
    if setup.law.rolling == crate::contact::Rolling::None
        && setup
            .tables
            .all_pp()
            .chain(setup.tables.all_wp())
            .any(|c| c.mu_r > 0.0)
    {
        notes.push("contact.rolling = \"none\": mu_r is ignored".into());
    }
    Derived {
        particles: n,
        total_mass: p.mass.iter().fold(0.0, |a, m| a + m),
        radius_min: rmin,
        radius_max: rmax,
        radius_mean: rmean,
        contact_duration,
        critical_time,
        dt_fraction: setup.params.dt / critical_time,
        dt_max: max_dt_fraction * critical_time,
        skin: setup.params.skin,
        drums,
        meshes: mesh_infos(setup, rmax),
        materials: setup.materials.clone(),
        pairs: setup.pair_rows.clone(),
        notes,
    }
}

/// Each mesh wall's report, with a warning where its size is implausible
/// against the largest particle radius `rmax` (m): a mesh in mm read as m
/// is a thousand times too big, one in m scaled by 0.001 too small.
fn mesh_infos(setup: &Setup, rmax: f64) -> Vec<MeshInfo> {
    let mut out = Vec::new();
    for w in &setup.walls {
        let Some(data) = &w.mesh else { continue };
        let r = &data.mesh.report;
        let mut warnings = Vec::new();
        if let Some(f) = &r.far {
            warnings.push(format!(
                "{} triangle(s) in {} piece(s) lie far from the rest, the nearest {:.4e} m from the main piece (largest extent {:.4e} m), over 100 times either's size; the first is triangle {} (0-based, in file order): a stray triangle? It stays a wall, and it widens the mesh's box, which coarsens the contact search",
                f.triangles, f.pieces, f.gap, f.main_extent, f.first_triangle
            ));
        }
        // the main piece's size, where a stray piece widens the box
        let size = r
            .far
            .as_ref()
            .map_or((r.max - r.min).max_element(), |f| f.main_extent);
        if rmax > 0.0 && size < 4.0 * rmax {
            warnings.push(format!(
                "its largest extent {size:.4e} m is under two particle diameters ({:.4e} m): is scale right (a file in m read with scale = 0.001)?",
                4.0 * rmax
            ));
        }
        if rmax > 0.0 && size > 1e4 * rmax {
            warnings.push(format!(
                "its largest extent {size:.4e} m is over 10,000 particle radii: is scale right (a file in mm needs scale = 0.001)?"
            ));
        }
        out.push(MeshInfo {
            wall: w.name.clone(),
            file: data.source.clone(),
            triangles: data.mesh.len(),
            report: r.clone(),
            warnings,
        });
    }
    out
}
