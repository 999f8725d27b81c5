//! Rolling resistance (eqs. 4-16) against analytic rigid-body results:
//! a sphere rolling on a floor, on a slope, the EPSD slider (eq. 16), and
//! angular-momentum conservation of the partner-torque rule (eqs. 15, 24).
//!
//! Set-up: sphere R = 10 mm, 2500 kg/m^3, Hooke k_n = 1e5 N/m, k_s = 0.8 k_n,
//! e = 0.5, dt = 1e-5 s (about 100 steps per normal period), mu_s = 0.5.
//!
//! Facts checked: CDT decelerates a rolling sphere at `5/7 mu_r g` and stops
//! it at the analytic distance and time; EPSD stops it at the same distance
//! and holds it; without resistance it keeps rolling; on a slope both hold
//! below `tan theta = mu_r` and roll at `5/7 g (sin - mu_r cos)` above; the
//! EPSD slider's elastic loading, limit, spring reset (eq. 16) and elastic
//! unloading; SSR and objective conserve angular momentum, RSR does not.

mod support;

use glam::DVec3;
use scree::contact::{self, Bending, Damping, Geometry, History, NormalModel, PairCoeffs, Rolling};
use scree::sim::Simulation;
use support::*;

const R: f64 = 0.01;
const RHO: f64 = 2500.0;
const DT: f64 = 1e-5;
const MU_R: f64 = 0.1;

fn floor_law(rolling: Rolling) -> scree::contact::ContactLaw {
    law(NormalModel::Hooke, Damping::Rd, rolling, Bending::Ssr, true)
}

/// Rolls at `v0` (no slip) in +x; returns (x at first v.x <= 0 or at the
/// end, time of that, simulation, v.x and |w| sampled every step).
fn roll(rolling: Rolling, v0: f64, t_end: f64) -> (f64, f64, Simulation, Vec<f64>, Vec<f64>) {
    let c = hooke(1e5, 0.5, 0.5, MU_R, 0.1, 1.5);
    let mut sim = resting_on_floor(
        c,
        DVec3::new(0.0, 0.0, -G),
        R,
        RHO,
        v0 * DVec3::X,
        (v0 / R) * DVec3::Y,
    )
    .law(floor_law(rolling))
    .dt(DT)
    .build();
    let mut stop = None;
    let mut speeds = Vec::new();
    let mut spins = Vec::new();
    let n = (t_end / DT).round() as usize;
    for _ in 0..n {
        sim.step();
        let v = sim.state.particles.v[0].x;
        speeds.push(v);
        spins.push(sim.state.particles.w[0].length());
        if stop.is_none() && v <= 0.0 {
            stop = Some((sim.state.particles.x[0].x, sim.time()));
        }
    }
    let (x, t) = stop.unwrap_or((sim.state.particles.x[0].x, sim.time()));
    (x, t, sim, speeds, spins)
}

/// CDT: a constant torque `mu_r R F_n` (R_r = R on a wall, F_n = m g) on a
/// rolling sphere, with `m a = -f`, `I a / R = f R - mu_r R m g`, `I = 0.4 m R^2`,
/// gives `a = -(5/7) mu_r g`; it stops after `d = v0^2 / (2 (5/7) mu_r g)` at
/// `t = v0 / ((5/7) mu_r g)`. Tolerance 2 % (deceleration measured between
/// 0.02 s and 0.10 s, away from the start and the stop).
#[test]
fn cdt_rolling_stops_at_analytic_distance() {
    let v0 = 0.1;
    let a = 5.0 / 7.0 * MU_R * G;
    let (x, t, _sim, v, _) = roll(Rolling::Cdt, v0, 0.2);
    let (i1, i2) = (2000, 10000);
    let a_meas = (v[i1] - v[i2]) / ((i2 - i1) as f64 * DT);
    eprintln!(
        "cdt: a {a_meas:.5} vs {a:.5} ({:.2e}), stop x {x:.6} vs {:.6} ({:.2e}), t {t:.4} vs {:.4}",
        rel_err(a_meas, a),
        v0 * v0 / (2.0 * a),
        rel_err(x, v0 * v0 / (2.0 * a)),
        v0 / a
    );
    assert!(rel_err(a_meas, a) < 0.02);
    assert!(rel_err(x, v0 * v0 / (2.0 * a)) < 0.02);
    assert!(rel_err(t, v0 / a) < 0.02);
}

