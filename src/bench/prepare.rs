//! A case's starting state: prepared once, cached as a checkpoint.

use super::Case;
use crate::checkpoint::{self, Checkpoint};
use crate::error::Error;
use crate::scenario::Loaded;
use crate::sim::Simulation;
use glam::DVec3;
use std::path::{Path, PathBuf};

/// Copies the bed of a prepared drum `copies` times along its axis into a
/// drum `copies` times as long (ids renumbered, materials and pair tables
/// kept; histories start afresh),
/// stored in cell order, as a run keeps it (`neighbor.reorder_interval`),
/// not copy by copy. The scenario's inflows and outflows (`loaded`) start
/// afresh on the copies: an inflow of such a case starts at or after the
/// preparation's end.
fn replicate(sim: Simulation, copies: usize, loaded: &Loaded) -> Simulation {
    if copies <= 1 {
        return sim;
    }
    let mut walls = sim.state.walls.walls.clone();
    let (axis, len) = match walls[0].shapes[0] {
        crate::walls::Shape::Cylinder(c) => (c.axis, 2.0 * c.half_length),
        _ => (DVec3::Y, 0.0),
    };
    let total = len * copies as f64;
    let shift0 = -0.5 * (copies as f64 - 1.0) * len;
    for s in walls[0].shapes.iter_mut() {
        match s {
            crate::walls::Shape::Cylinder(c) => c.half_length = 0.5 * total,
            crate::walls::Shape::Disk(d) => {
                let side = d.normal.dot(axis).signum();
                d.center = -side * 0.5 * total * axis;
            }
            _ => {}
        }
    }
    let src = &sim.state.particles;
    let mut p = crate::state::Particles::default();
    for c in 0..copies {
        let off = axis * (shift0 + c as f64 * len);
        for k in 0..src.len() {
            let id = p.len() as u32;
            p.push(
                id,
                src.x[k] + off,
                src.v[k],
                src.w[k],
                src.radius[k],
                src.mass[k],
                src.inertia[k],
            );
            p.material[id as usize] = src.material[k];
        }
    }
    let mut out = Simulation::with_tables(
        sim.params,
        sim.law,
        sim.tables.clone(),
        p,
        crate::walls::WallSet::new(walls),
    );
    out.state.step = sim.state.step;
    out.state.walls.update(out.time());
    out.reorder();
    out.state.flow = loaded.flow_of(&out.state.particles);
    out
}

/// Changed whenever the same scenario prepares to a different state
/// (2: runs start in cell order), so that no stale cached state is timed.
const PREPARATION: u32 = 2;

/// Where prepared states are cached: `target/bench-cache/` in a directory
/// with a `target/` (the repository), else `scree-bench-cache/` in the
/// system's temporary directory, so that a bench run elsewhere leaves no
/// `target/` behind.
fn cache_dir() -> PathBuf {
    if Path::new("target").is_dir() {
        PathBuf::from("target/bench-cache")
    } else {
        std::env::temp_dir().join("scree-bench-cache")
    }
}

/// The case's built-in mesh written into the cache folder (unless it is
/// there already), for its scenario to read.
fn mesh_file(case: &Case, bytes: &[u8]) -> Result<PathBuf, Error> {
    let dir = cache_dir();
    let path = std::path::absolute(dir.join(format!("{}.stl", case.name)))
        .map_err(|e| Error::Failed(format!("bench cache folder {}: {e}", dir.display())))?;
    if std::fs::read(&path).ok().as_deref() != Some(bytes) {
        std::fs::create_dir_all(&dir)
            .and_then(|()| std::fs::write(&path, bytes))
            .map_err(|e| Error::Failed(format!("cannot write {}: {e}", path.display())))?;
    }
    Ok(path)
}

