//! The blow-up checks of a run and the messages that name what went wrong.
//!
//! The run loop checks on its own cadence (`run_loop`); a caller that
//! steps a [`Simulation`] itself keeps a [`Monitor`] and calls
//! [`Monitor::after_step`] after every step, with the checks of
//! [`checks_only`].

use super::Control;
use crate::checkpoint;
use crate::contact::NormalModel;
use crate::output::OutputDir;
use crate::scenario::Loaded;
use crate::sim::{Between, ContactView, Simulation};
use crate::state::Particles;
use crate::walls::WallSet;
use std::path::Path;

/// One of the blow-up checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// An overlap deeper than `checks.max_overlap_ratio` of the smaller
    /// radius (or not a number), every step.
    Overlap,
    /// A position or velocity that is not finite, every
    /// `checks.scan_interval` steps.
    NonFinite,
    /// The mechanical energy of an undamped run grown by more than
    /// `checks.energy_growth`.
    EnergyGrowth,
}

impl Check {
    /// Its name: the scenario key under `[checks]` that sets its limit
    /// (`max_overlap_ratio`, `energy_growth`), or `non_finite`.
    pub fn name(self) -> &'static str {
        match self {
            Check::Overlap => "max_overlap_ratio",
            Check::NonFinite => "non_finite",
            Check::EnergyGrowth => "energy_growth",
        }
    }
}

/// A failed check: which one, and what it found (ids, positions, numbers).
#[derive(Clone, Debug, PartialEq)]
pub struct Tripped {
    /// The check that failed.
    pub check: Check,
    /// What it found, in words.
    pub what: String,
}

impl Tripped {
    /// The blow-up message of this failure in `sim` under `ctl`: step,
    /// time, what was found, the likely cause, then `notes` (where the
    /// inspection files are).
    pub fn message(&self, sim: &Simulation, ctl: &Control, notes: &[String]) -> String {
        let deep = sim.last.max_overlap_ratio > ctl.max_overlap_ratio;
        let impact = (deep && ctl.dt_resolved)
            .then(|| impact_note(sim, ctl.max_overlap_ratio))
            .flatten();
        let mut m = format!(
            "blow-up at step {} (t = {} s): {}. Likely cause: {}.",
            sim.state.step,
            sim.time(),
            self.what,
            match impact {
                Some(why) => why,
                None if ctl.dt_note.is_empty() => {
                    "dt too large for the stiffness and the smallest mass".to_string()
                }
                None => ctl.dt_note.clone(),
            },
        );
        if !notes.is_empty() {
            m.push(' ');
            m.push_str(&notes.join("; "));
        }
        m
    }
}

/// The state kept for blow-up detection: energy baseline and the last
/// scanned-good particles.
pub struct Monitor {
    e0: Option<f64>,
    scale: f64,
    good: Particles,
    good_step: u64,
    pub(super) last_frame_step: Option<u64>,
}

impl Monitor {
    /// A monitor whose last good state is `sim`'s present one.
    pub fn new(sim: &Simulation) -> Self {
        Monitor {
            e0: None,
            scale: 0.0,
            good: sim.state.particles.clone(),
            good_step: sim.state.step,
            last_frame_step: None,
        }
    }

    /// The step of the last state that passed the energy check (or of
    /// the start): the state a blow-up is inspected from.
    pub fn good_step(&self) -> u64 {
        self.good_step
    }

    /// The checks of a caller stepping `sim` itself, after every step:
    /// the overlap every step, the scan of positions and velocities every
    /// `ctl.scan_interval` steps and at `end` (the last step of the
    /// caller's stretch), and the energy balance of an undamped run at
    /// `end`.
    pub fn after_step(
        &mut self,
        sim: &Simulation,
        ctl: &Control,
        end: bool,
    ) -> Result<(), Tripped> {
        let full = end || sim.state.step.is_multiple_of(ctl.scan_interval.max(1));
        check(sim, ctl, self, full, end)
    }
}

/// The checks of `loaded`'s run for a caller that steps `sim` itself,
/// without outputs: no checkpoints and no stop flag.
pub fn checks_only(loaded: &Loaded, sim: &Simulation) -> Control {
    Control {
        checkpoint_dir: None,
        checkpoint_every: 0,
        checkpoint_wall: 0.0,
        scenario: String::new(),
        ..super::control_unsignalled(loaded, Path::new("."), "", sim)
    }
}

