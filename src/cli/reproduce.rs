//! `scree reproduce`: the paper's model matrix for one case, run as
//! parallel jobs, then a report (table, findings), plots and pictures.
//!
//! Each combination is a full run directory `DIR/<name>/` made with the
//! machinery of `scree run` ([`Loaded`], [`OutputDir`], [`super::run::advance_with`]); every
//! job steps its own [`crate::sim::Simulation`] in its own one-thread rayon
//! pool, so the results do not depend on `--jobs`.

use super::ReproduceArgs;
use super::run::{Failure, Outcome as RunOutcome, Plan, advance_with, control_for, scenario_text};
use crate::analysis::{Case, Metrics, RunDir, stats};
use crate::output::{OutputDir, Summary};
use crate::render::{self, Bounds, Curve, Hist, PictureOptions, View};
use crate::scenario::Loaded;
use crate::walls::WallSet;
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The paper's cases, with their built-in scenarios.
pub const CASES: [(&str, &str); 3] = [
    ("drum-60", include_str!("../../scenarios/drum-60.toml")),
    ("drum-100", include_str!("../../scenarios/drum-100.toml")),
    ("ledge", include_str!("../../scenarios/ledge.toml")),
];

/// One model combination.
#[derive(Clone, Debug, PartialEq)]
pub struct Combo {
    /// Directory name, e.g. `nrd-ssr-twist`.
    pub name: String,
    /// As in the paper's captions, e.g. `NRD SSR Twist`.
    pub label: String,
    /// `nrd` or `rd`.
    pub damping: &'static str,
    /// `ssr` or `rsr`.
    pub bending: &'static str,
    pub twisting: bool,
    /// Rolling and twisting coefficients halved (the ledge's Fig. 4e).
    pub halved: bool,
}

/// The combinations of a case: damping x bending x twisting in the paper's
/// figure order, and for the ledge Fig. 4e (RD SSR Twist, mu_r and mu_t halved).
pub fn combos(case: &str) -> Vec<Combo> {
    let mut out = Vec::new();
    for damping in ["nrd", "rd"] {
        for bending in ["ssr", "rsr"] {
            for twisting in [true, false] {
                out.push(Combo {
                    name: format!(
                        "{damping}-{bending}-{}",
                        if twisting { "twist" } else { "notwist" }
                    ),
                    label: format!(
                        "{} {} {}",
                        damping.to_uppercase(),
                        bending.to_uppercase(),
                        if twisting { "Twist" } else { "No Twist" }
                    ),
                    damping,
                    bending,
                    twisting,
                    halved: false,
                });
            }
        }
    }
    if case == "ledge" {
        out.push(Combo {
            name: "rd-ssr-twist-half".into(),
            label: "RD SSR Twist (coefficients/2)".into(),
            damping: "rd",
            bending: "ssr",
            twisting: true,
            halved: true,
        });
    }
    out
}

/// The `--set` overrides of one combination on top of `base` (the case's
/// scenario with the user's overrides).
pub fn combo_sets(base: &Loaded, c: &Combo) -> Vec<String> {
    let mut s = vec![
        format!("contact.damping={}", c.damping),
        format!("contact.bending={}", c.bending),
        format!("contact.twisting={}", c.twisting),
    ];
    if c.halved {
        let k = &base.scenario.contact;
        for (kind, p) in [("pp", &k.pp), ("wp", &k.wp)] {
            s.push(format!("contact.{kind}.mu_r={:?}", 0.5 * p.mu_r));
            s.push(format!("contact.{kind}.mu_t={:?}", 0.5 * p.mu_t));
        }
    }
    s
}

struct Job {
    combo: Combo,
    loaded: Loaded,
    dir: PathBuf,
}

