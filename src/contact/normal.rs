//! Normal elastic law: linear (Hooke) or Hertzian spring (eq. 2), and the
//! stiffnesses and dashpots of the other springs that follow from it
//! (eqs. 3, 12, 20).
//!
//! What a normal model knows lives here, once, as the methods of
//! [`NormalModel`]: its spring ([`NormalModel::spring`], which the kernel's
//! [`hooke`] and [`hertz`] evaluate), the energy that spring holds
//! ([`NormalModel::stored_energy`]), the tangential stiffness a history
//! keeps ([`NormalModel::held_tangential_stiffness`]), and the time scales
//! that bound the step ([`NormalModel::critical_time`],
//! [`NormalModel::contact_duration`]).

use super::law::Kin;
use super::real::Real;
use super::{Coeffs, Damping, History, NormalModel, PairCoeffs, rolling, twisting};
use std::f64::consts::PI;

/// The normal spring of one contact at an overlap: its elastic force and
/// the tangent stiffnesses that the other springs and dashpots follow.
#[derive(Clone, Copy, Debug)]
pub struct Spring<R> {
    /// Elastic normal force magnitude `|F_n|` (N), eq. 2.
    pub fn_el: R,
    /// Normal stiffness `d|F_n|/dd` (N/m): `k_n`, or Hertz's `S_n = 2 E* a`.
    pub k_norm: R,
    /// Tangential stiffness (N/m): `k_s`, or Mindlin's `S_t = 8 G* a`.
    pub k_tan: R,
}

/// Of the mass `m*` of a contact, the part a tangential spring at the
/// contact point moves for solid spheres (`I = 2/5 m R^2`):
/// `1/m_t = 1/m* + R^2/I*` gives `m_t = 2/7 m*`.
pub const TANGENTIAL_MASS: f64 = 2.0 / 7.0;

/// The Hertz contact duration's constant: `2.9432 (15/16)^(2/5)`, the
/// half-period of the undamped `d^(3/2)` spring from impact speed `v` in
/// units of `(m*^2 / (R* E*^2 v))^(1/5)`.
pub const HERTZ_DURATION: f64 = 2.868;

impl NormalModel {
    /// The normal spring at overlap `d` (m) with effective radius `r_eff`
    /// (`R*`, m), eq. 2: Hooke `|F_n| = k_n d`, stiffnesses `k_n`, `k_s`;
    /// Hertz-Mindlin with `a = sqrt(R* d)`: `|F_n| = 4/3 E* a d`, `S_n = 2
    /// E* a`, `S_t = 8 G* a`. The kernel's [`hooke`] and [`hertz`] call it,
    /// so every caller sees the kernel's bits.
    #[inline(always)]
    pub fn spring<R: Real>(self, c: &Coeffs<R>, d: R, r_eff: R) -> Spring<R> {
        match self {
            NormalModel::Hooke => Spring {
                fn_el: c.kn * d,
                k_norm: c.kn,
                k_tan: c.ks,
            },
            NormalModel::Hertz => {
                let a = (r_eff * d).sqrt();
                Spring {
                    fn_el: c.four_thirds_e_star * a * d,
                    k_norm: c.two_e_star * a,
                    k_tan: c.eight_g_star * a,
                }
            }
        }
    }

    /// The ratio `U / (|F_n| d)` of the energy the normal spring holds to its
    /// force times the overlap: `1/2` for Hooke (`U = k_n d^2 / 2`), `2/5`
    /// for Hertz (`U = 8/15 E* sqrt(R*) d^(5/2)`, the integral of eq. 2's
    /// `4/3 E* sqrt(R*) d^(3/2)`).
    #[inline(always)]
    pub fn energy_ratio(self) -> f64 {
        match self {
            NormalModel::Hooke => 0.5,
            NormalModel::Hertz => 0.4,
        }
    }

    /// The energy (J) the normal spring holds with elastic force `fn_el`
    /// (N) at overlap `d` (m): [`Self::energy_ratio`] `|F_n| d`.
    #[inline(always)]
    pub fn spring_energy<R: Real>(self, fn_el: R, d: R) -> R {
        R::splat(self.energy_ratio()) * fn_el * d
    }

