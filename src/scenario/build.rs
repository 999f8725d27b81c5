//! From a parsed [`Scenario`] to the engine's types, checking every value
//! on the way (ranges, required keys of each kind, consistency).

use super::load::Seg;
use super::schema::{self, Scenario};
use crate::contact::{self, Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use crate::insert::{Group, RadiusDist, Region, Target};
use crate::sim::SimParams;
use crate::walls::{Cylinder, Disk, Plane, Plate, Rotation, Shape, Wall};
use glam::DVec3;

/// Everything needed to start a simulation, before particles are placed.
#[derive(Clone, Debug)]
pub struct Setup {
    pub params: SimParams,
    pub law: ContactLaw,
    pub pp: PairCoeffs,
    pub wp: PairCoeffs,
    pub walls: Vec<Wall>,
    pub groups: Vec<Group>,
    pub duration: f64,
    pub seed: u64,
    /// Skin was given explicitly (otherwise derived from the smallest radius).
    pub skin_given: bool,
}

/// A problem with one key.
pub type Issue = (Vec<Seg>, String);

struct Check {
    issues: Vec<Issue>,
}

fn p(parts: &[&str]) -> Vec<Seg> {
    parts.iter().map(|s| Seg::Key(s.to_string())).collect()
}

fn join(base: &[Seg], more: &[&str]) -> Vec<Seg> {
    let mut v = base.to_vec();
    v.extend(more.iter().map(|s| Seg::Key(s.to_string())));
    v
}

impl Check {
    fn bad(&mut self, path: Vec<Seg>, msg: impl Into<String>) {
        self.issues.push((path, msg.into()));
    }
    /// `lo < x` (or `lo <= x`) and `x <= hi`, finite.
    fn range(
        &mut self,
        path: Vec<Seg>,
        x: f64,
        lo: f64,
        lo_open: bool,
        hi: f64,
        unit: &str,
    ) -> f64 {
        let ok = x.is_finite() && (if lo_open { x > lo } else { x >= lo }) && x <= hi;
        if !ok {
            let l = if lo_open { "(" } else { "[" };
            let h = if hi.is_infinite() {
                "inf)".to_string()
            } else {
                format!("{hi}]")
            };
            self.bad(
                path,
                format!("value {x} is out of range; allowed: {l}{lo}, {h}{unit}"),
            );
        }
        x
    }
    fn positive(&mut self, path: Vec<Seg>, x: f64, unit: &str) -> f64 {
        self.range(path, x, 0.0, true, f64::INFINITY, unit)
    }
    fn non_negative(&mut self, path: Vec<Seg>, x: f64, unit: &str) -> f64 {
        self.range(path, x, 0.0, false, f64::INFINITY, unit)
    }
    fn choice<T: Copy>(&mut self, path: Vec<Seg>, s: &str, options: &[(&str, T)]) -> Option<T> {
        let found = options.iter().find(|(n, _)| *n == s).map(|(_, v)| *v);
        if found.is_none() {
            let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            self.bad(
                path,
                format!(
                    "value \"{s}\" is not allowed; allowed: {}",
                    names.join(", ")
                ),
            );
        }
        found
    }
    fn required<T: Copy>(&mut self, path: Vec<Seg>, v: Option<T>, why: &str) -> Option<T> {
        if v.is_none() {
            self.bad(path, format!("missing; required {why}"));
        }
        v
    }
    fn vec3(&mut self, path: Vec<Seg>, v: [f64; 3]) -> DVec3 {
        if v.iter().any(|c| !c.is_finite()) {
            self.bad(path, format!("value {v:?} must be finite"));
        }
        DVec3::from_array(v)
    }
    fn direction(&mut self, path: Vec<Seg>, v: [f64; 3]) -> DVec3 {
        let d = self.vec3(path.clone(), v);
        if d.length() < 1e-12 || !d.is_finite() {
            self.bad(path, format!("value {v:?} must be a non-zero direction"));
            return DVec3::Z;
        }
        d.normalize()
    }
}

fn pair_coeffs(c: &mut Check, base: &str, k: &schema::PairKind) -> PairCoeffs {
    let b = p(&["contact", base]);
    let e = c.range(
        join(&b, &["restitution"]),
        k.restitution,
        0.0,
        true,
        1.0,
        "",
    );
    let mut pc = PairCoeffs::hooke(0.0, 0.0, if e > 0.0 && e <= 1.0 { e } else { 1.0 });
    pc.mu_s = c.non_negative(join(&b, &["mu_s"]), k.mu_s, "");
    pc.mu_r = c.non_negative(join(&b, &["mu_r"]), k.mu_r, "");
    pc.mu_t = c.non_negative(join(&b, &["mu_t"]), k.mu_t, "");
    pc.mu_v = c.non_negative(join(&b, &["mu_v"]), k.mu_v, " s/m");
    pc
}

fn region(c: &mut Check, base: &[Seg], r: &schema::RegionSpec) -> Option<Region> {
    let kind = c.choice(
        join(base, &["kind"]),
        &r.kind,
        &[("box", 0), ("cylinder", 1)],
    )?;
    let why = |k: &str| format!("for region kind = \"{k}\"");
    if kind == 0 {
        let min = c.required(join(base, &["min"]), r.min, &why("box"))?;
        let max = c.required(join(base, &["max"]), r.max, &why("box"))?;
        let (min, max) = (
            c.vec3(join(base, &["min"]), min),
            c.vec3(join(base, &["max"]), max),
        );
        if min.cmpge(max).any() {
            c.bad(
                join(base, &["max"]),
                format!(
                    "value {:?} must exceed min = {:?} in every coordinate",
                    max.to_array(),
                    min.to_array()
                ),
            );
        }
        Some(Region::Box { min, max })
    } else {
        let center = c.required(join(base, &["center"]), r.center, &why("cylinder"))?;
        let axis = c.required(join(base, &["axis"]), r.axis, &why("cylinder"))?;
        let radius = c.required(join(base, &["radius"]), r.radius, &why("cylinder"))?;
        let length = c.required(join(base, &["length"]), r.length, &why("cylinder"))?;
        Some(Region::Cylinder {
            center: c.vec3(join(base, &["center"]), center),
            axis: c.direction(join(base, &["axis"]), axis),
            radius: c.positive(join(base, &["radius"]), radius, " m"),
            half_length: 0.5 * c.positive(join(base, &["length"]), length, " m"),
        })
    }
}

fn radius(c: &mut Check, base: &[Seg], r: &schema::RadiusSpec) -> Option<RadiusDist> {
    let kind = c.choice(
        join(base, &["distribution"]),
        &r.distribution,
        &[
            ("fixed", 0),
            ("uniform", 1),
            ("normal", 2),
            ("lognormal", 3),
        ],
    )?;
    let why = format!("for distribution = \"{}\"", r.distribution);
    let pos = |c: &mut Check, key: &str, v: Option<f64>| -> Option<f64> {
        let v = c.required(join(base, &[key]), v, &why)?;
        Some(c.positive(join(base, &[key]), v, " m"))
    };
    if kind == 0 {
        return Some(RadiusDist::Fixed(pos(c, "value", r.value)?));
    }
    let min = pos(c, "min", r.min)?;
    let max = pos(c, "max", r.max)?;
    if min > max {
        c.bad(
            join(base, &["min"]),
            format!("value {min} must not exceed max = {max}"),
        );
        return None;
    }
    Some(match kind {
        1 => RadiusDist::Uniform { min, max },
        2 => {
            let mean = pos(c, "mean", r.mean)?;
            let std = pos(c, "std", r.std)?;
            if mean + 3.0 * std < min || mean - 3.0 * std > max {
                c.bad(join(base, &["mean"]), format!("value {mean} with std = {std} puts almost no mass inside [min, max] = [{min}, {max}]"));
            }
            RadiusDist::Normal {
                mean,
                std,
                min,
                max,
            }
        }
        _ => {
            let median = pos(c, "median", r.median)?;
            let sigma = c.required(join(base, &["sigma"]), r.sigma, &why)?;
            let sigma = c.positive(join(base, &["sigma"]), sigma, "");
            let (l, h) = ((min / median).ln() / sigma, (max / median).ln() / sigma);
            if h < -3.0 || l > 3.0 {
                c.bad(join(base, &["median"]), format!("value {median} with sigma = {sigma} puts almost no mass inside [min, max] = [{min}, {max}]"));
            }
            RadiusDist::LogNormal {
                median,
                sigma,
                min,
                max,
            }
        }
    })
}

fn wall(c: &mut Check, base: &[Seg], w: &schema::WallSpec) -> Option<Wall> {
    if w.name.is_empty()
        || !w
            .name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
    {
        c.bad(
            join(base, &["name"]),
            format!(
                "value \"{}\" is not allowed; use letters, digits, '_' or '-'",
                w.name
            ),
        );
    }
    let kind = c.choice(
        join(base, &["kind"]),
        &w.kind,
        &[("plane", 0), ("plate", 1), ("cylinder", 2)],
    )?;
    let why = format!("for wall kind = \"{}\"", w.kind);
    let mut shapes = Vec::new();
    let (default_axis, center);
    match kind {
        0 => {
            let point = c.required(join(base, &["point"]), w.point, &why)?;
            let normal = c.required(join(base, &["normal"]), w.normal, &why)?;
            center = c.vec3(join(base, &["point"]), point);
            let normal = c.direction(join(base, &["normal"]), normal);
            default_axis = normal;
            shapes.push(Shape::Plane(Plane {
                point: center,
                normal,
            }));
        }
        1 => {
            let ctr = c.required(join(base, &["center"]), w.center, &why)?;
            let normal = c.required(join(base, &["normal"]), w.normal, &why)?;
            let u = c.required(join(base, &["u"]), w.u, &why)?;
            let size = c.required(join(base, &["size"]), w.size, &why)?;
            center = c.vec3(join(base, &["center"]), ctr);
            let normal = c.direction(join(base, &["normal"]), normal);
            let u = c.direction(join(base, &["u"]), u);
            let u_in = u - u.dot(normal) * normal;
            if u_in.length() < 1e-6 {
                c.bad(join(base, &["u"]), "must not be parallel to normal");
                return None;
            }
            let sx = c.positive(join(base, &["size"]), size[0], " m");
            let sy = c.positive(join(base, &["size"]), size[1], " m");
            default_axis = normal;
            shapes.push(Shape::Plate(Plate {
                center,
                normal,
                u: u_in.normalize(),
                half: [0.5 * sx, 0.5 * sy],
            }));
        }
        _ => {
            let ctr = c.required(join(base, &["center"]), w.center, &why)?;
            let axis = c.required(join(base, &["axis"]), w.axis, &why)?;
            let radius = c.required(join(base, &["radius"]), w.radius, &why)?;
            let length = c.required(join(base, &["length"]), w.length, &why)?;
            center = c.vec3(join(base, &["center"]), ctr);
            let axis = c.direction(join(base, &["axis"]), axis);
            let radius = c.positive(join(base, &["radius"]), radius, " m");
            let half_length = 0.5 * c.positive(join(base, &["length"]), length, " m");
            default_axis = axis;
            shapes.push(Shape::Cylinder(Cylinder {
                center,
                axis,
                radius,
                half_length,
            }));
            if w.caps {
                for s in [-1.0, 1.0] {
                    shapes.push(Shape::Disk(Disk {
                        center: center + s * half_length * axis,
                        normal: -s * axis,
                        radius,
                    }));
                }
            }
        }
    }
    if w.caps && kind != 2 {
        c.bad(join(base, &["caps"]), "only a cylinder has end caps");
    }
    let rotation = w.rotation.as_ref().map(|r| {
        let rb = join(base, &["rotation"]);
        let rpm = c.range(join(&rb, &["rpm"]), r.rpm, -1e6, false, 1e6, " rev/min");
        let axis = match r.axis {
            Some(a) => c.direction(join(&rb, &["axis"]), a),
            None => default_axis,
        };
        let point = r
            .point
            .map_or(center, |pt| c.vec3(join(&rb, &["point"]), pt));
        Rotation {
            point,
            axis,
            omega: rpm * std::f64::consts::TAU / 60.0,
            start: c.non_negative(join(&rb, &["start"]), r.start, " s"),
            ramp: c.non_negative(join(&rb, &["ramp"]), r.ramp, " s"),
        }
    });
    let remove_at = w
        .remove_at
        .map(|t| c.non_negative(join(base, &["remove_at"]), t, " s"));
    Some(Wall {
        name: w.name.clone(),
        shapes,
        rotation,
        remove_at,
    })
}

/// Checks every value and converts. All problems are returned at once.
pub fn build(s: &Scenario) -> Result<Setup, Vec<Issue>> {
    let mut c = Check { issues: Vec::new() };
    let r = &s.run;
    let duration = c.positive(p(&["run", "duration"]), r.duration, " s");
    let dt = c.positive(p(&["run", "dt"]), r.dt, " s");
    if dt.is_finite() && duration.is_finite() && dt > duration && duration > 0.0 {
        c.bad(
            p(&["run", "dt"]),
            format!("value {dt} exceeds run.duration = {duration}"),
        );
    }
    let gravity = c.vec3(p(&["run", "gravity"]), r.gravity);
    c.range(
        p(&["run", "max_dt_fraction"]),
        r.max_dt_fraction,
        0.0,
        true,
        1.0,
        "",
    );
    c.positive(p(&["run", "reference_speed"]), r.reference_speed, " m/s");
    if let Some(skin) = s.neighbor.skin {
        c.positive(p(&["neighbor", "skin"]), skin, " m");
    }

    let k = &s.contact;
    let normal = c.choice(
        p(&["contact", "normal"]),
        &k.normal,
        &[("hooke", NormalModel::Hooke), ("hertz", NormalModel::Hertz)],
    );
    let damping = c.choice(
        p(&["contact", "damping"]),
        &k.damping,
        &[("rd", Damping::Rd), ("nrd", Damping::Nrd)],
    );
    let rolling = c.choice(
        p(&["contact", "rolling"]),
        &k.rolling,
        &[
            ("epsd", Rolling::Epsd),
            ("cdt", Rolling::Cdt),
            ("viscous", Rolling::Viscous),
            ("none", Rolling::None),
        ],
    );
    let bending = c.choice(
        p(&["contact", "bending"]),
        &k.bending,
        &[
            ("rsr", Bending::Rsr),
            ("ssr", Bending::Ssr),
            ("objective", Bending::Objective),
        ],
    );
    let mut pp = pair_coeffs(&mut c, "pp", &k.pp);
    let mut wp = pair_coeffs(&mut c, "wp", &k.wp);
    match normal {
        Some(NormalModel::Hooke) => {
            let why = "when contact.normal = \"hooke\"";
            let kn = c
                .required(p(&["contact", "kn"]), k.kn, why)
                .map(|v| c.positive(p(&["contact", "kn"]), v, " N/m"));
            let ks = c
                .required(p(&["contact", "ks"]), k.ks, why)
                .map(|v| c.non_negative(p(&["contact", "ks"]), v, " N/m"));
            for pc in [&mut pp, &mut wp] {
                pc.kn = kn.unwrap_or(0.0);
                pc.ks = ks.unwrap_or(0.0);
            }
        }
        Some(NormalModel::Hertz) => {
            let why = "when contact.normal = \"hertz\"";
            let e = c
                .required(p(&["contact", "youngs_modulus"]), k.youngs_modulus, why)
                .map(|v| c.positive(p(&["contact", "youngs_modulus"]), v, " Pa"));
            let nu = c
                .required(p(&["contact", "poisson_ratio"]), k.poisson_ratio, why)
                .map(|v| c.range(p(&["contact", "poisson_ratio"]), v, -1.0, true, 0.5, ""));
            let ew = k
                .wall_youngs_modulus
                .map(|v| c.positive(p(&["contact", "wall_youngs_modulus"]), v, " Pa"));
            let nuw = k.wall_poisson_ratio.map(|v| {
                c.range(
                    p(&["contact", "wall_poisson_ratio"]),
                    v,
                    -1.0,
                    true,
                    0.5,
                    "",
                )
            });
            if let (Some(e), Some(nu)) = (e, nu) {
                let (ew, nuw) = (ew.unwrap_or(e), nuw.unwrap_or(nu));
                pp.e_star = contact::effective_youngs(e, nu, e, nu);
                pp.g_star = contact::effective_shear(e, nu, e, nu);
                wp.e_star = contact::effective_youngs(e, nu, ew, nuw);
                wp.g_star = contact::effective_shear(e, nu, ew, nuw);
            }
            for key in ["kn", "ks"] {
                let given = if key == "kn" {
                    k.kn.is_some()
                } else {
                    k.ks.is_some()
                };
                if given {
                    c.bad(p(&["contact", key]), "not used by contact.normal = \"hertz\" (stiffness follows from youngs_modulus and poisson_ratio); remove it");
                }
            }
        }
        None => {}
    }
    let kr = k.kr.map(|v| c.positive(p(&["contact", "kr"]), v, " N/m"));
    let kt =
        k.kt.map(|v| c.positive(p(&["contact", "kt"]), v, " N m/rad"));
    let eta_r = c.non_negative(p(&["contact", "eta_r"]), k.eta_r, "");
    let thr = c.non_negative(p(&["contact", "cdt_threshold"]), k.cdt_threshold, " rad/s");
    for pc in [&mut pp, &mut wp] {
        pc.kr = kr;
        pc.kt = kt;
        pc.eta_r = eta_r;
        pc.cdt_threshold = thr;
    }

    let o = &s.output;
    c.positive(p(&["output", "series_interval"]), o.series_interval, " s");
    c.non_negative(p(&["output", "frame_interval"]), o.frame_interval, " s");
    c.positive(
        p(&["output", "plane_display_half"]),
        o.plane_display_half,
        " m",
    );

    let ck = &s.checkpoint;
    c.non_negative(p(&["checkpoint", "interval"]), ck.interval, " s");
    c.non_negative(p(&["checkpoint", "wall_interval"]), ck.wall_interval, " s");
    if !(1..=1000).contains(&ck.keep) {
        c.bad(
            p(&["checkpoint", "keep"]),
            format!("value {} is out of range; allowed: [1, 1000]", ck.keep),
        );
    }
    let ch = &s.checks;
    c.range(
        p(&["checks", "max_overlap_ratio"]),
        ch.max_overlap_ratio,
        0.0,
        true,
        2.0,
        "",
    );
    c.positive(p(&["checks", "energy_growth"]), ch.energy_growth, "");
    if ch.scan_interval == 0 || ch.scan_interval > 1_000_000 {
        c.bad(
            p(&["checks", "scan_interval"]),
            format!(
                "value {} is out of range; allowed: [1, 1000000] steps",
                ch.scan_interval
            ),
        );
    }

    let mut walls = Vec::new();
    for (i, w) in s.walls.iter().enumerate() {
        let base = vec![Seg::Key("walls".into()), Seg::Index(i)];
        if s.walls[..i].iter().any(|o| o.name == w.name) {
            c.bad(
                join(&base, &["name"]),
                format!(
                    "value \"{}\" is used by an earlier wall; names must be unique",
                    w.name
                ),
            );
        }
        if let Some(w) = wall(&mut c, &base, w) {
            walls.push(w);
        }
    }

    let mut groups = Vec::new();
    if s.particles.is_empty() {
        c.bad(
            p(&["particles"]),
            "no [[particles]] group: a scenario needs at least one",
        );
    }
    for (i, g) in s.particles.iter().enumerate() {
        let base = vec![Seg::Key("particles".into()), Seg::Index(i)];
        let target = match (g.count, g.mass) {
            (Some(n), None) => {
                if n == 0 || n > u32::MAX as u64 / 2 {
                    c.bad(
                        join(&base, &["count"]),
                        format!("value {n} is out of range; allowed: [1, {}]", u32::MAX / 2),
                    );
                }
                Some(Target::Count(n))
            }
            (None, Some(m)) => Some(Target::Mass(c.positive(join(&base, &["mass"]), m, " kg"))),
            _ => {
                c.bad(
                    join(&base, &["count"]),
                    "give exactly one of `count` and `mass`",
                );
                None
            }
        };
        let density = c.positive(join(&base, &["density"]), g.density, " kg/m^3");
        let velocity = c.vec3(join(&base, &["velocity"]), g.velocity);
        if g.max_attempts == 0 || g.max_attempts > MAX_ATTEMPTS {
            c.bad(
                join(&base, &["max_attempts"]),
                format!(
                    "value {} is out of range; allowed: [1, {MAX_ATTEMPTS}]",
                    g.max_attempts
                ),
            );
        }
        let rad = radius(&mut c, &join(&base, &["radius"]), &g.radius);
        let reg = region(&mut c, &join(&base, &["region"]), &g.region);
        if let (Some(target), Some(radius), Some(region)) = (target, rad, reg) {
            fits(&mut c, &base, target, density, radius, region);
            inside_drums(&mut c, &base, region, &walls, &s.walls);
            groups.push(Group {
                target,
                density,
                velocity,
                radius,
                region,
                max_attempts: g.max_attempts,
            });
        }
    }

    if !c.issues.is_empty() {
        return Err(c.issues);
    }
    let rmin = groups
        .iter()
        .map(|g| g.radius.bounds().0)
        .fold(f64::INFINITY, f64::min);
    let law = ContactLaw {
        normal: normal.expect("checked"),
        damping: damping.expect("checked"),
        rolling: rolling.expect("checked"),
        bending: bending.expect("checked"),
        twisting: k.twisting,
    };
    Ok(Setup {
        params: SimParams {
            dt,
            gravity,
            skin: s.neighbor.skin.unwrap_or(0.5 * rmin),
            reorder_interval: s.neighbor.reorder_interval,
        },
        law,
        pp,
        wp,
        walls,
        groups,
        duration,
        seed: r.seed,
        skin_given: s.neighbor.skin.is_some(),
    })
}

/// Largest `max_attempts` accepted (placement tries per particle).
pub const MAX_ATTEMPTS: u64 = 1_000_000;

/// Densest packing of equal spheres (Kepler): no region holds more.
const MAX_PACKING: f64 = 0.7405;

/// Refuses a group whose spheres cannot fit in its region, before any is
/// placed: even at the smallest radius their volume (or the target mass
/// over the density) exceeds the densest packing of the region.
fn fits(c: &mut Check, base: &[Seg], target: Target, density: f64, r: RadiusDist, region: Region) {
    let rmin = r.bounds().0;
    let volume = match region {
        Region::Box { min, max } => {
            let e = max - min;
            e.x * e.y * e.z
        }
        Region::Cylinder {
            radius,
            half_length,
            ..
        } => std::f64::consts::PI * radius * radius * 2.0 * half_length,
    };
    let extent = match region {
        Region::Box { min, max } => (max - min).min_element(),
        Region::Cylinder {
            radius,
            half_length,
            ..
        } => (2.0 * radius).min(2.0 * half_length),
    };
    if 2.0 * rmin > extent {
        c.bad(
            join(base, &["region"]),
            format!(
                "the region ({extent} m across at its narrowest) is too small for a sphere of the smallest radius {rmin} m"
            ),
        );
        return;
    }
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * rmin.powi(3);
    let (needed, what) = match target {
        Target::Count(n) => (
            n as f64 * sphere,
            format!("{n} spheres of radius >= {rmin} m"),
        ),
        Target::Mass(m) => (m / density, format!("{m} kg at {density} kg/m^3")),
    };
    if needed > MAX_PACKING * volume {
        let (key, limit) = match target {
            Target::Count(_) => (
                "count",
                format!("at most {:.0}", (MAX_PACKING * volume / sphere).floor()),
            ),
            Target::Mass(_) => (
                "mass",
                format!("at most {:.4e} kg", MAX_PACKING * volume * density),
            ),
        };
        c.bad(
            join(base, &[key]),
            format!(
                "{what} need {needed:.4e} m^3, more than the densest packing ({MAX_PACKING}) of the region's {volume:.4e} m^3; allowed: {limit}"
            ),
        );
    }
}

/// Refuses an insertion region that lies partly inside and partly outside
/// a cylinder wall (a drum): particles would be placed outside the drum.
/// Regions wholly outside a cylinder are accepted.
fn inside_drums(
    c: &mut Check,
    base: &[Seg],
    region: Region,
    walls: &[Wall],
    specs: &[schema::WallSpec],
) {
    let points: Vec<DVec3> = match region {
        Region::Box { min, max } => (0..8)
            .map(|k| {
                DVec3::new(
                    if k & 1 == 0 { min.x } else { max.x },
                    if k & 2 == 0 { min.y } else { max.y },
                    if k & 4 == 0 { min.z } else { max.z },
                )
            })
            .collect(),
        Region::Cylinder {
            center,
            axis,
            radius,
            half_length,
        } => {
            let (e1, e2) = axis.any_orthonormal_pair();
            let mut v = Vec::new();
            for s in [-1.0, 1.0] {
                for k in 0..64 {
                    let phi = std::f64::consts::TAU * k as f64 / 64.0;
                    v.push(
                        center
                            + s * half_length * axis
                            + radius * (phi.cos() * e1 + phi.sin() * e2),
                    );
                }
            }
            v
        }
    };
    let region_center = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    for (wall, spec) in walls.iter().zip(specs) {
        for shape in &wall.shapes {
            let Shape::Cylinder(cyl) = shape else {
                continue;
            };
            let inside = |x: DVec3| {
                let d = x - cyl.center;
                let a = d.dot(cyl.axis);
                (d - a * cyl.axis).length() <= cyl.radius * (1.0 + 1e-12)
                    && a.abs() <= cyl.half_length * (1.0 + 1e-12)
            };
            let n_in = points.iter().filter(|&&x| inside(x)).count();
            let straddles = n_in > 0 && n_in < points.len();
            // no sample point inside, but the region's centre is: it surrounds the drum
            let contains_drum = n_in == 0 && inside(region_center);
            if straddles || contains_drum {
                c.bad(
                    join(base, &["region"]),
                    format!(
                        "the region is not inside the cylinder wall `{}` (radius {} m, length {} m, centre {:?}) it overlaps: particles would be placed outside the drum; shrink the region to fit inside the wall",
                        spec.name,
                        cyl.radius,
                        2.0 * cyl.half_length,
                        cyl.center.to_array()
                    ),
                );
                return;
            }
        }
    }
}
