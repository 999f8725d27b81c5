//! Shared set-up helpers for the analytic verification suite.
//!
//! Every integration-test crate includes this module with `mod common;` and
//! uses only part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use glam::DVec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scree::contact::{Bending, ContactLaw, Damping, NormalModel, Rolling};
use scree::sim::Simulation;
use scree::state::Particles;
use scree::walls::{Plane, Shape, Wall, WallSet};

/// Standard gravity (m/s^2).
pub const G: f64 = 9.81;
/// Default sphere radius (m) and density (kg/m^3) of the single-particle tests.
pub const RADIUS: f64 = 0.005;
pub const DENSITY: f64 = 2500.0;

/// Mass (kg) of a solid sphere of radius `r` (m) and density `rho` (kg/m^3).
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// Relative error `|measured - expected| / |expected|`.
pub fn rel_err(measured: f64, expected: f64) -> f64 {
    (measured - expected).abs() / expected.abs()
}

/// The plain linear spring-dashpot law: Hooke, the given damping mode, no
/// rolling resistance, no twisting (the bending switch is then irrelevant).
pub fn hooke_law(damping: Damping) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Hooke,
        damping,
        rolling: Rolling::None,
        bending: Bending::Ssr,
        twisting: false,
    }
}

/// A static wall made of one infinite plane.
pub fn plane_wall(name: &str, point: DVec3, normal: DVec3) -> Wall {
    Wall {
        name: name.into(),
        shapes: vec![Shape::Plane(Plane { point, normal })],
        rotation: None,
        remove_at: None,
    }
}

/// A single floor plane `z = 0`, normal `+z`.
pub fn floor() -> WallSet {
    WallSet::new(vec![plane_wall("floor", DVec3::ZERO, DVec3::Z)])
}

/// An open-topped (or closed, with `lid`) box `lo..hi` of five (six) static
/// planes with inward normals.
pub fn box_walls(lo: DVec3, hi: DVec3, lid: bool) -> WallSet {
    let mut w = vec![
        plane_wall("floor", lo, DVec3::Z),
        plane_wall("x-", lo, DVec3::X),
        plane_wall("x+", hi, -DVec3::X),
        plane_wall("y-", lo, DVec3::Y),
        plane_wall("y+", hi, -DVec3::Y),
    ];
    if lid {
        w.push(plane_wall("lid", hi, -DVec3::Z));
    }
    WallSet::new(w)
}

/// Spheres on a cubic lattice of pitch `pitch` (m) filling `lo..hi`, at most
/// `n`, radii uniform in `[rmin, rmax]`, centres jittered by up to
/// `(pitch - 2 rmax)/2` so none overlap, velocities uniform in a cube of half
/// side `vmax` (m/s), no spin. Deterministic for a given `seed`.
#[allow(clippy::too_many_arguments)]
pub fn lattice_pack(
    n: usize,
    lo: DVec3,
    hi: DVec3,
    pitch: f64,
    rmin: f64,
    rmax: f64,
    vmax: f64,
    seed: u64,
) -> Particles {
    assert!(pitch > 2.0 * rmax);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::default();
    let dims = ((hi - lo) / pitch).floor();
    let (nx, ny, nz) = (dims.x as usize, dims.y as usize, dims.z as usize);
    let jit = 0.5 * (pitch - 2.0 * rmax);
    'fill: for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                if p.len() == n {
                    break 'fill;
                }
                let mut u = || rng.random_range(-1.0..1.0);
                let c = lo + pitch * DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                let x = c + jit * DVec3::new(u(), u(), u());
                let v = vmax * DVec3::new(u(), u(), u());
                let r = rng.random_range(rmin..=rmax);
                p.push_sphere(p.len() as u32, x, v, DVec3::ZERO, r, DENSITY);
            }
        }
    }
    assert_eq!(p.len(), n, "lattice too small for {n} spheres");
    p
}

/// Bit patterns of position, velocity and angular velocity of every particle,
/// sorted by particle id (independent of storage order).
pub fn state_bits(sim: &Simulation) -> Vec<(u32, [u64; 9])> {
    let p = &sim.particles;
    let mut out: Vec<(u32, [u64; 9])> = (0..p.len())
        .map(|k| {
            let (x, v, w) = (p.x[k], p.v[k], p.w[k]);
            (
                p.id[k],
                [
                    x.x.to_bits(),
                    x.y.to_bits(),
                    x.z.to_bits(),
                    v.x.to_bits(),
                    v.y.to_bits(),
                    v.z.to_bits(),
                    w.x.to_bits(),
                    w.y.to_bits(),
                    w.z.to_bits(),
                ],
            )
        })
        .collect();
    out.sort_by_key(|e| e.0);
    out
}

/// First difference between two [`state_bits`] snapshots, described, or `None`.
pub fn first_mismatch(a: &[(u32, [u64; 9])], b: &[(u32, [u64; 9])]) -> Option<String> {
    if a.len() != b.len() {
        return Some(format!(
            "particle counts differ: {} vs {}",
            a.len(),
            b.len()
        ));
    }
    const NAMES: [&str; 9] = [
        "x.x", "x.y", "x.z", "v.x", "v.y", "v.z", "w.x", "w.y", "w.z",
    ];
    let count = a.iter().zip(b).filter(|(p, q)| p != q).count();
    for (p, q) in a.iter().zip(b) {
        if p.0 != q.0 {
            return Some(format!("ids differ: {} vs {}", p.0, q.0));
        }
        for ((name, pb), qb) in NAMES.iter().zip(&p.1).zip(&q.1) {
            if pb != qb {
                let (u, v) = (f64::from_bits(*pb), f64::from_bits(*qb));
                return Some(format!(
                    "{count} particles differ; first: id {} {name}: {u:e} vs {v:e} (diff {:e})",
                    p.0,
                    u - v
                ));
            }
        }
    }
    None
}

/// Largest particle speed (m/s).
pub fn max_speed(p: &Particles) -> f64 {
    p.v.iter().map(|v| v.length()).fold(0.0, f64::max)
}