    /// The energy (J) the normal spring holds at overlap `d` (m), zero
    /// where `d < 0` (NaN stays NaN): [`Self::spring_energy`] of
    /// [`Self::spring`].
    pub fn stored_energy(self, c: &Coeffs<f64>, d: f64, r_eff: f64) -> f64 {
        let d = if d < 0.0 { 0.0 } else { d };
        self.spring_energy(self.spring(c, d, r_eff).fn_el, d)
    }

    /// The overlap (m) at which the normal spring holds the energy `u` (J),
    /// the inverse of [`Self::stored_energy`] for `u >= 0`: Hooke `d =
    /// sqrt(2 u / k_n)`; Hertz `d = (15 u / (8 E* sqrt(R*)))^(2/5)`.
    pub fn overlap_at_energy(self, c: &Coeffs<f64>, u: f64, r_eff: f64) -> f64 {
        let ratio = self.energy_ratio();
        match self {
            NormalModel::Hooke => (u / (ratio * c.kn)).sqrt(),
            NormalModel::Hertz => (u / (ratio * c.four_thirds_e_star * r_eff.sqrt())).powf(0.4),
        }
    }

    /// The tangential stiffness (N/m) at which a contact's tangential,
    /// rolling and twisting springs hold the history `h` after its last
    /// step: Hooke `k_s`; Hertz the `S_t` of that step (`k_tan_prev`).
    #[inline(always)]
    pub fn held_tangential_stiffness(self, c: &Coeffs<f64>, h: &History) -> f64 {
        match self {
            NormalModel::Hooke => c.ks,
            NormalModel::Hertz => h.k_tan_prev,
        }
    }

    /// The shortest undamped spring half-period (s) of a contact of
    /// effective mass `m_eff` (kg) and radius `r_eff` (m), the time the
    /// step must resolve. Hooke: the normal `pi sqrt(m*/k_n)` and the
    /// tangential `pi sqrt(m_t/k_s)` ([`TANGENTIAL_MASS`]), the shorter;
    /// Hertz, whose period depends on the impact: the contact duration at
    /// `speed` (m/s), [`Self::contact_duration`].
    pub fn critical_time(self, c: &PairCoeffs, m_eff: f64, r_eff: f64, speed: f64) -> f64 {
        match self {
            NormalModel::Hooke => {
                let t_s = if c.ks > 0.0 {
                    PI * (TANGENTIAL_MASS * m_eff / c.ks).sqrt()
                } else {
                    f64::INFINITY
                };
                hooke_half_period(c, m_eff).min(t_s)
            }
            NormalModel::Hertz => hertz_duration(c, m_eff, r_eff, speed),
        }
    }

    /// The normal contact duration (s) of a head-on impact, for damping
    /// `damping` ([`Damping::duration`] on the linear spring's `w0 =
    /// sqrt(k_n / m*)`); Hertz, undamped at impact speed `speed` (m/s):
    /// [`HERTZ_DURATION`] `(m*^2 / (R* E*^2 v))^(1/5)`.
    pub fn contact_duration(
        self,
        damping: Damping,
        c: &PairCoeffs,
        m_eff: f64,
        r_eff: f64,
        speed: f64,
    ) -> f64 {
        match self {
            NormalModel::Hooke => damping.duration(c.beta, PI / hooke_half_period(c, m_eff)),
            NormalModel::Hertz => hertz_duration(c, m_eff, r_eff, speed),
        }
    }
}

/// The linear normal spring's undamped half-period `pi sqrt(m*/k_n)` (s).
fn hooke_half_period(c: &PairCoeffs, m_eff: f64) -> f64 {
    PI * (m_eff / c.kn).sqrt()
}

/// The undamped Hertz contact duration (s) at impact speed `v` (m/s).
fn hertz_duration(c: &PairCoeffs, m_eff: f64, r_eff: f64, v: f64) -> f64 {
    let e = c.e_star;
    HERTZ_DURATION * (m_eff * m_eff / (r_eff * e * e * v)).powf(0.2)
}

