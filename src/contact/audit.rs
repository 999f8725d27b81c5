//! The energy one contact turns over in one step, for the energy audit
//! ([`crate::energy`]): what each mechanism dissipates, the energy its
//! springs hold after the step, and the work of the rolling pseudo-torques
//! that a wall does not balance.
//!
//! Each element (normal dashpot; tangential spring, dashpot and slider;
//! rolling spring, dashpot and slider; twisting spring, dashpot and
//! slider) receives the power that its force or torque takes from the
//! two bodies' relative motion; what it does not store, it dissipates:
//!
//! - normal dashpot: `(|F_n| - k_n d) v_n dt` (eqs. 25-27), `v_n` the
//!   approach speed;
//! - sliding: `-F_t . v_t dt - (U_s' - U_s)`, `U_s = k_s |s|^2 / 2` (eq. 1);
//! - rolling: `-(T_i . w_i + T_j . w_j) dt - (U_r' - U_r)`, `U_r = k_r |b|^2
//!   / 2` (eqs. 9-16, 23, 24), the torques of the rolling model on both
//!   bodies; with `V_b` of the same bending form this power is `-F_b .
//!   V_b`, for RSR, SSR and the objective form alike (docs/model.md);
//! - twisting: `-T . (w_i - w_j) dt - (U_t' - U_t)`, `U_t = k_t theta^2 / 2`
//!   (eqs. 17-22).
//!
//! The velocities are those the law sees: the half step before the force,
//! or with `run.velocity_at_force = "synchronized"` that plus the last
//! step's acceleration times `dt/2`. Velocity Verlet pairs the force with
//! the mean of the half steps before and after it, so the work it does on
//! a body is larger by `F . a dt^2 / 2` (`T . alpha dt^2 / 2` for a
//! torque), `a` the body's acceleration of the step (synchronized: its
//! change since the last step), known once the pass is complete: [`Mechanisms`] carries each
//! mechanism's force and torques to the bodies' sums, from which the
//! force pass takes that term off (`crate::forces`). Without it a stuck
//! spring would dissipate `k |v dt|^2 / 2` a step and a dashpot that starts
//! at full force its first step's work again.
//!
//! At a wall (body j, turning at `W_w`) the drive supplies the reaction of
//! what the particle receives; the rolling torque the model puts on the
//! wall, `T_j`, is not the reaction of `T_i` (RSR, SSR), and the power
//! `-(T_i + T_j) . W_w` is energy that the model makes:
//! [`StepEnergy::unbalanced`]. For particle pairs the same sum does not
//! enter: both bodies receive their torques.

use super::law::Kin;
use super::real::{Real, V3};
use super::{ContactLaw, History, NormalModel, PairTable, rolling, sliding, twisting};

/// Energy (J) of one contact over one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepEnergy<R> {
    /// Dissipated by the normal dashpot.
    pub normal: R,
    /// Dissipated by the tangential slider and dashpot.
    pub sliding: R,
    /// Dissipated by the rolling slider and dashpot.
    pub rolling: R,
    /// Dissipated by the twisting slider and dashpot.
    pub twisting: R,
    /// Held by the contact's springs after the step (normal, tangential,
    /// rolling, twisting).
    pub stored: R,
    /// Work of the rolling pseudo-torques that the wall does not balance.
    pub unbalanced: R,
}

impl<R: Real> StepEnergy<R> {
    /// The six terms in field order.
    pub fn terms(&self) -> [R; 6] {
        [
            self.normal,
            self.sliding,
            self.rolling,
            self.twisting,
            self.stored,
            self.unbalanced,
        ]
    }

    /// From [`Self::terms`].
    pub fn from_terms([normal, sliding, rolling, twisting, stored, unbalanced]: [R; 6]) -> Self {
        StepEnergy {
            normal,
            sliding,
            rolling,
            twisting,
            stored,
            unbalanced,
        }
    }
}

impl std::ops::AddAssign for StepEnergy<f64> {
    fn add_assign(&mut self, e: Self) {
        let mut t = self.terms();
        for (a, b) in t.iter_mut().zip(e.terms()) {
            *a += b;
        }
        *self = Self::from_terms(t);
    }
}