/// The blow-up checks; `full` adds the array scan, `energy` the energy balance.
pub(super) fn check(
    sim: &Simulation,
    ctl: &Control,
    mon: &mut Monitor,
    full: bool,
    energy: bool,
) -> Result<(), Tripped> {
    let r = sim.last.max_overlap_ratio;
    if r.is_nan() || r > ctl.max_overlap_ratio {
        return Err(Tripped {
            check: Check::Overlap,
            what: format!(
                "overlap of {r:.4} times the smaller radius (limit checks.max_overlap_ratio = {}): {}",
                ctl.max_overlap_ratio,
                worst_overlap(sim)
            ),
        });
    }
    if !full {
        return Ok(());
    }
    let p = &sim.state.particles;
    let bad: Vec<usize> = (0..p.len())
        .filter(|&k| !(p.x[k].is_finite() && p.v[k].is_finite() && p.w[k].is_finite()))
        .collect();
    if !bad.is_empty() {
        let list: Vec<String> = bad
            .iter()
            .take(5)
            .map(|&k| {
                format!(
                    "particle {} at {:?} with velocity {:?}",
                    p.id[k],
                    p.x[k].to_array(),
                    p.v[k].to_array()
                )
            })
            .collect();
        return Err(Tripped {
            check: Check::NonFinite,
            what: format!(
                "non-finite position or velocity of {} particle(s): {}",
                bad.len(),
                list.join("; ")
            ),
        });
    }
    if energy && let Some(limit) = ctl.energy_growth {
        let kin = p.kinetic_translational() + p.kinetic_rotational();
        let spring = sim.spring_energy();
        let g = sim.params.gravity;
        let pot: f64 = p.x.iter().zip(&p.mass).map(|(x, m)| -m * g.dot(*x)).sum();
        let e = kin + spring + pot;
        mon.scale = mon.scale.max(kin + spring);
        let e0 = *mon.e0.get_or_insert(e);
        if e - e0 > limit * mon.scale && mon.scale > 0.0 {
            return Err(Tripped {
                check: Check::EnergyGrowth,
                what: format!(
                    "the energy of this undamped run grew by {:.4e} J from {e0:.4e} J, more than checks.energy_growth = {limit} of the largest kinetic + spring energy {:.4e} J",
                    e - e0,
                    mon.scale
                ),
            });
        }
    }
    // the inspection snapshot is kept at series rows only: a copy of every
    // particle each scan would cost O(N) memory traffic every few steps
    if energy {
        mon.good.clone_from(&sim.state.particles);
        mon.good_step = sim.state.step;
    }
    Ok(())
}

/// The deepest contact now (pairs, walls and meshes), by overlap over the
/// smaller radius (a NaN ratio first), with its description: ids and
/// positions.
fn deepest(sim: &Simulation) -> Option<(ContactView<'_>, String)> {
    let p = &sim.state.particles;
    let mut best: Option<(f64, ContactView)> = None;
    sim.for_each_contact(|c| {
        let r = c.overlap / c.radius;
        if best.as_ref().is_none_or(|b| r > b.0) || r.is_nan() {
            best = Some((r, *c));
        }
    });
    let (_, c) = best?;
    let what = match c.between {
        Between::Pair(a, b) => format!(
            "particles {} at {:?} and {} at {:?}",
            p.id[a],
            p.x[a].to_array(),
            p.id[b],
            p.x[b].to_array()
        ),
        Between::Wall(k, w) => format!(
            "particle {} at {:?} against wall `{}`{}",
            p.id[k],
            p.x[k].to_array(),
            sim.state.walls.walls[w as usize].name,
            if sim.state.step <= 10 {
                " (so early that the particle was probably inserted inside or behind the wall)"
            } else {
                ""
            }
        ),
    };
    Some((c, what))
}

/// The deepest contact of the last evaluation, described with ids and positions.
fn worst_overlap(sim: &Simulation) -> String {
    deepest(sim).map(|d| d.1).unwrap_or_default()
}

