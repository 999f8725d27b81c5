//! Normal damping: returning (RD) and non-returning (NRD), eqs. 25-27.

use super::Damping;
use super::real::Real;
use std::f64::consts::PI;

/// Damping ratio from a restitution coefficient (eq. 3):
/// `beta(e) = ln(1/e) / sqrt(pi^2 + ln(1/e)^2)`.
pub fn beta_from_restitution(e: f64) -> f64 {
    let l = (1.0 / e).ln();
    l / (PI.powi(2) + l * l).sqrt()
}

/// Restitution a linear spring-dashpot gives under NRD for damping ratio `beta`
/// (damping on approach only, free elastic return):
/// `e = exp(-beta/sqrt(1-beta^2) * atan(sqrt(1-beta^2)/beta))`.
pub fn nrd_restitution(beta: f64) -> f64 {
    let s = (1.0 - beta * beta).sqrt();
    (-beta / s * (s / beta).atan()).exp()
}

impl Damping {
    /// Duration (s) of a head-on contact of the linear spring-dashpot with
    /// undamped angular frequency `w0 = sqrt(k_n / m*)` (rad/s) and damping
    /// ratio `beta`, `s = sqrt(1 - beta^2)`: RD (eq. 26) the damped
    /// half-period `pi / (w0 s)`; NRD (eq. 27) the damped approach to the
    /// turning point `atan(s / beta) / (w0 s)` and the undamped return `pi /
    /// (2 w0)`.
    pub fn duration(self, beta: f64, w0: f64) -> f64 {
        let s = (1.0 - beta * beta).sqrt();
        match self {
            Damping::Rd => PI / (w0 * s),
            Damping::Nrd => (s / beta).atan() / (w0 * s) + PI / (2.0 * w0),
        }
    }
}

/// Signed magnitude of the normal damping force along `-n` on particle i (N),
/// for dashpot coefficient `nu` (kg/s) and approach speed `v_n` (m/s, positive
/// while closing in).
/// - RD (eq. 26): `nu v_n` always (may pull while separating).
/// - NRD (eq. 27): `max(nu v_n, 0)`: damping on approach only.
#[inline(always)]
pub fn normal_damping<R: Real>(mode: Damping, nu: R, v_n: R) -> R {
    match mode {
        Damping::Rd => nu * v_n,
        Damping::Nrd => (nu * v_n).max0(),
    }
}
