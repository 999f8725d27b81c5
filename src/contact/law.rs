//! The contact law as one composition of its sub-models, generic over the
//! number type ([`Real`]): [`super::evaluate_with`] runs it on `f64` (one
//! contact), [`super::batch`] on the packed lanes.

use super::audit::{self, Mechanisms, StepEnergy};
use super::real::{Real, V3};
use super::{
    Coeffs, ContactLaw, Geometry, History, NormalModel, Rolling, normal, rolling, sliding, twisting,
};

/// The energy (J) each spring of one contact holds: what the energy audit
/// counts as stored, and as dissipated when the contact ends and its
/// history is forgotten.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StoredEnergy {
    /// The normal spring ([`NormalModel::stored_energy`], eq. 2).
    pub normal: f64,
    /// The tangential spring ([`sliding::stored_energy`], eq. 1).
    pub sliding: f64,
    /// The EPSD bending spring ([`rolling::stored_energy`], eqs. 9-16);
    /// zero for a rolling model without one.
    pub rolling: f64,
    /// The twisting spring ([`twisting::stored_energy`], eqs. 17-22); zero
    /// without twisting.
    pub twisting: f64,
}

impl StoredEnergy {
    /// The four springs' sum, in field order (the order of the audit's
    /// `stored` term).
    pub fn total(&self) -> f64 {
        self.normal + self.sliding + self.rolling + self.twisting
    }
}

impl ContactLaw {
    /// The energy each spring of a contact with coefficients `c`, history
    /// `h` (as its last step left it), rolling radius `r_roll` (`R_r = R*`,
    /// m) and overlap `overlap` (m) holds. Each spring's stiffness is the
    /// one its law gives ([`NormalModel::held_tangential_stiffness`],
    /// [`rolling::stiffness`], [`twisting::stiffness`]), so this is the
    /// `stored` term of [`audit::step`] of the step that left `h`, to the
    /// bit, at that step's overlap.
    pub fn stored_energy(
        self,
        c: &Coeffs<f64>,
        h: &History,
        r_roll: f64,
        overlap: f64,
    ) -> StoredEnergy {
        let k_tan = self.normal.held_tangential_stiffness(c, h);
        StoredEnergy {
            normal: self.normal.stored_energy(c, overlap, r_roll),
            sliding: sliding::stored_energy(k_tan, h.s.into()),
            rolling: if self.rolling.has_spring() {
                rolling::stored_energy(rolling::stiffness(c.kr, k_tan), h.b.into())
            } else {
                0.0
            },
            twisting: if self.twisting {
                twisting::stored_energy(twisting::stiffness(c.kt, k_tan, r_roll), h.twist)
            } else {
                0.0
            },
        }
    }
}

/// The kinematics and inertia of a contact ([`Geometry`] per lane).
#[derive(Clone, Copy, Debug, Default)]
pub struct Kin<R> {
    /// Unit normal from i towards j.
    pub n: V3<R>,
    /// Branch vector of i, `R_i n` (m); read by the general (wall) form only.
    pub r_i: V3<R>,
    /// Branch vector of j (m): `-R_j n`, or `p - c_w` for a wall; read by
    /// the general (wall) form only.
    pub r_j: V3<R>,
    /// Overlap `d` (m), positive in contact.
    pub overlap: R,
    /// Radius of i (m).
    pub radius_i: R,
    /// Radius of j (m); 0 for a wall.
    pub radius_j: R,
    /// Rolling radius `R_r` (m), eq. 6.
    pub r_roll: R,
    /// `sqrt(m*)` (kg^0.5).
    pub sqrt_m_eff: R,
    /// `sqrt(I_t*)` (kg^0.5 m).
    pub sqrt_i_twist: R,
    /// Velocity of i (m/s).
    pub v_i: V3<R>,
    /// Translational velocity of j (m/s).
    pub v_j: V3<R>,
    /// Angular velocity of i (rad/s).
    pub w_i: V3<R>,
    /// Angular velocity of j (rad/s).
    pub w_j: V3<R>,
    /// Effective mass `m*` (kg); read by the Hertz law only.
    pub m_eff: R,
    /// Effective rolling mass `m_r*` (kg), eq. 12; read by the Hertz law only.
    pub m_roll: R,
    /// Effective twisting inertia `I_t*` (kg m^2); read by the Hertz law only.
    pub i_twist: R,
    /// Hertz effective radius `R*` (m); read by the Hertz law only.
    pub r_eff: R,
}