/// The springs and dashpots of one contact.
#[derive(Clone, Copy, Debug)]
pub struct Springs<R> {
    /// Elastic normal force magnitude `|F_n|` (N).
    pub fn_el: R,
    /// Tangential stiffness (N/m).
    pub k_tan: R,
    /// Rolling stiffness `k_r` (N/m; [`crate::contact::rolling::stiffness`]).
    pub k_r: R,
    /// Twisting stiffness `k_t` (N m/rad; [`crate::contact::twisting::stiffness`]).
    pub k_t: R,
    /// Normal dashpot coefficient (N s/m; eqs. 3, 26-27).
    pub nu_n: R,
    /// Tangential (sliding) dashpot coefficient (N s/m).
    pub nu_s: R,
    /// Rolling dashpot coefficient (N m s/rad).
    pub nu_r: R,
    /// Twisting dashpot coefficient (N m s/rad).
    pub nu_t: R,
}

/// Hooke (eq. 2): `|F_n| = k_n d`, tangential `k_s`; every dashpot
/// `2 beta sqrt(k m)` (eqs. 3, 12, 20) is a pair-kind constant of
/// [`Coeffs`] times `sqrt(m*)` or `sqrt(I_t*)`. `k_r` defaults to `k_s`,
/// `k_t` to `k_s R_r^2`.
#[inline(always)]
pub fn hooke<R: Real>(c: &Coeffs<R>, g: &Kin<R>) -> Springs<R> {
    let sm = g.sqrt_m_eff;
    let sp = NormalModel::Hooke.spring(c, g.overlap, g.r_eff);
    let k_t = twisting::stiffness(c.kt, sp.k_tan, g.r_roll);
    let nu_t = match c.kt {
        Some(_) => c.a_t,
        None => c.a_t * g.r_roll,
    } * g.sqrt_i_twist;
    Springs {
        fn_el: sp.fn_el,
        k_tan: sp.k_tan,
        k_r: c.kr_or_ks,
        k_t,
        nu_n: c.a_n * sm,
        nu_s: c.a_s * sm,
        nu_r: c.a_r * sm,
        nu_t,
    }
}

/// Hertz-Mindlin: `|F_n| = 4/3 E* sqrt(R* d) d`, `S_n = 2 E* sqrt(R* d)`,
/// `S_t = 8 G* sqrt(R* d)`; `k_r` defaults to `S_t`, `k_t` to `S_t R_r^2`;
/// dashpots `2 beta sqrt(5/6) sqrt(S m*)` ([`dashpot`]) and
/// `2 eta_r sqrt(k m)` for rolling (on `m_r*`) and twisting (on `I_t*`).
#[inline(always)]
pub fn hertz<R: Real>(c: &Coeffs<R>, g: &Kin<R>) -> Springs<R> {
    let sp = NormalModel::Hertz.spring(c, g.overlap, g.r_eff);
    let k_tan = sp.k_tan;
    let k_r = rolling::stiffness(c.kr, k_tan);
    let k_t = twisting::stiffness(c.kt, k_tan, g.r_roll);
    Springs {
        fn_el: sp.fn_el,
        k_tan,
        k_r,
        k_t,
        nu_n: dashpot(c.two_beta, sp.k_norm, g.m_eff),
        nu_s: dashpot(c.two_beta, k_tan, g.m_eff),
        nu_r: c.two_eta_r * (k_r * g.m_roll).sqrt(),
        nu_t: c.two_eta_r * (k_t * g.i_twist).sqrt(),
    }
}

/// Dashpot coefficient (kg/s) of the Hertzian spring of stiffness `k` on
/// mass `m` for damping ratio `beta`, given `two_beta = 2 beta`:
/// `2 beta sqrt(k m)` (eq. 3) times the usual `sqrt(5/6)` factor of the
/// non-linear spring.
#[inline(always)]
pub fn dashpot<R: Real>(two_beta: R, k: R, m: R) -> R {
    two_beta * (k * m).sqrt() * R::splat((5.0f64 / 6.0).sqrt())
}

#[cfg(test)]
mod tests;
