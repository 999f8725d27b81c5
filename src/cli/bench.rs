//! `scree bench`: whole-run throughput on fixed cases, for 1 and N threads.
//!
//! Each case is a scenario file of `bench/` (or `scenarios/`), built into
//! the binary so that the bench runs from any directory. The bench prepares the case's
//! starting state once (fill, settle, start turning), then times a fixed
//! number of steps from a clone of it under each thread count, so every
//! thread count measures the same physics.

use crate::checkpoint::{self, Checkpoint};
use crate::error::{Error, failed, input};
use crate::scenario::Loaded;
use crate::sim::Simulation;
use glam::DVec3;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One benchmark case.
pub struct Case {
    pub name: &'static str,
    /// The scenario's path in the repository, for messages and the cache key.
    pub file: &'static str,
    /// The scenario's text, built in.
    pub text: &'static str,
    /// Simulated time (s) the preparation runs to before timing starts.
    pub prepare_until: f64,
    /// Copies of the prepared bed along the drum axis (the long drum).
    pub copies: usize,
    pub default_steps: u64,
}

const DRUM: &str = include_str!("../../bench/drum.toml");

pub const CASES: &[Case] = &[
    Case {
        name: "drum",
        file: "bench/drum.toml",
        text: DRUM,
        prepare_until: 0.6,
        copies: 1,
        default_steps: 5000,
    },
    Case {
        name: "long-drum",
        file: "bench/drum.toml",
        text: DRUM,
        prepare_until: 0.6,
        copies: 30,
        default_steps: 500,
    },
    Case {
        name: "ledge",
        file: "scenarios/ledge.toml",
        text: include_str!("../../scenarios/ledge.toml"),
        // the outer sections go at 0.5 s: the window has the pile on the
        // ledge and the material over the removed sections falling
        prepare_until: 0.55,
        copies: 1,
        default_steps: 20000,
    },
    Case {
        name: "box-2m",
        file: "bench/box-2m.toml",
        text: include_str!("../../bench/box-2m.toml"),
        prepare_until: 0.002,
        copies: 1,
        default_steps: 20,
    },
];

/// Cases run when no `--case` is given (box-2m needs minutes and ~2 GB).
pub const DEFAULT_CASES: &[&str] = &["drum", "long-drum", "ledge"];

/// One measured row.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    pub case: String,
    pub threads: usize,
    pub particles: usize,
    pub steps: u64,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    /// CPU seconds of all threads in the timed window.
    pub cpu_seconds: f64,
    /// Particle-steps per CPU-second per thread: what a quiet machine would give.
    pub particle_steps_per_cpu_second: f64,
    /// Wall time per contact evaluated (pairs and walls in contact), ns.
    pub ns_per_contact: f64,
    pub contacts_mean: f64,
    /// Listed pairs (contacts plus skin candidates), mean over the window.
    pub pairs_listed_mean: f64,
    /// Listed pairs whose distance was tested per step (the near lists).
    pub pairs_tested_mean: f64,
    /// Near skin / Verlet skin at the end of the window (tuned unless
    /// `--near-fraction` fixed it; 0: near lists off).
    pub near_fraction: f64,
    pub rebuilds_per_1000_steps: f64,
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
fn reset_peak_rss() {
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

/// Copies the bed of a prepared drum `copies` times along its axis into a
/// drum `copies` times as long (ids renumbered; histories start afresh),
/// stored in cell order, as a run keeps it (`neighbor.reorder_interval`),
/// not copy by copy.
fn replicate(sim: Simulation, copies: usize) -> Simulation {
    if copies <= 1 {
        return sim;
    }
    let mut walls = sim.walls.walls.clone();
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
    let src = &sim.particles;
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
        }
    }
    let mut out = Simulation::new(
        sim.params,
        sim.law,
        sim.pp,
        sim.wp,
        p,
        crate::walls::WallSet::new(walls),
    );
    out.step = sim.step;
    out.walls.update(out.time());
    out.reorder();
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

