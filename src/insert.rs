//! Particle insertion: regions, radius distributions, and random sequential
//! placement without overlap (seeded, so a scenario always gives the same bed).

use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustc_hash::FxHashMap;

/// Where particles are placed (the whole sphere lies inside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Region {
    /// An axis-aligned box.
    Box {
        /// Lowest corner (m).
        min: DVec3,
        /// Highest corner (m).
        max: DVec3,
    },
    /// A solid circular cylinder.
    Cylinder {
        /// Centre of the axis segment (m).
        center: DVec3,
        /// Unit axis.
        axis: DVec3,
        /// Radius (m).
        radius: f64,
        /// Half of the axial length (m).
        half_length: f64,
    },
}

impl Region {
    /// Volume (m^3).
    pub fn volume(&self) -> f64 {
        match *self {
            Region::Box { min, max } => (max - min).element_product(),
            Region::Cylinder {
                radius,
                half_length,
                ..
            } => std::f64::consts::PI * radius * radius * 2.0 * half_length,
        }
    }

    /// Uniform random centre for a sphere of radius `r`, or `None` if it cannot fit.
    pub(crate) fn sample(&self, r: f64, rng: &mut ChaCha8Rng) -> Option<DVec3> {
        match *self {
            Region::Box { min, max } => {
                let lo = min + DVec3::splat(r);
                let hi = max - DVec3::splat(r);
                if lo.cmpgt(hi).any() {
                    return None;
                }
                let u = DVec3::new(rng.random(), rng.random(), rng.random());
                Some(lo + (hi - lo) * u)
            }
            Region::Cylinder {
                center,
                axis,
                radius,
                half_length,
            } => {
                let (rr, hl) = (radius - r, half_length - r);
                if rr < 0.0 || hl < 0.0 {
                    return None;
                }
                let (e1, e2) = axis.any_orthonormal_pair();
                let rho = rr * rng.random::<f64>().sqrt();
                let phi = std::f64::consts::TAU * rng.random::<f64>();
                let a = hl * (2.0 * rng.random::<f64>() - 1.0);
                Some(center + axis * a + (e1 * phi.cos() + e2 * phi.sin()) * rho)
            }
        }
    }
}

/// Radius distribution (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RadiusDist {
    /// Every particle has this radius (m).
    Fixed(f64),
    /// Uniform in `[min, max]` (the paper's).
    Uniform {
        /// Smallest radius (m).
        min: f64,
        /// Largest radius (m).
        max: f64,
    },
    /// Normal, truncated to `[min, max]`.
    Normal {
        /// Mean before truncation (m).
        mean: f64,
        /// Standard deviation before truncation (m).
        std: f64,
        /// Smallest radius (m).
        min: f64,
        /// Largest radius (m).
        max: f64,
    },
    /// Log-normal with the given median and standard deviation of ln r, truncated.
    LogNormal {
        /// Median radius (m).
        median: f64,
        /// Standard deviation of ln r (dimensionless).
        sigma: f64,
        /// Smallest radius (m).
        min: f64,
        /// Largest radius (m).
        max: f64,
    },
}

impl RadiusDist {
    /// The smallest and largest radius the distribution can give (m).
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            RadiusDist::Fixed(r) => (r, r),
            RadiusDist::Uniform { min, max }
            | RadiusDist::Normal { min, max, .. }
            | RadiusDist::LogNormal { min, max, .. } => (min, max),
        }
    }

    /// Mean radius (m), for derived quantities (truncation ignored for normal/log-normal).
    pub fn mean(&self) -> f64 {
        match *self {
            RadiusDist::Fixed(r) => r,
            RadiusDist::Uniform { min, max } => 0.5 * (min + max),
            RadiusDist::Normal { mean, .. } => mean,
            RadiusDist::LogNormal { median, sigma, .. } => median * (0.5 * sigma * sigma).exp(),
        }
    }

    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
        let gauss = |rng: &mut ChaCha8Rng| {
            // Box-Muller; 1 - u keeps the logarithm finite
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        match *self {
            RadiusDist::Fixed(r) => r,
            RadiusDist::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
            RadiusDist::Normal {
                mean,
                std,
                min,
                max,
            } => loop {
                let r = mean + std * gauss(rng);
                if (min..=max).contains(&r) {
                    break r;
                }
            },
            RadiusDist::LogNormal {
                median,
                sigma,
                min,
                max,
            } => loop {
                let r = median * (sigma * gauss(rng)).exp();
                if (min..=max).contains(&r) {
                    break r;
                }
            },
        }
    }
}

/// How many particles a group asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// This many particles.
    Count(u64),
    /// Add particles until the group's mass reaches this (kg).
    Mass(f64),
}

