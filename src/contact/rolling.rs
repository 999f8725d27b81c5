//! Rolling resistance models (eqs. 4-16, 24): direction-constant torque (CDT),
//! viscous, and the elastic-plastic spring-dashpot (EPSD, the paper's model).

use super::bending::{lever, torques_of, velocity_of};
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

#[inline(always)]
fn project(v: DVec3, n: DVec3) -> DVec3 {
    v - v.dot(n) * n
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
    rolling_torques_of::<false>(model, bend, g, p, fn_el, h, dt)
}

/// [`rolling_torques`], specialised for particle pairs when `PAIR`.
#[inline(always)]
pub fn rolling_torques_of<const PAIR: bool>(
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
        // eq. 7 is a torque: |T_i| = mu_v R_r |F_n| |V_b| (mu_v in s/m), applied
        // through the pseudo-force F_b = -mu_v (R_r / lever) |F_n| V_b so that the
        // partner rule still gives j its torque
        Rolling::Viscous => {
            let vb = velocity_of::<PAIR>(bend, g);
            let arm = lever(bend, g.radius_i, g.r_roll);
            let f_b = -p.mu_v * (g.r_roll / arm) * fn_el * vb;
            torques_of::<PAIR>(bend, f_b, g)
        }
        // eqs. 9-16
        Rolling::Epsd => {
            let vb = velocity_of::<PAIR>(bend, g);
            if !h.started {
                h.vb_prev = vb;
                h.ab_prev = DVec3::ZERO;
            }
            // the previous rates only enter differences: projecting them onto the
            // tangent plane is enough (b itself is rotated, keeping its length)
            let (inc, acc) = taylor_increment(vb, project(h.vb_prev, n), project(h.ab_prev, n), dt);
            h.b = rotate_into_plane(h.b, n) + inc; // eq. 11
            h.vb_prev = vb;
            h.ab_prev = acc;
            let mut f_b = -(p.k_r * h.b + p.nu_r * vb); // eqs. 9, 12
            // eqs. 13, 16: the limit is a torque, |r_i x F_b| <= mu_r R_r |F_n|
            let arm = lever(bend, g.radius_i, g.r_roll);
            let mag2 = f_b.length_squared();
            if mag2 * arm * arm > limit * limit {
                f_b *= limit / (arm * mag2.sqrt());
                h.b = -f_b / p.k_r;
            }
            torques_of::<PAIR>(bend, f_b, g)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom(w_i: DVec3, w_j: DVec3) -> Geometry {
        let (r, m) = (0.01, 0.01);
        Geometry::particles(
            DVec3::X,
            1e-5,
            (r, m, 0.4 * m * r * r, DVec3::ZERO, w_i),
            (r, m, 0.4 * m * r * r, DVec3::ZERO, w_j),
        )
    }

    fn params() -> RollingParams {
        RollingParams {
            mu_r: 0.1,
            mu_v: 2.0,
            k_r: 1e4,
            nu_r: 1.0,
            cdt_threshold: 1e-3,
        }
    }

    /// CDT (eqs. 4-6): `T_i = -mu_r R_r |F_n| w_rel/|w_rel|`, w_rel the tangential
    /// part of `w_i - w_j` (the normal part is twist, ignored), `T_j = -T_i`; zero
    /// below the threshold. Independent of the bending switch. Round-off tolerance.
    #[test]
    fn cdt_torque() {
        let g = geom(DVec3::new(5.0, 2.0, -1.0), DVec3::new(-3.0, 1.0, 1.0));
        let fnel = 2.0;
        let limit = 0.1 * 0.005 * fnel;
        let w_rel = DVec3::new(0.0, 1.0, -2.0);
        for b in [Bending::Rsr, Bending::Ssr, Bending::Objective] {
            let (ti, tj) = rolling_torques(
                Rolling::Cdt,
                b,
                &g,
                &params(),
                fnel,
                &mut History::default(),
                1e-5,
            );
            assert!((ti + limit * w_rel.normalize()).length() < 1e-15);
            assert_eq!(tj, -ti);
        }
        let g = geom(DVec3::new(5.0, 4e-4, 0.0), DVec3::new(5.0, 0.0, 4e-4));
        let (ti, _) = rolling_torques(
            Rolling::Cdt,
            Bending::Ssr,
            &g,
            &params(),
            fnel,
            &mut History::default(),
            1e-5,
        );
        assert_eq!(ti, DVec3::ZERO, "|w_rel| = 5.7e-4 < 1e-3: off");
    }

    /// Viscous (eq. 7, a torque): `|T_i| = mu_v R_r |F_n| |V_b|`, via
    /// `F_b = -mu_v (R_r/R_i) |F_n| V_b` and the partner rule.
    /// SSR on a gear-like pair (`V_b = 2 R w0 y`): `T_i = R x x F_b`.
    #[test]
    fn viscous_torque() {
        let w0 = 4.0;
        let g = geom(w0 * DVec3::Z, -w0 * DVec3::Z);
        let (ti, tj) = rolling_torques(
            Rolling::Viscous,
            Bending::Ssr,
            &g,
            &params(),
            2.0,
            &mut History::default(),
            1e-5,
        );
        let fb = -2.0 * (0.005 / 0.01) * 2.0 * (2.0 * 0.01 * w0) * DVec3::Y;
        let want = (0.01 * DVec3::X).cross(fb);
        // eq. 7 in N m: mu_v R_r |F_n| |V_b|
        assert!((ti.length() - 2.0 * 0.005 * 2.0 * (2.0 * 0.01 * w0)).abs() < 1e-15);
        assert!((ti - want).length() < 1e-15 && (tj + want).length() < 1e-15);
        assert!(ti.z < 0.0, "opposes w_i");
    }
}
