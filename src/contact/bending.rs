//! Bending (rolling) velocity kinematics and the partner-torque rule
//! (eqs. 10, 15, 23, 24).
//!
//! `F_b` is a pseudo-force: only its torques are applied.

use super::Bending;
use glam::DVec3;

/// Bending velocity `V_b` (m/s) of a contact, in the tangent plane.
///
/// - RSR (eq. 10): `V_b = w_i x r_i - w_j x r_j`
/// - SSR (eq. 23): `V_b = w_i x r_i + w_j x r_j`
/// - objective (LAMMPS/LIGGGHTS): `V_b = R_r (w_i - w_j) x n`
///
/// For a wall, `w_j` is the wall's angular velocity and `r_j = p - c_w`, the
/// contact point relative to the nearest point of the wall's axis.
#[inline]
pub fn bending_velocity(
    mode: Bending,
    w_i: DVec3,
    r_i: DVec3,
    w_j: DVec3,
    r_j: DVec3,
    n: DVec3,
    r_roll: f64,
) -> DVec3 {
    let v = match mode {
        Bending::Rsr => w_i.cross(r_i) - w_j.cross(r_j),
        Bending::Ssr => w_i.cross(r_i) + w_j.cross(r_j),
        Bending::Objective => r_roll * (w_i - w_j).cross(n),
    };
    // exact tangent-plane projection (r_j of a wall is not along n)
    v - v.dot(n) * n
}

/// Torques (N m) on i and j of a bending pseudo-force `F_b` acting on i.
///
/// On i: `r_i x F_b`. On j: RSR `r_j x (-F_b)` (eq. 15); SSR `r_j x F_b`
/// (eq. 24); objective `-R_r n x F_b` (equal and opposite to i's).
#[inline]
pub fn bending_torques(
    mode: Bending,
    f_b: DVec3,
    r_i: DVec3,
    r_j: DVec3,
    n: DVec3,
    r_roll: f64,
) -> (DVec3, DVec3) {
    match mode {
        Bending::Rsr => (r_i.cross(f_b), -r_j.cross(f_b)),
        Bending::Ssr => (r_i.cross(f_b), r_j.cross(f_b)),
        Bending::Objective => {
            let t = (r_roll * n).cross(f_b);
            (t, -t)
        }
    }
}

/// Lever arm (m) that turns `|F_b|` into the torque on i: `R_i` for RSR/SSR
/// (`|r_i x F_b|`), `R_r` for the objective form.
#[inline]
pub fn lever(mode: Bending, radius_i: f64, r_roll: f64) -> f64 {
    match mode {
        Bending::Objective => r_roll,
        _ => radius_i,
    }
}

/// [`bending_velocity`] from a contact's geometry. For a particle pair
/// (`PAIR`) the branch vectors lie along n (`r_i = R_i n`, `r_j = -R_j n`), so
/// each form is one cross product and already tangent.
#[inline(always)]
pub fn velocity_of<const PAIR: bool>(mode: Bending, g: &super::Geometry) -> DVec3 {
    if !PAIR {
        return bending_velocity(mode, g.w_i, g.r_i, g.w_j, g.r_j, g.n, g.r_roll);
    }
    match mode {
        Bending::Rsr => (g.radius_i * g.w_i + g.radius_j * g.w_j).cross(g.n),
        Bending::Ssr => (g.radius_i * g.w_i - g.radius_j * g.w_j).cross(g.n),
        Bending::Objective => g.r_roll * (g.w_i - g.w_j).cross(g.n),
    }
}

/// [`bending_torques`] from a contact's geometry (one cross product for a pair).
#[inline(always)]
pub fn torques_of<const PAIR: bool>(
    mode: Bending,
    f_b: DVec3,
    g: &super::Geometry,
) -> (DVec3, DVec3) {
    if !PAIR {
        return bending_torques(mode, f_b, g.r_i, g.r_j, g.n, g.r_roll);
    }
    let q = g.n.cross(f_b);
    match mode {
        Bending::Rsr => (g.radius_i * q, g.radius_j * q),
        Bending::Ssr => (g.radius_i * q, -g.radius_j * q),
        Bending::Objective => (g.r_roll * q, -g.r_roll * q),
    }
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