/// One insertion group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Group {
    /// How many particles to place.
    pub target: Target,
    /// Particle density (kg/m^3).
    pub density: f64,
    /// The particles' material (an index into the scenario's `[[materials]]`).
    pub material: u16,
    /// Initial velocity of every particle (m/s).
    pub velocity: DVec3,
    /// The radius distribution.
    pub radius: RadiusDist,
    /// Where the particles are placed.
    pub region: Region,
    /// Random placement tries per particle before the group fails.
    pub max_attempts: u64,
}

/// What a group placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupReport {
    /// Particles placed.
    pub placed: u64,
    /// Their total mass (kg).
    pub mass: f64,
}

/// A group that could not be placed.
#[derive(Clone, Debug, PartialEq)]
pub struct InsertError {
    /// Index of the group in the list given to [`insert`].
    pub group: usize,
    /// What went wrong, for the user.
    pub message: String,
}

/// Places every group in order, without overlaps between particles or with
/// any wall active at t = 0. Ids are assigned consecutively from 0.
pub fn insert(
    groups: &[Group],
    walls: &WallSet,
    seed: u64,
) -> Result<(Particles, Vec<GroupReport>), InsertError> {
    insert_with(groups, walls, seed, &mut |_| true)
}

/// Particles placed between two calls of a placement's progress.
pub const PROGRESS_EVERY: u64 = 4096;

/// [`insert`], calling `progress` with the particles placed so far every
/// [`PROGRESS_EVERY`] of them; it stops (an error naming the count) when
/// `progress` returns false.
pub fn insert_with(
    groups: &[Group],
    walls: &WallSet,
    seed: u64,
    progress: &mut dyn FnMut(u64) -> bool,
) -> Result<(Particles, Vec<GroupReport>), InsertError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rmax = groups
        .iter()
        .map(|g| g.radius.bounds().1)
        .fold(0.0, f64::max);
    let cell = (2.0 * rmax).max(1e-9);
    let key = |x: DVec3| {
        (
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            (x.z / cell).floor() as i64,
        )
    };
    let mut grid: FxHashMap<(i64, i64, i64), Vec<u32>> = FxHashMap::default();
    let mut p = Particles::default();
    let mut reports = Vec::new();
    let mut near = Vec::new();
    for (gi, g) in groups.iter().enumerate() {
        let mut placed = 0u64;
        let mut mass = 0.0;
        loop {
            let done = match g.target {
                Target::Count(n) => placed >= n,
                Target::Mass(m) => mass >= m,
            };
            if done {
                break;
            }
            let r = g.radius.sample(&mut rng);
            let mut ok = None;
            for _ in 0..g.max_attempts {
                let Some(x) = g.region.sample(r, &mut rng) else {
                    break;
                };
                let (cx, cy, cz) = key(x);
                let mut clear = true;
                'near: for dz in -1..=1 {
                    for dy in -1..=1 {
                        for dx in -1..=1 {
                            if let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) {
                                for &k in list {
                                    let k = k as usize;
                                    let reach = r + p.radius[k];
                                    if (p.x[k] - x).length_squared() < reach * reach {
                                        clear = false;
                                        break 'near;
                                    }
                                }
                            }
                        }
                    }
                }
                if clear && walls.overlaps(x, r, &mut near) {
                    clear = false;
                }
                if clear {
                    ok = Some(x);
                    break;
                }
            }
            let Some(x) = ok else {
                let asked = match g.target {
                    Target::Count(n) => format!("{n} particles"),
                    Target::Mass(m) => format!("{m} kg"),
                };
                return Err(InsertError {
                    group: gi,
                    message: format!(
                        "the region could hold only {placed} particles ({mass:.4} kg) of the {asked} asked \
                         (no free place for a sphere of radius {r} m after {} attempts); enlarge the region, \
                         ask for fewer particles, or raise max_attempts",
                        g.max_attempts
                    ),
                });
            };
            let id = p.len() as u32;
            p.push_sphere(id, x, g.velocity, DVec3::ZERO, r, g.density);
            if let Some(m) = p.material.last_mut() {
                *m = g.material;
            }
            grid.entry(key(x)).or_default().push(id);
            placed += 1;
            mass += p.mass[id as usize];
            if (p.len() as u64).is_multiple_of(PROGRESS_EVERY) && !progress(p.len() as u64) {
                return Err(InsertError {
                    group: gi,
                    message: format!("placement stopped after {} particles", p.len()),
                });
            }
        }
        reports.push(GroupReport { placed, mass });
    }
    Ok((p, reports))
}
