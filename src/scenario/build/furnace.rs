//! The validator of `[furnace]` and its expansion into ordinary walls and
//! inflows: the throat (a cylinder), the stock level (a plane), the
//! feeder tube and the chute (meshes generated from their parameters,
//! [`crate::furnace::geometry`]), the chute's motion (a spin about the
//! furnace axis, then the tilt program about its hinge) and one inflow per
//! batch ([`crate::furnace::program`]). The other validators then check
//! the expanded scenario as they check any other; every problem of the
//! table itself is found here, on its own keys.

use super::check::{Check, IntRange, join, p};
use super::particles::radius;
use crate::furnace::geometry::{Chute, Profile};
use crate::furnace::program::{self, BatchPlan, Overlap, Timeline};
use crate::furnace::spec::{BatchSpec, FurnaceSpec};
use crate::scenario::load::{Seg, did_you_mean};
use crate::scenario::schema::{FaceSpec, InflowSpec, MotionSpec, Scenario, WallSpec};
use crate::walls::{Cylinder, tessellate};
use glam::DVec3;
use std::sync::Arc;

/// The names of the walls a `[furnace]` adds, in order.
pub const WALLS: [&str; 4] = ["throat", "stock", "feeder", "chute"];

/// Largest tilt from the vertical a ring may ask for (degrees).
pub const MAX_TILT: f64 = 80.0;

const SEGMENTS: IntRange = IntRange {
    lo: 2,
    hi: 1024,
    unit: "",
};

/// What a valid `[furnace]` resolves to beyond its keys.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The hinge's height (m).
    pub pivot_z: f64,
    /// The feeder tube's top (m), where the batches enter.
    pub feed_z: f64,
    /// The program in time.
    pub timeline: Timeline,
    /// The chute's trough.
    pub chute: Chute,
}

/// The scenario with the furnace's walls and inflows added, if it has a
/// valid `[furnace]`; `None` otherwise (its problems are in `c`).
pub(super) fn expand(c: &mut Check, s: &Scenario) -> Option<Scenario> {
    let f = s.furnace.as_ref()?;
    let before = c.issues.len();
    let resolved = check(c, s, f);
    if c.issues.len() > before {
        return None;
    }
    let r = resolved?;
    let mut out = s.clone();
    out.walls.extend(walls(f, &r));
    for (spec, times) in f.batches.iter().zip(&r.timeline.batches) {
        out.inflows
            .push(inflow(f, spec, times.feed_start, times.mass_rate, &r));
    }
    Some(out)
}

/// Resolves the `[furnace]` of a scenario that built, as its expansion did.
pub fn resolve(s: &Scenario) -> Option<Resolved> {
    let f = s.furnace.as_ref()?;
    let mut c = Check::default();
    check(&mut c, s, f).filter(|_| c.issues.is_empty())
}

