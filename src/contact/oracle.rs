//! Today's scalar law, kept as the oracle the generic compositions are
//! checked against (test builds only).
#![allow(dead_code, clippy::too_many_arguments)]

pub mod normal {

    use crate::contact::{NormalModel, PairCoeffs};

    /// Elastic normal force magnitude `|F_n|` (N) and the current normal and
    /// tangential stiffnesses (N/m) for an overlap `d` (m).
    ///
    /// - Hooke (eq. 2): `|F_n| = k_n d`, stiffnesses `k_n`, `k_s`.
    /// - Hertz-Mindlin: `|F_n| = 4/3 E* sqrt(R* d) d`, `S_n = 2 E* sqrt(R* d)`,
    ///   `S_t = 8 G* sqrt(R* d)`.
    #[inline]
    pub fn elastic(model: NormalModel, c: &PairCoeffs, d: f64, r_eff: f64) -> (f64, f64, f64) {
        match model {
            NormalModel::Hooke => (c.kn * d, c.kn, c.ks),
            NormalModel::Hertz => {
                let a = (r_eff * d).sqrt();
                (
                    4.0 / 3.0 * c.e_star * a * d,
                    2.0 * c.e_star * a,
                    8.0 * c.g_star * a,
                )
            }
        }
    }

    /// Dashpot coefficient (kg/s) matching a damping ratio for a spring of
    /// stiffness `k` on mass `m`: `2 beta sqrt(k m)` (eq. 3); the Hertzian law
    /// carries the usual `sqrt(5/6)` factor of its non-linear spring.
    #[inline]
    pub fn dashpot(model: NormalModel, beta: f64, k: f64, m: f64) -> f64 {
        let base = 2.0 * beta * (k * m).sqrt();
        match model {
            NormalModel::Hooke => base,
            NormalModel::Hertz => base * (5.0f64 / 6.0).sqrt(),
        }
    }
}

pub mod damping {

    use crate::contact::Damping;

    /// Damping ratio from a restitution coefficient (eq. 3):
    /// `beta(e) = ln(1/e) / sqrt(pi^2 + ln(1/e)^2)`.
    pub fn beta_from_restitution(e: f64) -> f64 {
        let l = (1.0 / e).ln();
        l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
    }

    /// Restitution a linear spring-dashpot gives under NRD for damping ratio `beta`
    /// (damping on approach only, free elastic return):
    /// `e = exp(-beta/sqrt(1-beta^2) * atan(sqrt(1-beta^2)/beta))`.
    pub fn nrd_restitution(beta: f64) -> f64 {
        let s = (1.0 - beta * beta).sqrt();
        (-beta / s * (s / beta).atan()).exp()
    }

    /// Signed magnitude of the normal damping force along `-n` on particle i (N),
    /// for dashpot coefficient `nu` (kg/s) and approach speed `v_n` (m/s, positive
    /// while closing in).
    /// - RD (eq. 26): `nu v_n` always (may pull while separating).
    /// - NRD (eq. 27): `max(nu v_n, 0)`: damping on approach only.
    #[inline]
    pub fn normal_damping(mode: Damping, nu: f64, v_n: f64) -> f64 {
        match mode {
            Damping::Rd => nu * v_n,
            Damping::Nrd => (nu * v_n).max(0.0),
        }
    }
}

pub mod sliding {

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
}

pub mod bending {

    use crate::contact::Bending;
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
    pub fn velocity_of<const PAIR: bool>(mode: Bending, g: &crate::contact::Geometry) -> DVec3 {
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
        g: &crate::contact::Geometry,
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
}

pub mod rolling {

    use super::bending::{lever, torques_of, velocity_of};
    use super::history::{rotate_into_plane, taylor_increment};
    use crate::contact::History;
    use crate::contact::{Bending, Geometry, Rolling};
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
                let (inc, acc) =
                    taylor_increment(vb, project(h.vb_prev, n), project(h.ab_prev, n), dt);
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
}

pub mod twisting {

