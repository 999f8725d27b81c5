//! Normal contact law against the closed forms of the linear spring-dashpot
//! (spec "Normal force", eqs. 2, 25-27).
//!
//! For a head-on impact without gravity the normal overlap `d` obeys
//! `m* d'' + nu_n d' + k_n d = 0` while `d > 0`, with `nu_n = 2 beta sqrt(k_n m*)`:
//! a damped oscillator of natural frequency `w0 = sqrt(k_n/m*)` and damping
//! ratio `beta`. Hence
//! - RD: contact lasts half a damped period, `t_c = pi / (w0 sqrt(1 - beta^2))`,
//!   and the restitution is `exp(-pi beta / sqrt(1 - beta^2)) = e` when
//!   `beta = beta(e)` (eq. 3);
//! - NRD: damped compression until `d' = 0` at `t1 = atan(s/beta)/(w0 s)`,
//!   `s = sqrt(1 - beta^2)`, then a free elastic return of `pi/(2 w0)`, giving
//!   `e_NRD = exp(-beta/s atan(s/beta))`.

//!
//! Facts checked: RD restitution and contact time (pair and wall), NRD
//! restitution and contact time against the closed form, the spec's worked
//! value `beta(0.02) = 0.779`, `e_NRD = 0.43`, and the rest overlap
//! `m g / k_n` with the wall carrying the weight.

mod support;

use glam::DVec3;
use scree::contact::damping::{beta_from_restitution, nrd_restitution};
use scree::contact::{Damping, PairCoeffs};
use std::f64::consts::PI;
use support::*;

const KN: f64 = 1.0e4;
/// Approach speed (m/s), relative.
const V_APPROACH: f64 = 0.2;
/// Time steps per contact duration. The dashpot sees the half-step velocity
/// (velocity Verlet), a lag of dt/2 that biases the restitution to first order
/// in `w0 dt`; the bias is strongest at high damping (e = 0.02: measured
/// 9.4e-3 at t_c/2000, 4.7e-3 at t_c/4000), so use t_c/5000 (about 3.8e-3).
const STEPS_PER_CONTACT: f64 = 5000.0;

/// RD contact duration `t_c = pi / (w0 sqrt(1 - beta^2))`, `w0 = sqrt(k_n/m*)`.
fn t_contact_rd(kn: f64, m_eff: f64, beta: f64) -> f64 {
    PI / ((kn / m_eff).sqrt() * (1.0 - beta * beta).sqrt())
}

/// NRD contact duration `atan(s/beta)/(w0 s) + pi/(2 w0)`, `s = sqrt(1 - beta^2)`.
fn t_contact_nrd(kn: f64, m_eff: f64, beta: f64) -> f64 {
    let w0 = (kn / m_eff).sqrt();
    let s = (1.0 - beta * beta).sqrt();
    (s / beta).atan() / (w0 * s) + PI / (2.0 * w0)
}

/// Restitution and contact time of one head-on impact.
struct Normal {
    restitution: f64,
    contact_time: f64,
    dt: f64,
}

/// Where a head-on impact happens, and its effective mass `m*`.
#[derive(Clone, Copy, Debug)]
enum Setup {
    /// Two equal spheres (ids 0, 1) on the x axis, 0.01 R apart, closing at
    /// `V_APPROACH`: `m* = m/2`.
    Pair,
    /// One sphere 0.01 R above the plane `z = 0`, approaching at
    /// `V_APPROACH`: `m* = m`.
    Wall,
}

impl Setup {
    fn m_eff(self) -> f64 {
        let m = sphere_mass(RADIUS, DENSITY);
        match self {
            Setup::Pair => 0.5 * m,
            Setup::Wall => m,
        }
    }
}

/// Runs one head-on impact (no gravity, no friction) to its end, at
/// `STEPS_PER_CONTACT` steps per RD contact time.
fn head_on(setup: Setup, damping: Damping, e: f64) -> Normal {
    let beta = beta_from_restitution(e);
    let dt = t_contact_rd(KN, setup.m_eff(), beta) / STEPS_PER_CONTACT;
    let (builder, n) = match setup {
        Setup::Pair => (
            ImpactBuilder::head_on(RADIUS, DENSITY).velocity(0.5 * V_APPROACH * DVec3::X),
            DVec3::X,
        ),
        Setup::Wall => (
            ImpactBuilder::on_floor(RADIUS, DENSITY).velocity(-V_APPROACH * DVec3::Z),
            -DVec3::Z,
        ),
    };
    let imp = builder
        .gap(0.01 * RADIUS)
        .skin(0.1 * RADIUS)
        .dt(dt)
        .law(hooke_law(damping))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, e))
        .run_impact(1_000_000);
    // normal velocity of approach (positive), before and after
    let v_in = imp.v_before.dot(n);
    assert!(v_in > 0.0);
    Normal {
        restitution: -imp.v.dot(n) / v_in,
        contact_time: imp.t_c,
        dt,
    }
}

