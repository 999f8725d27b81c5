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
