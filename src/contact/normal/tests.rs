//! Each law's energy against the work of loading its spring, and the
//! critical time against the oscillation of a two-body contact.

use super::super::{
    Bending, ContactLaw, Damping, Geometry, History, NormalModel, PairCoeffs, PairTable, Rolling,
    effective_shear, effective_youngs, evaluate, evaluate_audited,
};
use glam::DVec3;

/// Radius (m), mass (kg) and moment of inertia (kg m^2) of each sphere.
const R: f64 = 0.005;
const M: f64 = 0.002;
const I: f64 = 0.4 * M * R * R;

fn law(normal: NormalModel, rolling: Rolling, twisting: bool) -> ContactLaw {
    ContactLaw {
        normal,
        damping: Damping::Rd,
        rolling,
        bending: Bending::Ssr,
        twisting,
    }
}

/// Restitution `e`, no friction limit that the tests reach, no rolling or
/// twisting dashpot.
fn coeffs(normal: NormalModel, e: f64) -> PairCoeffs {
    let mut c = match normal {
        NormalModel::Hooke => PairCoeffs::hooke(1.0e4, 3.0e3, e),
        NormalModel::Hertz => {
            let (y, nu) = (1.0e7, 0.3);
            PairCoeffs::hertz(
                effective_youngs(y, nu, y, nu),
                effective_shear(y, nu, y, nu),
                e,
            )
        }
    };
    (c.mu_s, c.mu_r, c.mu_t) = (1e3, 1e3, 1e3);
    c
}

/// Work (J) done on each spring.
#[derive(Default, Debug)]
struct Work {
    normal: f64,
    sliding: f64,
    rolling: f64,
    twisting: f64,
}

/// Drives sphere i against a sphere j at rest along `n = z` for `steps`
/// steps of `dt` (s) from overlap `d0` (m), the history fresh: approach
/// speed `v_n` (m/s), tangential velocity `u` (m/s) and angular velocity
/// `w` (rad/s), each constant (so that every spring's displacement grows
/// by its rate times dt). Returns the work each spring's force or torque
/// takes from the motion, by the trapezoidal rule over each step's
/// displacement (exact for a linear spring), and the history and overlap
/// after the last step.
fn load(
    law: ContactLaw,
    c: &PairCoeffs,
    d0: f64,
    (v_n, u, w): (f64, DVec3, DVec3),
    steps: usize,
    dt: f64,
) -> (Work, History, f64) {
    let t = PairTable::new(c);
    let n = DVec3::Z;
    let v_i = v_n * n + u;
    let mut h = History::default();
    let mut work = Work::default();
    let mut prev_fn = law.normal.spring(&t.k, d0, 0.5 * R).fn_el;
    let mut prev = [DVec3::ZERO; 4];
    let mut d = d0;
    for k in 1..=steps {
        d = d0 + v_n * k as f64 * dt;
        let g = Geometry::particles(n, d, (R, M, I, v_i, w), (R, M, I, DVec3::ZERO, DVec3::ZERO));
        let (out, a) = evaluate_audited::<false, true>(law, &t, &g, &mut h, dt);
        let m = a.unwrap().mechanisms;
        let now = [m.sliding[0], m.sliding[1], m.rolling[0], m.twisting].map(|v| v.to_dvec3());
        let mean = |j: usize| 0.5 * (prev[j] + now[j]);
        work.normal += 0.5 * (prev_fn + out.fn_elastic) * v_n * dt;
        work.sliding -= (mean(0).dot(v_i) + mean(1).dot(w)) * dt;
        work.rolling -= mean(2).dot(w) * dt;
        work.twisting -= mean(3).dot(w) * dt;
        (prev_fn, prev) = (out.fn_elastic, now);
    }
    (work, h, d)
}

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got:e}, want {want:e}"
    );
}