fn check(c: &mut Check, s: &Scenario, f: &FurnaceSpec) -> Option<Resolved> {
    let at = |keys: &[&str]| -> Vec<Seg> {
        let mut v = p(&["furnace"]);
        v.extend(p(keys));
        v
    };
    let g = s.run.gravity;
    if g[0] != 0.0 || g[1] != 0.0 || g[2].is_nan() || g[2] >= 0.0 {
        c.bad(
            p(&["run", "gravity"]),
            format!(
                "value {g:?}: a [furnace] needs gravity along -z (its axis is the z axis, up is +z)"
            ),
        );
    }
    let big_r = c.positive(at(&["throat_radius"]), f.throat_radius, " m");
    c.positive(at(&["throat_height"]), f.throat_height, " m");
    c.range(at(&["stock_level"]), f.stock_level, -1e6, false, 1e6, " m");
    let materials: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    let material = |c: &mut Check, path: Vec<Seg>, name: &str| {
        if !materials.contains(&name) {
            c.bad(
                path,
                format!(
                    "value \"{name}\" is not a [[materials]] name; allowed: {}{}",
                    if materials.is_empty() {
                        "none (the scenario has no [[materials]])".to_string()
                    } else {
                        materials
                            .iter()
                            .map(|m| format!("\"{m}\""))
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                    did_you_mean(name, &materials)
                ),
            );
        }
    };
    if let Some(m) = &f.material {
        material(c, at(&["material"]), m);
    }
    let ch = &f.chute;
    let length = c.positive(at(&["chute", "length"]), ch.length, " m");
    let width = c.positive(at(&["chute", "width"]), ch.width, " m");
    let profile = match (ch.profile.as_str(), ch.depth) {
        ("semicircle", None) => Some(Profile::Semicircle),
        ("semicircle", Some(_)) => {
            c.bad(
                at(&["chute", "depth"]),
                "only a profile = \"rectangle\" reads it",
            );
            None
        }
        ("rectangle", d) => {
            let depth = d.unwrap_or(0.5 * ch.width);
            Some(Profile::Rectangle {
                depth: c.positive(at(&["chute", "depth"]), depth, " m"),
            })
        }
        (other, _) => {
            c.bad(
                at(&["chute", "profile"]),
                format!(
                    "value \"{other}\" is not allowed; allowed: \"semicircle\", \"rectangle\"{}",
                    did_you_mean(other, &["semicircle", "rectangle"])
                ),
            );
            None
        }
    };
    let offset = c.non_negative(at(&["chute", "offset"]), ch.offset, " m");
    let pivot_height = c.positive(at(&["chute", "pivot_height"]), ch.pivot_height, " m");
    let rpm = c.range(at(&["chute", "rpm"]), ch.rpm, -1e3, false, 1e3, " rev/min");
    if rpm == 0.0 {
        c.bad(
            at(&["chute", "rpm"]),
            "value 0 is not allowed: the chute must turn to charge rings",
        );
    }
    c.range(
        at(&["chute", "azimuth"]),
        ch.azimuth,
        -360.0,
        false,
        360.0,
        " degrees",
    );
    let tilt_speed = c.range(
        at(&["chute", "tilt_speed"]),
        ch.tilt_speed,
        0.0,
        true,
        1e4,
        " degrees/s",
    );
    c.int(at(&["chute", "segments"]), ch.segments, SEGMENTS);
    if let Some(m) = &ch.material {
        material(c, at(&["chute", "material"]), m);
    }
    let fd = &f.feeder;
    let feeder_r = c.positive(at(&["feeder", "radius"]), fd.radius, " m");
    let feeder_len = c.positive(at(&["feeder", "length"]), fd.length, " m");
    let gap = c.non_negative(at(&["feeder", "gap"]), fd.gap, " m");
    let speed = c.positive(at(&["feeder", "speed"]), fd.speed, " m/s");
    if feeder_r.is_finite() && width.is_finite() && feeder_r >= 0.5 * width {
        c.bad(
            at(&["feeder", "radius"]),
            format!("value {feeder_r} m must be below half the chute's width ({} m): a wider stream misses the trough", 0.5 * width),
        );
    }
    for (k, w) in s.walls.iter().enumerate() {
        if WALLS.contains(&w.name.as_str()) {
            c.bad(
                p(&["furnace"]),
                format!(
                    "adds walls named {}; walls[{k}] is also named \"{}\": rename it",
                    WALLS.join(", "),
                    w.name
                ),
            );
        }
    }
    if f.batches.is_empty() {
        c.bad(
            at(&["batches"]),
            "missing: a furnace needs at least one batch",
        );
    }
    let mut names: Vec<&str> = s.inflows.iter().map(|f| f.name.as_str()).collect();
    let reach = offset + length;
    for (b, spec) in f.batches.iter().enumerate() {
        let base: Vec<Seg> = at(&["batches"])
            .into_iter()
            .chain([Seg::Index(b)])
            .collect();
        c.name(join(&base, &["name"]), &spec.name);
        if names.contains(&spec.name.as_str()) {
            c.bad(
                join(&base, &["name"]),
                format!("value \"{}\" is also the name of an earlier batch or inflow; names must be unique", spec.name),
            );
        }
        names.push(&spec.name);
        material(c, join(&base, &["material"]), &spec.material);
        let dense = s.materials.iter().find(|m| m.name == spec.material);
        if dense.is_some_and(|m| m.density.is_none()) {
            c.bad(
                join(&base, &["material"]),
                format!(
                    "value \"{}\": the material has no density; a batch's particles need one",
                    spec.material
                ),
            );
        }
        c.positive(join(&base, &["mass"]), spec.mass, " kg");
        if let Some(d) = radius(c, &join(&base, &["radius"]), &spec.radius) {
            let (_, r_max) = d.bounds();
            if 2.0 * r_max >= 0.9 * feeder_r {
                c.bad(
                    join(&base, &["radius"]),
                    format!("largest radius {r_max} m: the feeder tube (radius {feeder_r} m) must be wider than 2.2 largest diameters to pass a stream"),
                );
            }
        }
        if let Some(t) = spec.start {
            c.non_negative(join(&base, &["start"]), t, " s");
            if spec.gap != 0.0 {
                c.bad(join(&base, &["gap"]), "not with start: give one of them");
            }
        }
        c.non_negative(join(&base, &["gap"]), spec.gap, " s");
        if spec.rings.is_empty() {
            c.bad(
                join(&base, &["rings"]),
                "missing: a batch needs at least one ring",
            );
        }
        for (j, ring) in spec.rings.iter().enumerate() {
            let rb: Vec<Seg> = join(&base, &["rings"])
                .into_iter()
                .chain([Seg::Index(j)])
                .collect();
            let a = c.range(
                join(&rb, &["tilt"]),
                ring.tilt,
                0.0,
                false,
                MAX_TILT,
                " degrees from the vertical",
            );
            c.range(
                join(&rb, &["rotations"]),
                ring.rotations,
                0.0,
                true,
                1e4,
                "",
            );
            fits(
                c,
                join(&rb, &["tilt"]),
                a.to_radians(),
                (reach, width, big_r, pivot_height),
            );
        }
    }
    let chute = Chute {
        length,
        width,
        profile: profile?,
        offset,
        segments: ch.segments as usize,
    };
    if c.issues
        .iter()
        .any(|(path, _)| path.first() == Some(&Seg::Key("furnace".into())))
    {
        return None;
    }
    let pivot_z = f.stock_level + pivot_height;
    let feed_z = pivot_z + gap + feeder_len;
    let transit = program::fall_time(speed, feed_z - pivot_z, -g[2]);
    let plans: Vec<BatchPlan> = f.batches.iter().map(plan).collect();
    match program::timeline(&plans, rpm, tilt_speed, transit) {
        Ok(timeline) => Some(Resolved {
            pivot_z,
            feed_z,
            timeline,
            chute,
        }),
        Err(Overlap(b, end)) => {
            c.bad(
                at(&["batches"])
                    .into_iter()
                    .chain([Seg::Index(b), Seg::Key("start".into())])
                    .collect(),
                format!(
                    "value {} s comes before the previous batch's feed ends ({end} s)",
                    f.batches[b].start.unwrap_or(0.0)
                ),
            );
            None
        }
    }
}

/// Refuses, on `path`, a tilt `a` (rad) at which the chute's tip leaves
/// the throat or goes under the stock level.
fn fits(
    c: &mut Check,
    path: Vec<Seg>,
    a: f64,
    (reach, width, big_r, pivot_height): (f64, f64, f64, f64),
) {
    let tip_r = reach * a.sin() + 0.5 * width * a.cos();
    let tip_z = pivot_height - reach * a.cos() - 0.5 * width * a.sin();
    if tip_r >= big_r {
        c.bad(path, format!("the chute's tip would reach {tip_r:.4} m from the axis, beyond the throat radius {big_r} m"));
    } else if tip_z <= 0.0 {
        c.bad(
            path,
            format!(
                "the chute's tip would be {:.4} m under the stock level",
                -tip_z
            ),
        );
    }
}

fn plan(b: &BatchSpec) -> BatchPlan {
    BatchPlan {
        start: b.start,
        gap: b.gap,
        mass: b.mass,
        rings: b.rings.iter().map(|r| (r.tilt, r.rotations)).collect(),
    }
}

fn wall(name: &str, kind: &str, material: &Option<String>) -> WallSpec {
    WallSpec {
        name: name.into(),
        kind: kind.into(),
        file: None,
        scale: None,
        rotate_axis: None,
        rotate_degrees: None,
        translate: None,
        smooth_angle: None,
        point: None,
        normal: None,
        center: None,
        u: None,
        size: None,
        axis: None,
        radius: None,
        length: None,
        caps: false,
        rotation: None,
        motion: Vec::new(),
        remove_at: None,
        material: material.clone(),
        triangles: None,
    }
}

fn motion(kind: &str) -> MotionSpec {
    MotionSpec {
        kind: kind.into(),
        rpm: None,
        axis: None,
        point: None,
        start: None,
        ramp: None,
        angles: None,
        velocity: None,
        stop: None,
        path: None,
    }
}

fn walls(f: &FurnaceSpec, r: &Resolved) -> [WallSpec; 4] {
    let z0 = f.stock_level;
    let throat = WallSpec {
        center: Some([0.0, 0.0, z0 + 0.5 * f.throat_height]),
        axis: Some([0.0, 0.0, 1.0]),
        radius: Some(f.throat_radius),
        length: Some(f.throat_height),
        ..wall(WALLS[0], "cylinder", &f.material)
    };
    let stock = WallSpec {
        point: Some([0.0, 0.0, z0]),
        normal: Some([0.0, 0.0, 1.0]),
        ..wall(WALLS[1], "plane", &f.material)
    };
    let fd = &f.feeder;
    let tube = Cylinder {
        center: DVec3::new(0.0, 0.0, r.feed_z - 0.5 * fd.length),
        axis: DVec3::Z,
        radius: fd.radius,
        half_length: 0.5 * fd.length,
    };
    let around = around(f);
    let rows = ((fd.length / (std::f64::consts::TAU * fd.radius / around as f64)).ceil() as usize)
        .clamp(1, 256);
    let feeder = WallSpec {
        triangles: Some(Arc::new(tessellate::tube(&tube, around, rows))),
        ..wall(WALLS[2], "mesh", &f.material)
    };
    let ch = &f.chute;
    let phi = ch.azimuth.to_radians();
    let spin = MotionSpec {
        rpm: Some(ch.rpm),
        axis: Some([0.0, 0.0, 1.0]),
        point: Some([0.0, 0.0, 0.0]),
        ..motion("spin")
    };
    // the hinge axis of a chute pointing to azimuth phi: its tilt swings
    // the tip outwards ([0, -1, 0] at phi = 0)
    let tilt = MotionSpec {
        axis: Some([phi.sin(), -phi.cos(), 0.0]),
        point: Some([0.0, 0.0, r.pivot_z]),
        angles: Some(r.timeline.tilt.clone()),
        ..motion("angles")
    };
    let chute = WallSpec {
        triangles: Some(Arc::new(r.chute.triangles())),
        rotate_axis: Some([0.0, 0.0, 1.0]),
        rotate_degrees: Some(ch.azimuth),
        translate: Some([0.0, 0.0, r.pivot_z]),
        motion: vec![spin, tilt],
        ..wall(WALLS[3], "mesh", &ch.material)
    };
    [throat, stock, feeder, chute]
}

/// Facets around the feeder tube.
fn around(f: &FurnaceSpec) -> usize {
    (f.chute.segments as usize * 2).max(16)
}

/// Batch `b`'s inflow: a disk across the feeder's top, inside the tube's
/// facets (which lie inside its circle by `1 - cos(pi / n)` of the radius).
fn inflow(f: &FurnaceSpec, b: &BatchSpec, start: f64, rate: f64, r: &Resolved) -> InflowSpec {
    let inside = (std::f64::consts::PI / around(f) as f64).cos();
    InflowSpec {
        name: b.name.clone(),
        material: Some(b.material.clone()),
        density: None,
        mass_rate: Some(rate),
        particle_rate: None,
        start,
        stop: None,
        total_mass: Some(b.mass),
        velocity: [0.0, 0.0, -f.feeder.speed],
        velocity_spread: 0.0,
        radius: b.radius.clone(),
        region: None,
        face: Some(FaceSpec {
            kind: "disk".into(),
            center: [0.0, 0.0, r.feed_z],
            normal: [0.0, 0.0, -1.0],
            radius: Some(0.99 * inside * f.feeder.radius),
            u: None,
            size: None,
        }),
        max_attempts: 200,
    }
}