/// EPSD: at full mobilisation the torque is the same `mu_r R F_n` (eq. 13 read
/// as a torque limit), so the stop distance is CDT's (2 %); then the spring
/// holds it and the dashpot (eta_r = 1.5, over-critical on the rolling mode
/// `1.4 m R^2`) settles it: |w| < 1e-6 rad/s from 0.05 s after the stop to
/// the end (0.3 s).
#[test]
fn epsd_rolling_stops_and_stays() {
    let v0 = 0.1;
    let a = 5.0 / 7.0 * MU_R * G;
    let (x, t, sim, _v, w) = roll(Rolling::Epsd, v0, 0.3);
    let d = v0 * v0 / (2.0 * a);
    eprintln!(
        "epsd: stop x {x:.6} vs {d:.6} ({:.2e}), t {t:.4}",
        rel_err(x, d)
    );
    assert!(rel_err(x, d) < 0.02);
    let i0 = ((t + 0.05) / DT) as usize;
    let wmax = w[i0..].iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "epsd: max |w| after t_stop + 0.05 s: {wmax:.3e}; final x {}",
        sim.state.particles.x[0].x
    );
    assert!(wmax < 1e-6, "{wmax}");
}

/// No rolling resistance: a rolling sphere (no slip, no dissipation at the
/// contact) keeps its speed: |v - v0| / v0 < 1e-6 after 0.2 s.
#[test]
fn no_rolling_resistance_keeps_rolling() {
    let v0 = 0.1;
    let (_, _, sim, _, _) = roll(Rolling::None, v0, 0.2);
    let v = sim.state.particles.v[0].x;
    eprintln!("none: v {v:.9} ({:.2e})", rel_err(v, v0));
    assert!(rel_err(v, v0) < 1e-6);
}

/// A sphere released at rest on a slope (gravity tilted by theta about y,
/// high mu_s = 0.8). A rolling torque up to `mu_r R m g cos(theta)` holds it
/// iff the friction's torque `R m g sin(theta)` fits: `tan(theta) <= mu_r`.
/// Below (tan = 0.5 mu_r): EPSD holds it (displacement < 1e-6 m, speed
/// < 1e-6 m/s after 0.3 s); CDT holds it up to its switch-off creep (it is
/// off below `|w| = 1e-3 rad/s`): displacement < 1e-5 m. Above (tan = 2 mu_r):
/// both roll with `a = (5/7) g (sin - mu_r cos)`, 2 %.
#[test]
fn slope_holds_below_mu_r_rolls_above() {
    for rolling in [Rolling::Cdt, Rolling::Epsd] {
        for (tan, holds) in [(0.5 * MU_R, true), (2.0 * MU_R, false)] {
            let th = f64::atan(tan);
            let gv = G * DVec3::new(th.sin(), 0.0, -th.cos());
            let c = hooke(1e5, 0.5, 0.8, MU_R, 0.1, 1.5);
            let mut sim = resting_on_floor(c, gv, R, RHO, DVec3::ZERO, DVec3::ZERO)
                .law(floor_law(rolling))
                .dt(DT)
                .build();
            let mut v_half = 0.0;
            while sim.time() < 0.3 - 0.5 * DT {
                sim.step();
                if (sim.time() - 0.1).abs() < 0.5 * DT {
                    v_half = sim.state.particles.v[0].x;
                }
            }
            let (x, v) = (sim.state.particles.x[0].x, sim.state.particles.v[0].x);
            eprintln!("{rolling:?} tan {tan}: x {x:.3e} v {v:.3e}");
            if holds {
                let lim = if rolling == Rolling::Epsd { 1e-6 } else { 1e-5 };
                assert!(x.abs() < lim, "{rolling:?}: moved {x}");
                if rolling == Rolling::Epsd {
                    assert!(v.abs() < 1e-6);
                }
            } else {
                let a = 5.0 / 7.0 * G * (th.sin() - MU_R * th.cos());
                let a_meas = (v - v_half) / 0.2;
                eprintln!("  a {a_meas:.5} vs {a:.5} ({:.2e})", rel_err(a_meas, a));
                assert!(rel_err(a_meas, a) < 0.02);
            }
        }
    }
}