/// Prepares a case's starting state, or reads it from the cache
/// ([`cache_dir`], a scree checkpoint keyed by the scenario text,
/// the overrides, the preparation time, the scree version and
/// `PREPARATION`).
pub fn prepare(case: &Case, threads: usize, sets: &[String]) -> Result<Simulation, Error> {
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
    if let Ok(mut ck) = Checkpoint::read(&cache) {
        let s = &loaded.setup;
        let sim = Simulation::restore(
            s.params,
            s.law,
            s.pp,
            s.wp,
            std::mem::take(&mut ck.body.particles),
            crate::walls::WallSet::new(s.walls.clone()),
            ck.meta.step,
            &ck.body.pair_hist,
            &ck.body.wall_hist,
            ck.body.last.clone(),
        );
        drop(ck);
        return Ok(replicate(sim, case.copies));
    }
    let mut prep = loaded.prepare()?;
    let target = (case.prepare_until / loaded.setup.params.dt).round() as u64;
    let pool = crate::driver::pool(Some(threads))?;
    pool.install(|| {
        while prep.sim.step < target {
            prep.sim.step();
        }
    });
    let snap = checkpoint::Snapshot::of(&prep.sim, checkpoint::OutputState::default(), &key);
    if let Some(dir) = cache.parent() {
        // a failed cache write only costs the next run its preparation
        let _ = std::fs::create_dir_all(dir).and_then(|_| snap.save(&cache));
    }
    drop(snap);
    Ok(replicate(prep.sim, case.copies))
}

