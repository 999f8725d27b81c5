//! LAMMPS data files of a particle state (`atom_style sphere`, `units si`),
//! so that other codes can be timed on exactly the states the bench times
//! (`scree bench --lammps-data DIR`, `bench/lammps/drum.in`,
//! `scripts/compare-lammps.sh`).

use super::atomic::AtomicFile;
use crate::error::{Error, failed};
use crate::sim::Simulation;
use crate::state::Particles;
use glam::DVec3;
use std::io::{self, Write};
use std::path::Path;

/// Refuses a data file `path` that exists: an export never replaces one.
pub fn refuse_existing(path: &Path) -> Result<(), Error> {
    if path.exists() {
        return Err(failed(format!(
            "{} exists; it is kept: remove it or name another directory",
            path.display()
        )));
    }
    Ok(())
}

/// Writes the particles of `sim` as the LAMMPS data file `path` with the
/// title line `title` (never replacing a file there; its folder is
/// created), in a box that takes in the walls (as drawn for ParaView) and
/// a margin of two diameters, so that no sphere touching a wall is
/// outside it. Returns what was written, in words, and for a drum on the
/// y axis through the origin the command that runs `bench/lammps/drum.in`
/// on it.
pub fn export(sim: &Simulation, path: &Path, title: &str) -> Result<String, Error> {
    refuse_existing(path)?;
    let p = &sim.state.particles;
    let rmax = p.radius.iter().fold(0.0f64, |a, &b| a.max(b));
    let (plo, phi) = bounds(p.x.iter().copied(), 0.0);
    let meshes = sim.state.walls.drawn((phi - plo).max_element().max(1e-3));
    let points = meshes.iter().flat_map(|(_, m)| m.points.iter().copied());
    let (lo, hi) = bounds(p.x.iter().copied().chain(points), 4.0 * rmax);
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).map_err(failed)?;
    }
    let write = || -> io::Result<()> {
        let f = AtomicFile::create(path)?;
        write_data(f, p, title, lo, hi)?.commit()
    };
    write().map_err(|e| failed(format!("{}: {e}", path.display())))?;
    let mut msg = format!(
        "wrote {} ({} particles at t = {} s)",
        path.display(),
        p.len(),
        sim.time()
    );
    // bench/lammps/drum.in: a drum on the y axis through the origin
    let first = sim.state.walls.walls.first().and_then(|w| w.shapes.first());
    if let Some(crate::walls::Shape::Cylinder(c)) = first
        && c.center == DVec3::ZERO
        && c.axis.y.abs() == 1.0
    {
        msg += &format!(
            "\n  LAMMPS: lmp -in bench/lammps/drum.in -var data {} -var radius {} -var halflen {}",
            path.display(),
            c.radius,
            c.half_length
        );
    }
    Ok(msg)
}

/// Writes `p` as a LAMMPS data file: a title line, the counts, a fixed box
/// from `lo` to `hi` (m), `Atoms # sphere` (id, type 1, diameter m,
/// density kg/m^3, x y z m) and `Velocities` (id, v m/s, omega rad/s).
///
/// LAMMPS ids start at 1: a particle's LAMMPS id is its scree id + 1.
/// LAMMPS derives the mass as density x (pi/6) d^3, so the density written
/// is mass / ((pi/6) d^3): the particle's own mass, to rounding. Numbers are
/// written in the shortest form that reads back to the same `f64`.
pub fn write_data<W: Write>(
    mut w: W,
    p: &Particles,
    title: &str,
    lo: DVec3,
    hi: DVec3,
) -> io::Result<W> {
    // the title is one line in the format
    let title: String = title
        .chars()
        .map(|c| if c == '\n' { ' ' } else { c })
        .collect();
    writeln!(w, "{title}\n")?;
    writeln!(w, "{} atoms\n1 atom types\n", p.len())?;
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        writeln!(w, "{:e} {:e} {axis}lo {axis}hi", lo[k], hi[k])?;
    }
    writeln!(w, "\nAtoms # sphere\n")?;
    for i in 0..p.len() {
        let d = 2.0 * p.radius[i];
        let density = p.mass[i] / (std::f64::consts::FRAC_PI_6 * d * d * d);
        let x = p.x[i];
        writeln!(
            w,
            "{} 1 {:e} {:e} {:e} {:e} {:e}",
            p.id[i] as u64 + 1,
            d,
            density,
            x.x,
            x.y,
            x.z
        )?;
    }
    writeln!(w, "\nVelocities\n")?;
    for i in 0..p.len() {
        let (v, o) = (p.v[i], p.w[i]);
        writeln!(
            w,
            "{} {:e} {:e} {:e} {:e} {:e} {:e}",
            p.id[i] as u64 + 1,
            v.x,
            v.y,
            v.z,
            o.x,
            o.y,
            o.z
        )?;
    }
    Ok(w)
}