/// Where the deepest contact is deep because its impact is too fast for
/// the stiffness, the numbers that say so; `None` where it is not.
///
/// The speed at first touch `v` follows from the overlap `d` and approach
/// speed `v_n` now, the spring's energy given back to the motion (damping
/// only lowers `v_n`, so `v` is a lower bound): `m* v^2 / 2 = m* v_n^2 / 2 +
/// U(d)`, `U = k_n d^2 / 2` (Hooke) or `8/15 E* sqrt(R*) d^(5/2)` (Hertz).
/// The spring stops that speed at the overlap `delta = v sqrt(m*/k_n)`
/// (Hooke), `(15 m* v^2 / (16 E* sqrt(R*)))^(2/5)` (Hertz). Where `delta`
/// exceeds `limit` times the smaller radius `r`, no dt can keep the overlap
/// under the limit: the stiffness that holds it is `k_n = m* (v / (limit
/// r))^2`, `E* = 15 m* v^2 / (16 sqrt(R*) (limit r)^(5/2))`.
pub(super) fn impact_note(sim: &Simulation, limit: f64) -> Option<String> {
    let (c, _) = deepest(sim)?;
    let (m, d, r) = (c.m_eff, c.overlap, c.radius);
    let hold = limit * r;
    let normal = sim.law.normal;
    let (k, pc) = (&c.table.k, &c.table.c);
    // the kinetic energy at closing is the approach's plus what the spring holds
    let u = 0.5 * m * c.approach * c.approach + normal.stored_energy(k, d, c.r_eff);
    let v = (2.0 * u / m).sqrt();
    let delta = normal.overlap_at_energy(k, u, c.r_eff);
    // the stored energy is linear in the stiffness: scale it to hold `u` at `hold`
    let scale = u / normal.stored_energy(k, hold, c.r_eff);
    let (law, need) = match normal {
        NormalModel::Hooke => (
            format!("k_n = {} N/m", pc.kn),
            format!("k_n >= {:.4e} N/m", pc.kn * scale),
        ),
        NormalModel::Hertz => (
            format!("E* = {:.4e} Pa, R* = {:.4e} m", pc.e_star, c.r_eff),
            format!("E* >= {:.4e} Pa", pc.e_star * scale),
        ),
    };
    if !(v.is_finite() && delta.is_finite() && delta > hold) {
        return None;
    }
    let spring = match sim.law.normal {
        NormalModel::Hooke => "v sqrt(m*/k_n)",
        NormalModel::Hertz => "(15 m* v^2 / (16 E* sqrt(R*)))^(2/5)",
    };
    Some(format!(
        "an impact too fast for the stiffness, not dt: the contact closes at {v:.4e} m/s \
         (m* = {m:.4e} kg, {law}), which the spring stops only at an overlap {spring} = {delta:.4e} m, \
         {:.4} times the smaller radius {r:.4e} m (limit checks.max_overlap_ratio = {limit}); \
         {need} would hold it at that speed, or the speed must be lower",
        delta / r
    ))
}

/// Writes the last good frame and an inspection checkpoint; builds the message.
pub(super) fn blow_up(
    sim: &Simulation,
    out: &mut OutputDir,
    ctl: &Control,
    mon: &Monitor,
    tripped: Tripped,
) -> super::Failure {
    let mut notes = Vec::new();
    if mon.last_frame_step != Some(mon.good_step) {
        let t = crate::sim::time_of(mon.good_step, sim.params.dt);
        let mut walls = WallSet::new(sim.state.walls.walls.clone());
        walls.update(t);
        match out.write_frame_of(t, &mon.good, &walls) {
            Ok(()) => notes.push(format!(
                "the last good state (step {}, t = {t} s) is frame {}",
                mon.good_step,
                out.frames_written() - 1
            )),
            Err(e) => notes.push(format!("could not write the last good frame: {e}")),
        }
    }
    if let Some(dir) = &ctl.checkpoint_dir {
        let path = dir.join(format!("blowup-{:012}.bin", sim.state.step));
        let snap = checkpoint::Snapshot::of(sim, out.state(), &ctl.scenario);
        let r = std::fs::create_dir_all(dir).and_then(|_| snap.save(&path));
        match r {
            Ok(()) => notes.push(format!(
                "the state at detection is in {} for inspection",
                path.display()
            )),
            Err(e) => notes.push(format!("could not write {}: {e}", path.display())),
        }
    }
    super::Failure::BlowUp(tripped.message(sim, ctl, &notes))
}

/// True where dt is within `run.max_dt_fraction` of the critical time
/// (the contacts' oscillations are resolved).
pub(super) fn dt_resolved(loaded: &Loaded, sim: &Simulation) -> bool {
    let d = crate::scenario::derived::derive(
        &loaded.setup,
        &sim.state.particles,
        loaded.scenario.run.max_dt_fraction,
        loaded.scenario.run.reference_speed,
    );
    d.dt_fraction <= loaded.scenario.run.max_dt_fraction
}

