//! Rolling resistance models (eqs. 4-16, 24): direction-constant torque (CDT),
//! viscous, and the elastic-plastic spring-dashpot (EPSD, the paper's model).

use super::bending::{lever, torques as bending_torques, velocity};
use super::history::{project, rotate_into_plane, taylor_increment};
use super::law::{Kin, State};
use super::real::{Real, V3, select_with};
use super::{Bending, Geometry, History, Rolling};
use glam::DVec3;

/// The effective rolling mass per effective mass, `m_r* / m*` (eq. 12):
/// `1.4 m R^2` is a solid sphere's moment of inertia about its contact
/// point, so `m_r* = 1 / (1/(1.4 m_i) + 1/(1.4 m_j)) = 1.4 m*` (`1.4 m_i`
/// against a wall).
pub const MASS_FACTOR: f64 = 1.4;

/// The effective rolling mass `m_r*` (kg) of a contact of effective mass
/// `m_eff` (kg), eq. 12.
#[inline(always)]
pub fn mass(m_eff: f64) -> f64 {
    MASS_FACTOR * m_eff
}

/// The rolling stiffness `k_r` (N/m): `given`, or by default the contact's
/// tangential stiffness `k_tan` (the paper's `k_r = k_s`, eq. 9).
#[inline(always)]
pub fn stiffness<R: Real>(given: Option<R>, k_tan: R) -> R {
    given.unwrap_or(k_tan)
}

/// The energy (J) the EPSD bending spring of stiffness `k_r` (N/m) holds
/// at displacement `b` (m): `k_r |b|^2 / 2` (eqs. 9, 11).
#[inline(always)]
pub fn stored_energy<R: Real>(k_r: R, b: V3<R>) -> R {
    R::splat(0.5) * k_r * b.length_squared()
}

impl Rolling {
    /// Whether the model has a spring, whose displacement the history
    /// keeps: EPSD only.
    #[inline(always)]
    pub fn has_spring(self) -> bool {
        self == Rolling::Epsd
    }
}

/// What a rolling model needs besides geometry and history.
#[derive(Clone, Copy, Debug)]
pub struct RollingParams<R> {
    /// Rolling friction coefficient `mu_r` (dimensionless).
    pub mu_r: R,
    /// Viscous rolling coefficient `mu_v` (s/m), eq. 7.
    pub mu_v: R,
    /// Rolling spring stiffness `k_r` (N/m).
    pub k_r: R,
    /// Rolling dashpot `nu_r = 2 eta_r sqrt(k_r m_r*)` (kg/s), eq. 12.
    pub nu_r: R,
    /// CDT switches off below this relative angular speed (rad/s).
    pub cdt_threshold: R,
}

/// Rolling torques `(T_i, T_j)` (N m) of `model` for elastic normal force
/// `fn_el` (N); `model` is not [`Rolling::None`].
#[inline(always)]
pub fn torques<R: Real, const PAIR: bool>(
    model: Rolling,
    bend: Bending,
    g: &Kin<R>,
    p: &RollingParams<R>,
    fn_el: R,
    h: &mut State<R>,
    dt: f64,
) -> (V3<R>, V3<R>) {
    let limit = p.mu_r * g.r_roll * fn_el;
    match model {
        Rolling::None => (V3::zero(), V3::zero()),
        Rolling::Cdt => cdt(g, p, limit),
        Rolling::Viscous => viscous::<R, PAIR>(bend, g, p, fn_el),
        Rolling::Epsd => epsd::<R, PAIR>(bend, g, p, limit, h, dt),
    }
}

