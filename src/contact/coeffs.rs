//! The coefficients that the law reads, per lane: [`Coeffs<f64>`] for one
//! contact, [`Coeffs<L>`] for a packed batch.
//!
//! A batch whose contacts share one pair table takes the table's values in
//! every lane ([`Coeffs::splat`]); one whose contacts are of different
//! material pairs takes each lane from its own table (`Coeffs::gather`).
//! Every field is the f64 that the law's expression used to compute from
//! [`PairCoeffs`] (`2 E*`, `2 beta`, ...), computed once per table in
//! [`Coeffs::of`]: a lane holds the bits that its table gives, so each lane
//! keeps the bits of its contact evaluated alone, whatever its neighbours'
//! tables.

use super::PairCoeffs;
use super::lanes::{L, LANES, Lane};
use super::real::Real;
use super::rolling;

/// One contact's coefficients per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coeffs<R> {
    /// Hooke normal stiffness `k_n` (N/m).
    pub kn: R,
    /// Hooke tangential stiffness `k_s` (N/m).
    pub ks: R,
    /// Rolling stiffness `k_r` (N/m), `k_s` where not given.
    pub kr_or_ks: R,
    /// Given rolling stiffness `k_r` (N/m); `None`: the tangential stiffness.
    pub kr: Option<R>,
    /// Given twisting stiffness `k_t` (N m/rad); `None`: tangential stiffness times `R_r^2`.
    pub kt: Option<R>,
    /// Hooke normal dashpot per `sqrt(m*)`: `2 beta sqrt(k_n)` (eq. 3).
    pub a_n: R,
    /// Hooke tangential dashpot per `sqrt(m*)`: `2 beta sqrt(k_s)` (eq. 3).
    pub a_s: R,
    /// Hooke rolling dashpot per `sqrt(m*)`: `2 eta_r sqrt(1.4 k_r)`
    /// (`m_r* = 1.4 m*`, [`rolling::MASS_FACTOR`], eq. 12).
    pub a_r: R,
    /// Hooke twisting dashpot per `sqrt(I_t*)`: `2 eta_r sqrt(k_t)`, or
    /// `2 eta_r sqrt(k_s)` to be multiplied by `R_r` when `k_t` is the default.
    pub a_t: R,
    /// Hertz: `2 E*` (Pa).
    pub two_e_star: R,
    /// Hertz: `8 G*` (Pa).
    pub eight_g_star: R,
    /// Hertz: `4/3 E*` (Pa).
    pub four_thirds_e_star: R,
    /// `2 beta`, `beta` the damping ratio (eq. 3).
    pub two_beta: R,
    /// `2 eta_r`, `eta_r` the rolling and twisting damping ratio.
    pub two_eta_r: R,
    /// Sliding friction `mu_s`.
    pub mu_s: R,
    /// Rolling friction `mu_r`.
    pub mu_r: R,
    /// Twisting friction `mu_t`.
    pub mu_t: R,
    /// Viscous rolling coefficient `mu_v` (s/m), eq. 7.
    pub mu_v: R,
    /// CDT threshold on `|w_rel|` (rad/s).
    pub cdt_threshold: R,
}

impl Coeffs<f64> {
    /// The values of one pair table.
    pub fn of(c: &PairCoeffs) -> Self {
        let kr = rolling::stiffness(c.kr, c.ks);
        Coeffs {
            kn: c.kn,
            ks: c.ks,
            kr_or_ks: kr,
            kr: c.kr,
            kt: c.kt,
            a_n: 2.0 * c.beta * c.kn.sqrt(),
            a_s: 2.0 * c.beta * c.ks.sqrt(),
            a_r: 2.0 * c.eta_r * (rolling::MASS_FACTOR * kr).sqrt(),
            a_t: 2.0 * c.eta_r * c.kt.unwrap_or(c.ks).sqrt(),
            two_e_star: 2.0 * c.e_star,
            eight_g_star: 8.0 * c.g_star,
            four_thirds_e_star: 4.0 / 3.0 * c.e_star,
            two_beta: 2.0 * c.beta,
            two_eta_r: 2.0 * c.eta_r,
            mu_s: c.mu_s,
            mu_r: c.mu_r,
            mu_t: c.mu_t,
            mu_v: c.mu_v,
            cdt_threshold: c.cdt_threshold,
        }
    }
}

impl<R: Real> Coeffs<R> {
    /// Every lane the values of `k`.
    #[inline(always)]
    pub fn splat(k: &Coeffs<f64>) -> Self {
        Self::build(|f| R::splat(f(k)), (k.kr.is_some(), k.kt.is_some()))
    }

    /// Each field from `v`, given the field's getter; `kr`, `kt` present as
    /// `given` says.
    #[inline(always)]
    fn build(v: impl Fn(fn(&Coeffs<f64>) -> f64) -> R, given: (bool, bool)) -> Self {
        Coeffs {
            kn: v(|k| k.kn),
            ks: v(|k| k.ks),
            kr_or_ks: v(|k| k.kr_or_ks),
            kr: given.0.then(|| v(|k| k.kr.unwrap_or(0.0))),
            kt: given.1.then(|| v(|k| k.kt.unwrap_or(0.0))),
            a_n: v(|k| k.a_n),
            a_s: v(|k| k.a_s),
            a_r: v(|k| k.a_r),
            a_t: v(|k| k.a_t),
            two_e_star: v(|k| k.two_e_star),
            eight_g_star: v(|k| k.eight_g_star),
            four_thirds_e_star: v(|k| k.four_thirds_e_star),
            two_beta: v(|k| k.two_beta),
            two_eta_r: v(|k| k.two_eta_r),
            mu_s: v(|k| k.mu_s),
            mu_r: v(|k| k.mu_r),
            mu_t: v(|k| k.mu_t),
            mu_v: v(|k| k.mu_v),
            cdt_threshold: v(|k| k.cdt_threshold),
        }
    }
}

impl<R: Copy> Coeffs<R> {
    /// `f` of every field.
    #[inline(always)]
    pub fn map<S>(&self, f: impl Fn(R) -> S) -> Coeffs<S> {
        Coeffs {
            kn: f(self.kn),
            ks: f(self.ks),
            kr_or_ks: f(self.kr_or_ks),
            kr: self.kr.map(&f),
            kt: self.kt.map(&f),
            a_n: f(self.a_n),
            a_s: f(self.a_s),
            a_r: f(self.a_r),
            a_t: f(self.a_t),
            two_e_star: f(self.two_e_star),
            eight_g_star: f(self.eight_g_star),
            four_thirds_e_star: f(self.four_thirds_e_star),
            two_beta: f(self.two_beta),
            two_eta_r: f(self.two_eta_r),
            mu_s: f(self.mu_s),
            mu_r: f(self.mu_r),
            mu_t: f(self.mu_t),
            mu_v: f(self.mu_v),
            cdt_threshold: f(self.cdt_threshold),
        }
    }
}

impl Coeffs<L> {
    /// Lane `l` the values of `k[l]`. The tables must agree on whether `k_r`
    /// and `k_t` are given (they are scenario-wide, [`super::Tables`]
    /// checks it).
    #[inline(always)]
    pub(crate) fn gather(k: [&Coeffs<f64>; LANES]) -> Self {
        let given = (k[0].kr.is_some(), k[0].kt.is_some());
        debug_assert!(k.iter().all(|t| (t.kr.is_some(), t.kt.is_some()) == given));
        Self::build(|f| L::from_array(std::array::from_fn(|l| f(k[l]))), given)
    }
}