impl Kin<f64> {
    /// The one-lane kinematics of `g`.
    #[inline(always)]
    pub fn of(g: &Geometry) -> Self {
        Kin {
            n: g.n.into(),
            r_i: g.r_i.into(),
            r_j: g.r_j.into(),
            overlap: g.overlap,
            radius_i: g.radius_i,
            radius_j: g.radius_j,
            r_roll: g.r_roll,
            sqrt_m_eff: g.sqrt_m_eff,
            sqrt_i_twist: g.sqrt_i_twist,
            v_i: g.v_i.into(),
            v_j: g.v_j.into(),
            w_i: g.w_i.into(),
            w_j: g.w_j.into(),
            m_eff: g.m_eff,
            m_roll: g.m_roll,
            i_twist: g.i_twist,
            r_eff: g.r_eff,
        }
    }
}

/// A contact's [`History`] per lane.
#[derive(Clone, Copy, Debug)]
pub struct State<R: Real> {
    /// Tangential spring displacement `s` (m), eq. 1.
    pub s: V3<R>,
    /// Bending displacement `b` (m), eq. 11.
    pub b: V3<R>,
    /// Previous bending velocity `V_b` (m/s).
    pub vb_prev: V3<R>,
    /// Previous bending acceleration `dV_b/dt` (m/s^2).
    pub ab_prev: V3<R>,
    /// Twist angle `t` along `n` (rad), eq. 19.
    pub twist: R,
    /// Previous twisting rate `(w_i - w_j) . n` (rad/s), eq. 18.
    pub wt_prev: R,
    /// Previous twisting acceleration (rad/s^2).
    pub at_prev: R,
    /// Previous tangential stiffness (N/m), read by the Mindlin law.
    pub k_tan_prev: R,
    /// Evaluated before (else the "previous" rates are unset).
    pub started: R::Mask,
}

impl State<f64> {
    /// The one-lane state of `h`.
    #[inline(always)]
    pub fn of(h: &History) -> Self {
        State {
            s: h.s.into(),
            b: h.b.into(),
            vb_prev: h.vb_prev.into(),
            ab_prev: h.ab_prev.into(),
            twist: h.twist,
            wt_prev: h.wt_prev,
            at_prev: h.at_prev,
            k_tan_prev: h.k_tan_prev,
            started: h.started,
        }
    }

    /// Writes back the parts of the state that `law` advances, and `started`.
    #[inline(always)]
    pub fn store_for(&self, law: ContactLaw, h: &mut History) {
        let (roll, twist, mindlin) = written(law);
        h.s = self.s.to_dvec3();
        if roll {
            h.b = self.b.to_dvec3();
            h.vb_prev = self.vb_prev.to_dvec3();
            h.ab_prev = self.ab_prev.to_dvec3();
        }
        if twist {
            h.twist = self.twist;
            h.wt_prev = self.wt_prev;
            h.at_prev = self.at_prev;
        }
        if mindlin {
            h.k_tan_prev = self.k_tan_prev;
        }
        h.started = true;
    }

    /// Writes the whole state back (`started` stays as the caller sets it).
    #[inline(always)]
    pub fn store(&self, h: &mut History) {
        h.s = self.s.to_dvec3();
        h.b = self.b.to_dvec3();
        h.vb_prev = self.vb_prev.to_dvec3();
        h.ab_prev = self.ab_prev.to_dvec3();
        h.twist = self.twist;
        h.wt_prev = self.wt_prev;
        h.at_prev = self.at_prev;
        h.k_tan_prev = self.k_tan_prev;
    }
}

