//! What follows from a prepared scenario, as `scree check` reports it:
//! the lines of its text report ([`text`]) and its JSON ([`json`]).

use super::{Loaded, Prepared};
use crate::driver::estimate::Estimate;

/// The human-readable report of a prepared scenario: what `scree check`
/// prints after the estimate.
pub fn text(loaded: &Loaded, prep: &Prepared) -> String {
    let d = &prep.derived;
    let s = &loaded.setup;
    let mut out = String::new();
    let mut line = |t: String| {
        out.push_str(&t);
        out.push('\n');
    };
    line(format!("scenario: {}", loaded.name));
    line(format!(
        "contact law: normal {:?}, damping {:?}, rolling {:?}, bending {:?}, twisting {}",
        s.law.normal,
        s.law.damping,
        s.law.rolling,
        s.law.bending,
        if s.law.twisting { "on" } else { "off" }
    ));
    for (k, (r, g)) in prep.reports.iter().zip(&s.groups).enumerate() {
        let asked = match g.target {
            crate::insert::Target::Count(n) => format!("{n} particles"),
            crate::insert::Target::Mass(m) => format!("{m} kg"),
        };
        line(format!(
            "particles[{k}]: placed {} particles, {:.4} kg (asked: {asked})",
            r.placed, r.mass
        ));
    }
    line(format!(
        "particles: {} in all, total mass {:.4} kg",
        d.particles, d.total_mass
    ));
    for (k, f) in s.inflows.iter().enumerate() {
        let rate = match f.rate {
            crate::flow::Rate::Mass(r) => format!("{r} kg/s"),
            crate::flow::Rate::Particles(r) => format!("{r} particles/s"),
        };
        let until = match (f.stop.is_finite(), f.total_mass.is_finite()) {
            (true, true) => format!("until {} s or {} kg", f.stop, f.total_mass),
            (true, false) => format!("until {} s", f.stop),
            (false, true) => format!("until {} kg", f.total_mass),
            (false, false) => "to the end".to_string(),
        };
        line(format!(
            "inflows[{k}] `{}`: {rate} from {} s {until}, density {} kg/m^3",
            f.name, f.start, f.density
        ));
    }
    if let Some(f) = crate::furnace::layout(loaded) {
        for l in crate::furnace::program_lines(&f) {
            line(l);
        }
    }
    for (k, o) in s.outflows.iter().enumerate() {
        let orifice = o
            .orifice_diameter
            .map_or(String::new(), |d| format!(", orifice {d} m"));
        line(format!(
            "outflows[{k}] `{}`: deletes particles whose centre {}{orifice}",
            o.name,
            match o.drain {
                crate::flow::Drain::Region(_) => "enters its region",
                crate::flow::Drain::Below { .. } => "is below its plane",
            }
        ));
    }
    for l in s.material_lines() {
        line(l);
    }
    if d.particles > 0 {
        line(format!(
            "radius: min {:.4e} m, mean {:.4e} m, max {:.4e} m",
            d.radius_min, d.radius_mean, d.radius_max
        ));
    } else {
        // no particle at the start: the radii are the inflows' only
        line(format!(
            "radius: no particles at the start; the inflows' radii from {:.4e} m to {:.4e} m",
            d.radius_min, d.radius_max
        ));
    }
    line(format!(
        "contact duration (smallest pair): {:.4e} s",
        d.contact_duration
    ));
    line(format!(
        "critical time (shortest spring half-period): {:.4e} s; dt = {:.3e} s is {:.4} of it (allowed up to {}, i.e. dt <= {:.3e} s)",
        d.critical_time, s.params.dt, d.dt_fraction, loaded.scenario.run.max_dt_fraction, d.dt_max
    ));
    line(format!(
        "steps: {} ({} s at dt = {} s)",
        crate::driver::Plan::new(loaded).total_steps,
        s.duration,
        s.params.dt
    ));
    line(format!("neighbour skin: {:.4e} m", d.skin));
    for w in &d.drums {
        line(format!(
            "drum `{}`: {:.2} rpm, critical speed (eq. 28) {:.2} rpm ({:.1} % of critical), Froude number {:.3}",
            w.wall,
            w.rpm,
            w.critical_rpm,
            100.0 * w.rpm.abs() / w.critical_rpm,
            w.froude
        ));
    }
    for m in &d.meshes {
        let r = &m.report;
        line(format!(
            "mesh `{}` ({}): {} triangles, box [{:.4e}, {:.4e}, {:.4e}] to [{:.4e}, {:.4e}, {:.4e}] m, area {:.4e} m^2",
            m.wall,
            m.file,
            m.triangles,
            r.min.x,
            r.min.y,
            r.min.z,
            r.max.x,
            r.max.y,
            r.max.z,
            r.area
        ));
        let cleaned = [
            (r.degenerate_dropped, "zero-area triangles dropped"),
            (r.duplicate_dropped, "duplicate triangles dropped"),
            (r.vertices_merged, "coincident vertex copies merged"),
            (
                r.open_edges,
                "open edges (allowed: a surface need not be closed)",
            ),
            (
                r.nonmanifold_edges,
                "edges shared by more than two triangles",
            ),
            (
                r.inconsistent_edges,
                "edges whose triangles' normals disagree (contact works from both sides)",
            ),
        ];
        for (count, what) in cleaned {
            if count > 0 {
                line(format!("mesh `{}`: {count} {what}", m.wall));
            }
        }
    }
    for n in &d.notes {
        line(format!("note: {n}"));
    }
    for w in prep.warnings(loaded) {
        line(format!("warning: {w}"));
    }
    out
}

/// What `scree check --json` prints (and Python's `Scenario.check`
/// returns): the derived quantities with the estimate (and its disk
/// total) under `estimate`.
pub fn json(prep: &Prepared, e: &Estimate) -> serde_json::Value {
    let mut v = serde_json::to_value(&prep.derived).unwrap_or_default();
    if let Some(m) = v.as_object_mut() {
        let disk = serde_json::json!({ "disk": e.disk() });
        let mut est = serde_json::to_value(e).unwrap_or_default();
        if let (Some(o), Some(d)) = (est.as_object_mut(), disk.as_object()) {
            o.extend(d.clone());
        }
        m.insert("estimate".into(), est);
    }
    v
}