/// EPSD slider (eqs. 13, 16) on a wall contact, constant `V_b` until past
/// the limit, then reversed:
/// - loading: `b = V_b t`, `F_b = -(k_r b + nu_r V_b)`;
/// - at the limit: `|T_i| = mu_r R_r |F_n|` and the spring is reset to carry
///   it alone, `b = -F_b / k_r` (eq. 16), with `F_b = (T_i x r_i)/|r_i|^2`;
/// - reversed rotation: elastic unloading, `|T|` falls by `k_r R |V_b| dt`
///   per step (slope `k_r * lever`), after the Taylor update's (eq. 11)
///   3-step transient at the velocity jump.
///
/// Exact arithmetic up to round-off: tolerance 1e-9 relative on torques and
/// on `b`, 1e-6 on the unloading step (a difference of nearly equal torques).
/// Run for a wall (lever R, R_r = R) and for a particle pair with the
/// objective form (lever R_r = R/2) and SSR (lever R_i, limit at R_r).
#[test]
fn epsd_slider_limit_and_elastic_unloading() {
    let (r, m, dt) = (0.01, 0.01, 1e-5);
    let i = 0.4 * m * r * r;
    let (kn, kr, eta) = (1e5, 2e4, 0.2);
    let d = 1e-5;
    let w0 = 0.1; // damping alone (nu_r |V_b| lever <= 1e-4 N m) stays below the limits
    for (wall, mode) in [
        (true, Bending::Ssr),
        (false, Bending::Objective),
        (false, Bending::Ssr),
    ] {
        let mut c = PairCoeffs::hooke(kn, 8e4, 0.5);
        (c.mu_r, c.eta_r, c.kr) = (0.05, eta, Some(kr));
        let l = law(NormalModel::Hooke, Damping::Rd, Rolling::Epsd, mode, false);
        let n = -DVec3::Z;
        let geom = |w: DVec3| {
            if wall {
                Geometry::wall(
                    (n, d),
                    (r, m, i, DVec3::ZERO, w),
                    (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO),
                )
            } else {
                // j spins opposite: SSR V_b = 2 R w x n, objective R_r 2 w x n; no slip
                Geometry::particles(n, d, (r, m, i, DVec3::ZERO, w), (r, m, i, DVec3::ZERO, -w))
            }
        };
        let g0 = geom(w0 * DVec3::Y);
        let limit = c.mu_r * g0.r_roll * kn * d;
        let lever = if mode == Bending::Objective {
            g0.r_roll
        } else {
            r
        };
        let nu = 2.0 * eta * (kr * g0.m_roll).sqrt();
        let vb = scree::contact::bending::bending_velocity(
            mode, g0.w_i, g0.r_i, g0.w_j, g0.r_j, n, g0.r_roll,
        );
        let arm = |t: DVec3| t.cross(lever * n) / (lever * lever); // F_b from T_i (lever n x F_b = T)
        let mut h = History::default();
        // loading, elastic
        let mut k = 0;
        let mut t_prev = 0.0;
        loop {
            k += 1;
            let o = contact::evaluate(l, &c, &g0, &mut h, dt);
            let t = o.torque_i.length();
            if (t - limit).abs() <= 1e-9 * limit {
                // eq. 16
                let fb = arm(o.torque_i);
                assert!(
                    (h.b + fb / kr).length() <= 1e-9 * h.b.length(),
                    "b = -F_b/k_r"
                );
                assert!(k > 20, "an elastic phase came first");
                break;
            }
            // elastic: F_b = -(k_r V_b k dt + nu V_b)
            let want = lever * (kr * vb.length() * k as f64 * dt + nu * vb.length());
            assert!(rel_err(t, want) < 1e-9, "step {k}: {t} vs {want}");
            assert!(t > t_prev && t < limit);
            t_prev = t;
            assert!(k < 100_000);
        }
        // past the limit: torque stays at the limit, spring stays reset
        for _ in 0..200 {
            let o = contact::evaluate(l, &c, &g0, &mut h, dt);
            assert!(rel_err(o.torque_i.length(), limit) < 1e-9);
            assert!((h.b + arm(o.torque_i) / kr).length() <= 1e-9 * h.b.length());
            assert!(o.torque_i.dot(g0.w_i) < 0.0, "opposes the spin");
        }
        // reverse: elastic unloading at slope k_r * lever per unit of b
        let g1 = geom(-w0 * DVec3::Y);
        let mut ts = Vec::new();
        for _ in 0..40 {
            let o = contact::evaluate(l, &c, &g1, &mut h, dt);
            ts.push(o.torque_i.dot(DVec3::Y)); // signed component along the torque axis (y)
        }
        let step = kr * lever * vb.length() * dt;
        for k in 4..ts.len() {
            let slope = (ts[k] - ts[k - 1]).abs();
            assert!(rel_err(slope, step) < 1e-6, "step {k}: {slope} vs {step}");
            assert!(ts[k].abs() < limit, "unloading is elastic");
        }
        eprintln!(
            "{mode:?} wall={wall}: limit {limit:.3e} reached after {k} steps, unload step {step:.3e}"
        );
    }
}

