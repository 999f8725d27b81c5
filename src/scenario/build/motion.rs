//! The validator of a wall's motion: `[walls.rotation]` and the list
//! `[[walls.motion]]` of spins, angle programs, velocities and paths.

use super::check::{Check, join};
use crate::scenario::load::Seg;
use crate::scenario::names::MotionKind;
use crate::scenario::schema::{MotionSpec, RotationSpec, WallSpec};
use crate::walls::{Motion, Program, Rotation};
use glam::DVec3;

/// The wall's motion from `rotation` or `motion` (not both); `center` and
/// `default_axis` are what an axis point and an axis default to.
pub(super) fn motions(
    c: &mut Check,
    base: &[Seg],
    w: &WallSpec,
    center: DVec3,
    default_axis: DVec3,
) -> Vec<Motion> {
    if w.rotation.is_some() && !w.motion.is_empty() {
        c.bad(
            join(base, &["motion"]),
            "give either rotation or motion, not both (a spin is a motion of kind = \"spin\")",
        );
        return Vec::new();
    }
    if let Some(r) = &w.rotation {
        let rb = join(base, &["rotation"]);
        return vec![Motion::Spin(rotation(c, &rb, r, center, default_axis))];
    }
    let mut out = Vec::new();
    for (i, m) in w.motion.iter().enumerate() {
        let mut mb = join(base, &["motion"]);
        mb.push(Seg::Index(i));
        if let Some(m) = motion(c, &mb, m, center, default_axis) {
            out.push(m);
        }
    }
    out
}

/// `[walls.rotation]`: speed, axis and point (defaults from the shape), start and ramp.
fn rotation(
    c: &mut Check,
    rb: &[Seg],
    r: &RotationSpec,
    center: DVec3,
    default_axis: DVec3,
) -> Rotation {
    let spec = MotionSpec {
        kind: "spin".into(),
        rpm: Some(r.rpm),
        axis: r.axis,
        point: r.point,
        start: Some(r.start),
        ramp: Some(r.ramp),
        angles: None,
        velocity: None,
        stop: None,
        path: None,
    };
    spin(c, rb, &spec, r.rpm, center, default_axis)
}

fn spin(
    c: &mut Check,
    rb: &[Seg],
    r: &MotionSpec,
    rpm: f64,
    center: DVec3,
    default_axis: DVec3,
) -> Rotation {
    let rpm = c.range(join(rb, &["rpm"]), rpm, -1e6, false, 1e6, " rev/min");
    let (point, axis) = axis_of(c, rb, r, center, default_axis);
    Rotation {
        point,
        axis,
        omega: rpm * std::f64::consts::TAU / 60.0,
        start: c.non_negative(join(rb, &["start"]), r.start.unwrap_or(0.0), " s"),
        ramp: c.non_negative(join(rb, &["ramp"]), r.ramp.unwrap_or(0.0), " s"),
    }
}

fn axis_of(
    c: &mut Check,
    rb: &[Seg],
    r: &MotionSpec,
    center: DVec3,
    default_axis: DVec3,
) -> (DVec3, DVec3) {
    let axis = match r.axis {
        Some(a) => c.direction(join(rb, &["axis"]), a),
        None => default_axis,
    };
    let point = r
        .point
        .map_or(center, |pt| c.vec3(join(rb, &["point"]), pt));
    (point, axis)
}

/// One `[[walls.motion]]` entry.
fn motion(
    c: &mut Check,
    mb: &[Seg],
    m: &MotionSpec,
    center: DVec3,
    default_axis: DVec3,
) -> Option<Motion> {
    let kind = c.choice::<MotionKind>(join(mb, &["kind"]), &m.kind)?;
    let why = format!("for motion kind = \"{}\"", m.kind);
    // the keys each kind reads; any other is a mistake worth naming
    let used: &[&str] = match kind {
        MotionKind::Spin => &["rpm", "axis", "point", "start", "ramp"],
        MotionKind::Angles => &["angles", "axis", "point"],
        MotionKind::Velocity => &["velocity", "start", "stop"],
        MotionKind::Path => &["path"],
    };
    let given = [
        ("rpm", m.rpm.is_some()),
        ("axis", m.axis.is_some()),
        ("point", m.point.is_some()),
        ("start", m.start.is_some()),
        ("ramp", m.ramp.is_some()),
        ("angles", m.angles.is_some()),
        ("velocity", m.velocity.is_some()),
        ("stop", m.stop.is_some()),
        ("path", m.path.is_some()),
    ];
    for (key, set) in given {
        if set && !used.contains(&key) {
            c.bad(
                join(mb, &[key]),
                format!("not used {why}; it takes {}", used.join(", ")),
            );
        }
    }
    match kind {
        MotionKind::Spin => {
            let rpm = c.required(join(mb, &["rpm"]), m.rpm, &why)?;
            Some(Motion::Spin(spin(c, mb, m, rpm, center, default_axis)))
        }
        MotionKind::Angles => {
            let (point, axis) = axis_of(c, mb, m, center, default_axis);
            let table = m.angles.as_ref();
            let table = c.required(join(mb, &["angles"]), table.map(|_| ()), &why);
            table?;
            let points = program(c, &join(mb, &["angles"]), m.angles.as_deref()?, |a| {
                (a[0], a[1].to_radians(), a[1].is_finite())
            })?;
            Some(Motion::Angles {
                point,
                axis,
                program: Program { points },
            })
        }
        MotionKind::Velocity => {
            let v = c.required(join(mb, &["velocity"]), m.velocity, &why)?;
            let velocity = c.vec3(join(mb, &["velocity"]), v);
            let start = c.non_negative(join(mb, &["start"]), m.start.unwrap_or(0.0), " s");
            let stop = m.stop.unwrap_or(f64::INFINITY);
            if m.stop.is_some() && !(stop > start && stop.is_finite()) {
                c.bad(
                    join(mb, &["stop"]),
                    format!("value {stop} must be finite and after start = {start} s"),
                );
            }
            Some(Motion::Velocity {
                velocity,
                start,
                stop,
            })
        }
        MotionKind::Path => {
            c.required(join(mb, &["path"]), m.path.as_ref().map(|_| ()), &why)?;
            let points = program(c, &join(mb, &["path"]), m.path.as_deref()?, |a| {
                let d = DVec3::new(a[1], a[2], a[3]);
                (a[0], d, d.is_finite())
            })?;
            Some(Motion::Path(Program { points }))
        }
    }
}

/// A program's points from its rows: at least one, finite, times
/// non-negative and strictly increasing.
fn program<A, T>(
    c: &mut Check,
    path: &[Seg],
    rows: &[A],
    point: impl Fn(&A) -> (f64, T, bool),
) -> Option<Vec<(f64, T)>> {
    if rows.is_empty() {
        c.bad(path.to_vec(), "must list at least one [time, value] row");
        return None;
    }
    let mut out: Vec<(f64, T)> = Vec::with_capacity(rows.len());
    let mut ok = true;
    for (i, r) in rows.iter().enumerate() {
        let (t, v, finite) = point(r);
        let mut at = path.to_vec();
        at.push(Seg::Index(i));
        if !finite || !t.is_finite() || t < 0.0 {
            c.bad(at, "must hold finite values and a time >= 0 s");
            ok = false;
        } else if let Some(&(prev, _)) = out.last()
            && t <= prev
        {
            c.bad(
                at,
                format!("time {t} s must be after the previous row's {prev} s"),
            );
            ok = false;
        }
        out.push((t, v));
    }
    ok.then_some(out)
}