/// Writes the prepared starting state of `case` as `dir/CASE.data`, a
/// LAMMPS data file (never replacing a file there), and returns what was
/// written with the LAMMPS command for the drum cases.
fn export_lammps(
    case: &Case,
    dir: &Path,
    threads: usize,
    sets: &[String],
) -> Result<String, Error> {
    use crate::output::{atomic::AtomicFile, lammps};
    let path = dir.join(format!("{}.data", case.name));
    if path.exists() {
        return Err(failed(format!(
            "{} exists; it is kept: remove it or name another directory",
            path.display()
        )));
    }
    let sim = prepare(case, threads, sets)?;
    let p = &sim.particles;
    // the box takes in the walls (as drawn for ParaView) and a margin of two
    // diameters, so that no sphere touching a wall is outside it
    let rmax = p.radius.iter().fold(0.0f64, |a, &b| a.max(b));
    let (plo, phi) = lammps::bounds(p.x.iter().copied(), 0.0);
    let meshes = sim.walls.meshes((phi - plo).max_element().max(1e-3));
    let points = meshes.iter().flat_map(|(_, m)| m.points.iter().copied());
    let (lo, hi) = lammps::bounds(p.x.iter().copied().chain(points), 4.0 * rmax);
    let title = format!(
        "scree bench case {}: {} prepared to t = {} s (step {}), SI units; LAMMPS id = scree id + 1",
        case.name,
        case.file,
        sim.time(),
        sim.step
    );
    std::fs::create_dir_all(dir).map_err(failed)?;
    let write = || -> std::io::Result<()> {
        let f = AtomicFile::create(&path)?;
        lammps::write_data(f, p, &title, lo, hi)?.commit()
    };
    write().map_err(|e| failed(format!("{}: {e}", path.display())))?;
    let mut msg = format!(
        "wrote {} ({} particles at t = {} s)",
        path.display(),
        p.len(),
        sim.time()
    );
    // bench/lammps/drum.in: a drum on the y axis through the origin
    let first = sim.walls.walls.first().and_then(|w| w.shapes.first());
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

/// How fast this core runs right now on a chain of dependent 64-bit
/// shift-xor-multiply steps, in billions of steps per second (each step
/// needs the one before, and two cannot be folded into one as affine
/// steps can; on x86 a step is 5 cycles of latency, so 5x this is the
/// clock the chain saw, in GHz). It catches a core clocked down or
/// time-sliced away; it barely sees other tenants sharing the core's
/// caches and execution units, which slow the bench's memory-bound
/// stepping far more. Rows are only comparable at similar probes, and even
/// then only roughly.
pub fn clock_probe() -> f64 {
    let n = 4_000_000u64;
    let t0 = Instant::now();
    let mut x = std::hint::black_box(0x2545_F491_4F6C_DD1Du64);
    for _ in 0..n {
        x = (x ^ (x >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
    std::hint::black_box(x);
    n as f64 / t0.elapsed().as_secs_f64() / 1e9
}

/// Times `steps` steps of `sim` on `threads` threads.
pub fn measure(
    case: &str,
    mut sim: Simulation,
    threads: usize,
    steps: u64,
) -> Result<BenchRow, Error> {
    let pool = crate::driver::pool(Some(threads))?;
    // one warm-up step outside the timed window (lists built, pages touched)
    pool.install(|| sim.step());
    let probe0 = clock_probe();
    let builds0 = sim.nl.builds;
    let mut contacts = 0u64;
    let mut listed = 0u64;
    let mut tested = 0u64;
    let t0 = Instant::now();
    let c0 = cpu_seconds();
    pool.install(|| {
        sim.steps_while(steps, |sim| {
            contacts += sim.contacts as u64;
            listed += sim.nl.pairs.len() as u64;
            tested += sim.pairs_tested() as u64;
            true
        });
    });
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - c0;
    let probe = 0.5 * (probe0 + clock_probe());
    let n = sim.particles.len();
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
        rebuilds_per_1000_steps: (sim.nl.builds - builds0) as f64 * 1000.0 / steps as f64,
        peak_rss_bytes: peak_rss_bytes(),
        bytes_per_particle: sim.state_bytes() as f64 / n as f64,
        clock_probe_gops: probe,
    })
}

pub fn bench(a: &super::BenchArgs) -> Result<(), Error> {
    let names: Vec<&str> = if a.case.is_empty() {
        DEFAULT_CASES.to_vec()
    } else {
        a.case.iter().map(String::as_str).collect()
    };
    if let Some(f) = a.near_fraction
        && !(f.is_finite() && f >= 0.0)
    {
        return Err(input(format!(
            "--near-fraction {f}: must be a number >= 0 (0: near lists off)"
        )));
    }
    let mut rows = Vec::new();
    let max_threads = a.threads.iter().copied().max().unwrap_or(1);
    for name in names {
        let Some(case) = CASES.iter().find(|c| c.name == name) else {
            let all: Vec<&str> = CASES.iter().map(|c| c.name).collect();
            return Err(input(format!(
                "--case {name}: unknown case; allowed: {}",
                all.join(", ")
            )));
        };
        if let Some(dir) = &a.lammps_data {
            let msg = export_lammps(case, dir, max_threads, &a.set)
                .map_err(|e| failed(format!("--lammps-data {}: {e}", dir.display())))?;
            eprintln!("{msg}");
            continue;
        }
        if !a.json {
            eprintln!(
                "preparing `{}` (from {}, to t = {} s)...",
                case.name, case.file, case.prepare_until
            );
        }
        for &t in &a.threads {
            // a fresh start (from the cache after the first) for each thread
            // count, so that each row's peak memory is that of one run
            reset_peak_rss();
            let start = prepare(case, max_threads, &a.set).map_err(as_failure)?;
            let r = measure(
                case.name,
                tuned(start, a),
                t,
                a.steps.unwrap_or(case.default_steps),
            )?;
            if !a.json {
                eprintln!(
                    "  {} threads: {:.3e} particle-steps/s",
                    t, r.particle_steps_per_second
                );
            }
            rows.push(r);
        }
    }
    if a.lammps_data.is_none() {
        print_rows(&rows, a.json);
    }
    Ok(())
}

/// A case that cannot be prepared fails the bench (exit 1), as a timing
/// failure does, whatever the reason.
fn as_failure(e: Error) -> Error {
    match e {
        Error::Input(_) | Error::Scenario(_) => Error::Failed(e.to_string()),
        e => e,
    }
}

/// The prepared state with the comparison switches of the command line.
fn tuned(mut s: Simulation, a: &super::BenchArgs) -> Simulation {
    s.batch_pairs = !a.scalar_kernel;
    if a.serial_forces {
        s.parallel_min_pairs = usize::MAX;
    }
    if let Some(f) = a.near_fraction {
        s.near_fraction = f;
        s.near_tuned = false;
    }
    s
}

/// The rows as a JSON list or as a markdown table on stdout.
fn print_rows(rows: &[BenchRow], json: bool) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).unwrap_or_default()
        );
        return;
    }
    println!(
        "| case | threads | particles | steps | particle-steps/s | per CPU-second | ns/contact | contacts | pairs listed / tested | near skin | rebuilds/1000 steps | peak RSS (MB) | bytes/particle | clock probe (G/s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        println!(
            "| {} | {} | {} | {} | {:.3e} | {:.3e} | {:.1} | {:.0} | {:.0} / {:.0} | {:.3} | {:.1} | {:.1} | {:.0} | {:.3} |",
            r.case,
            r.threads,
            r.particles,
            r.steps,
            r.particle_steps_per_second,
            r.particle_steps_per_cpu_second,
            r.ns_per_contact,
            r.contacts_mean,
            r.pairs_listed_mean,
            r.pairs_tested_mean,
            r.near_fraction,
            r.rebuilds_per_1000_steps,
            r.peak_rss_bytes as f64 / 1e6,
            r.bytes_per_particle,
            r.clock_probe_gops
        );
    }
}
