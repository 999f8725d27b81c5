//! The warnings on a prepared scenario: what is allowed but likely a
//! mistake. `scree check` and `scree run` both print these, so that a run
//! never starts without the warnings its check would have shown.

use super::{Loaded, Prepared};
use crate::flow::{Face, InflowSpec, Source};
use crate::insert::Region;
use crate::walls::{Shape, Wall};
use glam::DVec3;

impl Prepared {
    /// Every warning on `loaded` as prepared here, one line each without
    /// the `warning: ` the commands print before it: each mesh's (its size
    /// against the particles, and what its cleaning found), a `run.dt`
    /// above the allowed fraction let through, and inflows that cannot
    /// place anything useful.
    pub fn warnings(&self, loaded: &Loaded) -> Vec<String> {
        let mut out = Vec::new();
        for m in &self.derived.meshes {
            for w in &m.warnings {
                out.push(format!("mesh `{}`: {w}", m.wall));
            }
        }
        let s = &loaded.setup;
        for (k, f) in s.inflows.iter().enumerate() {
            out.extend(
                inflow_warnings(f, &s.walls, &s.outflows, s.duration)
                    .into_iter()
                    .map(|w| format!("inflows[{k}] `{}`: {w}", f.name)),
            );
        }
        if let Some(w) = &self.dt_warning {
            out.push(format!("run.dt: {w} (run.allow_large_dt = true)"));
        }
        out
    }
}

/// Where an inflow puts its first particles: the centre of a sphere of
/// its largest radius on the middle of its face, or its region's centre.
/// `[x, y, z]` to ten significant digits, for computed points.
fn point(x: DVec3) -> String {
    let short = |v: f64| {
        let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
        format!("{r}")
    };
    format!("[{}, {}, {}]", short(x.x), short(x.y), short(x.z))
}

fn entry_point(f: &InflowSpec) -> DVec3 {
    match f.source {
        Source::Face(Face { center, normal, .. }) => center + normal * f.radius.bounds().1,
        Source::Region(Region::Box { min, max }) => 0.5 * (min + max),
        Source::Region(Region::Cylinder { center, .. }) => center,
    }
}

/// What the inflow's own terms say cannot work: a start at or after the
/// end of the run, an entry behind a wall that stands still, or one that
/// an outflow drains at once.
fn inflow_warnings(
    f: &InflowSpec,
    walls: &[Wall],
    outflows: &[crate::flow::Outflow],
    duration: f64,
) -> Vec<String> {
    let mut out = Vec::new();
    if f.start >= duration {
        out.push(format!(
            "it starts at {} s, not before the run ends at run.duration = {duration} s: it places nothing",
            f.start
        ));
    }
    let x = entry_point(f);
    let place = match f.source {
        Source::Face(_) => "its face's middle",
        Source::Region(_) => "its region's centre",
    };
    for w in walls {
        // a moving wall may clear the entry later, a removed one is gone
        if !w.motion.is_empty() || w.remove_at.is_some_and(|t| t <= f.start) {
            continue;
        }
        for shape in &w.shapes {
            let why = match shape {
                Shape::Plane(p) if (x - p.point).dot(p.normal) < 0.0 => format!(
                    "a plane contacted from the side its normal {:?} points to",
                    p.normal.to_array()
                ),
                Shape::Cylinder(c) => {
                    let d = x - c.center;
                    let a = d.dot(c.axis);
                    if a.abs() > c.half_length || (d - a * c.axis).length() <= c.radius {
                        continue;
                    }
                    format!("a cylinder of radius {} m contacted from inside", c.radius)
                }
                _ => continue,
            };
            out.push(format!(
                "{place} {} m is behind wall `{}` ({why}): its particles start on the wall's far side",
                point(x),
                w.name
            ));
        }
    }
    for (j, o) in outflows.iter().enumerate() {
        if o.takes(x) {
            out.push(format!(
                "outflows[{j}] `{}` deletes particles at {place} {} m: they leave as soon as they are placed",
                o.name,
                point(x)
            ));
        }
    }
    out
}
