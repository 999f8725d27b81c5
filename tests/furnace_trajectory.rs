//! A dilute stream leaving the rotating chute lands where the point-mass
//! model of `scree::furnace::trajectory` predicts (the first verification
//! of the furnace case).
//!
//! The lab-scale chute: a half-pipe ([`Profile::Semicircle`]) 0.15 m wide
//! and 0.6 m long, from 0.1 m to 0.7 m along its axis from the pivot, 191
//! facets across (odd, so a facet's middle is the lowest line), its pivot
//! 1.5 m above a flat floor at z = 0. It is a mesh wall whose motion is a
//! spin about the furnace axis at 8 or 14 rpm (outer) carrying a constant
//! tilt of 20, 30 or 40 degrees about `[0, -1, 0]` through the pivot. Three
//! spheres of radius 2.5 mm (2500 kg/m^3) start on the trough floor at
//! 0.12, 0.2 and 0.3 m from the pivot, moving with the chute plus 0.3 m/s
//! along it: 0.08 m or more apart, they never touch (checked at every
//! step). A sphere lands where its centre crosses z = R, interpolated
//! within the step (its first touch of the floor, so the floor needs no
//! wall). That radius is compared with [`Path::Round`], the model of a
//! sphere sliding in a round trough and free to swing up its side under
//! the Coriolis load (it does: up to 1 rad at 14 rpm).
//!
//! Contact: Hooke, `k_n = 5000` N/m (the overlap stays below 0.1 % of R,
//! checked), NRD damping with restitution 0.1, `rolling = none`, no
//! twisting; `dt = 1e-5` s, `t_c / 57`.
//!
//! Tolerances (relative, on the landing radius): 0.5 % without friction,
//! 3 % with sliding friction `mu = 0.4`.
//!
//! With friction the spin is locked: after every step each sphere's
//! angular velocity is set to the chute's (`omega z`), so that it does not
//! turn relative to the chute and slides, against its velocity relative
//! to the chute, as the model's point mass does. A free sphere would roll
//! instead where `mu > (2/7) cot a` (the trough's floor is inclined
//! `90 - a` from the horizontal): `(2/7) cot a` is 0.785 at 20 degrees and
//! 0.495 at 30 (a free sphere slides too: `mu = 0.4` is below), 0.340 at
//! 40 (a free sphere would roll; locked, it slides). The Coriolis side load
//! raises the normal load and with it the friction available, which only
//! widens the rolling range.
//!
//! What limits the agreement. Without friction, the facets: the swing
//! across a polygon rather than a circle (the deviation halves as the
//! facets double). With friction, scree lands slightly farther than the
//! model at every case, more at 14 rpm: Coulomb's limit applies to the
//! elastic normal force, and while the sphere swings across the facets
//! each crease turns its path by a kink that it meets as a small impact,
//! whose normal impulse the NRD damping partly carries, so the friction is
//! a little below `mu` times the normal load (with restitution 0.9 instead
//! the friction is `mu` times the load within 3 %, but the sphere then
//! chatters past the overlap bound). A sphere started on the chute's side
//! at rest, swinging down, shows the same; a sphere sliding straight down
//! a chute at rest, with no swing, lands where the model says to 1e-4
//! (the last test).

mod support;

use glam::DVec3;
use scree::contact::{Damping, PairCoeffs};
use scree::furnace::geometry::{Chute, Profile, floor_direction};
use scree::furnace::trajectory::{Model, Path};
use scree::sim::Simulation;
use scree::walls::{Motion, Program, Rotation, Wall, WallSet, motion};
use std::f64::consts::{PI, TAU};
use support::*;

const R: f64 = 0.0025;
const RHO: f64 = 2500.0;
const KN: f64 = 5000.0;
const DT: f64 = 1e-5;
const H: f64 = 1.5;
const V0: f64 = 0.3;
const STARTS: [f64; 3] = [0.12, 0.2, 0.3];
/// The spin's start (s): the chute already turns at full speed at t = 0,
/// at the azimuth `omega * SPIN_LEAD`.
const SPIN_LEAD: f64 = 1.0;

fn chute() -> Chute {
    Chute {
        length: 0.6,
        width: 0.15,
        profile: Profile::Semicircle,
        offset: 0.1,
        segments: 191,
    }
}

/// Distance (m) from the trough axis to the middle of the floor's facet.
fn facet_depth(c: &Chute) -> f64 {
    c.floor_depth() * (0.5 * PI / c.segments as f64).cos()
}

