//! The contact law: a fixed pipeline of sub-models, evaluated per contact.
//!
//! `geometry -> normal (eq. 2) -> damping (eqs. 25-27) -> sliding (eq. 1)
//! -> rolling (eqs. 4-16) -> twisting (eqs. 17-22)`.
//!
//! Each sub-model's arithmetic is written once, generic over the number
//! type ([`real::Real`]: `f64` for one contact, a packed lane type for a
//! batch), and [`law::contact`] composes them; [`evaluate_with`] runs it on
//! one contact, [`batch`] on [`batch::LANES`] at once, with the same bits.
//! The packed lanes and kernels are crate-private (their AVX form runs
//! only on a CPU with AVX); the scalar law is the public one.
//!
//! Each stage is selected by a small `Copy` enum resolved once from the
//! scenario ([`ContactLaw`]); its coefficients for a pair kind come from a
//! [`PairCoeffs`] derived once at set-up. [`evaluate`] is a pure function of
//! plain data plus the contact's [`History`], the same for particle-particle
//! and wall-particle contacts (a wall is body `j`).

pub mod audit;
pub mod batch;
pub mod bending;
pub mod coeffs;
pub mod damping;
pub mod history;
pub(crate) mod lanes;
pub mod law;
pub mod normal;
pub mod real;
pub mod rolling;
pub mod sliding;
pub mod tables;
pub mod twisting;

pub use audit::{Mechanisms, StepEnergy};
pub use coeffs::Coeffs;
pub use history::History;
pub use law::{Audited, StoredEnergy};
pub use tables::Tables;

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Normal (and matching tangential stiffness) law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalModel {
    /// Linear spring `k_n`, tangential spring `k_s` (the paper's law).
    Hooke,
    /// Hertz normal spring with Mindlin tangential stiffness, from E and nu.
    Hertz,
}

/// Normal damping mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Damping {
    /// Returning damping (eq. 26): acts on approach and separation.
    Rd,
    /// Non-returning damping (eq. 27): acts on approach only.
    Nrd,
}

/// Rolling resistance model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rolling {
    /// No rolling resistance.
    None,
    /// Direction-constant torque (eqs. 4-6).
    Cdt,
    /// Viscous rolling resistance (eq. 7).
    Viscous,
    /// Elastic-plastic spring-dashpot (eqs. 9-16), the paper's model.
    Epsd,
}

/// Bending velocity kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bending {
    /// Relative speed of rotation (eq. 10).
    Rsr,
    /// Summed speed of rotation (eq. 23).
    Ssr,
    /// `R_r (w_i - w_j) x n`, as in LAMMPS and LIGGGHTS.
    Objective,
}

/// Which sub-model runs at each stage of the pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactLaw {
    /// Normal force model (Hooke eq. 2, or Hertz).
    pub normal: NormalModel,
    /// Normal damping: returning (eq. 26) or non-returning (eq. 27).
    pub damping: Damping,
    /// Rolling resistance model (eqs. 4-16).
    pub rolling: Rolling,
    /// Bending velocity kinematics (eqs. 10, 23).
    pub bending: Bending,
    /// Twisting resistance (eqs. 17-22) on or off.
    pub twisting: bool,
}

impl Default for ContactLaw {
    /// The paper's full model: Hooke, NRD, EPSD rolling, SSR, twisting on.
    fn default() -> Self {
        ContactLaw {
            normal: NormalModel::Hooke,
            damping: Damping::Nrd,
            rolling: Rolling::Epsd,
            bending: Bending::Ssr,
            twisting: true,
        }
    }
}

/// Coefficients of one pair kind (particle-particle or wall-particle),
/// derived once at set-up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairCoeffs {
    /// Normal stiffness `k_n` (N/m), Hooke.
    pub kn: f64,
    /// Tangential stiffness `k_s` (N/m), Hooke.
    pub ks: f64,
    /// Effective Young's modulus `E*` (Pa), Hertz.
    pub e_star: f64,
    /// Effective shear modulus `G*` (Pa), Hertz.
    pub g_star: f64,
    /// Damping ratio `beta(e)` from the restitution coefficient (eq. 3).
    pub beta: f64,
    /// Sliding friction `mu_s`.
    pub mu_s: f64,
    /// Rolling friction `mu_r`.
    pub mu_r: f64,
    /// Twisting friction `mu_t`.
    pub mu_t: f64,
    /// Viscous rolling coefficient `mu_v` (s/m).
    pub mu_v: f64,
    /// Rolling/twisting damping ratio `eta_r`.
    pub eta_r: f64,
    /// Rolling stiffness `k_r` (N/m); `None`: the current tangential stiffness.
    pub kr: Option<f64>,
    /// Twisting stiffness `k_t` (N m/rad); `None`: tangential stiffness times `R_r^2`.
    pub kt: Option<f64>,
    /// CDT threshold on `|w_rel|` (rad/s).
    pub cdt_threshold: f64,
}