    use super::history::taylor_increment;
    use crate::contact::Geometry;
    use crate::contact::History;
    use glam::DVec3;

    /// What the twisting model needs besides geometry and history.
    #[derive(Clone, Copy, Debug)]
    pub struct TwistingParams {
        /// Twisting friction coefficient `mu_t` (dimensionless).
        pub mu_t: f64,
        /// Twisting spring `k_t` (N m/rad); default `k_s R_r^2`.
        pub k_t: f64,
        /// Twisting dashpot `nu_t = 2 eta_r sqrt(k_t I_t*)` (N m s/rad).
        pub nu_t: f64,
    }

    /// Twisting torque on i (N m) for elastic normal force `fn_el` (N); j gets the
    /// opposite (eq. 22).
    ///
    /// `w_t = (w_i - w_j) . n` (eq. 18), the twist angle follows the Taylor update
    /// (eq. 19), trial torque `T = -(k_t theta + nu_t w_t)` (eq. 20), limited to
    /// `mu_t R_r |F_n|` with the spring reset `theta = -T/k_t` on the limit (eq. 21).
    #[inline]
    pub fn twisting_torque(
        g: &Geometry,
        p: &TwistingParams,
        fn_el: f64,
        h: &mut History,
        dt: f64,
    ) -> DVec3 {
        let wt = (g.w_i - g.w_j).dot(g.n);
        if !h.started {
            h.wt_prev = wt;
            h.at_prev = 0.0;
        }
        let (inc, acc) = taylor_increment(wt, h.wt_prev, h.at_prev, dt);
        h.twist += inc;
        h.wt_prev = wt;
        h.at_prev = acc;
        let mut t = -(p.k_t * h.twist + p.nu_t * wt);
        let limit = p.mu_t * g.r_roll * fn_el;
        if t.abs() > limit {
            t = limit.copysign(t);
            h.twist = -t / p.k_t;
        }
        t * g.n
    }
}

pub mod history {
    use glam::DVec3;
    /// Rotates a history vector into the tangent plane of the current normal,
    /// keeping its length (the paper's "rotate, then increment" rule for eq. 1).
    #[inline]
    pub fn rotate_into_plane(v: DVec3, n: DVec3) -> DVec3 {
        let len2 = v.length_squared();
        if len2 == 0.0 {
            return v;
        }
        let p = v - v.dot(n) * n;
        let p2 = p.length_squared();
        if p2 == 0.0 {
            return DVec3::ZERO;
        }
        p * (len2 / p2).sqrt()
    }