/// Hooke, every spring loaded at once from first touch: each spring's
/// energy as the law reports it ([`ContactLaw::stored_energy`]: `k_n d^2 /
/// 2`, `k_s |s|^2 / 2`, `k_r |b|^2 / 2` and `k_t theta^2 / 2` with the
/// default `k_r = k_s`, `k_t = k_s R_r^2`) equals the work its force or
/// torque took from the motion, to rounding.
#[test]
fn hooke_springs_store_the_work_of_loading_them() {
    let law = law(NormalModel::Hooke, Rolling::Epsd, true);
    let c = coeffs(NormalModel::Hooke, 1.0);
    let motion = (
        0.05,
        DVec3::new(0.02, -0.01, 0.0),
        DVec3::new(3.0, -2.0, 5.0),
    );
    let (work, h, d) = load(law, &c, 0.0, motion, 2000, 1e-6);
    let e = law.stored_energy(&PairTable::new(&c).k, &h, 0.5 * R, d);
    close(e.normal, work.normal, 1e-9, "normal");
    close(e.sliding, work.sliding, 1e-9, "sliding");
    close(e.rolling, work.rolling, 1e-9, "rolling");
    close(e.twisting, work.twisting, 1e-9, "twisting");
    assert!(e.sliding > 1e-3 * e.normal && e.rolling > 1e-3 * e.normal);
    assert!(e.twisting > 1e-6 * e.normal);
}

/// Hertz: the normal spring loaded from first touch holds `2/5 |F_n| d =
/// 8/15 E* sqrt(R*) d^(5/2)`, the integral of eq. 2's force (trapezoidal
/// rule, 2e4 steps); at a fixed overlap, the tangential, rolling and
/// twisting springs hold the work that loaded them at the Mindlin
/// stiffness `S_t` (and its defaults `k_r = S_t`, `k_t = S_t R_r^2`).
#[test]
fn hertz_springs_store_the_work_of_loading_them() {
    let law = law(NormalModel::Hertz, Rolling::Epsd, true);
    let c = coeffs(NormalModel::Hertz, 1.0);
    let k = PairTable::new(&c).k;
    let (work, h, d) = load(law, &c, 0.0, (0.05, DVec3::ZERO, DVec3::ZERO), 20_000, 1e-7);
    let e = law.stored_energy(&k, &h, 0.5 * R, d);
    close(e.normal, work.normal, 1e-6, "normal");
    let closed = 8.0 / 15.0 * c.e_star * (0.5 * R).sqrt() * d.powf(2.5);
    close(e.normal, closed, 1e-12, "normal, closed form");

    let motion = (
        0.0,
        DVec3::new(0.02, -0.01, 0.0),
        DVec3::new(3.0, -2.0, 5.0),
    );
    let (work, h, d) = load(law, &c, 1e-4, motion, 2000, 1e-6);
    let e = law.stored_energy(&k, &h, 0.5 * R, d);
    assert_eq!(work.normal, 0.0);
    close(e.sliding, work.sliding, 1e-9, "sliding");
    close(e.rolling, work.rolling, 1e-9, "rolling");
    close(e.twisting, work.twisting, 1e-9, "twisting");
    assert!(e.sliding > 0.0 && e.rolling > 0.0 && e.twisting > 0.0);
}

/// Two equal spheres meet head-on at `v0` (m/s) along x, integrated by
/// leapfrog with the law; the time (s) they overlap, from the crossings of
/// zero overlap interpolated between steps.
fn head_on(law: ContactLaw, c: &PairCoeffs, v0: f64, dt: f64) -> f64 {
    let (mut x, mut v) = ([0.0, 2.0 * R], [0.5 * v0, -0.5 * v0]);
    let mut h = History::default();
    let (mut d_prev, mut t_in, mut k) = (0.0, None, 0u64);
    loop {
        k += 1;
        x = [x[0] + v[0] * dt, x[1] + v[1] * dt];
        let d = 2.0 * R - (x[1] - x[0]);
        let t = k as f64 * dt;
        let cross = t - dt * d / (d - d_prev);
        if d > 0.0 {
            t_in.get_or_insert(cross);
            let (vi, vj) = (v[0] * DVec3::X, v[1] * DVec3::X);
            let g = Geometry::particles(
                DVec3::X,
                d,
                (R, M, I, vi, DVec3::ZERO),
                (R, M, I, vj, DVec3::ZERO),
            );
            let f = evaluate(law, c, &g, &mut h, dt).force_i.x;
            v = [v[0] + f / M * dt, v[1] - f / M * dt];
        } else if let Some(t_in) = t_in {
            return cross - t_in;
        }
        d_prev = d;
        assert!(k < 10_000_000);
    }
}

