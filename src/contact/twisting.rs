//! Elastic-plastic twisting friction (eqs. 17-22).

use super::history::taylor_increment;
use super::law::{Kin, State};
use super::real::{Real, V3, select_with};
use super::{Geometry, History};
use glam::DVec3;

/// The twisting stiffness `k_t` (N m/rad): `given`, or by default the
/// contact's tangential stiffness times the rolling radius squared, `k_tan
/// R_r^2` (eq. 20, the paper's `k_s` in the unit of a torque spring).
#[inline(always)]
pub fn stiffness<R: Real>(given: Option<R>, k_tan: R, r_roll: R) -> R {
    match given {
        Some(k_t) => k_t,
        None => k_tan * r_roll * r_roll,
    }
}

/// The energy (J) the twisting spring of stiffness `k_t` (N m/rad) holds at
/// twist angle `theta` (rad): `k_t theta^2 / 2` (eqs. 19, 20).
#[inline(always)]
pub fn stored_energy<R: Real>(k_t: R, theta: R) -> R {
    R::splat(0.5) * k_t * (theta * theta)
}

/// What the twisting model needs besides geometry and history.
#[derive(Clone, Copy, Debug)]
pub struct TwistingParams<R> {
    /// Twisting friction coefficient `mu_t` (dimensionless).
    pub mu_t: R,
    /// Twisting spring `k_t` (N m/rad); default `k_s R_r^2`.
    pub k_t: R,
    /// Twisting dashpot `nu_t = 2 eta_r sqrt(k_t I_t*)` (N m s/rad).
    pub nu_t: R,
}

/// Twisting torque on i (N m) for elastic normal force `fn_el` (N); j gets the
/// opposite (eq. 22).
///
/// `w_t = (w_i - w_j) . n` (eq. 18), the twist angle follows the Taylor update
/// (eq. 19), trial torque `T = -(k_t theta + nu_t w_t)` (eq. 20), limited to
/// `mu_t R_r |F_n|` with the spring reset `theta = -T/k_t` on the limit (eq. 21).
#[inline(always)]
pub fn torque<R: Real>(
    g: &Kin<R>,
    p: &TwistingParams<R>,
    fn_el: R,
    h: &mut State<R>,
    dt: f64,
) -> V3<R> {
    let wt = (g.w_i - g.w_j).dot(g.n);
    // a fresh contact has no previous rates: w_t now, no acceleration
    let wp = R::select(h.started, h.wt_prev, wt);
    let ap = R::select(h.started, h.at_prev, R::splat(0.0));
    let (inc, acc) = taylor_increment::<R, _>(wt, wp, ap, dt);
    let twist = h.twist + inc;
    h.wt_prev = wt;
    h.at_prev = acc;
    let t = -(p.k_t * twist + p.nu_t * wt);
    let limit = p.mu_t * g.r_roll * fn_el;
    let over = t.abs().gt(limit);
    let tq;
    (tq, h.twist) = select_with(
        over,
        #[inline(always)]
        || {
            let t_lim = limit.copysign_of(t);
            (t_lim, -t_lim / p.k_t)
        },
        #[inline(always)]
        || (t, twist),
    );
    g.n.scale(tq)
}

/// [`torque`] on one contact's [`Geometry`] and [`History`].
pub fn twisting_torque(
    g: &Geometry,
    p: &TwistingParams<f64>,
    fn_el: f64,
    h: &mut History,
    dt: f64,
) -> DVec3 {
    let mut s = State::of(h);
    let t = torque(&Kin::of(g), p, fn_el, &mut s, dt);
    s.store(h);
    t.to_dvec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slider (eqs. 20-21) on a pair of equal spheres (R_r = R/2): constant
    /// twist rate w_t; elastic `T = -(k_t w_t k dt + nu_t w_t)` until the limit
    /// `mu_t R_r |F_n|`, then `|T|` stays there with `theta = -T/k_t`; the torque
    /// opposes the twist, along n. Round-off tolerance (1e-12 relative).
    #[test]
    fn slider_limit_and_reset() {
        let (r, m, dt) = (0.01, 0.01, 1e-5);
        let n = DVec3::new(0.0, 0.0, 1.0);
        let g = Geometry::particles(
            n,
            1e-5,
            (r, m, 0.4 * m * r * r, DVec3::ZERO, 2.0 * n),
            (r, m, 0.4 * m * r * r, DVec3::ZERO, -1.0 * n),
        );
        let p = TwistingParams {
            mu_t: 0.1,
            k_t: 0.5,
            nu_t: 1e-4,
        };
        let fnel = 1.0;
        let limit = 0.1 * 0.005 * fnel;
        let mut h = History::default();
        let mut k = 0;
        loop {
            k += 1;
            let t = twisting_torque(&g, &p, fnel, &mut h, dt);
            h.started = true;
            assert!(t.dot(n) < 0.0 && t.cross(n).length() == 0.0);
            let mag = t.length();
            if (mag - limit).abs() < 1e-12 * limit {
                assert!((h.twist + t.dot(n) / p.k_t).abs() < 1e-12 * h.twist.abs());
                break;
            }
            let want = p.k_t * 3.0 * k as f64 * dt + p.nu_t * 3.0;
            assert!((mag - want).abs() < 1e-12 * want, "step {k}");
            assert!(k < 10_000);
        }
        assert!(k > 10);
        for _ in 0..10 {
            let t = twisting_torque(&g, &p, fnel, &mut h, dt);
            assert!((t.length() - limit).abs() < 1e-12 * limit);
        }
    }
}
