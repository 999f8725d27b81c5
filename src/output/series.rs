//! `series.csv`: one row of global quantities per output time.
//!
//! Each row goes to the file as one complete line and is flushed at once,
//! so a run that is killed leaves only whole rows, and a reader polling the
//! file sees the run's progress. Floats use Rust's shortest round-trip
//! formatting, so values parse back bit-exactly.

use crate::sim::Simulation;
use glam::DVec3;
use std::fs::File;
use std::io::{self, BufRead, BufWriter, Read, Write};
use std::path::Path;

mod columns;
pub use columns::{Owner, collisions, columns};

/// Columns before the per-wall ones.
pub const GLOBAL_COLUMNS: [&str; 6] = [
    "time",
    "ke_translational",
    "ke_rotational",
    "ke_total",
    "contacts",
    "max_overlap_ratio",
];

/// The flow's columns, after the global ones: particles in the run, put
/// in (placed at the start and by inflows) and deleted by outflows; mass
/// (kg) put in, deleted and in the run.
pub const FLOW_COLUMNS: [&str; 6] = [
    "particles",
    "particles_inserted",
    "particles_deleted",
    "mass_inserted",
    "mass_deleted",
    "mass_in_system",
];

/// Per-wall column suffixes (docs/output.md): the load that balances what
/// the wall's contacts apply to the particles, force (N) and torque (N m)
/// about the wall's rotation point (reference point if static), its
/// torque about the rotation axis (N m) and the power its drive delivers
/// (W); then the torque that the contact law applies to the wall about
/// the axis (N m) and the drive power that would match it (W).
pub const WALL_COLUMNS: [&str; 10] = [
    "fx",
    "fy",
    "fz",
    "tx",
    "ty",
    "tz",
    "torque_axis",
    "power",
    "model_torque_axis",
    "model_power",
];

/// The energy audit's columns (J), per wall `work_NAME` after the
/// dissipated ones ([`crate::energy`]).
pub const ENERGY_COLUMNS: [&str; 4] = [
    "dissipated_normal",
    "dissipated_sliding",
    "dissipated_rolling",
    "dissipated_twisting",
];
/// The energy audit's columns after the walls' work (J).
pub const ENERGY_TAIL: [&str; 5] = [
    "work_unbalanced",
    "energy_spring",
    "energy_potential",
    "energy_flow",
    "energy_closure",
];

/// What `series.csv` has columns for, beyond the fixed ones.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// The walls' names, in wall order (the [`WALL_COLUMNS`] of each).
    pub walls: Vec<String>,
    /// The energy audit's columns.
    pub audit: bool,
    /// Named materials (`mass_in_system_NAME`); none without `[[materials]]`.
    pub materials: Vec<String>,
    /// Inflows (`inflow_backlog_NAME`, `inflow_blocked_NAME`).
    pub inflows: Vec<String>,
}

impl Layout {
    /// The columns of `sim`'s series.
    pub fn of(sim: &Simulation) -> Self {
        Layout {
            walls: sim
                .state
                .walls
                .walls
                .iter()
                .map(|w| w.name.clone())
                .collect(),
            audit: sim.last.energy.is_some(),
            materials: sim.state.flow.material_names.clone(),
            inflows: sim
                .state
                .flow
                .inflows
                .iter()
                .map(|f| f.spec.name.clone())
                .collect(),
        }
    }
}

/// An open `series.csv`.
pub struct Series {
    out: BufWriter<File>,
    walls: usize,
    audit: bool,
    rows: u64,
}

impl Series {
    /// Creates (truncating) `path` and writes the header for `layout`.
    pub fn create(path: &Path, layout: &Layout) -> io::Result<Self> {
        let mut s = Series {
            out: BufWriter::new(File::create(path)?),
            walls: layout.walls.len(),
            audit: layout.audit,
            rows: 0,
        };
        s.write_line(&header(layout))?;
        Ok(s)
    }

    /// Reopens `path` for appending after its header and first `rows` data
    /// rows; anything after them (rows written after a checkpoint, a torn
    /// last line) is cut off. The header must match `layout`. Only a
    /// regular file is read, and only as far as those rows.
    pub fn resume(path: &Path, layout: &Layout, rows: u64) -> io::Result<Self> {
        let (file, _) = crate::files::open(path)?;
        let mut text = io::BufReader::new(file);
        let head = header(layout);
        let mut first = vec![0; head.len()];
        if text.read_exact(&mut first).is_err() || first != head.as_bytes() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                "its header does not match the scenario's walls, materials, inflows and output.energy_audit",
            ));
        }
        let mut end = head.len() as u64;
        let mut line = Vec::new();
        for k in 0..rows {
            line.clear();
            let n = text.read_until(b'\n', &mut line)?;
            if line.last() != Some(&b'\n') {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("it has {k} complete rows, the checkpoint recorded {rows}"),
                ));
            }
            end += n as u64;
        }
        drop(text);
        let file = std::fs::OpenOptions::new().write(true).open(path)?;
        file.set_len(end)?;
        file.sync_all()?;
        drop(file);
        let file = std::fs::OpenOptions::new().append(true).open(path)?;
        Ok(Series {
            out: BufWriter::new(file),
            walls: layout.walls.len(),
            audit: layout.audit,
            rows,
        })
    }

    /// Number of data rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Appends the row for the simulation's current state.
    pub fn write_row(&mut self, sim: &Simulation) -> io::Result<()> {
        if sim.state.walls.walls.len() != self.walls {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "series.csv has columns for {} walls, the simulation has {}",
                    self.walls,
                    sim.state.walls.walls.len()
                ),
            ));
        }
        if sim.last.energy.is_some() != self.audit {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "series.csv and the simulation disagree on the energy audit",
            ));
        }
        self.write_line(&row(sim))?;
        self.rows += 1;
        Ok(())
    }

    fn write_line(&mut self, line: &str) -> io::Result<()> {
        self.out.write_all(line.as_bytes())?;
        self.out.flush()
    }
}

