//! Tangential spring-dashpot with a Coulomb slider (eqs. 1, 3).

use super::history::rotate_into_plane;
use glam::DVec3;

/// Tangential force on particle i (N), updating the spring displacement `s` (m).
///
/// `s` is first rotated into the current tangent plane (keeping its length),
/// then incremented by `v_t dt`. Trial force `F_t = -k s - nu v_t`; if
/// `|F_t| > mu |F_n|` it is scaled onto the Coulomb limit and the spring is
/// reset to carry it, `s = -F_t / k` (eq. 1).
#[inline]
pub fn tangential(
    s: &mut DVec3,
    n: DVec3,
    v_t: DVec3,
    k: f64,
    nu: f64,
    mu: f64,
    fn_el: f64,
    dt: f64,
) -> DVec3 {
    *s = rotate_into_plane(*s, n) + v_t * dt;
    let mut f = -k * *s - nu * v_t;
    let limit = mu * fn_el;
    let mag2 = f.length_squared();
    if mag2 > limit * limit {
        f *= limit / mag2.sqrt();
        *s = -f / k;
    }
    f
}