/// The numbers behind "dt too large" for a blow-up message.
pub(super) fn dt_note(loaded: &Loaded, sim: &Simulation) -> String {
    let p = &sim.state.particles;
    let mmin = p.mass.iter().cloned().fold(f64::INFINITY, f64::min);
    let d = crate::scenario::derived::derive(
        &loaded.setup,
        p,
        loaded.scenario.run.max_dt_fraction,
        loaded.scenario.run.reference_speed,
    );
    let stiff = match loaded.setup.law.normal {
        crate::contact::NormalModel::Hooke => format!("k_n = {} N/m", sim.tables.pp(0, 0).kn),
        crate::contact::NormalModel::Hertz => format!("E* = {:.4e} Pa", sim.tables.pp(0, 0).e_star),
    };
    format!(
        "dt too large: dt = {} s is {:.3} of the critical time {:.4e} s ({stiff}, smallest mass {mmin:.4e} kg); \
         keep dt below {:.4e} s (run.max_dt_fraction = {}); or a particle inserted inside a wall",
        sim.params.dt,
        d.dt_fraction,
        d.critical_time,
        d.dt_max,
        loaded.scenario.run.max_dt_fraction
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stepping caller's monitor scans positions and velocities only at
    /// the scan interval and at the end of its stretch, and names the
    /// check, the step and the cause.
    #[test]
    fn a_stepping_caller_scans_at_the_interval_and_at_the_end() {
        let text = r#"[run]
duration = 0.1
dt = 1e-5
[checks]
scan_interval = 4
[contact]
kn = 1e4
ks = 3e3
[contact.pp]
restitution = 0.5
[contact.wp]
restitution = 0.5
[[particles]]
count = 10
density = 2500.0
radius = { distribution = "fixed", value = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.0], max = [0.06, 0.06, 0.06] }
"#;
        let loaded = Loaded::from_text("s.toml", text, &[]).unwrap();
        let mut sim = loaded.prepare().unwrap().sim;
        let ctl = checks_only(&loaded, &sim);
        assert_eq!((ctl.checkpoint_dir.as_ref(), ctl.scan_interval), (None, 4));
        let mut mon = Monitor::new(&sim);
        sim.step();
        sim.state.particles.v[3].x = f64::NAN;
        mon.after_step(&sim, &ctl, false).expect("step 1: no scan");
        let t = mon.after_step(&sim, &ctl, true).unwrap_err();
        assert_eq!((t.check, t.check.name()), (Check::NonFinite, "non_finite"));
        sim.state.particles.v[3].x = 0.0;
        for _ in 0..3 {
            sim.step();
        }
        mon.after_step(&sim, &ctl, false)
            .expect("step 4, all finite");
        sim.state.particles.v[3].x = f64::NAN;
        let t = mon.after_step(&sim, &ctl, false).unwrap_err();
        assert_eq!(t.check, Check::NonFinite, "step 4 is scanned");
        let m = t.message(&sim, &ctl, &["a note".into()]);
        assert!(m.starts_with("blow-up at step 4 (t = "), "{m}");
        assert!(
            m.contains("Likely cause: ") && m.ends_with(". a note"),
            "{m}"
        );
        assert_eq!(mon.good_step(), 0, "no energy check passed since the start");
    }

    /// An undamped, frictionless box: the energy check accepts the run as it
    /// is and stops it once its mechanical energy grows by more than the limit.
    #[test]
    fn energy_growth_in_an_undamped_run_is_a_blow_up() {
        let text = r#"[run]
duration = 0.1
dt = 1e-5
[contact]
kn = 1e4
ks = 3e3
[contact.pp]
restitution = 1.0
[contact.wp]
restitution = 1.0
[[particles]]
count = 30
density = 2500.0
radius = { distribution = "fixed", value = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.0], max = [0.06, 0.06, 0.06] }
[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;
        let loaded = Loaded::from_text("s.toml", text, &[]).unwrap();
        let mut sim = loaded.prepare().unwrap().sim;
        let ctl = Control {
            energy_growth: Some(0.05),
            ..Control::default()
        };
        let mut mon = Monitor::new(&sim);
        for _ in 0..2000 {
            sim.step();
        }
        check(&sim, &ctl, &mut mon, true, true).expect("baseline");
        for _ in 0..2000 {
            sim.step();
        }
        // free fall and elastic bounces conserve kinetic + spring + potential energy
        check(&sim, &ctl, &mut mon, true, true).expect("conserved within 5 %");
        assert_eq!(mon.good_step, 4000, "snapshot taken at the passing check");
        // 20 % more speed: the kinetic energy grows by 44 %
        for v in sim.state.particles.v.iter_mut() {
            *v *= 1.2;
        }
        let e = check(&sim, &ctl, &mut mon, true, true).unwrap_err();
        assert_eq!(e.check, Check::EnergyGrowth);
        assert!(e.what.contains("energy of this undamped run grew"), "{e:?}");
        assert_eq!(mon.good_step, 4000, "the last good state is kept");
    }
}