/// The header line (with newline).
pub fn header(layout: &Layout) -> String {
    let cols: Vec<String> = columns(layout).iter().map(|(c, _)| csv_field(c)).collect();
    cols.join(",") + "\n"
}

/// The data line (with newline) for the simulation's current state.
pub fn row(sim: &Simulation) -> String {
    let t = sim.time();
    let ke_t = sim.state.particles.kinetic_translational();
    let ke_r = sim.state.particles.kinetic_rotational();
    let mut cols = vec![
        num(t),
        num(ke_t),
        num(ke_r),
        num(ke_t + ke_r),
        sim.last.contacts.to_string(),
        num(sim.last.max_overlap_ratio),
    ];
    let l = &sim.state.flow.ledger;
    let (in_system, by_material) = sim.mass_in_system();
    cols.extend([
        sim.state.particles.len().to_string(),
        l.inserted.to_string(),
        l.deleted.to_string(),
    ]);
    cols.extend([l.mass_inserted, l.mass_deleted, in_system].map(num));
    if !sim.state.flow.material_names.is_empty() {
        cols.extend(by_material.iter().map(|&m| num(m)));
    }
    for f in &sim.state.flow.inflows {
        cols.push(num(f.backlog_kg(t)));
        cols.push(f.state.blocked_steps.to_string());
    }
    for (k, wall) in sim.state.walls.walls.iter().enumerate() {
        let f = sim.last.wall_force[k];
        let tq = sim.last.wall_torque[k];
        // torques of the particles about the drive's axis; the drive
        // supplies their negative, so its power is -torque_axis * speed for
        // a wall turning about one axis, -(F . v_c + T . omega) about the
        // reference point c for any other motion
        let drive = wall.drive_axis(t);
        let about_axis = |v: DVec3| drive.map_or(0.0, |(a, _)| v.dot(a));
        let m = &sim.state.walls.motion[k];
        let power = |torque: DVec3, torque_axis: f64| match (m.axis, drive) {
            (Some(_), Some((_, speed))) if speed != 0.0 => -torque_axis * speed,
            (None, _) if !wall.motion.is_empty() => -(f.dot(m.v_reference) + torque.dot(m.omega)),
            _ => 0.0,
        };
        let (balanced, model) = (about_axis(tq), about_axis(sim.last.wall_torque_model[k]));
        cols.extend(
            [
                f.x,
                f.y,
                f.z,
                tq.x,
                tq.y,
                tq.z,
                balanced,
                power(tq, balanced),
            ]
            .into_iter()
            .chain([model, power(sim.last.wall_torque_model[k], model)])
            .map(num),
        );
    }
    if let Some(a) = &sim.last.energy {
        let kinetic = ke_t + ke_r;
        let potential = sim.potential_energy();
        cols.extend(a.dissipated.map(num));
        cols.extend(a.work_walls.iter().map(|&w| num(w)));
        cols.extend(
            [
                a.work_unbalanced,
                a.stored,
                potential,
                a.flow,
                a.closure(kinetic, potential),
            ]
            .map(num),
        );
    }
    cols.join(",") + "\n"
}

