//! Tangential spring-dashpot with a Coulomb slider (eqs. 1, 3), the
//! contact-point velocity it acts on, and the Mindlin rescaling of the
//! Hertzian spring.

use super::history::rotate_into_plane;
use super::law::Kin;
use super::real::{Real, V3, select_with};

/// Relative velocity of the contact point, i against j:
/// `(v_i + w_i x r_i) - (v_j + w_j x r_j)`; for a particle pair (`PAIR`,
/// `r_i = R_i n`, `r_j = -R_j n`) `v_i - v_j + (R_i w_i + R_j w_j) x n`.
/// Its normal part is the approach speed (a wall's rotation can add to it).
#[inline(always)]
pub fn contact_velocity<R: Real, const PAIR: bool>(g: &Kin<R>) -> V3<R> {
    if PAIR {
        (g.v_i - g.v_j) + (g.w_i.scale(g.radius_i) + g.w_j.scale(g.radius_j)).cross(g.n)
    } else {
        (g.v_i + g.w_i.cross(g.r_i)) - (g.v_j + g.w_j.cross(g.r_j))
    }
}

/// The energy (J) the tangential spring of stiffness `k` (N/m) holds at
/// displacement `s` (m): `k |s|^2 / 2` (eq. 1).
#[inline(always)]
pub fn stored_energy<R: Real>(k: R, s: V3<R>) -> R {
    R::splat(0.5) * k * s.length_squared()
}

/// Mindlin: new contact area carries no stress, so a stiffening spring
/// (`k_tan` above the previous step's) keeps its force (`s` scaled by
/// `k_old / k_new`); a softening one keeps `s`. Records `k_tan` for the next step.
#[inline(always)]
pub fn mindlin<R: Real>(s: &mut V3<R>, k_tan_prev: &mut R, k_tan: R, started: R::Mask) {
    let stiffens = R::and(
        started,
        R::and(k_tan.gt(*k_tan_prev), k_tan.gt(R::splat(0.0))),
    );
    let kept = *s;
    *s = select_with(
        stiffens,
        #[inline(always)]
        || kept.scale(*k_tan_prev / k_tan),
        #[inline(always)]
        || kept,
    );
    *k_tan_prev = k_tan;
}

/// Tangential force on particle i (N), updating the spring displacement `s` (m).
///
/// `s` is first rotated into the current tangent plane (keeping its length),
/// then incremented by `v_t dt`. Trial force `F_t = -k s - nu v_t`; if
/// `|F_t| > mu |F_n|` it is scaled onto the Coulomb limit and the spring is
/// reset to carry it, `s = -F_t / k` (eq. 1).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn tangential<R: Real>(
    s: &mut V3<R>,
    n: V3<R>,
    v_t: V3<R>,
    k: R,
    nu: R,
    mu: R,
    fn_el: R,
    dt: f64,
) -> V3<R> {
    *s = rotate_into_plane(*s, n) + v_t.scale(R::splat(dt));
    let f = s.scale(-k) - v_t.scale(nu);
    let limit = mu * fn_el;
    let mag2 = f.length_squared();
    let slip = mag2.gt(limit * limit);
    let trial = (f, *s);
    let f_t;
    (f_t, *s) = select_with(
        slip,
        #[inline(always)]
        || {
            let f_lim = f.scale(limit / mag2.sqrt());
            (f_lim, (-f_lim) / k)
        },
        #[inline(always)]
        || trial,
    );
    f_t
}

/// Torques (N m) on i and j of the tangential force `F_t` on i:
/// `r_i x F_t` and `r_j x (-F_t)` (one cross product with n for a pair).
#[inline(always)]
pub fn torques<R: Real, const PAIR: bool>(f_t: V3<R>, g: &Kin<R>) -> (V3<R>, V3<R>) {
    if PAIR {
        let q = g.n.cross(f_t);
        (q.scale(g.radius_i), q.scale(g.radius_j))
    } else {
        (g.r_i.cross(f_t), g.r_j.cross(-f_t))
    }
}