/// The law's critical time is the half-period of the normal oscillation of
/// two bodies in contact (Hooke, `k_s = 0`: `pi sqrt(m*/k_n)`; Hertz: the
/// undamped contact duration at the impact speed), and its contact
/// duration that of a damped impact, RD and NRD: each to 1e-3 of an
/// integrated head-on impact (the Hertz constant 2.868 is good to 1e-4).
#[test]
fn critical_time_and_duration_are_those_of_a_head_on_impact() {
    let (m_eff, r_eff, v0) = (0.5 * M, 0.5 * R, 0.3);
    let mut c = coeffs(NormalModel::Hooke, 1.0);
    c.ks = 0.0;
    let want = NormalModel::Hooke.critical_time(&c, m_eff, r_eff, v0);
    let l = law(NormalModel::Hooke, Rolling::None, false);
    close(
        head_on(l, &c, v0, want * 1e-4),
        want,
        1e-3,
        "Hooke half-period",
    );
    for damping in [Damping::Rd, Damping::Nrd] {
        let c = coeffs(NormalModel::Hooke, 0.5);
        let l = ContactLaw { damping, ..l };
        let want = NormalModel::Hooke.contact_duration(damping, &c, m_eff, r_eff, v0);
        close(
            head_on(l, &c, v0, want * 1e-4),
            want,
            1e-3,
            "Hooke duration",
        );
    }
    let c = coeffs(NormalModel::Hertz, 1.0);
    let want = NormalModel::Hertz.critical_time(&c, m_eff, r_eff, v0);
    let l = law(NormalModel::Hertz, Rolling::None, false);
    close(
        head_on(l, &c, v0, want * 1e-4),
        want,
        1e-3,
        "Hertz duration",
    );
}

/// Hooke with `k_s = k_n`: the tangential half-period `pi sqrt(2/7 m* /
/// k_s)` is the shorter and the critical time. Two spheres held at a fixed
/// overlap, one given a tangential speed, oscillate under the law's
/// tangential spring (translation and rotation of both, leapfrog): the
/// spring returns to zero after the critical time, to 1e-3.
#[test]
fn critical_time_is_the_tangential_half_period_of_a_stiff_tangential_spring() {
    let mut c = coeffs(NormalModel::Hooke, 1.0);
    c.ks = c.kn;
    let want = NormalModel::Hooke.critical_time(&c, 0.5 * M, 0.5 * R, 0.0);
    let t_n = std::f64::consts::PI * (0.5 * M / c.kn).sqrt();
    assert!(want < 0.6 * t_n, "{want} against the normal {t_n}");
    let l = law(NormalModel::Hooke, Rolling::None, false);
    let dt = want * 1e-4;
    let (mut v, mut w) = ([0.01 * DVec3::X, DVec3::ZERO], [DVec3::ZERO; 2]);
    let mut h = History::default();
    let mut s_prev = 0.0;
    for k in 1..100_000u64 {
        let g = Geometry::particles(DVec3::Z, 1e-5, (R, M, I, v[0], w[0]), (R, M, I, v[1], w[1]));
        let out = evaluate(l, &c, &g, &mut h, dt);
        let f = out.force_i - out.force_i.dot(DVec3::Z) * DVec3::Z;
        v = [v[0] + f / M * dt, v[1] - f / M * dt];
        w = [w[0] + out.torque_i / I * dt, w[1] + out.torque_j / I * dt];
        let s = h.s.x;
        if k > 1 && s <= 0.0 {
            let t = k as f64 * dt - dt * s / (s - s_prev);
            return close(t, want, 1e-3, "tangential half-period");
        }
        s_prev = s;
    }
    panic!("the tangential spring did not return");
}

#[test]
fn overlap_at_energy_inverts_stored_energy() {
    for normal in [NormalModel::Hooke, NormalModel::Hertz] {
        let t = PairTable::new(&coeffs(normal, 0.8));
        for d in [1e-7, 3e-5, 2e-4] {
            let u = normal.stored_energy(&t.k, d, 0.5 * R);
            assert!(u > 0.0, "{normal:?} at {d} m");
            let back = normal.overlap_at_energy(&t.k, u, 0.5 * R);
            close(back, d, 1e-12, &format!("{normal:?} overlap at {u} J"));
        }
    }
}