/// What the law computed in one step that the audit reads.
pub struct Parts<R: Real> {
    /// Normal force magnitude `|F_n|` with its dashpot (N).
    pub f_norm: R,
    /// Elastic normal force magnitude `k_n d` (N), eq. 2.
    pub fn_el: R,
    /// Approach speed `v_n` (m/s).
    pub v_n: R,
    /// The normal model the law ran, whose spring holds
    /// [`NormalModel::spring_energy`].
    pub normal: NormalModel,
    /// Tangential force on i (N).
    pub f_t: V3<R>,
    /// Relative tangential velocity at the contact point (m/s).
    pub v_t: V3<R>,
    /// Tangential spring displacement before and after the step (m).
    pub s: (V3<R>, V3<R>),
    /// Tangential stiffness before and after the step (N/m).
    pub k_s: (R, R),
    /// Rolling torques on i and j (N m).
    pub t_roll: (V3<R>, V3<R>),
    /// Rolling spring displacement before and after the step (m).
    pub b: (V3<R>, V3<R>),
    /// Rolling stiffness (N/m); zero without a rolling spring.
    pub k_r: R,
    /// Twisting torque on i (N m).
    pub t_twist: V3<R>,
    /// Twist angle before and after the step (rad).
    pub theta: (R, R),
    /// Twisting stiffness (N m/rad); zero without twisting.
    pub k_t: R,
}

/// The force and torques of each dissipating mechanism of one contact, on
/// body i (and j): what the leapfrog's term needs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mechanisms<R> {
    /// Normal dashpot force on i (N); j gets the opposite.
    pub damping: V3<R>,
    /// Tangential force on i (N; j gets the opposite) and its torques on i
    /// and j (N m).
    pub sliding: [V3<R>; 3],
    /// Rolling torques on i and j (N m).
    pub rolling: [V3<R>; 2],
    /// Twisting torque on i (N m); j gets the opposite.
    pub twisting: V3<R>,
}

impl<R: Real> Mechanisms<R> {
    /// The seven vectors in field order.
    pub fn vectors(&self) -> [V3<R>; 7] {
        let [s0, s1, s2] = self.sliding;
        let [r0, r1] = self.rolling;
        [self.damping, s0, s1, s2, r0, r1, self.twisting]
    }

    /// From [`Self::vectors`].
    pub fn from_vectors([d, s0, s1, s2, r0, r1, t]: [V3<R>; 7]) -> Self {
        Mechanisms {
            damping: d,
            sliding: [s0, s1, s2],
            rolling: [r0, r1],
            twisting: t,
        }
    }
}

/// The step's energy of a contact of kinematics `g`; `PAIR` as in
/// [`super::law::contact`] (a wall contact when false).
#[inline(always)]
pub fn step<R: Real, const PAIR: bool>(g: &Kin<R>, p: &Parts<R>, dt: f64) -> StepEnergy<R> {
    let dt = R::splat(dt);
    let u_s = (
        sliding::stored_energy(p.k_s.0, p.s.0),
        sliding::stored_energy(p.k_s.1, p.s.1),
    );
    let u_r = (
        rolling::stored_energy(p.k_r, p.b.0),
        rolling::stored_energy(p.k_r, p.b.1),
    );
    let u_t = (
        twisting::stored_energy(p.k_t, p.theta.0),
        twisting::stored_energy(p.k_t, p.theta.1),
    );
    let (ti, tj) = p.t_roll;
    let roll_power = -(ti.dot(g.w_i) + tj.dot(g.w_j));
    let twist_power = -p.t_twist.dot(g.w_i - g.w_j);
    let unbalanced = if PAIR {
        R::splat(0.0)
    } else {
        -(ti + tj).dot(g.w_j) * dt
    };
    StepEnergy {
        normal: (p.f_norm - p.fn_el) * p.v_n * dt,
        sliding: -p.f_t.dot(p.v_t) * dt - (u_s.1 - u_s.0),
        rolling: roll_power * dt - (u_r.1 - u_r.0),
        twisting: twist_power * dt - (u_t.1 - u_t.0),
        stored: p.normal.spring_energy(p.fn_el, g.overlap) + u_s.1 + u_r.1 + u_t.1,
        unbalanced,
    }
}