const RESTITUTIONS: [f64; 3] = [0.02, 0.5, 0.9];

/// RD against [`t_contact_rd`] and `e`, every restitution of the table.
fn assert_rd(setup: Setup) {
    for e in RESTITUTIONS {
        let imp = head_on(setup, Damping::Rd, e);
        let tc = t_contact_rd(KN, setup.m_eff(), beta_from_restitution(e));
        let (er, et) = (rel_err(imp.restitution, e), rel_err(imp.contact_time, tc));
        println!(
            "{setup:?} RD e={e}: e_meas={:.6} (err {er:.2e}), t_c={:.6e} vs {tc:.6e} (err {et:.2e}, dt={:.2e})",
            imp.restitution, imp.contact_time, imp.dt
        );
        assert!(
            er < 0.01,
            "{setup:?} e={e}: restitution {} (err {er:e})",
            imp.restitution
        );
        assert!(
            et < 0.01,
            "{setup:?} e={e}: contact time {} vs {tc} (err {et:e})",
            imp.contact_time
        );
    }
}

/// RD: measured restitution = e, contact time = `pi / (w0 sqrt(1 - beta^2))`,
/// `w0 = sqrt(k_n / m*)`, `m* = m/2` for two equal spheres.
/// Tolerance: 1 % on both (observed errors are O(dt/t_c) = O(1e-3)).
#[test]
fn rd_restitution_and_contact_time_pair() {
    assert_rd(Setup::Pair);
}

/// Same as [`rd_restitution_and_contact_time_pair`] against a static plane,
/// where `m* = m`. Tolerance 1 %.
#[test]
fn rd_restitution_and_contact_time_wall() {
    assert_rd(Setup::Wall);
}

/// NRD: measured restitution = `nrd_restitution(beta(e))`
/// `= exp(-beta/s atan(s/beta))`, `s = sqrt(1 - beta^2)`, and contact time
/// `atan(s/beta)/(w0 s) + pi/(2 w0)`. Tolerance 1 % on both, pair and wall.
#[test]
fn nrd_restitution_closed_form() {
    for e in RESTITUTIONS {
        let beta = beta_from_restitution(e);
        let e_nrd = nrd_restitution(beta);
        for setup in [Setup::Pair, Setup::Wall] {
            let imp = head_on(setup, Damping::Nrd, e);
            let tc = t_contact_nrd(KN, setup.m_eff(), beta);
            let (er, et) = (
                rel_err(imp.restitution, e_nrd),
                rel_err(imp.contact_time, tc),
            );
            println!(
                "{setup:?} NRD e={e}: e_meas={:.6} vs {e_nrd:.6} (err {er:.2e}), t_c err {et:.2e}",
                imp.restitution
            );
            assert!(
                er < 0.01,
                "{setup:?} e={e}: NRD restitution {} vs {e_nrd}",
                imp.restitution
            );
            assert!(
                et < 0.01,
                "{setup:?} e={e}: NRD contact time {} vs {tc}",
                imp.contact_time
            );
        }
    }
    // the spec's worked value: e = 0.02 gives beta = 0.779 and e_NRD = 0.43
    let beta = beta_from_restitution(0.02);
    assert!((beta - 0.779).abs() < 1e-3, "beta(0.02) = {beta}");
    assert!((nrd_restitution(beta) - 0.43).abs() < 5e-3);
}

/// A sphere dropped on a plane comes to rest with the spring carrying its
/// weight: overlap `d = m g / k_n`. Tolerance 0.5 % (the discrete equilibrium
/// is exact; the residual is the decayed bounce, e^-25 after 50 ms).
#[test]
fn sphere_rests_at_weight_overlap() {
    let m = sphere_mass(RADIUS, DENSITY);
    let e = 0.3;
    let x = DVec3::new(0.0, 0.0, RADIUS + 1e-4);
    let mut sim = SimBuilder::new()
        .skin(0.1 * RADIUS)
        .law(hooke_law(Damping::Rd))
        .coeffs(PairCoeffs::hooke(KN, 0.4 * KN, e).with_mu_s(0.5))
        .sphere(x, DVec3::ZERO, DVec3::ZERO, RADIUS, DENSITY)
        .floor()
        .build();
    while sim.time() < 0.05 {
        sim.step();
    }
    let d = RADIUS - sim.state.particles.x[0].z;
    let d_eq = m * G / KN;
    let err = rel_err(d, d_eq);
    println!("rest overlap {d:e} vs m g/k_n = {d_eq:e} (err {err:.2e})");
    assert!(err < 0.005, "rest overlap {d} vs {d_eq}");
    // the wall carries the weight
    assert!(rel_err(sim.last.wall_force[0].z, -m * G) < 0.005);
}