/// Where the law reads a contact's history from, each part when it needs
/// it (so that a batch loads its lanes where they are used).
pub trait Load<R: Real> {
    /// Whether the contact was evaluated before.
    fn started(&self) -> R::Mask;
    /// Tangential spring displacement `s` (m).
    fn s(&self) -> V3<R>;
    /// `b`, `vb_prev`, `ab_prev`.
    fn bending(&self) -> [V3<R>; 3];
    /// `twist`, `wt_prev`, `at_prev`.
    fn twisting(&self) -> [R; 3];
    /// Previous tangential stiffness (N/m).
    fn k_tan_prev(&self) -> R;
}

impl Load<f64> for History {
    #[inline(always)]
    fn started(&self) -> bool {
        self.started
    }
    #[inline(always)]
    fn s(&self) -> V3<f64> {
        self.s.into()
    }
    #[inline(always)]
    fn bending(&self) -> [V3<f64>; 3] {
        [self.b.into(), self.vb_prev.into(), self.ab_prev.into()]
    }
    #[inline(always)]
    fn twisting(&self) -> [f64; 3] {
        [self.twist, self.wt_prev, self.at_prev]
    }
    #[inline(always)]
    fn k_tan_prev(&self) -> f64 {
        self.k_tan_prev
    }
}

/// What one contact gives its two bodies ([`super::ContactOut`] per lane).
#[derive(Clone, Copy, Debug)]
pub struct Out<R> {
    /// Force on i (N); j gets the opposite.
    pub force_i: V3<R>,
    /// Torque on i (N m).
    pub torque_i: V3<R>,
    /// Torque on j (N m).
    pub torque_j: V3<R>,
    /// Elastic normal force magnitude `|F_n|` (N).
    pub fn_el: R,
}

