//! The validators of `[[inflows]]` and `[[outflows]]`.

use super::ATTEMPTS;
use super::check::{Check, item, join};
use super::particles::{radius, region};
use crate::flow::{Drain, Face, FaceShape, InflowSpec, Outflow, Rate, Source};
use crate::scenario::load::{Seg, did_you_mean};
use crate::scenario::names::FaceKind;
use crate::scenario::schema::{self, FaceSpec, MaterialSpec};

/// The inflows that pass. `seed` is the run's; each inflow draws from its
/// own stream derived from it and its position.
pub(super) fn inflows(
    c: &mut Check,
    specs: &[schema::InflowSpec],
    materials: &[MaterialSpec],
    seed: u64,
) -> Vec<InflowSpec> {
    let mut names = Vec::new();
    let mut out = Vec::new();
    for (i, f) in specs.iter().enumerate() {
        let base = item("inflows", i);
        name(c, &base, &f.name, &mut names);
        if let Some(spec) = inflow(c, &base, f, materials, stream_seed(seed, i)) {
            out.push(spec);
        }
    }
    out
}

/// The seed of inflow `i`'s stream: a SplitMix64 step of the run's seed
/// offset by `i + 1`, so that streams differ from each other and from the
/// placement's.
fn stream_seed(seed: u64, i: usize) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(i as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A name for output columns and messages, unique within its section.
fn name(c: &mut Check, base: &[Seg], n: &str, seen: &mut Vec<String>) {
    c.name(join(base, &["name"]), n);
    if seen.iter().any(|s| s == n) {
        c.bad(
            join(base, &["name"]),
            format!("value \"{n}\" is used twice; names must be unique"),
        );
    }
    seen.push(n.to_string());
}

fn inflow(
    c: &mut Check,
    base: &[Seg],
    f: &schema::InflowSpec,
    materials: &[MaterialSpec],
    seed: u64,
) -> Option<InflowSpec> {
    let (material, density) = material(c, base, f, materials);
    let rate = match (f.mass_rate, f.particle_rate) {
        (Some(r), None) => Some(Rate::Mass(c.positive(
            join(base, &["mass_rate"]),
            r,
            " kg/s",
        ))),
        (None, Some(r)) => Some(Rate::Particles(c.positive(
            join(base, &["particle_rate"]),
            r,
            " 1/s",
        ))),
        _ => {
            c.bad(
                join(base, &["mass_rate"]),
                "give exactly one of `mass_rate` (kg/s) and `particle_rate` (1/s)",
            );
            None
        }
    };
    let start = c.non_negative(join(base, &["start"]), f.start, " s");
    let stop = match f.stop {
        Some(s) => {
            if s.is_nan() || s <= start {
                c.bad(
                    join(base, &["stop"]),
                    format!("value {s} s must exceed start = {start} s"),
                );
            }
            s
        }
        None => f64::INFINITY,
    };
    let total_mass = f.total_mass.map_or(f64::INFINITY, |m| {
        c.positive(join(base, &["total_mass"]), m, " kg")
    });
    let velocity = c.vec3(join(base, &["velocity"]), f.velocity);
    let spread = c.non_negative(join(base, &["velocity_spread"]), f.velocity_spread, " m/s");
    c.int(join(base, &["max_attempts"]), f.max_attempts, ATTEMPTS);
    let rad = radius(c, &join(base, &["radius"]), &f.radius);
    let source = match (&f.region, &f.face) {
        (Some(r), None) => region(c, &join(base, &["region"]), r).map(Source::Region),
        (None, Some(face)) => face_of(c, &join(base, &["face"]), face).map(Source::Face),
        _ => {
            c.bad(
                join(base, &["region"]),
                "give exactly one of `region` and `face`",
            );
            None
        }
    };
    if let Some(Source::Face(face)) = source
        && velocity.dot(face.normal) <= 0.0
    {
        c.bad(
            join(base, &["velocity"]),
            format!(
                "value {:?} m/s does not leave the face: particles enter along its normal {:?}, so the velocity must have a positive component along it",
                f.velocity,
                face.normal.to_array()
            ),
        );
    }
    let (rate, radius, source, density) = (rate?, rad?, source?, density?);
    if let Some(r) = fits(&source, radius.bounds().1) {
        c.bad(join(base, &["radius"]), r);
    }
    Some(InflowSpec {
        name: f.name.clone(),
        material,
        density,
        rate,
        start,
        stop,
        total_mass,
        velocity,
        spread,
        radius,
        source,
        max_attempts: f.max_attempts,
        seed,
    })
}

/// The inflow's material index and density: `material` names one of
/// `[[materials]]` (its density, unless `density` is given too, which is an
/// error), or without materials `density` is required.
fn material(
    c: &mut Check,
    base: &[Seg],
    f: &schema::InflowSpec,
    materials: &[MaterialSpec],
) -> (u16, Option<f64>) {
    let density = |c: &mut Check, d: f64| c.positive(join(base, &["density"]), d, " kg/m^3");
    match (&f.material, f.density) {
        (Some(name), None) => {
            let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
            let Some(k) = names.iter().position(|n| n == name) else {
                let allowed = if names.is_empty() {
                    "none: the scenario has no [[materials]]".to_string()
                } else {
                    names
                        .iter()
                        .map(|n| format!("\"{n}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                c.bad(
                    join(base, &["material"]),
                    format!(
                        "value \"{name}\" is not a material; allowed: {allowed}{}",
                        did_you_mean(name, &names)
                    ),
                );
                return (0, None);
            };
            // the material's own validator checks its density, on its key
            match materials[k].density {
                Some(d) => (k as u16, Some(d)),
                None => {
                    c.bad(
                        join(base, &["material"]),
                        format!(
                            "material \"{name}\" has no density; give materials.density for it"
                        ),
                    );
                    (k as u16, None)
                }
            }
        }
        (None, Some(d)) if materials.is_empty() => (0, Some(density(c, d))),
        (None, Some(_)) => {
            c.bad(
                join(base, &["material"]),
                "missing: the scenario has [[materials]], so an inflow names one (its density comes from it)",
            );
            (0, None)
        }
        (Some(_), Some(_)) => {
            c.bad(
                join(base, &["density"]),
                "give `material` or `density`, not both: the material sets the density",
            );
            (0, None)
        }
        (None, None) => {
            c.bad(
                join(base, &["density"]),
                "missing; give `density` (kg/m^3) or `material`",
            );
            (0, None)
        }
    }
}

/// `[inflows.face]`: a disk or a rectangle with its normal.
fn face_of(c: &mut Check, base: &[Seg], f: &FaceSpec) -> Option<Face> {
    let kind = c.choice::<FaceKind>(join(base, &["kind"]), &f.kind)?;
    let center = c.vec3(join(base, &["center"]), f.center);
    // a refused normal is reported once: nothing is checked against it
    let before = c.issues.len();
    let normal = c.direction(join(base, &["normal"]), f.normal);
    let normal_ok = c.issues.len() == before;
    let why = |k: &str| format!("for face kind = \"{k}\"");
    let (u, v, shape) = match kind {
        FaceKind::Disk => {
            let r = c.required(join(base, &["radius"]), f.radius, &why("disk"))?;
            let (u, v) = normal.any_orthonormal_pair();
            (
                u,
                v,
                FaceShape::Disk(c.positive(join(base, &["radius"]), r, " m")),
            )
        }
        FaceKind::Rectangle => {
            let u = c.required(join(base, &["u"]), f.u, &why("rectangle"))?;
            let size = c.required(join(base, &["size"]), f.size, &why("rectangle"))?;
            let u = c.direction(join(base, &["u"]), u);
            let (a, b) = (
                c.positive(join(base, &["size"]), size[0], " m"),
                c.positive(join(base, &["size"]), size[1], " m"),
            );
            if !normal_ok {
                return None;
            }
            let u = c.in_plane(join(base, &["u"]), u, normal)?;
            (u, normal.cross(u), FaceShape::Rectangle(0.5 * a, 0.5 * b))
        }
    };
    if !normal_ok {
        return None;
    }
    Some(Face {
        center,
        normal,
        u,
        v,
        shape,
    })
}

/// Why the largest particle (radius `r`, m) cannot be placed in `source`, if so.
fn fits(source: &Source, r: f64) -> Option<String> {
    let room = match *source {
        Source::Face(Face {
            shape: FaceShape::Disk(radius),
            ..
        }) => radius,
        Source::Face(Face {
            shape: FaceShape::Rectangle(hu, hv),
            ..
        }) => hu.min(hv),
        Source::Region(crate::insert::Region::Box { min, max }) => 0.5 * (max - min).min_element(),
        Source::Region(crate::insert::Region::Cylinder {
            radius,
            half_length,
            ..
        }) => radius.min(half_length),
    };
    (r > room).then(|| {
        format!("the largest radius {r} m does not fit in the inflow's region or face (half width {room} m)")
    })
}

/// The outflows that pass.
pub(super) fn outflows(c: &mut Check, specs: &[schema::OutflowSpec]) -> Vec<Outflow> {
    let mut names = Vec::new();
    let mut out = Vec::new();
    for (i, o) in specs.iter().enumerate() {
        let base = item("outflows", i);
        name(c, &base, &o.name, &mut names);
        let drain = match (&o.region, &o.below) {
            (Some(r), None) => region(c, &join(&base, &["region"]), r).map(Drain::Region),
            (None, Some(b)) => Some(Drain::Below {
                point: c.vec3(join(&base, &["below", "point"]), b.point),
                normal: c.direction(join(&base, &["below", "normal"]), b.normal),
            }),
            _ => {
                c.bad(
                    join(&base, &["region"]),
                    "give exactly one of `region` and `below`",
                );
                None
            }
        };
        let orifice_diameter = o
            .orifice_diameter
            .map(|d| c.positive(join(&base, &["orifice_diameter"]), d, " m"));
        if let Some(drain) = drain {
            out.push(Outflow {
                name: o.name.clone(),
                drain,
                orifice_diameter,
            });
        }
    }
    out
}