/// Shortest round-trip text of `x`: plain notation for ordinary magnitudes,
/// exponent notation where plain would be long (Rust's `{}` never uses one).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e16).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Quotes a CSV field that holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::contact::{ContactLaw, PairCoeffs};
    use crate::output::test_dir;
    use crate::sim::SimParams;
    use crate::state::Particles;
    use crate::walls::{Motion, Plane, Rotation, Shape, Wall, WallSet};
    use glam::DVec3;

    fn sim() -> Simulation {
        let mut p = Particles::default();
        p.push_sphere(
            0,
            DVec3::new(0.0, 0.0, 0.0009),
            DVec3::X,
            DVec3::Z,
            0.001,
            2500.0,
        );
        let floor = Wall {
            name: "floor".into(),
            shapes: vec![Shape::Plane(Plane {
                point: DVec3::ZERO,
                normal: DVec3::Z,
            })],
            motion: vec![Motion::Spin(Rotation {
                point: DVec3::ZERO,
                axis: DVec3::Z,
                omega: 2.0,
                start: 0.0,
                ramp: 0.0,
            })],
            mesh: None,
            remove_at: None,
        };
        let side = Wall {
            name: "side,a".into(),
            shapes: vec![Shape::Plane(Plane {
                point: DVec3::new(-1.0, 0.0, 0.0),
                normal: DVec3::X,
            })],
            motion: Vec::new(),
            mesh: None,
            remove_at: None,
        };
        let c = PairCoeffs::hooke(1e4, 3e3, 0.5);
        Simulation::new(
            SimParams {
                energy_audit: true,
                ..SimParams::default()
            },
            ContactLaw::default(),
            c,
            c,
            p,
            WallSet::new(vec![floor, side]),
        )
    }

    /// A layout of `walls` (names), with the audit's columns or not.
    pub(crate) fn layout(walls: &[&str], audit: bool) -> Layout {
        Layout {
            walls: walls.iter().map(|w| w.to_string()).collect(),
            audit,
            ..Default::default()
        }
    }

    #[test]
    fn header_names_every_wall_column() {
        let h = header(&layout(&["drum", "a,b"], false));
        let cols: Vec<&str> = h.trim_end().split(',').collect();
        let w = 6 + 6; // the global and flow columns come first
        assert_eq!(cols.len(), w + 10 + 2 * 10); // each quoted "a,b_..." splits in two
        assert_eq!(cols[6..12], FLOW_COLUMNS);
        assert_eq!(cols[w], "drum_fx");
        assert_eq!(cols[w + 7], "drum_power");
        assert_eq!(cols[w + 9], "drum_model_power");
        assert!(h.contains("\"a,b_fx\""));
        assert!(h.ends_with("drum_model_power,\"a,b_fx\",\"a,b_fy\",\"a,b_fz\",\"a,b_tx\",\"a,b_ty\",\"a,b_tz\",\"a,b_torque_axis\",\"a,b_power\",\"a,b_model_torque_axis\",\"a,b_model_power\"\n"));
        // the audit's columns follow, the same columns before them
        let a = header(&layout(&["drum", "a,b"], true));
        assert!(a.starts_with(h.trim_end()));
        assert!(a.ends_with(",dissipated_normal,dissipated_sliding,dissipated_rolling,dissipated_twisting,work_drum,\"work_a,b\",work_unbalanced,energy_spring,energy_potential,energy_flow,energy_closure\n"));
        // materials and inflows add theirs after the flow columns
        let named = Layout {
            materials: vec!["coke".into()],
            inflows: vec!["feed".into()],
            ..layout(&["drum"], false)
        };
        let h = header(&named);
        let cols: Vec<&str> = h.trim_end().split(',').collect();
        assert_eq!(
            cols[12..16],
            [
                "mass_in_system_coke",
                "inflow_backlog_feed",
                "inflow_blocked_feed",
                "drum_fx"
            ]
        );
    }

    #[test]
    fn rows_match_the_simulation_and_round_trip() {
        let mut s = sim();
        let path = test_dir("series").join("series.csv");
        let mut out = Series::create(&path, &Layout::of(&s)).unwrap();
        for _ in 0..3 {
            s.step();
            out.write_row(&s).unwrap();
        }
        assert_eq!(out.rows(), 3);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        let last: Vec<f64> = lines[3].split(',').map(|v| v.parse().unwrap()).collect();
        let w = 6 + 6;
        assert_eq!(last.len(), w + 20 + 4 + 2 + 5);
        assert_eq!(last[0], s.time());
        assert_eq!(last[1], s.state.particles.kinetic_translational());
        assert_eq!(last[4], s.last.contacts as f64);
        assert!(s.last.contacts >= 1, "the sphere rests on the floor");
        // one particle, none added or deleted
        let m = s.state.particles.mass[0];
        assert_eq!(last[6..12], [1.0, 1.0, 0.0, m, 0.0, m]);
        let tq = s.last.wall_torque[0];
        assert_eq!(last[w + 5], tq.z);
        assert_eq!(last[w + 6], tq.z);
        assert_eq!(last[w + 7], -tq.z * 2.0);
        assert_eq!(last[w + 8], s.last.wall_torque_model[0].z);
        assert_eq!(last[w + 9], -s.last.wall_torque_model[0].z * 2.0);
        // static wall: no axis torque, no power
        assert_eq!(last[w + 10 + 6], 0.0);
        assert_eq!(last[w + 10 + 7], 0.0);
        let a = s.last.energy.as_ref().unwrap();
        assert_eq!(last[w + 20..w + 24], a.dissipated);
        assert_eq!(last[w + 24..w + 26], a.work_walls[..]);
        let pe = s.potential_energy();
        let ke = s.state.particles.kinetic_translational() + s.state.particles.kinetic_rotational();
        assert_eq!(
            last[w + 26..],
            [a.work_unbalanced, a.stored, pe, a.flow, a.closure(ke, pe)]
        );
    }

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            1e-5,
            1.5e-7,
            123456.789,
            1e300,
            -2.5e-310,
            0.1 + 0.2,
        ] {
            let s = num(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(num(1e-7), "1e-7");
        assert_eq!(num(0.25), "0.25");
    }
}