/// Prepares a case's starting state, or reads it from the cache
/// (`cache_dir()`, a scree checkpoint keyed by the scenario text,
/// the overrides, the preparation time, the scree version and
/// `PREPARATION`).
pub fn prepare(case: &Case, threads: usize, sets: &[String]) -> Result<Simulation, Error> {
    let mut sets = sets.to_vec();
    if let Some(bytes) = case.mesh {
        sets.insert(
            0,
            format!(
                "walls.drum.file={:?}",
                mesh_file(case, bytes)?.display().to_string()
            ),
        );
    }
    let sets = &sets[..];
    let loaded = Loaded::from_text(case.file, case.text, sets)?;
    let key = format!(
        "{}|{}|{}|{}|{}",
        loaded.text,
        sets.join("|"),
        case.prepare_until,
        env!("CARGO_PKG_VERSION"),
        PREPARATION
    );
    let cache = cache_dir().join(format!(
        "{}-{:016x}.bin",
        case.file.replace(['/', '.'], "_"),
        checkpoint::scenario_hash(&key)
    ));
    // a cached state that does not restore is prepared anew
    let cached = Checkpoint::read(&cache)
        .ok()
        .and_then(|mut ck| crate::driver::restore(&loaded, &cache, &mut ck).ok());
    if let Some(sim) = cached {
        return Ok(replicate(sim, case.copies, &loaded));
    }
    let mut prep = loaded.prepare()?;
    let target = (case.prepare_until / loaded.setup.params.dt).round() as u64;
    let pool = crate::driver::pool(Some(threads))?;
    prep.sim.tuning.threads = Some(threads);
    pool.install(|| {
        while prep.sim.state.step < target {
            prep.sim.step();
        }
    });
    let snap = checkpoint::Snapshot::of(&prep.sim, checkpoint::OutputState::default(), &key);
    if let Some(dir) = cache.parent() {
        // a failed cache write only costs the next run its preparation
        let _ = std::fs::create_dir_all(dir).and_then(|_| snap.save(&cache));
    }
    drop(snap);
    Ok(replicate(prep.sim, case.copies, &loaded))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A short drum of two materials, A (2500 kg/m^3) and B (4500 kg/m^3),
    /// with an A-B pair of its own.
    const TWO: &str = r#"[run]
duration = 0.01
dt = 1e-5

[contact]
kn = 16000.0
ks = 6154.0

[contact.pp]
restitution = 0.5
mu_s = 0.5

[contact.wp]
restitution = 0.5
mu_s = 0.5

[[materials]]
name = "A"
density = 2500.0

[[materials]]
name = "B"
density = 4500.0

[[contact.pairs]]
materials = ["A", "B"]
restitution = 0.3
mu_s = 0.2

[[particles]]
count = 20
material = "A"
radius = { distribution = "fixed", value = 0.006 }
region = { kind = "cylinder", center = [0.0, 0.0, 0.0], axis = [0.0, 1.0, 0.0], radius = 0.1, length = 0.18 }

[[particles]]
count = 20
material = "B"
radius = { distribution = "fixed", value = 0.006 }
region = { kind = "cylinder", center = [0.0, 0.0, 0.0], axis = [0.0, 1.0, 0.0], radius = 0.1, length = 0.18 }

[[walls]]
name = "drum"
kind = "cylinder"
center = [0.0, 0.0, 0.0]
axis = [0.0, 1.0, 0.0]
radius = 0.1485
length = 0.2
caps = true
"#;

    #[test]
    fn a_replicated_bed_keeps_its_materials_and_pair_tables() {
        let loaded = Loaded::from_text("two.toml", TWO, &[]).unwrap();
        let sim = loaded.prepare().unwrap().sim;
        let count = |s: &Simulation, m: u16| {
            s.state
                .particles
                .material
                .iter()
                .filter(|&&k| k == m)
                .count()
        };
        assert_eq!((count(&sim, 0), count(&sim, 1)), (20, 20));
        let tables = sim.tables.clone();
        let mass = |s: &Simulation| s.state.particles.mass.iter().sum::<f64>();
        let m1 = mass(&sim);
        let out = replicate(sim, 3, &loaded);
        assert_eq!(out.tables, tables);
        assert_eq!(out.tables.materials(), 2);
        assert_eq!((count(&out, 0), count(&out, 1)), (60, 60));
        // each particle keeps the material of its mass (B is 1.8 times as dense)
        for (m, &k) in out
            .state
            .particles
            .mass
            .iter()
            .zip(&out.state.particles.material)
        {
            let density = m / (4.0 / 3.0 * std::f64::consts::PI * 0.006f64.powi(3));
            let want = if k == 0 { 2500.0 } else { 4500.0 };
            assert!(
                (density / want - 1.0).abs() < 1e-9,
                "material {k}: {density} kg/m^3"
            );
        }
        assert!((mass(&out) / (3.0 * m1) - 1.0).abs() < 1e-12);
    }
}