    /// Third-order Taylor increment of a displacement from its rate (eq. 11 / eq. 19):
    /// `x += V dt + A dt^2/2 + (A - A_prev) dt^2/6`, with `A = (V - V_prev)/dt`.
    /// Returns `(increment, A)`.
    #[inline]
    pub fn taylor_increment<T>(rate: T, rate_prev: T, acc_prev: T, dt: f64) -> (T, T)
    where
        T: Copy
            + std::ops::Sub<Output = T>
            + std::ops::Add<Output = T>
            + std::ops::Mul<f64, Output = T>,
    {
        let acc = (rate - rate_prev) * (1.0 / dt);
        let inc = rate * dt + acc * (0.5 * dt * dt) + (acc - acc_prev) * (dt * dt / 6.0);
        (inc, acc)
    }
}

use crate::contact::{ContactLaw, ContactOut, Geometry, History, NormalModel, PairTable, Rolling};
/// [`evaluate`] with the pair kind's constants derived once. `PAIR` selects
/// the particle-pair specialisation, valid when `r_i = R_i n` and
/// `r_j = -R_j n` (as [`Geometry::particles`] builds them): every `w x r`
/// and `r x F` then collapses to one cross product with n. Walls use
/// `PAIR = false`, the general form.
#[inline(always)]
pub fn evaluate_with<const PAIR: bool>(
    law: ContactLaw,
    t: &PairTable,
    g: &Geometry,
    h: &mut History,
    dt: f64,
) -> ContactOut {
    let c = &t.c;
    let n = g.n;
    // normal: elastic (eq. 2) + damping (eqs. 26-27)
    let (fn_el, k_n, k_tan) = normal::elastic(law.normal, c, g.overlap, g.r_eff);
    // dashpots (eqs. 3, 12, 20)
    let (nu_n, nu_s, nu_r, nu_t, k_r, k_t) = match law.normal {
        NormalModel::Hooke => {
            let sm = g.sqrt_m_eff;
            let k_t = c.kt.unwrap_or(c.ks * g.r_roll * g.r_roll);
            let nu_t = if c.kt.is_some() {
                t.a_t
            } else {
                t.a_t * g.r_roll
            } * g.sqrt_i_twist;
            (
                t.a_n * sm,
                t.a_s * sm,
                t.a_r * sm,
                nu_t,
                c.kr.unwrap_or(c.ks),
                k_t,
            )
        }
        NormalModel::Hertz => {
            let k_r = c.kr.unwrap_or(k_tan);
            let k_t = c.kt.unwrap_or(k_tan * g.r_roll * g.r_roll);
            (
                normal::dashpot(law.normal, c.beta, k_n, g.m_eff),
                normal::dashpot(law.normal, c.beta, k_tan, g.m_eff),
                2.0 * c.eta_r * (k_r * g.m_roll).sqrt(),
                2.0 * c.eta_r * (k_t * g.i_twist).sqrt(),
                k_r,
                k_t,
            )
        }
    };
    // contact-point relative velocity: its normal part is the approach speed
    // (for a pair, (v_i - v_j) . n; a wall's rotation can add to it)
    let v_c = if PAIR {
        g.v_i - g.v_j + (g.radius_i * g.w_i + g.radius_j * g.w_j).cross(n)
    } else {
        (g.v_i + g.w_i.cross(g.r_i)) - (g.v_j + g.w_j.cross(g.r_j))
    };
    let v_n = v_c.dot(n);
    let f_norm = fn_el + damping::normal_damping(law.damping, nu_n, v_n);
    let mut force_i = -f_norm * n;

    // sliding (eq. 1): tangential part of the contact-point velocity
    let v_t = v_c - v_n * n;
    if law.normal == NormalModel::Hertz {
        // Mindlin: new contact area carries no stress, so a stiffening spring
        // keeps its force (s scaled by k_old/k_new); a softening one keeps s.
        if h.started && k_tan > h.k_tan_prev && k_tan > 0.0 {
            h.s *= h.k_tan_prev / k_tan;
        }
        h.k_tan_prev = k_tan;
    }
    let f_t = sliding::tangential(&mut h.s, n, v_t, k_tan, nu_s, c.mu_s, fn_el, dt);
    force_i += f_t;
    let (mut torque_i, mut torque_j) = if PAIR {
        let q = n.cross(f_t);
        (g.radius_i * q, g.radius_j * q)
    } else {
        (g.r_i.cross(f_t), g.r_j.cross(-f_t))
    };

    // rolling (eqs. 4-16, 24)
    if law.rolling != Rolling::None {
        let p = rolling::RollingParams {
            mu_r: c.mu_r,
            mu_v: c.mu_v,
            k_r,
            nu_r,
            cdt_threshold: c.cdt_threshold,
        };
        let (ti, tj) =
            rolling::rolling_torques_of::<PAIR>(law.rolling, law.bending, g, &p, fn_el, h, dt);
        torque_i += ti;
        torque_j += tj;
    }

    // twisting (eqs. 17-22)
    if law.twisting {
        let p = twisting::TwistingParams {
            mu_t: c.mu_t,
            k_t,
            nu_t,
        };
        let t = twisting::twisting_torque(g, &p, fn_el, h, dt);
        torque_i += t;
        torque_j -= t;
    }
    h.started = true;
    ContactOut {
        force_i,
        torque_i,
        torque_j,
        fn_elastic: fn_el,
    }
}
