//! Bending (rolling) velocity kinematics and the partner-torque rule
//! (eqs. 10, 15, 23, 24).
//!
//! `F_b` is a pseudo-force: only its torques are applied.

use super::Bending;
use super::history::project;
use super::law::Kin;
use super::real::{Real, V3};
use glam::DVec3;

/// Bending velocity `V_b` (m/s) of a contact, in the tangent plane.
///
/// - RSR (eq. 10): `V_b = w_i x r_i - w_j x r_j`
/// - SSR (eq. 23): `V_b = w_i x r_i + w_j x r_j`
/// - objective (LAMMPS/LIGGGHTS): `V_b = R_r (w_i - w_j) x n`
///
/// For a particle pair (`PAIR`) the branch vectors lie along n (`r_i = R_i
/// n`, `r_j = -R_j n`), so each form is one cross product and already
/// tangent. For a wall, `w_j` is the wall's angular velocity and `r_j = p -
/// c_w`, the contact point relative to the nearest point of the wall's
/// axis, and the result is projected onto the tangent plane exactly.
#[inline(always)]
pub fn velocity<R: Real, const PAIR: bool>(mode: Bending, g: &Kin<R>) -> V3<R> {
    let (n, w_i, w_j) = (g.n, g.w_i, g.w_j);
    match mode {
        Bending::Rsr if PAIR => (w_i.scale(g.radius_i) + w_j.scale(g.radius_j)).cross(n),
        Bending::Rsr => project(w_i.cross(g.r_i) - w_j.cross(g.r_j), n),
        Bending::Ssr if PAIR => (w_i.scale(g.radius_i) - w_j.scale(g.radius_j)).cross(n),
        Bending::Ssr => project(w_i.cross(g.r_i) + w_j.cross(g.r_j), n),
        Bending::Objective if PAIR => (w_i - w_j).cross(n).scale(g.r_roll),
        Bending::Objective => project((w_i - w_j).cross(n).scale(g.r_roll), n),
    }
}

/// Torques (N m) on i and j of a bending pseudo-force `F_b` acting on i.
///
/// On i: `r_i x F_b`. On j: RSR `r_j x (-F_b)` (eq. 15); SSR `r_j x F_b`
/// (eq. 24); objective `-R_r n x F_b` (equal and opposite to i's). One cross
/// product with n for a pair (`PAIR`).
#[inline(always)]
pub fn torques<R: Real, const PAIR: bool>(mode: Bending, f_b: V3<R>, g: &Kin<R>) -> (V3<R>, V3<R>) {
    if PAIR {
        let q = g.n.cross(f_b);
        return match mode {
            Bending::Rsr => (q.scale(g.radius_i), q.scale(g.radius_j)),
            Bending::Ssr => (q.scale(g.radius_i), q.scale(-g.radius_j)),
            Bending::Objective => (q.scale(g.r_roll), q.scale(-g.r_roll)),
        };
    }
    match mode {
        Bending::Rsr => (g.r_i.cross(f_b), -g.r_j.cross(f_b)),
        Bending::Ssr => (g.r_i.cross(f_b), g.r_j.cross(f_b)),
        Bending::Objective => {
            let t = g.n.scale(g.r_roll).cross(f_b);
            (t, -t)
        }
    }
}

/// Lever arm (m) that turns `|F_b|` into the torque on i: `R_i` for RSR/SSR
/// (`|r_i x F_b|`), `R_r` for the objective form.
#[inline(always)]
pub fn lever<R: Real>(mode: Bending, radius_i: R, r_roll: R) -> R {
    match mode {
        Bending::Objective => r_roll,
        _ => radius_i,
    }
}

/// [`velocity`] of the general form from plain vectors.
pub fn bending_velocity(
    mode: Bending,
    w_i: DVec3,
    r_i: DVec3,
    w_j: DVec3,
    r_j: DVec3,
    n: DVec3,
    r_roll: f64,
) -> DVec3 {
    let g = Kin {
        n: n.into(),
        r_i: r_i.into(),
        r_j: r_j.into(),
        w_i: w_i.into(),
        w_j: w_j.into(),
        r_roll,
        ..Kin::default()
    };
    velocity::<f64, false>(mode, &g).to_dvec3()
}

/// [`torques`] of the general form from plain vectors.
pub fn bending_torques(
    mode: Bending,
    f_b: DVec3,
    r_i: DVec3,
    r_j: DVec3,
    n: DVec3,
    r_roll: f64,
) -> (DVec3, DVec3) {
    let g = Kin {
        n: n.into(),
        r_i: r_i.into(),
        r_j: r_j.into(),
        r_roll,
        ..Kin::default()
    };
    let (a, b) = torques::<f64, false>(mode, f_b.into(), &g);
    (a.to_dvec3(), b.to_dvec3())
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: f64 = 0.01;

    /// Gear-like pair (n = x, w_i = w0 z, w_j = -w0 z): RSR 0, SSR `2 R w0 y`,
    /// objective `R_r 2 w0 y = R w0 y` (R_r = R/2). Exact to round-off.
    #[test]
    fn gear_like_velocities() {
        let (n, w) = (DVec3::X, 3.0 * DVec3::Z);
        let v = |m| bending_velocity(m, w, R * n, -w, -R * n, n, 0.5 * R);
        assert_eq!(v(Bending::Rsr), DVec3::ZERO);
        assert!((v(Bending::Ssr) - 2.0 * R * 3.0 * DVec3::Y).length() < 1e-15);
        assert!((v(Bending::Objective) - R * 3.0 * DVec3::Y).length() < 1e-15);
    }

    /// Partner rule for equal radii (r_j = -r_i): RSR `T_j = r_j x (-F_b) = +T_i`
    /// (eq. 15: the pair's torques add up, no angular-momentum balance);
    /// SSR `T_j = r_j x F_b = -T_i` (eq. 24); objective `T_j = -T_i` with lever R_r.
    #[test]
    fn partner_rule() {
        let n = DVec3::new(0.0, 0.6, 0.8);
        let fb = DVec3::new(1.0, 0.8, -0.6); // in the tangent plane
        assert!(fb.dot(n).abs() < 1e-15);
        let (ti, tj) = bending_torques(Bending::Rsr, fb, R * n, -R * n, n, 0.5 * R);
        assert_eq!(ti, tj);
        assert_eq!(ti, (R * n).cross(fb));
        let (ti, tj) = bending_torques(Bending::Ssr, fb, R * n, -R * n, n, 0.5 * R);
        assert_eq!(ti, -tj);
        let (ti, tj) = bending_torques(Bending::Objective, fb, R * n, -R * n, n, 0.5 * R);
        assert_eq!(ti, -tj);
        assert!(
            (ti.length() - 0.5 * R * fb.length()).abs() < 1e-15,
            "lever R_r"
        );
        assert_eq!(lever(Bending::Objective, R, 0.5 * R), 0.5 * R);
        assert_eq!(lever(Bending::Ssr, R, 0.5 * R), R);
        assert_eq!(lever(Bending::Rsr, R, 0.5 * R), R);
    }
}