/// The box a data file needs: the bounding box of `points` widened by
/// `margin` (m) on every side.
pub fn bounds(points: impl IntoIterator<Item = DVec3>, margin: f64) -> (DVec3, DVec3) {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for x in points {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo.x > hi.x {
        // no points: a box around the origin
        (lo, hi) = (DVec3::ZERO, DVec3::ZERO);
    }
    (lo - DVec3::splat(margin), hi + DVec3::splat(margin))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Particles {
        let mut p = Particles::default();
        let r = [0.006, 0.0071234567890123, 0.008];
        for (k, &r) in r.iter().enumerate() {
            let m = 4500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
            p.push(
                // ids out of order, as after a cell re-ordering
                [7, 0, 3][k],
                DVec3::new(0.1 * k as f64 - 1e-17, -0.3, 1.0 / 3.0),
                DVec3::new(0.5, -0.25 * k as f64, 1e-9),
                DVec3::new(-3.0, 2.0, 0.1 * k as f64),
                r,
                m,
                0.4 * m * r * r,
            );
        }
        p
    }

    /// Numbers of the data lines of the section that follows `head`.
    fn section(text: &str, head: &str) -> Vec<Vec<f64>> {
        let mut lines = text.lines().skip_while(|l| l.trim() != head).skip(1);
        assert_eq!(lines.next(), Some(""), "blank line after {head}");
        lines
            .take_while(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
            .collect()
    }

    #[test]
    fn data_file_reads_back_the_state_exactly() {
        let p = sample();
        let (lo, hi) = bounds(p.x.iter().copied(), 0.02);
        let out = write_data(Vec::new(), &p, "state\nat t", lo, hi).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().next(), Some("state at t"));
        assert!(text.contains("\n3 atoms\n1 atom types\n"));
        let box_y: Vec<f64> = text
            .lines()
            .find(|l| l.ends_with("ylo yhi"))
            .unwrap()
            .split_whitespace()
            .take(2)
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(box_y, [-0.3 - 0.02, -0.3 + 0.02]);

        let atoms = section(&text, "Atoms # sphere");
        let vels = section(&text, "Velocities");
        assert_eq!((atoms.len(), vels.len()), (3, 3));
        for i in 0..3 {
            let (a, v) = (&atoms[i], &vels[i]);
            assert_eq!(a[0], p.id[i] as f64 + 1.0);
            assert_eq!(v[0], a[0]);
            assert_eq!(a[1], 1.0);
            assert_eq!(a[2], 2.0 * p.radius[i]);
            // LAMMPS's mass from the written density is the particle's mass
            let m = a[3] * std::f64::consts::FRAC_PI_6 * a[2].powi(3);
            assert!((m / p.mass[i] - 1.0).abs() < 1e-14, "{m} vs {}", p.mass[i]);
            assert_eq!([a[4], a[5], a[6]], p.x[i].to_array());
            assert_eq!([v[1], v[2], v[3]], p.v[i].to_array());
            assert_eq!([v[4], v[5], v[6]], p.w[i].to_array());
        }
    }

    #[test]
    fn bounds_cover_every_point_with_the_margin() {
        let pts = [DVec3::new(1.0, -2.0, 0.5), DVec3::new(-1.0, 3.0, 0.0)];
        let (lo, hi) = bounds(pts, 0.5);
        assert_eq!(lo, DVec3::new(-1.5, -2.5, -0.5));
        assert_eq!(hi, DVec3::new(1.5, 3.5, 1.0));
        assert_eq!(
            bounds(std::iter::empty(), 1.0),
            (DVec3::splat(-1.0), DVec3::splat(1.0))
        );
    }
}
