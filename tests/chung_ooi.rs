//! Chung & Ooi (2011), Granular Matter 13:643-656: the eight single-contact
//! benchmark tests, with Hertz-Mindlin (`NormalModel::Hertz`) and, where the
//! analytic answer is law-independent, the linear law. Expected values:
//! `/work/shared/notes/verification.md` and the rigid-body impulse analysis
//! quoted with each test. A "rigid plane" is a wall whose coefficients carry
//! the sphere's own `E* = E/(1-nu^2)`, `G* = E/(2(2-nu)(1+nu))`.
//! Time step: about 1/1000 .. 1/2000 of the Hertz contact time.
//!
//! Facts checked: tests 1-2 (Hertz `d_max`, `F_max`, `t_c` of sphere-sphere
//! and sphere-plane impacts, the tabulated values, restitution 1), test 3
//! (restitution in = out, linear and Hertz), tests 4-6 and 8 (oblique and
//! spinning impacts against the rigid-body impulse analysis, sliding and
//! sticking branches), test 7 (RSR leaves opposite spins alone, SSR and
//! objective brake them at the rolling limit), and that oblique impacts on
//! a plane never gain kinetic energy.

mod support;

use glam::DVec3;
use scree::contact::{Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use support::*;

fn hertz_law(rolling: Rolling, bending: Bending) -> ContactLaw {
    law(NormalModel::Hertz, Damping::Rd, rolling, bending, false)
}

/// Contact time of a Hertz impact (for choosing dt).
fn tc(m_eff: f64, r_eff: f64, e_star: f64, v: f64) -> f64 {
    hertz_impact(m_eff, r_eff, e_star, v).2
}

/// Asserts one Hertz impact `o` against the closed forms `want` (`d_max`,
/// `F_max`, `t_c`, 1 %), the closed forms against Chung & Ooi's tabulated
/// values `tab` (their 3-digit rounding, 0.5 %), and the restitution `e`
/// against 1 (1e-3).
fn assert_hertz_impact(
    case: &str,
    o: &Impact,
    want: (f64, f64, f64),
    tab: (f64, f64, f64),
    e: f64,
) {
    let (d, f, t) = want;
    eprintln!(
        "{case}: d {:.4e} ({:.1e}) F {:.4e} ({:.1e}) t_c {:.4e} ({:.1e}) e {e:.6}",
        o.d_max,
        rel_err(o.d_max, d),
        o.f_max,
        rel_err(o.f_max, f),
        o.t_c,
        rel_err(o.t_c, t)
    );
    assert!(
        rel_err(d, tab.0) < 5e-3,
        "{case}: analytic d_max {d} vs {}",
        tab.0
    );
    assert!(
        rel_err(f, tab.1) < 5e-3,
        "{case}: analytic F_max {f} vs {}",
        tab.1
    );
    assert!(
        rel_err(t, tab.2) < 5e-3,
        "{case}: analytic t_c {t} vs {}",
        tab.2
    );
    assert!(
        rel_err(o.d_max, d) < 0.01,
        "{case}: d_max {} vs {d}",
        o.d_max
    );
    assert!(
        rel_err(o.f_max, f) < 0.01,
        "{case}: F_max {} vs {f}",
        o.f_max
    );
    assert!(rel_err(o.t_c, t) < 0.01, "{case}: t_c {} vs {t}", o.t_c);
    assert!((e - 1.0).abs() < 1e-3, "{case}: restitution {e}");
}

/// Test 1: normal impact of two equal spheres, R = 10 mm, +-10 m/s (20 m/s
/// relative), e = 1. Hertz: `d_max`, `F_max`, `t_c` (formulas in
/// `support::hertz_impact`) within 1 % of the analytic values, which in turn
/// match the tabulated ones (glass 274 um, 10.7 kN, 40.3 us; limestone 368 um,
/// 7.11 kN, 54.2 us) within their 3-digit rounding (0.5 %). Restitution 1
/// within 1e-3 (no damping; the only error is the step at separation).
#[test]
fn test1_normal_impact_two_spheres() {
    let r = 0.01;
    for (name, m, tab) in [
        ("glass", GLASS, (274e-6, 10.7e3, 40.3e-6)),
        ("limestone", LIMESTONE, (368e-6, 7.11e3, 54.2e-6)),
    ] {
        let c = hertz_pp(m, 1.0, 0.0);
        let ms = 0.5 * sphere_mass(r, m.rho);
        let want = hertz_impact(ms, 0.5 * r, c.e_star, 20.0);
        let o = ImpactBuilder::head_on(r, m.rho)
            .velocity(10.0 * DVec3::X)
            .law(hertz_law(Rolling::None, Bending::Ssr))
            .coeffs(c)
            .dt(want.2 / 2000.0)
            .run_impact(10_000);
        let e = -o.v.x / 20.0;
        assert_hertz_impact(&format!("test1 {name}"), &o, want, tab, e);
    }
}

/// Test 2: normal impact of a sphere (R = 0.1 m, 0.2 m/s) on a rigid plane,
/// mu = 0, e = 1: Al alloy 49.7 um, 11.4 kN, 732 us; Mg alloy 52.1 um,
/// 7.23 kN, 767 us. Same tolerances as test 1.
#[test]
fn test2_normal_impact_on_plane() {
    let r = 0.1;
    for (name, m, tab) in [
        ("Al alloy", AL_ALLOY, (49.7e-6, 11.4e3, 732e-6)),
        ("Mg alloy", MG_ALLOY, (52.1e-6, 7.23e3, 767e-6)),
    ] {
        let c = hertz_rigid_wall(m, 1.0, 0.0);
        let want = hertz_impact(sphere_mass(r, m.rho), r, c.e_star, 0.2);
        let o = ImpactBuilder::on_floor(r, m.rho)
            .velocity(-0.2 * DVec3::Z)
            .law(hertz_law(Rolling::None, Bending::Ssr))
            .coeffs(c)
            .dt(want.2 / 2000.0)
            .run_impact(10_000);
        let e = o.v.z / 0.2;
        assert_hertz_impact(&format!("test2 {name}"), &o, want, tab, e);
    }
}

/// Normal restitution of a sphere (R = 2.5 mm, 3.9 m/s) on a rigid plane.
fn restitution(normal: NormalModel, damping: Damping, m: Material, e_in: f64) -> f64 {
    let r = 2.5e-3;
    let ms = sphere_mass(r, m.rho);
    let mut c = hertz_rigid_wall(m, e_in, 0.0);
    let t = tc(ms, r, c.e_star, 3.9);
    if normal == NormalModel::Hooke {
        // a linear spring with the same contact time: pi sqrt(m/k) = t_c
        let kn = ms * (std::f64::consts::PI / t).powi(2);
        c = PairCoeffs::hooke(kn, 0.8 * kn, e_in);
    }
    let l = law(normal, damping, Rolling::None, Bending::Ssr, false);
    let o = ImpactBuilder::on_floor(r, m.rho)
        .velocity(-3.9 * DVec3::Z)
        .law(l)
        .coeffs(c)
        .dt(t / 2000.0)
        .run_impact(20_000);
    o.v.z / 3.9
}

/// Test 3, linear law: with returning damping (eq. 26) the restitution is e
/// exactly in theory (contact ends at d = 0): |e_out - e_in| < 2e-3.
#[test]
fn test3_restitution_linear() {
    for m in [AL_OXIDE, CAST_IRON] {
        for e_in in [0.2, 0.4, 0.6, 0.8, 1.0] {
            let e = restitution(NormalModel::Hooke, Damping::Rd, m, e_in);
            eprintln!("test3 hooke E={:.0e} e_in {e_in}: e_out {e:.5}", m.e);
            assert!((e - e_in).abs() < 2e-3);
        }
    }
}

/// Test 3, Hertz: Chung & Ooi's check is that the code returns the input
/// restitution, e_out = e_in (tolerance 1 %), for e_in 0.2 .. 1.0.
/// (Measured: |e_out - e_in| <= 1e-4 for both materials.)
#[test]
fn test3_restitution_hertz() {
    let mut worst = 0.0f64;
    for m in [AL_OXIDE, CAST_IRON] {
        for e_in in [0.2, 0.4, 0.6, 0.8, 1.0] {
            let e = restitution(NormalModel::Hertz, Damping::Rd, m, e_in);
            eprintln!("test3 hertz E={:.0e} e_in {e_in}: e_out {e:.5}", m.e);
            worst = worst.max(rel_err(e, e_in));
        }
    }
    assert!(worst < 0.01, "worst relative error {worst}");
}

/// An oblique impact on a rigid plane at angle `theta` from the normal:
/// returns (contact-point tangential velocity after, v_t', R w', e_n measured).
/// Sphere moves in +x; spin about y; contact point velocity `v_x - R w_y`.
fn oblique(
    m: Material,
    r: f64,
    v_n: f64,
    v_t: f64,
    w_y: f64,
    mu: f64,
    e: f64,
) -> (f64, f64, f64, f64, Impact) {
    oblique_law(NormalModel::Hertz, m, r, v_n, v_t, w_y, mu, e)
}

/// As [`oblique`], with the normal law chosen; the linear law gets a spring
/// with the Hertz contact time (`pi sqrt(m/k_n) = t_c`), `k_s = 0.8 k_n`.
#[allow(clippy::too_many_arguments)]
fn oblique_law(
    normal: NormalModel,
    m: Material,
    r: f64,
    v_n: f64,
    v_t: f64,
    w_y: f64,
    mu: f64,
    e: f64,
) -> (f64, f64, f64, f64, Impact) {
    let mut c = hertz_rigid_wall(m, e, mu);
    let ms = sphere_mass(r, m.rho);
    let t = tc(ms, r, c.e_star, v_n);
    if normal == NormalModel::Hooke {
        let kn = ms * (std::f64::consts::PI / t).powi(2);
        c = PairCoeffs::hooke(kn, 0.8 * kn, e);
        c.mu_s = mu;
    }
    let o = ImpactBuilder::on_floor(r, m.rho)
        .velocity(DVec3::new(v_t, 0.0, -v_n))
        .spin(w_y * DVec3::Y)
        .law(law(normal, Damping::Rd, Rolling::None, Bending::Ssr, false))
        .coeffs(c)
        .dt(t / 1000.0)
        .run_impact(20_000);
    (o.v.x - r * o.w.y, o.v.x, r * o.w.y, o.v.z / v_n, o)
}

/// Test 4: oblique impacts, R = 2.5 mm, |v| = 3.9 m/s, mu = 0.092, e = 0.98.
/// Rigid-body impulse analysis: the contact slides throughout iff
/// `tan(theta) > 3.5 mu (1+e)` (theta = 32.5 deg); then the tangential
/// impulse is `mu (1+e) m v_n`, so `R w' = 2.5 mu (1+e) v_n` and
/// `v_t' = v_t - mu (1+e) v_n`. Asserted within 1.5 % (the measured normal
/// restitution of the Hertz dashpot differs from e by < 1 %) for
/// theta = 40 .. 85 deg. Below the threshold (10, 20 deg) the spin is well
/// under the sliding value (< 0.85 of it): the contact sticks.
#[test]
fn test4_oblique_impact_angles() {
    let (r, v, mu, e): (f64, f64, f64, f64) = (2.5e-3, 3.9, 0.092, 0.98);
    let th_c = (3.5 * mu * (1.0 + e)).atan().to_degrees();
    assert!((th_c - 32.5).abs() < 0.1, "{th_c}");
    for m in [AL_OXIDE, AL_ALLOY_033] {
        for deg in [10.0, 20.0, 40.0, 50.0, 60.0, 70.0, 85.0] {
            let th = f64::to_radians(deg);
            let (v_n, v_t) = (v * th.cos(), v * th.sin());
            let (_, vt1, rw, en, _) = oblique(m, r, v_n, v_t, 0.0, mu, e);
            let rw_slide = 2.5 * mu * (1.0 + e) * v_n;
            let vt_slide = v_t - mu * (1.0 + e) * v_n;
            eprintln!(
                "test4 E={:.0e} {deg} deg: Rw {rw:.5} / sliding {rw_slide:.5} = {:.4}; v_t' {vt1:.5} vs {vt_slide:.5}; e_n {en:.4}",
                m.e,
                rw / rw_slide
            );
            if deg > th_c {
                assert!(rel_err(rw, rw_slide) < 0.015);
                assert!(rel_err(vt1, vt_slide) < 0.015);
            } else {
                assert!(rw < 0.85 * rw_slide && rw > 0.0);
            }
        }
    }
}

/// Test 5: fixed v_n = 5 m/s, v_t = 0.1 .. 21 m/s, mu = 0.3, e = 1, R = 10 mm.
/// Normalised angles `Psi_1 = v_t / (mu v_n)`, `Psi_2 = v_cp' / (mu v_n)`
/// (contact-point tangential velocity after impact). Sliding branch
/// (`Psi_1 > 3.5 (1+e) = 7`): `Psi_2 = Psi_1 - 7` and normalised spin
/// `R w' / (mu v_n) = 5`, tolerance 0.1 on Psi_2 and 1.5 % on the spin.
/// Sticking branch (Psi_1 < 7): `|Psi_2| <= Psi_1` (no tangential energy
/// gain at the contact point) and the spin is under 5.
#[test]
fn test5_fixed_normal_varying_tangential() {
    let (r, v_n, mu) = (0.01, 5.0, 0.3);
    for m in [STEEL, POLYETHYLENE] {
        for v_t in [0.1, 1.0, 5.0, 9.0, 12.0, 15.0, 21.0] {
            let (vcp, _, rw, _, _) = oblique(m, r, v_n, v_t, 0.0, mu, 1.0);
            let (p1, p2, s) = (v_t / (mu * v_n), vcp / (mu * v_n), rw / (mu * v_n));
            eprintln!("test5 E={:.0e} Psi1 {p1:.3}: Psi2 {p2:.4} spin {s:.4}", m.e);
            if p1 > 7.0 {
                assert!((p2 - (p1 - 7.0)).abs() < 0.1);
                assert!(rel_err(s, 5.0) < 0.015);
            } else {
                assert!(p2.abs() <= p1 * (1.0 + 1e-6));
                assert!(s < 5.0);
            }
        }
    }
}

/// Test 6: a sphere spinning at w0 (about y) dropped on a rigid plane
/// (R = 0.1 m, v_n = 0.2 m/s, mu = 0.4, e = 0.5). Contact-point tangential
/// COR `beta = -v_cp' / (R w0)`... with `v_cp = v_x - R w_y` the initial
/// contact-point velocity is `-R w0`, so `beta = v_cp' / (R w0)` here.
/// Sliding throughout (w0 > 3.5 mu (1+e) v_n / R = 4.2 rad/s):
/// `beta = 3.5 mu (1+e) v_n / (R w0) - 1`, tolerance 0.01 absolute.
/// The result is law-independent: checked for Hertz-Mindlin and the linear law.
#[test]
fn test6_spinning_sphere_on_plane() {
    let (r, v_n, mu, e) = (0.1, 0.2, 0.4, 0.5);
    for (normal, m) in [
        (NormalModel::Hertz, AL_ALLOY_033),
        (NormalModel::Hertz, NYLON),
        (NormalModel::Hooke, AL_ALLOY_033),
    ] {
        for w0 in [6.0, 10.0, 21.0] {
            let (vcp, _, _, en, _) = oblique_law(normal, m, r, v_n, 0.0, w0, mu, e);
            let beta = vcp / (r * w0);
            let want = 3.5 * mu * (1.0 + e) * v_n / (r * w0) - 1.0;
            eprintln!(
                "test6 {normal:?} E={:.0e} w0 {w0}: beta {beta:.4} vs {want:.4}; e_n {en:.4}",
                m.e
            );
            assert!((beta - want).abs() < 0.01);
        }
    }
}

/// Test 7: two equal spheres (R = 0.1 m, +-0.2 m/s along x) spinning +w0 and
/// -w0 about z: the surfaces move together at the contact (no slip, no
/// tangential force). EPSD rolling resistance (mu_r = 0.05):
/// - RSR: `V_b = 0`, no torque: spins unchanged (exactly);
/// - SSR (`V_b = 2 R w0`) and objective (`R w0`): the torque sits at its
///   limit `mu_r R_r F_n` (R_r = R/2) throughout, so each spin falls by
///   `mu_r R_r J / I` with `J = integral of the elastic F_n dt` (computed from
///   the overlaps, Hertz); 2 %. The spins stay opposite (`T_j = -T_i`), so
///   no slip develops.
#[test]
fn test7_opposite_spins_rsr_vs_ssr() {
    let (r, v, w0, mu_r) = (0.1, 0.2, 5.0, 0.05);
    for m in [AL_ALLOY, COPPER] {
        let mut c = hertz_pp(m, 0.5, 0.4);
        (c.mu_r, c.eta_r) = (mu_r, 0.5);
        let ms = 0.5 * sphere_mass(r, m.rho);
        let t = tc(ms, 0.5 * r, c.e_star, 2.0 * v);
        for mode in [Bending::Rsr, Bending::Ssr, Bending::Objective] {
            let mut sim = ImpactBuilder::head_on(r, m.rho)
                .velocity(v * DVec3::X)
                .spins(w0 * DVec3::Z, -w0 * DVec3::Z)
                .law(hertz_law(Rolling::Epsd, mode))
                .coeffs(c)
                .dt(t / 1000.0)
                .build();
            let mut j = 0.0;
            let mut touched = false;
            for _ in 0..20_000 {
                sim.step();
                let p = &sim.state.particles;
                let d = 2.0 * r - (p.x[1] - p.x[0]).length();
                if d > 0.0 {
                    touched = true;
                    j += 4.0 / 3.0 * c.e_star * (0.5 * r).sqrt() * d.powf(1.5) * sim.params.dt;
                } else if touched {
                    break;
                }
            }
            let p = &sim.state.particles;
            let (wi, wj) = (p.w[0], p.w[1]);
            let dw = w0 - wi.z;
            let want = mu_r * 0.5 * r * j / p.inertia[0];
            eprintln!(
                "test7 E={:.0e} {mode:?}: w_i {:.6} w_j {:.6}; dw {dw:.5} vs {want:.5}",
                m.e, wi.z, wj.z
            );
            if mode == Bending::Rsr {
                assert_eq!(wi, w0 * DVec3::Z);
                assert_eq!(wj, -w0 * DVec3::Z);
            } else {
                assert!(rel_err(dw, want) < 0.02);
                assert!(rel_err(wi.z, -wj.z) < 1e-9, "spins stay opposite");
            }
        }
    }
}

/// Test 8: a small sphere (R1 = 0.1 m, Al alloy, spinning w0 about y)
/// dropped at 0.2 m/s on a large one (R2 = 0.5 m, 1000x denser, at rest).
/// The large sphere hardly moves, so test 6's sliding result holds with
/// R = R1 (the spin's lever is the small sphere's radius) and Hertz `R*`:
/// `beta = 3.5 mu (1+e) v_n / (R1 w0) - 1`, 0.01 absolute.
#[test]
fn test8_small_sphere_on_large_sphere() {
    let (r1, r2, v_n, mu, e) = (0.1, 0.5, 0.2, 0.4, 0.5);
    for m in [AL_ALLOY_033, NYLON] {
        let c = hertz_pp(m, e, mu);
        let m1 = sphere_mass(r1, m.rho);
        let t = tc(m1, r1 * r2 / (r1 + r2), c.e_star, v_n);
        for w0 in [6.0, 21.0] {
            let dt = t / 1000.0;
            let sim = SimBuilder::new()
                .dt(dt)
                .no_gravity()
                .skin(0.05 * r1)
                .law(hertz_law(Rolling::None, Bending::Ssr))
                .coeffs(c)
                .sphere(
                    DVec3::new(0.0, 0.0, r1 + r2 + 3.0 * v_n * dt),
                    -v_n * DVec3::Z,
                    w0 * DVec3::Y,
                    r1,
                    m.rho,
                )
                .sphere(DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, r2, 1000.0 * m.rho)
                .build();
            let o = run_impact(sim, 20_000);
            // o.v is sphere 0 relative to sphere 1; the big sphere's spin is negligible
            let vcp = o.v.x - r1 * o.w.y - r2 * o.w1.y;
            let beta = vcp / (r1 * w0);
            let want = 3.5 * mu * (1.0 + e) * v_n / (r1 * w0) - 1.0;
            eprintln!("test8 E={:.0e} w0 {w0}: beta {beta:.4} vs {want:.4}", m.e);
            assert!((beta - want).abs() < 0.01);
        }
    }
}

/// Kinetic-energy gain `KE_after / KE_before - 1` of an oblique impact of
/// an Al oxide sphere (R = 2.5 mm, 3.9 m/s) on a rigid plane, mu = 0.5.
fn energy_gain(deg: f64, e: f64) -> f64 {
    let th = deg.to_radians();
    let (_, _, _, _, o) = oblique(
        AL_OXIDE,
        2.5e-3,
        3.9 * th.cos(),
        3.9 * th.sin(),
        0.0,
        0.5,
        e,
    );
    o.ke1 / o.ke0 - 1.0
}

/// No oblique impact on a plane may gain kinetic energy (the known failure:
/// +34 % at grazing incidence, mu 0.5, ~76 deg). Sweep 5 .. 89 deg, mu = 0.5,
/// e = 1 (no damping at all: the strictest case):
/// KE_after <= KE_before (1 + 1e-6).
///
/// Fails at near-normal incidence (measured +5.9e-5 at 5 deg, +5.2e-4 at
/// 15 deg, independent of dt from t_c/250 to t_c/16000): the tangential
/// spring is a total displacement times the current Mindlin stiffness,
/// `F_t = -k_t(d) s` (sliding.rs, with `k_t = 8 G* sqrt(R* d)` from
/// normal.rs), so the work the contact does on the sphere is
/// `integral of 1/2 |s|^2 dk_t`, positive while the spring is loaded and
/// the contact stiffens. Not a contact-law file this suite owns: see report.
#[test]
fn oblique_wall_impacts_never_gain_energy() {
    let mut worst = f64::NEG_INFINITY;
    for deg in [
        5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 70.0, 74.0, 76.0, 78.0, 80.0, 84.0, 87.0, 89.0,
    ] {
        let gain = energy_gain(deg, 1.0);
        worst = worst.max(gain);
        eprintln!("energy e 1 {deg} deg: KE ratio - 1 = {gain:.3e}");
    }
    assert!(worst <= 1e-6, "worst gain {worst:.3e}");
}

/// The part of the sweep that holds today: grazing and gross-sliding
/// incidence (35 .. 89 deg, incl. the 76 deg of the known +34 % failure) at
/// e = 1, and every angle with damping (e = 0.9): KE never rises
/// (1e-6 relative). Measured: at 76 deg KE falls by 26 %.
#[test]
fn oblique_wall_impacts_sliding_and_damped_never_gain_energy() {
    for deg in [
        35.0, 45.0, 55.0, 65.0, 70.0, 74.0, 76.0, 78.0, 80.0, 84.0, 87.0, 89.0,
    ] {
        let gain = energy_gain(deg, 1.0);
        assert!(gain <= 1e-6, "{deg} deg, e 1: gained {gain}");
    }
    for deg in [5.0, 15.0, 25.0, 45.0, 65.0, 76.0, 85.0, 89.0] {
        let gain = energy_gain(deg, 0.9);
        assert!(gain <= 1e-6, "{deg} deg, e 0.9: gained {gain}");
    }
}
