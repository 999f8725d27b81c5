//! Timing a prepared case, with the machine's state around the window.

use crate::error::Error;
use crate::machine::clock_probe;
use crate::sim::Simulation;
use crate::stage::StageSeconds;
use serde::Serialize;
use std::time::Instant;

/// One measured row.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// The benchmark case's name.
    pub case: String,
    /// Worker threads of the step.
    pub threads: usize,
    /// Particles in the case.
    pub particles: usize,
    /// Steps in the timed window.
    pub steps: u64,
    /// Wall-clock seconds of the timed window (s).
    pub wall_seconds: f64,
    /// Particles times steps per wall-clock second.
    pub particle_steps_per_second: f64,
    /// CPU seconds of all threads in the timed window.
    pub cpu_seconds: f64,
    /// Particle-steps per CPU-second per thread: what a quiet machine would give.
    pub particle_steps_per_cpu_second: f64,
    /// Wall time per contact evaluated (pairs and walls in contact), ns.
    pub ns_per_contact: f64,
    /// Contacts in overlap (pairs and walls), mean over the window.
    pub contacts_mean: f64,
    /// Listed pairs (contacts plus skin candidates), mean over the window.
    pub pairs_listed_mean: f64,
    /// Listed pairs whose distance was tested per step (the near lists).
    pub pairs_tested_mean: f64,
    /// Near skin / Verlet skin at the end of the window (tuned unless
    /// `--near-fraction` fixed it; 0: near lists off).
    pub near_fraction: f64,
    /// Neighbour list rebuilds per 1000 steps in the window.
    pub rebuilds_per_1000_steps: f64,
    /// Seconds of `wall_seconds` spent in each stage of the steps
    /// ([`crate::stage`]; no output is written, so `output` is 0).
    pub stage_seconds: StageSeconds,
    /// Peak resident set size of the process (bytes) at the end of the
    /// window, since the last [`reset_peak_rss`].
    pub peak_rss_bytes: u64,
    /// State bytes per particle (particle arrays + its share of lists and histories).
    pub bytes_per_particle: f64,
    /// [`clock_probe`] around the timed window (mean of before and after),
    /// billions of dependent shift-xor-multiply steps per second.
    pub clock_probe_gops: f64,
}

/// CPU time (s) used so far by all threads of this process, from
/// /proc/self/task/*/schedstat (ns resolution). On a loaded machine it
/// measures the work better than wall time does.
pub fn cpu_seconds() -> f64 {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    dir.filter_map(|e| e.ok())
        .filter_map(|e| std::fs::read_to_string(e.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .sum::<f64>()
        * 1e-9
}

/// Starts the peak resident set size afresh (Linux `clear_refs`), so that
/// each row reports its own peak; without it the peak is the process's.
pub fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Peak resident set size of this process (bytes), from /proc.
pub fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

/// Times `steps` steps of `sim` on `threads` threads.
pub fn measure(
    case: &str,
    mut sim: Simulation,
    threads: usize,
    steps: u64,
) -> Result<BenchRow, Error> {
    let pool = crate::machine::pool(Some(threads))?;
    sim.tuning.threads = Some(threads);
    // one warm-up step outside the timed window (lists built, pages touched)
    pool.install(|| sim.step());
    let probe0 = clock_probe();
    let builds0 = sim.state.nl.builds;
    let mut contacts = 0u64;
    let mut listed = 0u64;
    let mut tested = 0u64;
    let stages0 = sim.stage_seconds;
    let t0 = Instant::now();
    let c0 = cpu_seconds();
    pool.install(|| {
        sim.steps_while(steps, |sim| {
            contacts += sim.last.contacts as u64;
            listed += sim.state.nl.pairs.len() as u64;
            tested += sim.pairs_tested() as u64;
            true
        });
    });
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - c0;
    let stage_seconds = sim.stage_seconds.since(&stages0);
    let probe = 0.5 * (probe0 + clock_probe());
    let n = sim.state.particles.len();
    Ok(BenchRow {
        case: case.to_string(),
        threads,
        particles: n,
        steps,
        wall_seconds: wall,
        particle_steps_per_second: n as f64 * steps as f64 / wall,
        cpu_seconds: cpu,
        particle_steps_per_cpu_second: n as f64 * steps as f64 / cpu.max(1e-9),
        ns_per_contact: wall * 1e9 / contacts.max(1) as f64,
        contacts_mean: contacts as f64 / steps as f64,
        pairs_listed_mean: listed as f64 / steps as f64,
        pairs_tested_mean: tested as f64 / steps as f64,
        near_fraction: sim.near_fraction_now(),
        rebuilds_per_1000_steps: (sim.state.nl.builds - builds0) as f64 * 1000.0 / steps as f64,
        stage_seconds,
        peak_rss_bytes: peak_rss_bytes(),
        bytes_per_particle: sim.state_bytes() as f64 / n as f64,
        clock_probe_gops: probe,
    })
}
