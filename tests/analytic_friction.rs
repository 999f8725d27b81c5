//! Sliding friction (Coulomb slider, eq. 1) against rigid-body mechanics of a
//! solid sphere (`I = 2/5 m R^2`) on a plane. Rolling resistance off, twisting off.
//!
//! Facts checked: a sliding sphere starts rolling at `t* = 2 v0 / (7 mu_s g)`
//! at `5/7 v0`; on an incline it rolls without slip at `5/7 g sin theta`
//! below `tan theta = 7/2 mu_s` and slides at `g (sin - mu_s cos)` with the
//! analytic slip ratio above it.

mod support;

use glam::DVec3;
use scree::contact::{Damping, PairCoeffs};
use scree::sim::Simulation;
use support::*;

const KN: f64 = 1.0e4;
const KS: f64 = 0.4 * KN;
const DT: f64 = 1e-5;

/// A sphere resting on the floor `z = 0` at its equilibrium overlap under
/// `gravity` (normal component `g_n`), with velocity `v0` along x and no spin.
fn sphere_on_floor(mu_s: f64, gravity: DVec3, v0: f64) -> Simulation {
    let c = PairCoeffs::hooke(KN, KS, 0.3).with_mu_s(mu_s);
    resting_on_floor(c, gravity, RADIUS, DENSITY, v0 * DVec3::X, DVec3::ZERO)
        .dt(DT)
        .law(hooke_law(Damping::Rd))
        .build()
}

/// Slip speed of the contact point along x: `v_x - R w_y` (zero when rolling).
fn slip(sim: &Simulation) -> f64 {
    sim.state.particles.v[0].x - RADIUS * sim.state.particles.w[0].y
}

/// A sphere launched at `v0` without spin slides with deceleration `mu_s g`
/// while friction spins it up at `5/2 mu_s g / R`; the slip `v0 - 7/2 mu_s g t`
/// vanishes at `t* = 2 v0 / (7 mu_s g)`, after which it rolls at `5/7 v0`.
/// Tolerances: 2 % on `t*` (first step with slip <= 0) and on the rolling speed.
#[test]
fn sliding_turns_into_rolling_at_five_sevenths() {
    let (mu_s, v0) = (0.3, 0.5);
    let mut sim = sphere_on_floor(mu_s, DVec3::new(0.0, 0.0, -G), v0);
    let t_star = 2.0 * v0 / (7.0 * mu_s * G);
    let mut t_roll = None;
    while sim.time() < 2.0 * t_star {
        sim.step();
        if t_roll.is_none() && slip(&sim) <= 0.0 {
            t_roll = Some(sim.time());
        }
    }
    let t_roll = t_roll.expect("never started rolling");
    let v = sim.state.particles.v[0].x;
    let (et, ev) = (rel_err(t_roll, t_star), rel_err(v, 5.0 / 7.0 * v0));
    println!(
        "slide->roll at {t_roll:.5} s vs {t_star:.5} s (err {et:.2e}); v = {v:.5} vs {:.5} (err {ev:.2e}); slip {:.2e}",
        5.0 / 7.0 * v0,
        slip(&sim)
    );
    assert!(et < 0.02, "transition at {t_roll} s, expected {t_star} s");
    assert!(ev < 0.02, "rolling speed {v}, expected {}", 5.0 / 7.0 * v0);
    // and it really rolls: the slip is a tiny fraction of the speed
    assert!(slip(&sim).abs() < 1e-3 * v, "slip {}", slip(&sim));
}

/// Mean acceleration along the slope between `t_end/2` and `t_end` on a plane
/// inclined by `theta` (gravity tilted), and the final slip ratio.
fn incline(mu_s: f64, theta: f64, t_end: f64) -> (f64, f64) {
    let gravity = G * DVec3::new(theta.sin(), 0.0, -theta.cos());
    let mut sim = sphere_on_floor(mu_s, gravity, 0.0);
    let mut v_half = None;
    while sim.time() < t_end {
        sim.step();
        if v_half.is_none() && sim.time() >= 0.5 * t_end {
            v_half = Some((sim.time(), sim.state.particles.v[0].x));
        }
    }
    let (t1, v1) = v_half.unwrap();
    let a = (sim.state.particles.v[0].x - v1) / (sim.time() - t1);
    (a, slip(&sim) / sim.state.particles.v[0].x)
}

/// Below the slip limit (`tan theta < 7/2 mu_s`, static friction
/// `2/7 m g sin theta <= mu_s m g cos theta`) the sphere rolls without
/// slipping with `a = 5/7 g sin theta`. Tolerance 2 % on `a`; slip ratio
/// `(v - w R)/v` below 1e-3.
#[test]
fn incline_rolls_without_slip_below_limit() {
    let mu_s = 0.3;
    for deg in [15.0f64, 40.0] {
        let th = deg.to_radians();
        assert!(th.tan() < 3.5 * mu_s);
        let (a, slip_ratio) = incline(mu_s, th, 0.05);
        let a_th = 5.0 / 7.0 * G * th.sin();
        let err = rel_err(a, a_th);
        println!(
            "roll {deg} deg: a = {a:.5} vs {a_th:.5} (err {err:.2e}), slip ratio {slip_ratio:.2e}"
        );
        assert!(err < 0.02, "{deg} deg: a = {a}, expected {a_th}");
        assert!(
            slip_ratio.abs() < 1e-3,
            "{deg} deg: slip ratio {slip_ratio}"
        );
    }
}

/// Above the limit (`tan theta > 7/2 mu_s`) it slides with
/// `a = g (sin theta - mu_s cos theta)`. Tolerance 2 %; the slip must grow.
#[test]
fn incline_slips_above_limit() {
    let mu_s = 0.3;
    for deg in [55.0f64, 70.0] {
        let th = deg.to_radians();
        assert!(th.tan() > 3.5 * mu_s);
        let (a, slip_ratio) = incline(mu_s, th, 0.05);
        let a_th = G * (th.sin() - mu_s * th.cos());
        let err = rel_err(a, a_th);
        println!(
            "slip {deg} deg: a = {a:.5} vs {a_th:.5} (err {err:.2e}), slip ratio {slip_ratio:.3}"
        );
        assert!(err < 0.02, "{deg} deg: a = {a}, expected {a_th}");
        // analytic slip ratio: 1 - (5/2 mu cos)/(sin - mu cos)
        let s_th = 1.0 - 2.5 * mu_s * th.cos() / (th.sin() - mu_s * th.cos());
        assert!(
            (slip_ratio - s_th).abs() < 0.02,
            "slip ratio {slip_ratio} vs {s_th}"
        );
    }
}