/// The chute's motion: the spin about the furnace axis (outer), then the
/// tilt about `[0, -1, 0]`, both through the pivot at height `H`.
fn motions(alpha: f64, omega: f64) -> Vec<Motion> {
    let pivot = DVec3::new(0.0, 0.0, H);
    vec![
        Motion::Spin(Rotation {
            point: pivot,
            axis: DVec3::Z,
            omega,
            start: -SPIN_LEAD,
            ramp: 0.0,
        }),
        Motion::Angles {
            point: pivot,
            axis: DVec3::NEG_Y,
            program: Program {
                points: vec![(0.0, alpha)],
            },
        },
    ]
}

/// The chute as a mesh wall, its pivot at height `H`.
fn chute_wall(alpha: f64, omega: f64) -> Wall {
    let up = DVec3::new(0.0, 0.0, H);
    let tris: Vec<[DVec3; 3]> = (chute().triangles().into_iter())
        .map(|t| t.map(|p| p + up))
        .collect();
    Wall {
        motion: motions(alpha, omega),
        ..mesh_wall("chute", &tris)
    }
}

/// The reference-pose point at `s` along the chute axis, `d` from it
/// towards the floor, with the pivot at height `H`.
fn on_chute(s: f64, d: f64) -> DVec3 {
    DVec3::new(-d, 0.0, H - s)
}

fn sim(alpha: f64, omega: f64, mu: f64) -> Simulation {
    let c = chute();
    let m = sphere_mass(R, RHO);
    let k = motion::compose(&motions(alpha, omega), 0.0);
    // on the floor's facet at its static overlap
    let sink = m * G * alpha.sin() / KN;
    let mut b = SimBuilder::new()
        .dt(DT)
        .skin(2e-3)
        .law(hooke_law(Damping::Nrd))
        .coeffs(PairCoeffs::hooke(KN, 0.8 * KN, 0.1).with_mu_s(mu))
        .walls(WallSet::new(vec![chute_wall(alpha, omega)]));
    for s in STARTS {
        let x = k.pose.apply(on_chute(s, facet_depth(&c) - R + sink));
        let along = k.pose.q * DVec3::NEG_Z;
        b = b.sphere(x, k.velocity_at(x) + V0 * along, k.omega, R, RHO);
    }
    b.build()
}

/// The model's prediction for the sphere started at `s0`.
fn model(alpha: f64, omega: f64, mu: f64, s0: f64) -> Model {
    let c = chute();
    Model {
        alpha,
        omega,
        length: c.length,
        offset: c.offset,
        floor_depth: facet_depth(&c),
        radius: R,
        mu,
        s0,
        v0: V0,
        pivot_height: H,
        gravity: G,
        path: Path::Round,
    }
}

/// One case's result per sphere: (start s0, landing radius and azimuth
/// from scree, and from the model).
type Landings = Vec<(f64, f64, f64, f64, f64)>;

/// Runs one case until every sphere has landed; returns the landings.
fn run(alpha: f64, omega: f64, mu: f64) -> Landings {
    let mut sim = sim(alpha, omega, mu);
    let n = STARTS.len();
    let mut landed: Vec<Option<DVec3>> = vec![None; n];
    let mut max_overlap: f64 = 0.0;
    let limit = (3.0 / DT) as usize;
    for step in 0..limit {
        let before = sim.state.particles.x.clone();
        sim.step();
        let p = &mut sim.state.particles;
        if mu > 0.0 {
            for w in &mut p.w {
                *w = omega * DVec3::Z;
            }
        }
        max_overlap = max_overlap.max(sim.last.max_overlap_ratio);
        for (k, (&a, &b)) in before.iter().zip(&p.x).enumerate() {
            let i = p.id[k] as usize;
            if landed[i].is_none() && b.z <= R {
                let f = (a.z - R) / (a.z - b.z);
                landed[i] = Some(a + f * (b - a));
            }
        }
        // until both have landed, no two spheres touch
        for (k, &a) in p.x.iter().enumerate() {
            for (j, &b) in p.x.iter().enumerate().skip(k + 1) {
                if landed[p.id[k] as usize].is_none() || landed[p.id[j] as usize].is_none() {
                    let d = (a - b).length();
                    assert!(d > 2.0 * R, "step {step}: spheres touch ({d} m apart)");
                }
            }
        }
        if landed.iter().all(Option::is_some) {
            break;
        }
    }
    assert!(max_overlap < 1e-3, "overlap {max_overlap} of R");
    let lead = omega * SPIN_LEAD;
    (STARTS.iter().zip(&landed))
        .map(|(&s0, l)| {
            let l = l.unwrap_or_else(|| panic!("sphere from s0 = {s0} m did not land"));
            let f = model(alpha, omega, mu, s0).fly().unwrap();
            let az = (l.y.atan2(l.x) - lead + PI).rem_euclid(TAU) - PI;
            (
                s0,
                l.truncate().length(),
                az,
                f.landing_radius,
                f.landing_azimuth,
            )
        })
        .collect()
}