/// Runs one combination into its directory; returns the wall seconds.
fn run_job(job: &Job, force: bool, quiet: bool) -> Result<f64, String> {
    let mut prep = job.loaded.prepare().map_err(|e| e.to_string())?;
    let mut out = OutputDir::create(
        &job.dir,
        force,
        job.loaded.scenario.output.plane_display_half,
    )
    .map_err(|e| e.to_string())?;
    // the same machinery as `scree run`: scenario.toml, checkpoints, blow-up
    // checks, so that every combination can be inspected and resumed
    let text = scenario_text(&job.loaded);
    out.write_scenario(&text).map_err(|e| e.to_string())?;
    let ctl = control_for(&job.loaded, &job.dir, &text, &prep.sim);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    let plan = Plan::new(&job.loaded);
    let t0 = Instant::now();
    let mut last = Instant::now();
    let name = &job.combo.name;
    let duration = job.loaded.setup.duration;
    let outcome = pool.install(|| {
        advance_with(&mut prep.sim, plan, &mut out, &ctl, |sim| {
            if !quiet && last.elapsed().as_secs_f64() > 30.0 {
                last = Instant::now();
                eprintln!(
                    "[{name}] t = {:.3} s of {duration} s ({:.0} s elapsed)",
                    sim.time(),
                    t0.elapsed().as_secs_f64()
                );
            }
        })
    });
    match outcome {
        Ok(RunOutcome::Finished) => {}
        Ok(RunOutcome::Interrupted { .. }) => {
            return Err(format!(
                "interrupted; continue this combination with: scree resume {}",
                job.dir.display()
            ));
        }
        Err(Failure::BlowUp(m) | Failure::Output(m)) => return Err(m),
    }
    let wall = t0.elapsed().as_secs_f64();
    let scenario = serde_json::to_value(&job.loaded.resolved).unwrap_or(Value::Null);
    let summary = Summary::new(
        prep.sim.particles.len(),
        prep.sim.step,
        prep.sim.time(),
        wall,
        1,
        scenario,
    );
    out.write_summary(&summary).map_err(|e| e.to_string())?;
    Ok(wall)
}

/// The analysed result of one combination.
pub struct Outcome {
    pub combo: Combo,
    pub run: RunDir,
    pub metrics: Metrics,
    pub wall_seconds: f64,
}

pub fn reproduce(a: &ReproduceArgs) -> i32 {
    let Some(builtin) = CASES.iter().find(|c| c.0 == a.case) else {
        eprintln!(
            "error: unknown case `{}`; allowed: drum-60, drum-100, ledge",
            a.case
        );
        return 2;
    };
    let (name, text) = match &a.scenario {
        Some(p) => match std::fs::read_to_string(p) {
            Ok(t) => (p.display().to_string(), t),
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", p.display());
                return 2;
            }
        },
        None => (
            format!("scenarios/{}.toml (built in)", builtin.0),
            builtin.1.to_string(),
        ),
    };
    let mut user_sets = a.set.clone();
    if let Some(d) = a.duration {
        user_sets.push(format!("run.duration={d:?}"));
    }
    let base = match Loaded::from_text(&name, &text, &user_sets) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            return 2;
        }
    };
    let mut jobs = Vec::new();
    for c in combos(&a.case) {
        let mut sets = user_sets.clone();
        sets.extend(combo_sets(&base, &c));
        match Loaded::from_text(&name, &text, &sets) {
            Ok(loaded) => jobs.push(Job {
                dir: a.out.join(&c.name),
                combo: c,
                loaded,
            }),
            Err(e) => {
                eprintln!("{}: {e}", c.name);
                return 2;
            }
        }
    }
    let mut walls = vec![f64::NAN; jobs.len()];
    if !a.report_only {
        if let Ok(mut d) = std::fs::read_dir(&a.out)
            && d.next().is_some()
            && !a.force
        {
            eprintln!(
                "error: output directory {} already exists and is not empty; pass --force to replace the runs in it, or --report-only to redo only the report",
                a.out.display()
            );
            return 2;
        }
        let n_jobs = a.jobs.unwrap_or(1).clamp(1, jobs.len());
        if !a.quiet {
            eprintln!(
                "reproducing {} ({} combinations, {} s simulated each) with {n_jobs} job(s) into {}",
                a.case,
                jobs.len(),
                base.setup.duration,
                a.out.display()
            );
        }
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<Result<f64, String>>>> =
            Mutex::new((0..jobs.len()).map(|_| None).collect());
        std::thread::scope(|s| {
            for _ in 0..n_jobs {
                s.spawn(|| {
                    loop {
                        let k = next.fetch_add(1, Ordering::SeqCst);
                        if k >= jobs.len() {
                            break;
                        }
                        if !a.quiet {
                            eprintln!("[{}] started", jobs[k].combo.name);
                        }
                        let r = run_job(&jobs[k], a.force, a.quiet);
                        if !a.quiet {
                            match &r {
                                Ok(w) => eprintln!("[{}] done in {w:.1} s", jobs[k].combo.name),
                                Err(e) => eprintln!("[{}] failed: {e}", jobs[k].combo.name),
                            }
                        }
                        results.lock().expect("no panics while held")[k] = Some(r);
                    }
                });
            }
        });
        let results = results.into_inner().expect("threads joined");
        let mut failed = false;
        for (k, r) in results.into_iter().enumerate() {
            match r {
                Some(Ok(w)) => walls[k] = w,
                Some(Err(e)) => {
                    eprintln!("error: {}: {e}", jobs[k].combo.name);
                    failed = true;
                }
                None => failed = true,
            }
        }
        if failed {
            return 1;
        }
    }
    let mut outcomes = Vec::new();
    for (job, wall) in jobs.iter().zip(walls) {
        let run = match RunDir::open(&job.dir) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return 1;
            }
        };
        let metrics = match run.metrics() {
            Ok(m) => m,
            Err(e) => {
                eprintln!("error: {}: {e}", job.combo.name);
                return 1;
            }
        };
        let wall_seconds = if wall.is_finite() {
            wall
        } else {
            read_wall_seconds(&job.dir)
        };
        outcomes.push(Outcome {
            combo: job.combo.clone(),
            run,
            metrics,
            wall_seconds,
        });
    }
    match write_report(a, &base, &outcomes) {
        Ok(()) => {
            if !a.quiet {
                eprintln!("report: {}", a.out.join("report.md").display());
            }
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}

fn read_wall_seconds(dir: &Path) -> f64 {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["wall_seconds"].as_f64())
        .unwrap_or(f64::NAN)
}