/// The full law on contacts in overlap, advancing their state by one step
/// of `dt` (s); of the returned state, only the parts that `law` advances
/// are set (see [`written`]): normal (eq. 2), damping (eqs. 25-27), sliding (eq. 1),
/// rolling (eqs. 4-16, 23, 24), twisting (eqs. 17-22). `PAIR` selects the
/// particle-pair form of the kinematics, valid when `r_i = R_i n` and
/// `r_j = -R_j n`: every `w x r` and `r x F` is then one cross product with
/// n. Walls use `PAIR = false`, the general form. `ALL = false` compiles
/// only the laws of [`super::batch::supports`] (Hooke, EPSD or no rolling),
/// the packed kernel's hot path; `law` must then be one of them. With
/// `AUDIT`, also what the energy audit needs ([`audit::step`]); without,
/// `None`, and none of its arithmetic is compiled.
#[inline(always)]
pub fn contact<R: Real, const PAIR: bool, const ALL: bool, const AUDIT: bool>(
    law: ContactLaw,
    c: &Coeffs<R>,
    g: &Kin<R>,
    src: &impl Load<R>,
    dt: f64,
) -> (Out<R>, State<R>, Option<Audited<R>>) {
    debug_assert!(ALL || super::batch::supports(law));
    let n = g.n;
    let hertz = ALL && law.normal == NormalModel::Hertz;
    let rolling = match law.rolling {
        Rolling::Epsd => Rolling::Epsd,
        _ if !ALL => Rolling::None,
        other => other,
    };
    let (zv, z) = (V3::zero(), R::splat(0.0));
    let h = &mut State {
        s: src.s(),
        b: zv,
        vb_prev: zv,
        ab_prev: zv,
        twist: z,
        wt_prev: z,
        at_prev: z,
        k_tan_prev: z,
        started: src.started(),
    };
    let sp = if hertz {
        normal::hertz(c, g)
    } else {
        normal::hooke(c, g)
    };
    // the normal part of the contact-point velocity is the approach speed
    let v_c = sliding::contact_velocity::<R, PAIR>(g);
    let v_n = v_c.dot(n);
    let f_norm = sp.fn_el + super::damping::normal_damping(law.damping, sp.nu_n, v_n);
    let mut force_i = n.scale(-f_norm);

    let v_t = v_c - n.scale(v_n);
    let s_before = h.s;
    let mut k_s_before = sp.k_tan;
    if hertz {
        h.k_tan_prev = src.k_tan_prev();
        k_s_before = h.k_tan_prev;
        sliding::mindlin(&mut h.s, &mut h.k_tan_prev, sp.k_tan, h.started);
    }
    let f_t = sliding::tangential(&mut h.s, n, v_t, sp.k_tan, sp.nu_s, c.mu_s, sp.fn_el, dt);
    force_i = force_i + f_t;
    let (mut torque_i, mut torque_j) = sliding::torques::<R, PAIR>(f_t, g);
    let t_slide = [torque_i, torque_j];

    if rolling == Rolling::Epsd {
        [h.b, h.vb_prev, h.ab_prev] = src.bending();
    }
    let b_before = h.b;
    let mut t_roll = (zv, zv);
    if rolling != Rolling::None {
        let p = rolling::RollingParams {
            mu_r: c.mu_r,
            mu_v: c.mu_v,
            k_r: sp.k_r,
            nu_r: sp.nu_r,
            cdt_threshold: c.cdt_threshold,
        };
        let (ti, tj) = rolling::torques::<R, PAIR>(rolling, law.bending, g, &p, sp.fn_el, h, dt);
        torque_i = torque_i + ti;
        torque_j = torque_j + tj;
        t_roll = (ti, tj);
    }

    let (mut theta_before, mut t_twist) = (z, zv);
    if law.twisting {
        [h.twist, h.wt_prev, h.at_prev] = src.twisting();
        theta_before = h.twist;
        let p = twisting::TwistingParams {
            mu_t: c.mu_t,
            k_t: sp.k_t,
            nu_t: sp.nu_t,
        };
        let tq = twisting::torque(g, &p, sp.fn_el, h, dt);
        torque_i = torque_i + tq;
        torque_j = torque_j - tq;
        t_twist = tq;
    }
    let out = Out {
        force_i,
        torque_i,
        torque_j,
        fn_el: sp.fn_el,
    };
    // `None` without the audit: nothing of it is built or returned
    let audited = AUDIT.then(
        #[inline(always)]
        || {
            let parts = audit::Parts {
                f_norm,
                fn_el: sp.fn_el,
                v_n,
                normal: if hertz {
                    NormalModel::Hertz
                } else {
                    NormalModel::Hooke
                },
                f_t,
                v_t,
                s: (s_before, h.s),
                k_s: (k_s_before, sp.k_tan),
                t_roll,
                b: (b_before, h.b),
                k_r: if rolling == Rolling::Epsd { sp.k_r } else { z },
                t_twist,
                theta: (theta_before, h.twist),
                k_t: if law.twisting { sp.k_t } else { z },
            };
            Audited {
                energy: audit::step::<R, PAIR>(g, &parts, dt),
                mechanisms: Mechanisms {
                    damping: n.scale(-(f_norm - sp.fn_el)),
                    sliding: [f_t, t_slide[0], t_slide[1]],
                    rolling: [t_roll.0, t_roll.1],
                    twisting: t_twist,
                },
            }
        },
    );
    (out, *h, audited)
}

/// What the law gives the energy audit ([`audit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Audited<R> {
    /// The step's energy terms of the contact (J).
    pub energy: StepEnergy<R>,
    /// The forces and torques of each dissipating mechanism (N, N m).
    pub mechanisms: Mechanisms<R>,
}

/// The parts of a history that `law` advances: `(rolling, twisting,
/// Mindlin)` besides `s` and `started`, which every law writes.
#[inline(always)]
pub fn written(law: ContactLaw) -> (bool, bool, bool) {
    (
        law.rolling.has_spring(),
        law.twisting,
        law.normal == NormalModel::Hertz,
    )
}