/// CDT (eqs. 4-6): `T_i = -mu_r R_r |F_n| w_rel/|w_rel|` on `w_rel`, the
/// tangential part of `w_i - w_j`, `T_j = -T_i`; zero below the threshold
/// speed. `limit` is `mu_r R_r |F_n|`.
#[inline(always)]
pub fn cdt<R: Real>(g: &Kin<R>, p: &RollingParams<R>, limit: R) -> (V3<R>, V3<R>) {
    let w_rel = project(g.w_i - g.w_j, g.n);
    let mag = w_rel.length_squared().sqrt();
    let off = mag.lt(p.cdt_threshold);
    select_with(
        off,
        #[inline(always)]
        || (V3::zero(), V3::zero()),
        #[inline(always)]
        || {
            let t = w_rel.scale(-limit / mag);
            (t, -t)
        },
    )
}

/// Viscous (eq. 7), a torque: `|T_i| = mu_v R_r |F_n| |V_b|` (mu_v in s/m),
/// applied through the pseudo-force `F_b = -mu_v (R_r / lever) |F_n| V_b`
/// so that the partner rule still gives j its torque.
#[inline(always)]
pub fn viscous<R: Real, const PAIR: bool>(
    bend: Bending,
    g: &Kin<R>,
    p: &RollingParams<R>,
    fn_el: R,
) -> (V3<R>, V3<R>) {
    let vb = velocity::<R, PAIR>(bend, g);
    let arm = lever(bend, g.radius_i, g.r_roll);
    let f_b = vb.scale(-p.mu_v * (g.r_roll / arm) * fn_el);
    bending_torques::<R, PAIR>(bend, f_b, g)
}

/// EPSD (eqs. 9-16): the bending spring `b` follows the Taylor update of
/// `V_b` (eq. 11) after being rotated into the tangent plane; trial
/// `F_b = -(k_r b + nu_r V_b)` (eqs. 9, 12), limited so that the torque on
/// i stays within `limit = mu_r R_r |F_n|` (eqs. 13, 16), with the spring
/// reset `b = -F_b / k_r` on the limit.
#[inline(always)]
pub fn epsd<R: Real, const PAIR: bool>(
    bend: Bending,
    g: &Kin<R>,
    p: &RollingParams<R>,
    limit: R,
    h: &mut State<R>,
    dt: f64,
) -> (V3<R>, V3<R>) {
    let n = g.n;
    let vb = velocity::<R, PAIR>(bend, g);
    // a fresh contact has no previous rates: V_b now, no acceleration
    let vp = V3::select(h.started, h.vb_prev, vb);
    let ap = V3::select(h.started, h.ab_prev, V3::zero());
    // the previous rates only enter differences: projecting them onto the
    // tangent plane is enough (b itself is rotated, keeping its length)
    let (inc, acc) = taylor_increment::<R, _>(vb, project(vp, n), project(ap, n), dt);
    let b = rotate_into_plane(h.b, n) + inc; // eq. 11
    h.vb_prev = vb;
    h.ab_prev = acc;
    let f_b = -(b.scale(p.k_r) + vb.scale(p.nu_r));
    let arm = lever(bend, g.radius_i, g.r_roll);
    let mag2 = f_b.length_squared();
    let roll = (mag2 * arm * arm).gt(limit * limit);
    let f;
    (f, h.b) = select_with(
        roll,
        #[inline(always)]
        || {
            let f_lim = f_b.scale(limit / (arm * mag2.sqrt()));
            (f_lim, (-f_lim) / p.k_r)
        },
        #[inline(always)]
        || (f_b, b),
    );
    bending_torques::<R, PAIR>(bend, f, g)
}

/// [`torques`] of the general form on one contact's [`Geometry`] and
/// [`History`] (zero for [`Rolling::None`]).
pub fn rolling_torques(
    model: Rolling,
    bend: Bending,
    g: &Geometry,
    p: &RollingParams<f64>,
    fn_el: f64,
    h: &mut History,
    dt: f64,
) -> (DVec3, DVec3) {
    let mut s = State::of(h);
    let (a, b) = torques::<f64, false>(model, bend, &Kin::of(g), p, fn_el, &mut s, dt);
    s.store(h);
    (a.to_dvec3(), b.to_dvec3())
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

    fn params() -> RollingParams<f64> {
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
