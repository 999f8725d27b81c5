//! Rolling resistance models (eqs. 4-16, 24): direction-constant torque (CDT),
//! viscous, and the elastic-plastic spring-dashpot (EPSD, the paper's model).

use super::bending::{bending_torques, bending_velocity, lever};
use super::history::{History, rotate_into_plane, taylor_increment};
use super::{Bending, Geometry, Rolling};
use glam::DVec3;

/// What a rolling model needs besides geometry and history.
#[derive(Clone, Copy, Debug)]
pub struct RollingParams {
    /// Rolling friction coefficient `mu_r` (dimensionless).
    pub mu_r: f64,
    /// Viscous rolling coefficient `mu_v` (s/m), eq. 7.
    pub mu_v: f64,
    /// Rolling spring stiffness `k_r` (N/m).
    pub k_r: f64,
    /// Rolling dashpot `nu_r = 2 eta_r sqrt(k_r m_r*)` (kg/s), eq. 12.
    pub nu_r: f64,
    /// CDT switches off below this relative angular speed (rad/s).
    pub cdt_threshold: f64,
}

/// Rolling torques `(T_i, T_j)` (N m) for elastic normal force `fn_el` (N).
#[inline]
pub fn rolling_torques(
    model: Rolling,
    bend: Bending,
    g: &Geometry,
    p: &RollingParams,
    fn_el: f64,
    h: &mut History,
    dt: f64,
) -> (DVec3, DVec3) {
    let n = g.n;
    let limit = p.mu_r * g.r_roll * fn_el;
    match model {
        Rolling::None => (DVec3::ZERO, DVec3::ZERO),
        // eqs. 4-6: T_i = -mu_r R_r |F_n| w_rel/|w_rel|, on w_rel = (w_i - w_j) in the tangent plane
        Rolling::Cdt => {
            let w_rel = g.w_i - g.w_j;
            let w_rel = w_rel - w_rel.dot(n) * n;
            let mag = w_rel.length();
            if mag < p.cdt_threshold {
                return (DVec3::ZERO, DVec3::ZERO);
            }
            let t = -limit / mag * w_rel;
            (t, -t)
        }
        // eq. 7: F_b = -mu_v R_r |F_n| V_b
        Rolling::Viscous => {
            let vb = bending_velocity(bend, g.w_i, g.r_i, g.w_j, g.r_j, n, g.r_roll);
            let f_b = -p.mu_v * g.r_roll * fn_el * vb;
            bending_torques(bend, f_b, g.r_i, g.r_j, n, g.r_roll)
        }
        // eqs. 9-16
        Rolling::Epsd => {
            let vb = bending_velocity(bend, g.w_i, g.r_i, g.w_j, g.r_j, n, g.r_roll);
            if !h.started {
                h.vb_prev = vb;
                h.ab_prev = DVec3::ZERO;
            }
            let (inc, acc) = taylor_increment(
                vb,
                rotate_into_plane(h.vb_prev, n),
                rotate_into_plane(h.ab_prev, n),
                dt,
            );
            h.b = rotate_into_plane(h.b, n) + inc; // eq. 11
            h.vb_prev = vb;
            h.ab_prev = acc;
            let mut f_b = -(p.k_r * h.b + p.nu_r * vb); // eqs. 9, 12
            // eqs. 13, 16: the limit is a torque, |r_i x F_b| <= mu_r R_r |F_n|
            let arm = lever(bend, g.radius_i, g.r_roll);
            let mag = f_b.length();
            if mag * arm > limit {
                f_b *= limit / (arm * mag);
                h.b = -f_b / p.k_r;
            }
            bending_torques(bend, f_b, g.r_i, g.r_j, n, g.r_roll)
        }
    }
}
