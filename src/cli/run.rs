//! `scree run`: the main job.

use super::RunArgs;
use std::time::Instant;

pub fn run(a: &RunArgs) -> i32 {
    let loaded = match crate::scenario::Loaded::from_file(&a.scenario.scenario, &a.scenario.set) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let mut prep = match loaded.prepare() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(a.threads.unwrap_or(0)).build().unwrap();
    let total = (loaded.setup.duration / loaded.setup.params.dt).round() as u64;
    let t0 = Instant::now();
    pool.install(|| {
        let sim = &mut prep.sim;
        while sim.step < total {
            sim.step();
            if sim.step % 10000 == 0 {
                eprintln!(
                    "t={:.3} ke={:.4e} contacts={} maxov={:.4} builds={} rate={:.3e}",
                    sim.time(),
                    sim.particles.kinetic_translational() + sim.particles.kinetic_rotational(),
                    sim.contacts,
                    sim.max_overlap_ratio,
                    sim.nl.builds,
                    (sim.step as f64 * sim.particles.len() as f64) / t0.elapsed().as_secs_f64()
                );
            }
        }
    });
    0
}