/// Kinematics and inertia of one contact; body j is a particle or a wall.
#[derive(Clone, Copy, Debug, Default)]
pub struct Geometry {
    /// Unit normal from i towards j.
    pub n: DVec3,
    /// Overlap `d` (m), positive in contact.
    pub overlap: f64,
    /// Branch vector of i, `R_i n` (m).
    pub r_i: DVec3,
    /// Branch vector of j: `-R_j n` for a particle, `p - c_w` for a wall (m).
    pub r_j: DVec3,
    /// Velocity of i (m/s).
    pub v_i: DVec3,
    /// Angular velocity of i (rad/s).
    pub w_i: DVec3,
    /// Translational velocity of j (m/s); a wall's, without its rotation.
    pub v_j: DVec3,
    /// Angular velocity of j (rad/s); a wall's `W_w`.
    pub w_j: DVec3,
    /// Effective mass `m*` (kg).
    pub m_eff: f64,
    /// Effective rolling mass `m_r*` (kg), eq. 12 ([`rolling::mass`]).
    pub m_roll: f64,
    /// Effective twisting inertia `I_t*` (kg m^2).
    pub i_twist: f64,
    /// Rolling radius `R_r` (m), eq. 6.
    pub r_roll: f64,
    /// Hertz effective radius `R*` (m) (= `R_r`).
    pub r_eff: f64,
    /// Radius of i (m).
    pub radius_i: f64,
    /// Radius of j (m); 0 for a wall.
    pub radius_j: f64,
    /// `sqrt(m*)` (kg^0.5): every translational dashpot of the linear law is a constant times it.
    pub sqrt_m_eff: f64,
    /// `sqrt(I_t*)` (kg^0.5 m): the twisting dashpot is a constant times it.
    pub sqrt_i_twist: f64,
}

/// The part of a pair's geometry that depends only on the two particles
/// (cached per listed pair: it costs three divisions and two square roots).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairConst {
    /// Rolling radius `R_r` (m), eq. 6.
    pub r_roll: f64,
    /// Effective mass `m*` (kg).
    pub m_eff: f64,
    /// Effective twisting inertia `I_t*` (kg m^2).
    pub i_twist: f64,
    /// `sqrt(m*)` (kg^0.5).
    pub sqrt_m_eff: f64,
    /// `sqrt(I_t*)` (kg^0.5 m).
    pub sqrt_i_twist: f64,
}

impl PairConst {
    /// From radius (m), mass (kg) and moment of inertia (kg m^2) of each sphere.
    #[inline]
    pub fn new((r_a, m_a, i_a): (f64, f64, f64), (r_b, m_b, i_b): (f64, f64, f64)) -> Self {
        let m_eff = m_a * m_b / (m_a + m_b);
        let i_twist = i_a * i_b / (i_a + i_b);
        PairConst {
            r_roll: r_a * r_b / (r_a + r_b),
            m_eff,
            i_twist,
            sqrt_m_eff: m_eff.sqrt(),
            sqrt_i_twist: i_twist.sqrt(),
        }
    }
}

impl Geometry {
    /// Geometry of a particle-particle contact, `n` from i to j.
    #[inline]
    pub fn particles(
        n: DVec3,
        overlap: f64,
        a: (f64, f64, f64, DVec3, DVec3),
        b: (f64, f64, f64, DVec3, DVec3),
    ) -> Self {
        Self::particles_with(
            n,
            overlap,
            a,
            b,
            &PairConst::new((a.0, a.1, a.2), (b.0, b.1, b.2)),
        )
    }

    /// [`Self::particles`] with the pair's constants given.
    #[inline]
    pub fn particles_with(
        n: DVec3,
        overlap: f64,
        (r_a, _, _, v_a, w_a): (f64, f64, f64, DVec3, DVec3),
        (r_b, _, _, v_b, w_b): (f64, f64, f64, DVec3, DVec3),
        pc: &PairConst,
    ) -> Self {
        Geometry {
            n,
            overlap,
            r_i: r_a * n,
            r_j: -r_b * n,
            v_i: v_a,
            w_i: w_a,
            v_j: v_b,
            w_j: w_b,
            m_eff: pc.m_eff,
            m_roll: rolling::mass(pc.m_eff),
            i_twist: pc.i_twist,
            r_roll: pc.r_roll,
            r_eff: pc.r_roll,
            radius_i: r_a,
            radius_j: r_b,
            sqrt_m_eff: pc.sqrt_m_eff,
            sqrt_i_twist: pc.sqrt_i_twist,
        }
    }

