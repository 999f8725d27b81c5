//! Normal elastic law: linear (Hooke) or Hertzian spring (eq. 2).

use super::{NormalModel, PairCoeffs};

/// Elastic normal force magnitude `|F_n|` (N) and the current normal and
/// tangential stiffnesses (N/m) for an overlap `d` (m).
///
/// - Hooke (eq. 2): `|F_n| = k_n d`, stiffnesses `k_n`, `k_s`.
/// - Hertz-Mindlin: `|F_n| = 4/3 E* sqrt(R* d) d`, `S_n = 2 E* sqrt(R* d)`,
///   `S_t = 8 G* sqrt(R* d)`.
#[inline]
pub fn elastic(model: NormalModel, c: &PairCoeffs, d: f64, r_eff: f64) -> (f64, f64, f64) {
    match model {
        NormalModel::Hooke => (c.kn * d, c.kn, c.ks),
        NormalModel::Hertz => {
            let a = (r_eff * d).sqrt();
            (
                4.0 / 3.0 * c.e_star * a * d,
                2.0 * c.e_star * a,
                8.0 * c.g_star * a,
            )
        }
    }
}

/// Dashpot coefficient (kg/s) matching a damping ratio for a spring of
/// stiffness `k` on mass `m`: `2 beta sqrt(k m)` (eq. 3); the Hertzian law
/// carries the usual `sqrt(5/6)` factor of its non-linear spring.
#[inline]
pub fn dashpot(model: NormalModel, beta: f64, k: f64, m: f64) -> f64 {
    let base = 2.0 * beta * (k * m).sqrt();
    match model {
        NormalModel::Hooke => base,
        NormalModel::Hertz => base * (5.0f64 / 6.0).sqrt(),
    }
}