/// A metric of an outcome by its JSON key (NaN if missing or null).
fn metric(o: &Outcome, key: &str) -> f64 {
    serde_json::to_value(&o.metrics)
        .ok()
        .and_then(|v| v[key].as_f64())
        .unwrap_or(f64::NAN)
}

/// One checked finding of the paper.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Finding {
    pub statement: String,
    pub criterion: String,
    pub numbers: String,
    /// `holds`, `does not hold` or `undetermined`.
    pub verdict: String,
}

fn verdict(ok: Option<bool>) -> String {
    match ok {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "undetermined",
    }
    .into()
}

/// Evaluates the paper's findings for `case` over the outcomes.
pub fn findings(case: &str, outcomes: &[Outcome]) -> Vec<Finding> {
    let get = |name: &str, key: &str| -> f64 {
        outcomes
            .iter()
            .find(|o| o.combo.name == name)
            .map_or(f64::NAN, |o| metric(o, key))
    };
    let pairs = |vary: &str| -> Vec<(String, String)> {
        let mut v = Vec::new();
        for x in ["nrd", "rd"] {
            for y in ["ssr", "rsr"] {
                for z in ["twist", "notwist"] {
                    let n = format!("{x}-{y}-{z}");
                    let (a, b) = match vary {
                        "bending" if y == "ssr" => (n.clone(), format!("{x}-rsr-{z}")),
                        "damping" if x == "nrd" => (n.clone(), format!("rd-{y}-{z}")),
                        "twisting" if z == "twist" => (n.clone(), format!("{x}-{y}-notwist")),
                        _ => continue,
                    };
                    v.push((a, b));
                }
            }
        }
        v
    };
    let all = |v: Vec<Option<bool>>| -> Option<bool> {
        v.into_iter().try_fold(true, |acc, x| x.map(|b| acc && b))
    };
    let cmp = |a: f64, b: f64, f: &dyn Fn(f64, f64) -> bool| -> Option<bool> {
        (a.is_finite() && b.is_finite()).then(|| f(a, b))
    };
    let fmt_pairs = |key: &str, ps: &[(String, String)]| -> String {
        ps.iter()
            .map(|(a, b)| format!("{a} {:.3} vs {b} {:.3}", get(a, key), get(b, key)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let bend = pairs("bending");
    let mut out = Vec::new();
    match case {
        "drum-100" => {
            let ok = all(bend
                .iter()
                .map(|(s, r)| {
                    let (a, b) = (get(s, "upper_half_fraction"), get(r, "upper_half_fraction"));
                    cmp(a, b, &|a, b| a >= 0.3 && a > b)
                })
                .collect());
            out.push(Finding {
                statement: "100 rpm: under SSR most particles ride round the wall (the drum is a centrifuge)".into(),
                criterion: "every SSR combination has upper_half_fraction >= 0.3 (a full ring round the wall gives 0.5, a bed at the bottom about 0) and above its RSR counterpart".into(),
                numbers: format!("upper_half_fraction: {}", fmt_pairs("upper_half_fraction", &bend)),
                verdict: verdict(ok),
            });
            let ok = all(bend
                .iter()
                .map(|(s, r)| {
                    let uh = get(r, "upper_half_fraction");
                    let (ws, wr) = (get(s, "mean_w"), get(r, "mean_w"));
                    cmp(uh, wr / ws, &|uh, ratio| uh < 0.15 && ratio >= 2.0)
                })
                .collect());
            out.push(Finding {
                statement: "100 rpm: under RSR the bed stays at the bottom, spinning much faster".into(),
                criterion: "every RSR combination has upper_half_fraction < 0.15 and mean_w at least twice its SSR counterpart's".into(),
                numbers: format!(
                    "upper_half_fraction (RSR): {}; mean_w (rad/s): {}",
                    bend.iter()
                        .map(|(_, r)| format!("{r} {:.3}", get(r, "upper_half_fraction")))
                        .collect::<Vec<_>>()
                        .join(", "),
                    fmt_pairs("mean_w", &bend)
                ),
                verdict: verdict(ok),
            });
        }
        "drum-60" => {
            let ok = all(bend
                .iter()
                .map(|(s, r)| {
                    let up = cmp(get(s, "bed_angle_deg"), get(r, "bed_angle_deg"), &|a, b| {
                        a > b
                    });
                    let spin = cmp(get(s, "mean_w"), get(r, "mean_w"), &|a, b| a < b);
                    up.zip(spin).map(|(a, b)| a && b)
                })
                .collect());
            out.push(Finding {
                statement: "60 rpm: SSR lifts the bed higher, with less spin, than RSR".into(),
                criterion: "in every damping/twisting pair, SSR's bed_angle_deg is larger and its mean_w smaller than RSR's".into(),
                numbers: format!(
                    "bed_angle_deg: {}; mean_w (rad/s): {}",
                    fmt_pairs("bed_angle_deg", &bend),
                    fmt_pairs("mean_w", &bend)
                ),
                verdict: verdict(ok),
            });
            let ok = all(bend
                .iter()
                .map(|(s, r)| {
                    cmp(
                        get(s, "ke_relative_amplitude"),
                        get(r, "ke_relative_amplitude"),
                        &|a, b| a >= 1.5 * b,
                    )
                })
                .collect());
            out.push(Finding {
                statement: "60 rpm: SSR's kinetic energy shows periodic maxima and minima; RSR's rises to a steady level".into(),
                criterion: "in every damping/twisting pair, SSR's ke_relative_amplitude (oscillation half-range / mean after spin-up) is at least 1.5 times RSR's".into(),
                numbers: format!("ke_relative_amplitude: {}", fmt_pairs("ke_relative_amplitude", &bend)),
                verdict: verdict(ok),
            });
        }
        _ => {
            let key = "repose_angle_mean_deg";
            let ok = all(bend
                .iter()
                .map(|(s, r)| cmp(get(s, key), get(r, key), &|a, b| a > b))
                .collect());
            out.push(Finding {
                statement: "Ledge: SSR gives a higher angle of repose than RSR".into(),
                criterion: "in every damping/twisting pair, SSR's repose_angle_mean_deg (mean of the two sides) is larger".into(),
                numbers: format!("repose_angle_mean_deg: {}", fmt_pairs(key, &bend)),
                verdict: verdict(ok),
            });
            let (h, s, r) = (
                get("rd-ssr-twist-half", key),
                get("rd-ssr-twist", key),
                get("rd-rsr-twist", key),
            );
            let ok = (h.is_finite() && s.is_finite() && r.is_finite())
                .then(|| (h - r).abs() < 0.5 * (s - r).abs());
            out.push(Finding {
                statement: "Ledge: SSR with halved rolling and twisting coefficients is close to RSR (Fig. 4e)".into(),
                criterion: "|angle(rd-ssr-twist-half) - angle(rd-rsr-twist)| < half of |angle(rd-ssr-twist) - angle(rd-rsr-twist)|".into(),
                numbers: format!("repose_angle_mean_deg: rd-ssr-twist-half {h:.2}, rd-ssr-twist {s:.2}, rd-rsr-twist {r:.2}"),
                verdict: verdict(ok),
            });
        }
    }
    let key = primary_metric(case);
    let effect = |vary: &str| -> f64 {
        let d: Vec<f64> = pairs(vary)
            .iter()
            .map(|(a, b)| (get(a, key) - get(b, key)).abs())
            .collect();
        stats::mean(&d)
    };
    let (eb, ed, et) = (effect("bending"), effect("damping"), effect("twisting"));
    out.push(Finding {
        statement: "Damping mode (RD/NRD) and twisting change the results less than the bending kinematics (RSR/SSR) do".into(),
        criterion: format!("the mean change of {key} from switching damping, and from switching twisting, are each smaller than from switching bending (means over the four matched pairs)"),
        numbers: format!("mean |change| of {key}: bending {eb:.3}, damping {ed:.3}, twisting {et:.3}"),
        verdict: verdict(cmp(eb, ed.max(et), &|b, o| o < b)),
    });
    out
}

/// The metric a case's bending/damping/twisting effects are compared on.
pub fn primary_metric(case: &str) -> &'static str {
    match case {
        "drum-100" => "upper_half_fraction",
        "drum-60" => "bed_angle_deg",
        _ => "repose_angle_mean_deg",
    }
}

/// Columns of the report table: `(JSON key, heading, decimals)`.
fn columns(case: &str) -> Vec<(&'static str, &'static str, usize)> {
    if case == "ledge" {
        vec![
            ("repose_angle_left_deg", "left angle (deg)", 2),
            ("repose_angle_left_se_deg", "± se", 2),
            ("repose_angle_right_deg", "right angle (deg)", 2),
            ("repose_angle_right_se_deg", "± se", 2),
            ("repose_angle_mean_deg", "mean angle (deg)", 2),
            ("mass_on_ledge_kg", "mass on ledge (kg)", 4),
            ("particles_on_ledge", "particles on ledge", 0),
            ("pile_height", "pile height (m)", 4),
        ]
    } else {
        vec![
            ("upper_half_fraction", "upper half fraction", 3),
            ("bed_angle_deg", "bed angle (deg)", 1),
            ("mean_w", "mean W (rad/s)", 2),
            ("ke_mean", "KE mean (J)", 4),
            ("ke_amplitude", "KE amplitude (J)", 4),
            ("ke_relative_amplitude", "KE amplitude / mean", 3),
            ("drum_torque", "torque (N m)", 3),
            ("drum_power", "power (W)", 3),
        ]
    }
}

fn write_report(a: &ReproduceArgs, base: &Loaded, outcomes: &[Outcome]) -> Result<(), String> {
    let out = &a.out;
    let plots = out.join("plots");
    let pictures = out.join("pictures");
    for d in [&plots, &pictures] {
        std::fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
    }
    let case = a.case.as_str();
    let figs = figures(case, outcomes, &plots)?;
    let pics = draw_pictures(outcomes, &a.times, &pictures)?;
    let fs = findings(case, outcomes);

    // report.json
    let combos: Vec<Value> = outcomes
        .iter()
        .map(|o| {
            let mut v = serde_json::to_value(&o.metrics).unwrap_or(Value::Null);
            if let Some(m) = v.as_object_mut() {
                m.insert("name".into(), json!(o.combo.name));
                m.insert("label".into(), json!(o.combo.label));
                m.insert("damping".into(), json!(o.combo.damping));
                m.insert("bending".into(), json!(o.combo.bending));
                m.insert("twisting".into(), json!(o.combo.twisting));
                m.insert("halved_coefficients".into(), json!(o.combo.halved));
                m.insert("wall_seconds".into(), json!(o.wall_seconds));
                m.insert("dir".into(), json!(o.combo.name));
            }
            v
        })
        .collect();
    let report = json!({
        "case": case,
        "duration": base.setup.duration,
        "overrides": a.set,
        "version": env!("CARGO_PKG_VERSION"),
        "combinations": combos,
        "findings": fs,
        "plots": figs.iter().map(|f| f.0.clone()).collect::<Vec<_>>(),
        "pictures": pics,
    });
    let path = out.join("report.json");
    let mut text = serde_json::to_vec_pretty(&report).map_err(|e| e.to_string())?;
    text.push(b'\n');
    crate::output::atomic::write_atomic(&path, &text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;

    // report.md
    let mut md = String::new();
    let _ = writeln!(md, "# scree reproduce {case}\n");
    let _ = writeln!(
        md,
        "scree {}; {} s simulated per combination{}; metrics as defined in docs/reproduce.md.\n",
        env!("CARGO_PKG_VERSION"),
        base.setup.duration,
        if a.set.is_empty() {
            String::new()
        } else {
            format!("; overrides: `{}`", a.set.join("` `"))
        }
    );
    let full = match case {
        "drum-60" => 6.0,
        "drum-100" => 4.4,
        _ => 60.0,
    };
    if base.setup.duration < full || !a.set.is_empty() {
        let _ = writeln!(
            md,
            "**Not the paper's run:** the duration or the scenario differs from Table 1 (full length {full} s), so the findings below say little about the paper.\n"
        );
    }
    let cols = columns(case);
    let _ = write!(md, "| combination |");
    for c in &cols {
        let _ = write!(md, " {} |", c.1);
    }
    let _ = writeln!(md, " run time (s) |");
    let _ = writeln!(md, "|---|{}---|", "---|".repeat(cols.len()));
    for o in outcomes {
        let _ = write!(md, "| {} (`{}`) |", o.combo.label, o.combo.name);
        for c in &cols {
            let v = metric(o, c.0);
            if v.is_finite() {
                let _ = write!(md, " {:.*} |", c.2, v);
            } else {
                let _ = write!(md, " n/a |");
            }
        }
        let _ = writeln!(md, " {:.1} |", o.wall_seconds);
    }
    let _ = writeln!(md, "\n## The paper's findings in this run\n");
    for f in &fs {
        let _ = writeln!(
            md,
            "- **{}** — {}.\n  Criterion: {}.\n  Numbers: {}.",
            f.statement, f.verdict, f.criterion, f.numbers
        );
    }
    let _ = writeln!(md, "\n## Figures\n");
    for (file, caption) in &figs {
        let _ = writeln!(md, "- [{file}]({file}): {caption}");
    }
    let _ = writeln!(md, "\n## Pictures (front view, coloured by W)\n");
    for p in &pics {
        let _ = writeln!(md, "- [{p}]({p})");
    }
    let path = out.join("report.md");
    crate::output::atomic::write_atomic(&path, md.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Kinetic energy against time of some combinations.
fn ke_curves<'a>(outcomes: &'a [Outcome], names: &[&str]) -> Vec<Curve<'a>> {
    outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| names.is_empty() || names.contains(&o.combo.name.as_str()))
        .map(|(k, o)| {
            let t = o.run.series.column("time").unwrap_or(&[]);
            let e = o.run.series.column("ke_total").unwrap_or(&[]);
            Curve {
                name: &o.combo.label,
                points: t.iter().cloned().zip(e.iter().cloned()).collect(),
                color: k,
            }
        })
        .collect()
}

/// Draws the plots; returns `(path relative to DIR, caption)` of each.
fn figures(
    case: &str,
    outcomes: &[Outcome],
    plots: &Path,
) -> Result<Vec<(String, String)>, String> {
    let mut figs = Vec::new();
    let speed = match case {
        "drum-60" => "60 rpm drum",
        "drum-100" => "100 rpm drum",
        _ => "ledge",
    };
    let (fig_all, fig_pair) = match case {
        "drum-60" => ("Fig. 10", ["Fig. 11", "Fig. 12", "Fig. 13"]),
        "drum-100" => ("Fig. 14", ["Fig. 15", "Fig. 16", "Fig. 17"]),
        _ => ("", ["", "", ""]),
    };
    let mut plot =
        |file: &str, title: String, names: &[&str], caption: String| -> Result<(), String> {
            let curves = ke_curves(outcomes, names);
            render::line_plot(
                &plots.join(file),
                &title,
                "time (s)",
                "total kinetic energy (J)",
                &curves,
            )?;
            figs.push((format!("plots/{file}"), caption));
            Ok(())
        };
    plot(
        "ke_all.png",
        format!("Total kinetic energy, {speed}, all combinations"),
        &[],
        format!("total kinetic energy against time, every combination {fig_all}"),
    )?;
    plot(
        "ke_bending.png",
        format!("{speed}: NRD Twist, SSR vs RSR"),
        &["nrd-ssr-twist", "nrd-rsr-twist"],
        format!("SSR against RSR (NRD, twisting on) {}", fig_pair[0]),
    )?;
    plot(
        "ke_twisting.png",
        format!("{speed}: NRD SSR, twisting on vs off"),
        &["nrd-ssr-twist", "nrd-ssr-notwist"],
        format!("twisting on against off (NRD SSR) {}", fig_pair[1]),
    )?;
    plot(
        "ke_damping.png",
        format!("{speed}: SSR Twist, NRD vs RD"),
        &["nrd-ssr-twist", "rd-ssr-twist"],
        format!("NRD against RD (SSR, twisting on) {}", fig_pair[2]),
    )?;
    if case == "ledge" {
        plot(
            "ke_halved.png",
            "ledge: RD Twist, SSR, SSR with coefficients/2, RSR".into(),
            &["rd-ssr-twist", "rd-ssr-twist-half", "rd-rsr-twist"],
            "SSR with halved rolling and twisting coefficients against SSR and RSR (RD, twisting on; Fig. 4e)".into(),
        )?;
    }
    // histograms of the last frames: W for all cases, radial velocity for the drum (Fig. 9)
    let pick = ["nrd-ssr-twist", "nrd-rsr-twist"];
    let mut w_sets = Vec::new();
    let mut vr_sets = Vec::new();
    for (k, o) in outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| pick.contains(&o.combo.name.as_str()))
    {
        let f = o.run.frame(o.run.frames.len() - 1)?;
        w_sets.push((
            k,
            &o.combo.label,
            f.w.iter().map(|w| w.length()).collect::<Vec<f64>>(),
        ));
        if let Ok(Case::Drum { geometry, .. }) = o.run.case() {
            vr_sets.push((k, &o.combo.label, geometry.radial_velocity(&f)));
        }
    }
    let hist = |sets: &[(usize, &String, Vec<f64>)],
                symmetric: bool|
     -> Vec<(usize, String, Vec<usize>, f64, f64)> {
        let all: Vec<f64> = sets.iter().flat_map(|s| s.2.iter().cloned()).collect();
        let hi = stats::quantile(&all.iter().map(|x| x.abs()).collect::<Vec<_>>(), 0.995).max(1e-9);
        let lo = if symmetric { -hi } else { 0.0 };
        sets.iter()
            .map(|s| (s.0, s.1.clone(), stats::histogram(&s.2, lo, hi, 40), lo, hi))
            .collect()
    };
    let draw = |file: &str,
                title: &str,
                x: &str,
                hs: Vec<(usize, String, Vec<usize>, f64, f64)>|
     -> Result<(), String> {
        let h: Vec<Hist> = hs
            .iter()
            .map(|h| Hist {
                name: &h.1,
                counts: h.2.clone(),
                lo: h.3,
                hi: h.4,
                color: h.0,
            })
            .collect();
        render::histogram_plot(&plots.join(file), title, x, &h)
    };
    if !w_sets.is_empty() {
        draw(
            "hist_w.png",
            &format!("{speed}: particle angular speed W at the end"),
            "W (rad/s)",
            hist(&w_sets, false),
        )?;
        figs.push((
            "plots/hist_w.png".into(),
            "histogram of the particles' angular speed W in the last frame, NRD SSR Twist against NRD RSR Twist".into(),
        ));
    }
    if !vr_sets.is_empty() {
        draw(
            "hist_radial_velocity.png",
            &format!("{speed}: radial velocity at the end"),
            "radial velocity (m/s, outwards)",
            hist(&vr_sets, true),
        )?;
        figs.push((
            "plots/hist_radial_velocity.png".into(),
            "histogram of the particles' radial velocity in the last frame, NRD SSR Twist against NRD RSR Twist (Fig. 9)".into(),
        ));
    }
    if case == "ledge" {
        let mut curves = Vec::new();
        for (k, o) in outcomes.iter().enumerate() {
            if let Ok(Case::Ledge { geometry }) = o.run.case() {
                let f = o.run.frame(o.run.frames.len() - 1)?;
                let on = geometry.on_ledge(&f);
                let r = on.iter().map(|&i| f.radius[i]).sum::<f64>() / on.len().max(1) as f64;
                let p = geometry.profile(&f, &on, 2.0 * r.max(1e-6));
                curves.push(Curve {
                    name: &o.combo.label,
                    points: p.s.iter().cloned().zip(p.h.iter().cloned()).collect(),
                    color: k,
                });
            }
        }
        render::line_plot(
            &plots.join("ledge_profiles.png"),
            "ledge: pile surface on the fixed section",
            "across the ledge (m)",
            "surface height above the ledge (m)",
            &curves,
        )?;
        figs.push((
            "plots/ledge_profiles.png".into(),
            "the binned top-surface profiles the angles of repose are fitted to".into(),
        ));
    }
    Ok(figs)
}

/// Pictures of every combination at the end and at `times`; returns paths relative to DIR.
fn draw_pictures(outcomes: &[Outcome], times: &[f64], dir: &Path) -> Result<Vec<String>, String> {
    let view = View::front();
    // frames to draw: (outcome, frame index, suffix)
    let mut todo = Vec::new();
    for (k, o) in outcomes.iter().enumerate() {
        let last = o.run.frames.len() - 1;
        todo.push((k, last, "end".to_string()));
        for &t in times {
            if let Some(i) = o.run.frame_near(t) {
                todo.push((k, i, format!("t{:.2}", o.run.frames[i].0)));
            }
        }
    }
    let mut frames = Vec::new();
    for (k, i, s) in &todo {
        frames.push((*k, s.clone(), outcomes[*k].run.frame(*i)?));
    }
    // one colour scale and one frame of view for the whole case
    let all_w: Vec<f64> = frames
        .iter()
        .flat_map(|f| f.2.w.iter().map(|w| w.length()))
        .collect();
    let w_max = stats::quantile(&all_w, 0.99).max(1.0);
    let mut b = Bounds::empty();
    for o in outcomes {
        let mut walls = WallSet::new(o.run.loaded.setup.walls.clone());
        walls.update(0.0);
        b.add_walls(&walls, &view);
        b.add_frame(&o.run.frame(0)?, &view);
    }
    for f in &frames {
        b.add_frame(&f.2, &view);
    }
    let bounds = b.padded(0.03);
    let mut out = Vec::new();
    for (k, suffix, f) in frames {
        let o = &outcomes[k];
        let mut walls = WallSet::new(o.run.loaded.setup.walls.clone());
        walls.update(f.time);
        let file = format!("{}_{suffix}.png", o.combo.name);
        render::picture(
            &dir.join(&file),
            &f,
            &walls,
            &PictureOptions {
                view,
                bounds,
                w_max,
                width: 560,
                title: format!("{}, t = {:.2} s", o.combo.label, f.time),
            },
        )?;
        out.push(format!("pictures/{file}"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_and_their_overrides() {
        let c = combos("drum-60");
        assert_eq!(c.len(), 8);
        assert_eq!(c[0].name, "nrd-ssr-twist");
        assert_eq!(c[3].label, "NRD RSR No Twist");
        assert_eq!(c[7].name, "rd-rsr-notwist");
        let l = combos("ledge");
        assert_eq!(l.len(), 9);
        assert!(l[8].halved);
        let base = Loaded::from_text("ledge", CASES[2].1, &[]).unwrap();
        let s = combo_sets(&base, &l[8]);
        assert!(s.contains(&"contact.pp.mu_r=0.05".to_string()), "{s:?}");
        assert!(s.contains(&"contact.wp.mu_t=0.025".to_string()), "{s:?}");
        let mut sets = s.clone();
        sets.push("run.duration=0.01".into());
        let half = Loaded::from_text("ledge", CASES[2].1, &sets).unwrap();
        assert_eq!(half.scenario.contact.pp.mu_r, 0.05);
        assert_eq!(half.scenario.contact.damping, "rd");
    }
}