/// The cases (tilt in degrees, rpm, mu), run on the available threads;
/// each case's landings, in case order.
fn run_all(cases: &[(f64, f64, f64)]) -> Vec<((f64, f64, f64), Landings)> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(4));
    let mut out: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&(deg, rpm, mu)) = cases.get(k) else {
                            return mine;
                        };
                        let w = rpm * TAU / 60.0;
                        mine.push((k, run(f64::to_radians(deg), w, mu)));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    out.sort_by_key(|e| e.0);
    out.into_iter().map(|(k, l)| (cases[k], l)).collect()
}

#[test]
fn a_dilute_stream_lands_where_the_point_mass_model_predicts() {
    let mut worst = [0.0f64; 2];
    let mut failures = Vec::new();
    let mut cases = Vec::new();
    for mu in [0.0, 0.4] {
        for rpm in [8.0, 14.0] {
            for deg in [20.0, 30.0, 40.0] {
                cases.push((deg, rpm, mu));
            }
        }
    }
    for ((deg, rpm, mu), landings) in run_all(&cases) {
        let tol = if mu > 0.0 { 0.03 } else { 0.005 };
        for (s0, r, az, r_model, az_model) in landings {
            let dev = (r - r_model) / r_model;
            println!(
                "tilt {deg:>2} deg, {rpm:>2} rpm, mu {mu}: s0 {s0:.2} m: scree r = {r:.5} m, \
                 az = {az:.5} rad; model r = {r_model:.5} m, az = {az_model:.5} rad; \
                 deviation {:+.3} %",
                100.0 * dev
            );
            let slot = &mut worst[usize::from(mu > 0.0)];
            *slot = slot.max(dev.abs());
            if dev.abs() > tol {
                failures.push(format!("{deg} deg, {rpm} rpm, mu {mu}, s0 {s0}: {dev:+.4}"));
            }
        }
    }
    println!(
        "largest deviation: {:.3} % without friction, {:.3} % with",
        100.0 * worst[0],
        100.0 * worst[1]
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A sphere resting inside on the trough's floor is pushed off it,
/// towards the trough axis (up, for a tilted chute), at every tilt and
/// azimuth: the trough is contacted from inside.
#[test]
fn the_trough_pushes_a_resting_sphere_off_its_floor_in_every_pose() {
    let c = chute();
    for deg in [0.0f64, 15.0, 35.0, 60.0] {
        for turn in [0.0, 1.3, 3.9] {
            let alpha = deg.to_radians();
            let mut m = motions(alpha, 0.0);
            m.insert(
                0,
                Motion::Angles {
                    point: DVec3::ZERO,
                    axis: DVec3::Z,
                    program: Program {
                        points: vec![(0.0, turn)],
                    },
                },
            );
            let k = motion::compose(&m, 0.0);
            let x = k.pose.apply(on_chute(0.4, facet_depth(&c) - R + 1e-6));
            let wall = Wall {
                motion: m,
                ..chute_wall(alpha, 0.0)
            };
            let mut sim = SimBuilder::new()
                .law(hooke_law(Damping::Nrd))
                .coeffs(PairCoeffs::hooke(KN, 0.8 * KN, 0.1))
                .sphere(x, DVec3::ZERO, DVec3::ZERO, R, RHO)
                .walls(WallSet::new(vec![wall]))
                .build();
            sim.step();
            let push = -sim.last.wall_force[0];
            assert_eq!(sim.last.contacts, 1, "{deg} deg, turned {turn}");
            let away = -(k.pose.q * DVec3::NEG_X);
            assert!(
                push.normalize().dot(away) > 1.0 - 1e-9,
                "{deg} deg, turned {turn}: {push} against {away}"
            );
            if deg > 0.0 {
                assert!(push.z > 0.0);
            }
            // the tilted floor lies along floor_direction before the turn
            let q = glam::DQuat::from_rotation_z(turn);
            assert!((k.pose.q * DVec3::NEG_X - q * floor_direction(alpha)).length() < 1e-12);
        }
    }
}

/// On a chute at rest the sphere slides straight down the floor's lowest
/// line, with friction on its full normal load `m g sin a`: it lands where
/// the model (here the closed form of uniform acceleration
/// `g (cos a - mu sin a)`, then a parabola) says, to 1e-4.
#[test]
fn on_a_chute_at_rest_the_stream_lands_at_the_closed_form() {
    for (_, landings) in run_all(&[(40.0, 0.0, 0.4), (25.0, 0.0, 0.0)]) {
        for (s0, r, az, r_model, _) in landings {
            assert!(
                rel_err(r, r_model) < 1e-4,
                "s0 {s0}: {r} m against {r_model}"
            );
            assert!(az.abs() < 1e-9, "s0 {s0}: azimuth {az}");
        }
    }
}
