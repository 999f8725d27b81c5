//! Checks of an insertion group against its region and the walls, before
//! any particle is placed: the spheres must fit, and the region must not
//! straddle a drum.

use super::check::{Check, join};
use crate::insert::{RadiusDist, Region, Target};
use crate::scenario::load::Seg;
use crate::walls::{Shape, Wall};
use glam::DVec3;

/// Densest packing of equal spheres (Kepler): no region holds more.
const MAX_PACKING: f64 = 0.7405;

/// Refuses a group whose spheres cannot fit in its region, before any is
/// placed: even at the smallest radius their volume (or the target mass
/// over the density) exceeds the densest packing of the region.
pub(super) fn fits(
    c: &mut Check,
    base: &[Seg],
    target: Target,
    density: f64,
    r: RadiusDist,
    region: Region,
) {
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
pub(super) fn inside_drums(c: &mut Check, base: &[Seg], region: Region, walls: &[Wall]) {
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
    for wall in walls {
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
                        wall.name,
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
