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
use super::{ContactLaw, History, NormalModel, PairTable, Rolling};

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
    /// `|F_n|` with its dashpot, and the elastic part `k_n d` (N).
    pub f_norm: R,
    pub fn_el: R,
    /// Approach speed `v_n` (m/s).
    pub v_n: R,
    /// `1/2` (Hooke) or `2/5` (Hertz): the normal spring holds `c |F_n| d`.
    pub normal_energy: f64,
    /// Tangential force on i (N) and relative tangential velocity (m/s).
    pub f_t: V3<R>,
    pub v_t: V3<R>,
    /// Tangential spring before and after (m), its stiffness before and
    /// after (N/m).
    pub s: (V3<R>, V3<R>),
    pub k_s: (R, R),
    /// Rolling torques on i and j (N m); the rolling spring before and
    /// after (m) and its stiffness (N/m), zero without one.
    pub t_roll: (V3<R>, V3<R>),
    pub b: (V3<R>, V3<R>),
    pub k_r: R,
    /// Twisting torque on i (N m); twist angle before and after (rad) and
    /// the twisting stiffness (N m/rad), zero without twisting.
    pub t_twist: V3<R>,
    pub theta: (R, R),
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
    let (dt, half) = (R::splat(dt), R::splat(0.5));
    let spring = |k: R, x2: R| half * k * x2;
    let u_s = (
        spring(p.k_s.0, p.s.0.length_squared()),
        spring(p.k_s.1, p.s.1.length_squared()),
    );
    let u_r = (
        spring(p.k_r, p.b.0.length_squared()),
        spring(p.k_r, p.b.1.length_squared()),
    );
    let u_t = (
        spring(p.k_t, p.theta.0 * p.theta.0),
        spring(p.k_t, p.theta.1 * p.theta.1),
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
        stored: R::splat(p.normal_energy) * p.fn_el * g.overlap + u_s.1 + u_r.1 + u_t.1,
        unbalanced,
    }
}

/// The springs' energy (J) that a contact's history holds when the contact
/// ends and the history is forgotten: dissipated by each mechanism, as the
/// model discards it. `r_roll` is the contact's rolling radius (m);
/// `overlap` (m) is given where the contact ends while still overlapping
/// (its wall removed), so that the normal spring's energy goes too (to the
/// normal mechanism).
pub fn discarded(
    law: ContactLaw,
    t: &PairTable,
    h: &History,
    r_roll: f64,
    overlap: f64,
) -> StepEnergy<f64> {
    let c = &t.c;
    let (k_tan, normal) = match law.normal {
        NormalModel::Hooke => (c.ks, 0.5 * c.kn * overlap * overlap),
        NormalModel::Hertz => {
            let d = overlap.max(0.0);
            (
                h.k_tan_prev,
                0.4 * 4.0 / 3.0 * c.e_star * (r_roll * d).sqrt() * d * d,
            )
        }
    };
    let k_r = c.kr.unwrap_or(k_tan);
    let k_t = c.kt.unwrap_or(k_tan * r_roll * r_roll);
    let rolling = if law.rolling == Rolling::Epsd {
        0.5 * k_r * h.b.length_squared()
    } else {
        0.0
    };
    let twisting = if law.twisting {
        0.5 * k_t * h.twist * h.twist
    } else {
        0.0
    };
    StepEnergy {
        normal,
        sliding: 0.5 * k_tan * h.s.length_squared(),
        rolling,
        twisting,
        stored: 0.0,
        unbalanced: 0.0,
    }
}

/// The energy (J) the springs of a contact with history `h` and overlap
/// `overlap` (m) hold: the sum of [`discarded`]'s terms, the same as the
/// `stored` term of [`step`] after the step that left `h` (normal spring
/// `k_n d^2 / 2` or `2/5 |F_n| d`, the tangential, rolling and twisting
/// springs at the stiffness the history keeps). `r_roll` is `R*` (m).
pub fn held(law: ContactLaw, t: &PairTable, h: &History, r_roll: f64, overlap: f64) -> f64 {
    let e = discarded(law, t, h, r_roll, overlap);
    e.normal + e.sliding + e.rolling + e.twisting
}
