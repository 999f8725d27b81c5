//! Elastic-plastic twisting friction (eqs. 17-22).

use super::Geometry;
use super::history::{History, taylor_increment};
use glam::DVec3;

/// What the twisting model needs besides geometry and history.
#[derive(Clone, Copy, Debug)]
pub struct TwistingParams {
    /// Twisting friction coefficient `mu_t` (dimensionless).
    pub mu_t: f64,
    /// Twisting spring `k_t` (N m/rad); default `k_s R_r^2`.
    pub k_t: f64,
    /// Twisting dashpot `nu_t = 2 eta_r sqrt(k_t I_t*)` (N m s/rad).
    pub nu_t: f64,
}

/// Twisting torque on i (N m) for elastic normal force `fn_el` (N); j gets the
/// opposite (eq. 22).
///
/// `w_t = (w_i - w_j) . n` (eq. 18), the twist angle follows the Taylor update
/// (eq. 19), trial torque `T = -(k_t theta + nu_t w_t)` (eq. 20), limited to
/// `mu_t R_r |F_n|` with the spring reset `theta = -T/k_t` on the limit (eq. 21).
#[inline]
pub fn twisting_torque(
    g: &Geometry,
    p: &TwistingParams,
    fn_el: f64,
    h: &mut History,
    dt: f64,
) -> DVec3 {
    let wt = (g.w_i - g.w_j).dot(g.n);
    if !h.started {
        h.wt_prev = wt;
        h.at_prev = 0.0;
    }
    let (inc, acc) = taylor_increment(wt, h.wt_prev, h.at_prev, dt);
    h.twist += inc;
    h.wt_prev = wt;
    h.at_prev = acc;
    let mut t = -(p.k_t * h.twist + p.nu_t * wt);
    let limit = p.mu_t * g.r_roll * fn_el;
    if t.abs() > limit {
        t = limit.copysign(t);
        h.twist = -t / p.k_t;
    }
    t * g.n
}