/// The springs' energy (J) that a contact's history holds when the contact
/// ends and the history is forgotten: dissipated by each mechanism, as the
/// model discards it ([`ContactLaw::stored_energy`]). `r_roll` is the
/// contact's rolling radius (m); `overlap` (m) is given where the contact
/// ends while still overlapping (its wall removed), so that the normal
/// spring's energy goes too (to the normal mechanism).
pub fn discarded(
    law: ContactLaw,
    t: &PairTable,
    h: &History,
    r_roll: f64,
    overlap: f64,
) -> StepEnergy<f64> {
    let e = law.stored_energy(&t.k, h, r_roll, overlap);
    StepEnergy {
        normal: e.normal,
        sliding: e.sliding,
        rolling: e.rolling,
        twisting: e.twisting,
        stored: 0.0,
        unbalanced: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Bending, Damping, Geometry, PairCoeffs, Rolling, evaluate_audited};
    use super::*;
    use glam::DVec3;

    /// One source for a contact's spring energy: over a run of changing
    /// kinematics (slipping, rolling, twisting, Mindlin rescaling), for
    /// each normal model with and without the rolling and twisting
    /// springs, between particles (both forms) and at a wall, the `stored`
    /// term of every step's audit equals, to the bit, the law's
    /// [`ContactLaw::stored_energy`] of the history that step left, and the
    /// energy [`discarded`] gives when that history is forgotten sums to it.
    #[test]
    fn the_audit_stores_and_discards_what_the_law_holds() {
        let (r, m) = (0.004, 0.001);
        let i = 0.4 * m * r * r;
        // the third: a soft normal spring, no sliding or rolling friction,
        // so that the twisting spring holds most of the energy
        let cases = [
            (NormalModel::Hooke, 2.0e4, (0.3, 0.05, 0.05)),
            (NormalModel::Hertz, 2.0e4, (0.3, 0.05, 0.05)),
            (NormalModel::Hooke, 1e-3, (0.0, 0.0, 1e9)),
        ];
        for (normal, kn, mu) in cases {
            for (rolling, twisting) in [(Rolling::Epsd, true), (Rolling::Cdt, false)] {
                let law = ContactLaw {
                    normal,
                    damping: Damping::Rd,
                    rolling,
                    bending: Bending::Ssr,
                    twisting,
                };
                let mut c = match normal {
                    NormalModel::Hooke => PairCoeffs::hooke(kn, 6.0e3, 0.5),
                    NormalModel::Hertz => PairCoeffs::hertz(5.0e6, 2.0e6, 0.5),
                };
                ((c.mu_s, c.mu_r, c.mu_t), c.eta_r) = (mu, 0.5);
                let t = PairTable::new(&c);
                let mut hs = [History::default(); 3];
                let mut checked = 0.0;
                for k in 0..400 {
                    let x = k as f64;
                    let n = DVec3::new((1e-3 * x).sin(), 0.0, (1e-3 * x).cos());
                    let d = 5e-5 + 3e-5 * (0.01 * x).sin();
                    let v = DVec3::new(0.01 * (0.03 * x).cos(), 0.02 * (0.05 * x).sin(), 0.0);
                    let w = DVec3::new(2.0 * (0.04 * x).sin(), 3.0 * (0.02 * x).cos(), 4.0);
                    let a = (r, m, i, v, w);
                    let b = (0.7 * r, 0.5 * m, 0.2 * m * r * r, -v, 0.5 * w);
                    let wall = Geometry::wall((n, d), a, (1.5 * r * n, 0.3 * v, 0.2 * w));
                    let pair = Geometry::particles(n, d, a, b);
                    let runs = [
                        (
                            pair,
                            evaluate_audited::<true, true>(law, &t, &pair, &mut hs[0], 1e-5),
                        ),
                        (
                            pair,
                            evaluate_audited::<false, true>(law, &t, &pair, &mut hs[1], 1e-5),
                        ),
                        (
                            wall,
                            evaluate_audited::<false, true>(law, &t, &wall, &mut hs[2], 1e-5),
                        ),
                    ];
                    for ((g, (_, audited)), h) in runs.iter().zip(&hs) {
                        let stored = audited.unwrap().energy.stored;
                        let held = law.stored_energy(&t.k, h, g.r_roll, g.overlap);
                        assert_eq!(stored, held.total(), "{law:?} step {k}");
                        let e = discarded(law, &t, h, g.r_roll, g.overlap);
                        assert_eq!(e.normal + e.sliding + e.rolling + e.twisting, stored);
                        checked += held.twisting + held.rolling;
                    }
                }
                assert_eq!(checked > 0.0, twisting, "{law:?}");
            }
        }
    }
}
