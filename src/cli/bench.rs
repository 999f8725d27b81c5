//! `scree bench`: the arguments, the LAMMPS export and the table; the
//! cases and their timing are [`crate::bench`].

use crate::bench::{BenchRow, CASES, Case, DEFAULT_CASES, measure, prepare, reset_peak_rss};
use crate::error::{Error, failed, input};
use crate::output::lammps;
use crate::sim::Simulation;
use std::path::Path;

/// Writes the prepared starting state of `case` as `dir/CASE.data`, a
/// LAMMPS data file (never replacing a file there), and returns what was
/// written with the LAMMPS command for the drum cases.
fn export_lammps(
    case: &Case,
    dir: &Path,
    threads: usize,
    sets: &[String],
) -> Result<String, Error> {
    let path = dir.join(format!("{}.data", case.name));
    // before the case is prepared
    lammps::refuse_existing(&path)?;
    let sim = prepare(case, threads, sets)?;
    let title = format!(
        "scree bench case {}: {} prepared to t = {} s (step {}), SI units; LAMMPS id = scree id + 1",
        case.name,
        case.file,
        sim.time(),
        sim.state.step
    );
    lammps::export(&sim, &path, &title)
}

/// `scree bench`: times the benchmark cases and prints a row each.
pub(crate) fn bench(a: &super::BenchArgs) -> Result<(), Error> {
    for &t in &a.threads {
        crate::driver::check_threads(t, "--threads")?;
    }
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
    if let Some(isa) = a.isa {
        crate::isa::choose(isa).map_err(|e| input(format!("--isa {isa}: {e}")))?;
    }
    if !a.json && a.lammps_data.is_none() {
        eprintln!("instruction set: {}", crate::isa::chosen());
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
    s.tuning.batch_pairs = !a.scalar_kernel;
    s.tuning.append_lists = !a.rebuild_on_insert;
    if a.serial_forces {
        s.tuning.parallel_min_pairs = usize::MAX;
    }
    if let Some(f) = a.near_fraction {
        s.tuning.near_fraction = f;
        s.tuning.near_tuned = false;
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