/// Angular momentum (orbital + spin, about the origin) of two equal spheres
/// colliding off-centre with different spins, no walls, no gravity, sliding
/// friction off (mu_s = 0, see below), EPSD rolling + twisting on.
/// SSR (`T_j = r_j x F_b = -T_i` for equal radii) and objective (`T_j = -T_i`)
/// conserve it: |dL| < 1e-12 of the spin angular momentum exchanged;
/// RSR (`T_j = r_j x (-F_b) = +T_i`) does not: |dL| > 10 % of it.
///
/// Sliding is off because `r_i = R n`, `r_j = -R n` overlap by d: the
/// tangential force's torques plus its orbital moment leave `d n x F_t`,
/// an O(d/R) drift independent of the bending kinematics (printed, not asserted).
#[test]
fn angular_momentum_pp() {
    let r = 0.01;
    let run = |mode: Bending, mu_s: f64| {
        let mut c = hooke(1e5, 0.5, mu_s, 0.3, 0.3, 1.5);
        c.kr = None;
        let l = law(NormalModel::Hooke, Damping::Rd, Rolling::Epsd, mode, true);
        let sim = SimBuilder::new()
            .dt(DT)
            .no_gravity()
            .skin(1e-3)
            .law(l)
            .coeffs(c)
            .sphere(
                DVec3::new(-0.0101, 0.0, 0.0),
                DVec3::new(0.4, 0.05, 0.0),
                DVec3::new(30.0, -20.0, 10.0),
                r,
                RHO,
            )
            .sphere(
                DVec3::new(0.0101, 0.003, 0.001),
                DVec3::new(-0.4, 0.0, 0.03),
                DVec3::new(-10.0, 25.0, -40.0),
                r,
                RHO,
            )
            .build();
        let l0 = sim.state.particles.angular_momentum();
        let w0 = sim.state.particles.w[0];
        let imp = run_impact(sim, 100_000);
        let p = &imp.sim.state.particles;
        let dl = (p.angular_momentum() - l0).length();
        let dspin = (p.w[0] - w0).length() * p.inertia[0];
        (dl, dspin, imp.steps)
    };
    for mode in [Bending::Ssr, Bending::Objective, Bending::Rsr] {
        let (dl, dspin, steps) = run(mode, 0.0);
        let (dl_s, _, _) = run(mode, 0.5);
        eprintln!(
            "{mode:?}: |dL| {dl:.3e}, spin exchanged {dspin:.3e} ({steps} steps in contact); with mu_s 0.5: |dL| {dl_s:.3e}"
        );
        assert!(dspin > 1e-9, "bending/twisting torques acted");
        if mode == Bending::Rsr {
            assert!(dl > 0.1 * dspin);
        } else {
            assert!(dl < 1e-12 * dspin.max(1e-12), "{mode:?}: {dl} vs {dspin}");
        }
    }
}
