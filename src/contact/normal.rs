//! Normal elastic law: linear (Hooke) or Hertzian spring (eq. 2), and the
//! stiffnesses and dashpots of the other springs that follow from it
//! (eqs. 3, 12, 20).

use super::PairTable;
use super::law::Kin;
use super::real::Real;

/// The springs and dashpots of one contact.
#[derive(Clone, Copy, Debug)]
pub struct Springs<R> {
    /// Elastic normal force magnitude `|F_n|` (N).
    pub fn_el: R,
    /// Tangential stiffness (N/m).
    pub k_tan: R,
    /// Rolling stiffness `k_r` (N/m) and twisting stiffness `k_t` (N m/rad).
    pub k_r: R,
    pub k_t: R,
    /// Normal, tangential, rolling and twisting dashpots.
    pub nu_n: R,
    pub nu_s: R,
    pub nu_r: R,
    pub nu_t: R,
}

/// Hooke (eq. 2): `|F_n| = k_n d`, tangential `k_s`; every dashpot
/// `2 beta sqrt(k m)` (eqs. 3, 12, 20) is a pair-kind constant of
/// [`PairTable`] times `sqrt(m*)` or `sqrt(I_t*)`. `k_r` defaults to `k_s`,
/// `k_t` to `k_s R_r^2`.
#[inline(always)]
pub fn hooke<R: Real>(t: &PairTable, g: &Kin<R>) -> Springs<R> {
    let c = &t.c;
    let sm = g.sqrt_m_eff;
    let k_t = match c.kt {
        Some(kt) => R::splat(kt),
        None => R::splat(c.ks) * g.r_roll * g.r_roll,
    };
    let nu_t = match c.kt {
        Some(_) => R::splat(t.a_t),
        None => R::splat(t.a_t) * g.r_roll,
    } * g.sqrt_i_twist;
    Springs {
        fn_el: R::splat(c.kn) * g.overlap,
        k_tan: R::splat(c.ks),
        k_r: R::splat(c.kr.unwrap_or(c.ks)),
        k_t,
        nu_n: R::splat(t.a_n) * sm,
        nu_s: R::splat(t.a_s) * sm,
        nu_r: R::splat(t.a_r) * sm,
        nu_t,
    }
}

/// Hertz-Mindlin: `|F_n| = 4/3 E* sqrt(R* d) d`, `S_n = 2 E* sqrt(R* d)`,
/// `S_t = 8 G* sqrt(R* d)`; `k_r` defaults to `S_t`, `k_t` to `S_t R_r^2`;
/// dashpots `2 beta sqrt(5/6) sqrt(S m*)` ([`dashpot`]) and
/// `2 eta_r sqrt(k m)` for rolling (on `m_r*`) and twisting (on `I_t*`).
#[inline(always)]
pub fn hertz<R: Real>(t: &PairTable, g: &Kin<R>) -> Springs<R> {
    let c = &t.c;
    let d = g.overlap;
    let a = (g.r_eff * d).sqrt();
    let k_n = R::splat(2.0 * c.e_star) * a;
    let k_tan = R::splat(8.0 * c.g_star) * a;
    let k_r = c.kr.map_or(k_tan, R::splat);
    let k_t = match c.kt {
        Some(kt) => R::splat(kt),
        None => k_tan * g.r_roll * g.r_roll,
    };
    Springs {
        fn_el: R::splat(4.0 / 3.0 * c.e_star) * a * d,
        k_tan,
        k_r,
        k_t,
        nu_n: dashpot(c.beta, k_n, g.m_eff),
        nu_s: dashpot(c.beta, k_tan, g.m_eff),
        nu_r: R::splat(2.0 * c.eta_r) * (k_r * g.m_roll).sqrt(),
        nu_t: R::splat(2.0 * c.eta_r) * (k_t * g.i_twist).sqrt(),
    }
}

/// Dashpot coefficient (kg/s) of the Hertzian spring of stiffness `k` on
/// mass `m` for damping ratio `beta`: `2 beta sqrt(k m)` (eq. 3) times the
/// usual `sqrt(5/6)` factor of the non-linear spring.
#[inline(always)]
pub fn dashpot<R: Real>(beta: f64, k: R, m: R) -> R {
    R::splat(2.0 * beta) * (k * m).sqrt() * R::splat((5.0f64 / 6.0).sqrt())
}