    /// Geometry of a wall contact: `n` from the particle to the contact
    /// point `p` and the overlap; the particle's radius, mass, inertia,
    /// velocity and angular velocity; the wall's branch `p - c_w` from its
    /// branch origin `c_w`, the velocity of its body at `c_w` and its angular
    /// velocity `omega` (the surface moves at `v_wall + omega x (p - c_w)`).
    pub fn wall(
        (n, overlap): (DVec3, f64),
        (radius, mass, inertia, v, w): (f64, f64, f64, DVec3, DVec3),
        (p_minus_c, v_wall, omega): (DVec3, DVec3, DVec3),
    ) -> Self {
        Geometry {
            n,
            overlap,
            r_i: radius * n,
            r_j: p_minus_c,
            v_i: v,
            w_i: w,
            v_j: v_wall,
            w_j: omega,
            m_eff: mass,
            m_roll: rolling::mass(mass),
            i_twist: inertia,
            r_roll: radius,
            r_eff: radius,
            radius_i: radius,
            radius_j: 0.0,
            sqrt_m_eff: mass.sqrt(),
            sqrt_i_twist: inertia.sqrt(),
        }
    }
}

/// Result of one contact evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOut {
    /// Force on i (N); j gets the opposite.
    pub force_i: DVec3,
    /// Torque on i (N m).
    pub torque_i: DVec3,
    /// Torque on j (N m).
    pub torque_j: DVec3,
    /// Elastic normal force magnitude `|F_n|` (N).
    pub fn_elastic: f64,
}

/// Constants of one pair kind that the kernel would otherwise recompute per
/// contact: for the linear law every dashpot is `a sqrt(m)` with `a` fixed,
/// so a contact costs two square roots (`m*`, `I_t*`) instead of four.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairTable {
    /// The pair kind's coefficients as derived at set-up.
    pub c: PairCoeffs,
    /// What the law reads ([`Coeffs::of`]).
    pub k: Coeffs<f64>,
}

impl PairTable {
    /// The table of the pair kind with coefficients `c`.
    pub fn new(c: &PairCoeffs) -> Self {
        PairTable {
            c: *c,
            k: Coeffs::of(c),
        }
    }
}

/// Evaluates the full contact law for one contact in overlap and advances
/// its history by one step of `dt` (s).
#[inline]
pub fn evaluate(
    law: ContactLaw,
    c: &PairCoeffs,
    g: &Geometry,
    h: &mut History,
    dt: f64,
) -> ContactOut {
    evaluate_with::<false>(law, &PairTable::new(c), g, h, dt)
}

/// [`evaluate`] with the pair kind's constants derived once: the law's
/// composition ([`law::contact`]) on one contact. `PAIR` selects the
/// particle-pair specialisation, valid when `r_i = R_i n` and `r_j = -R_j n`
/// (as [`Geometry::particles`] builds them): every `w x r` and `r x F` then
/// collapses to one cross product with n. Walls use `PAIR = false`, the
/// general form.
#[inline(always)]
pub fn evaluate_with<const PAIR: bool>(
    law: ContactLaw,
    t: &PairTable,
    g: &Geometry,
    h: &mut History,
    dt: f64,
) -> ContactOut {
    evaluate_audited::<PAIR, false>(law, t, g, h, dt).0
}

/// [`evaluate_with`], and with `AUDIT` what the energy audit needs
/// ([`audit`]; `None` without).
#[inline(always)]
pub fn evaluate_audited<const PAIR: bool, const AUDIT: bool>(
    law: ContactLaw,
    t: &PairTable,
    g: &Geometry,
    h: &mut History,
    dt: f64,
) -> (ContactOut, Option<Audited<f64>>) {
    let (o, s, e) = law::contact::<f64, PAIR, true, AUDIT>(law, &t.k, &law::Kin::of(g), &*h, dt);
    s.store_for(law, h);
    let out = ContactOut {
        force_i: o.force_i.to_dvec3(),
        torque_i: o.torque_i.to_dvec3(),
        torque_j: o.torque_j.to_dvec3(),
        fn_elastic: o.fn_el,
    };
    (out, e)
}

impl PairCoeffs {
    /// Linear spring-dashpot coefficients with restitution `e`, no friction;
    /// set the friction fields afterwards as needed.
    pub fn hooke(kn: f64, ks: f64, e: f64) -> Self {
        PairCoeffs {
            kn,
            ks,
            e_star: 0.0,
            g_star: 0.0,
            beta: damping::beta_from_restitution(e),
            mu_s: 0.0,
            mu_r: 0.0,
            mu_t: 0.0,
            mu_v: 0.0,
            eta_r: 0.0,
            kr: None,
            kt: None,
            cdt_threshold: DEFAULT_CDT_THRESHOLD,
        }
    }

    /// Hertz-Mindlin coefficients from the effective moduli `E*`, `G*` (Pa).
    pub fn hertz(e_star: f64, g_star: f64, e: f64) -> Self {
        PairCoeffs {
            e_star,
            g_star,
            ..Self::hooke(0.0, 0.0, e)
        }
    }
}

/// Default CDT switch-off threshold on the relative angular speed (rad/s).
pub const DEFAULT_CDT_THRESHOLD: f64 = 1e-3;

/// Effective Young's modulus `E* = [(1-nu1^2)/E1 + (1-nu2^2)/E2]^-1` (Pa).
pub fn effective_youngs(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

/// Effective shear modulus `G* = [2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2]^-1` (Pa).
pub fn effective_shear(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2)
}
