//! The contact law on [`LANES`] contacts at once: particle pairs
//! (`evaluate_touching`) and wall contacts (`evaluate` with `PAIR =
//! false`).
//!
//! One contact of the full model is a single long dependency chain (three
//! square roots, divisions, the limit tests), so a scalar loop leaves most
//! of the core idle. Here every quantity is a lane of the instruction
//! set's lane type (`Packed::L`: one AVX register with AVX2, two SSE2
//! ones in the baseline), one contact per lane, so that the chains of
//! [`LANES`] contacts run side by side. Each entry point runs inside
//! [`crate::isa::Simd::run`], so it is compiled for the set of its token `simd`.
//! The kernels are crate-private: they take the lanes of the coefficient
//! tables, whose AVX form runs only on a CPU with AVX.
//!
//! The arithmetic is [`law::contact`], the composition that
//! [`super::evaluate_with`] runs on one contact: this file only gathers
//! the lanes and scatters the results. IEEE arithmetic is exact per lane,
//! so every lane has the bits of its contact evaluated alone (`tests`
//! check it over randomised contacts that take every branch).

// lane loops index several lane arrays in step
#![allow(clippy::needless_range_loop)]

use super::Rolling;
use super::audit::{Mechanisms, StepEnergy};
use super::lanes::{L, Lane, Packed};
use super::law::{self, Audited, Kin, Load};
use super::real::V3;
use super::{Coeffs, ContactLaw, ContactOut, Geometry, History, NormalModel, PairConst};
use glam::DVec3;

pub use super::lanes::LANES;

#[cfg(test)]
mod tests;

/// True if the packed kernel implements `law` (Hooke, EPSD or no rolling; the
/// other laws run the same composition on one contact at a time, which keeps
/// their code out of the packed kernel's hot path).
#[inline(always)]
pub fn supports(law: ContactLaw) -> bool {
    law.normal == NormalModel::Hooke && matches!(law.rolling, Rolling::Epsd | Rolling::None)
}

/// The lanes of `f`.
#[inline(always)]
fn lanes<X: Lane>(f: impl Fn(usize) -> f64) -> X {
    X::from_array(std::array::from_fn(f))
}

/// The lanes of the vectors `f`.
#[inline(always)]
fn gather<X: Lane>(f: impl Fn(usize) -> DVec3) -> V3<X> {
    let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for k in 0..LANES {
        let d = f(k);
        (x[k], y[k], z[k]) = (d.x, d.y, d.z);
    }
    V3 {
        x: X::from_array(x),
        y: X::from_array(y),
        z: X::from_array(z),
    }
}

/// The vectors of the lanes.
#[inline(always)]
fn scatter<X: Lane>(v: V3<X>) -> [DVec3; LANES] {
    let (x, y, z) = (v.x.to_array(), v.y.to_array(), v.z.to_array());
    std::array::from_fn(|k| DVec3::new(x[k], y[k], z[k]))
}

/// Evaluates [`LANES`] touching contacts with the coefficients `k` (each
/// lane its contact's, [`Coeffs::splat`] or [`Coeffs::gather`]) and
/// advances their histories: the same bits as
/// [`super::evaluate_with::<PAIR>`] on each with its own table. Particle
/// pairs (`PAIR`, geometries from [`Geometry::particles_with`]) or wall
/// contacts (geometries from [`Geometry::wall`]).
/// With `AUDIT`, also each lane's energy of the step into `energy`
/// (untouched without).
#[inline(always)]
pub(crate) fn evaluate<S: Packed, const PAIR: bool, const AUDIT: bool>(
    simd: S,
    law: ContactLaw,
    k: &Coeffs<L>,
    g: &[Geometry; LANES],
    h: &mut [&mut History; LANES],
    dt: f64,
    energy: &mut [Audited<f64>; LANES],
) -> [ContactOut; LANES] {
    in_lanes(
        simd,
        k,
        #[inline(always)]
        |k| {
            let kin = kin_of::<S::L, PAIR>(g, false);
            run::<S::L, PAIR, false, AUDIT>(law, k, &kin, h, dt, energy)
        },
    )
}

/// `f` of the table `k` in `simd`'s lane type, compiled for its
/// instruction set (`f` must be `#[inline(always)]` for that).
#[inline(always)]
fn in_lanes<S: Packed, T>(simd: S, k: &Coeffs<L>, f: impl FnOnce(&Coeffs<S::L>) -> T) -> T {
    simd.run(
        #[inline(always)]
        || S::L::with_coeffs(k, f),
    )
}

/// [`evaluate`] for every law, the Hertz law and the rolling models that
/// the force pass runs one contact at a time included: the randomised tests
/// compare it with [`super::evaluate_with`], lane width 4 against width 1.
#[cfg(test)]
pub(crate) fn evaluate_all<S: Packed, const PAIR: bool>(
    simd: S,
    law: ContactLaw,
    k: &Coeffs<L>,
    g: &[Geometry; LANES],
    h: &mut [&mut History; LANES],
    dt: f64,
) -> [ContactOut; LANES] {
    let mut energy = [Audited::default(); LANES];
    in_lanes(
        simd,
        k,
        #[inline(always)]
        |k| {
            let kin = kin_of::<S::L, PAIR>(g, true);
            run::<S::L, PAIR, true, false>(law, k, &kin, h, dt, &mut energy)
        },
    )
}

/// The lanes of `g`: the branch vectors only for the general form, the
/// inertia of the Hertz law only if `hertz`.
#[inline(always)]
fn kin_of<X: Lane, const PAIR: bool>(g: &[Geometry; LANES], hertz: bool) -> Kin<X> {
    let zero = V3::zero();
    let (r_i, r_j) = if PAIR {
        (zero, zero)
    } else {
        (gather(|k| g[k].r_i), gather(|k| g[k].r_j))
    };
    let mut kin = Kin {
        n: gather(|k| g[k].n),
        r_i,
        r_j,
        overlap: lanes(|k| g[k].overlap),
        radius_i: lanes(|k| g[k].radius_i),
        radius_j: lanes(|k| g[k].radius_j),
        r_roll: lanes(|k| g[k].r_roll),
        sqrt_m_eff: lanes(|k| g[k].sqrt_m_eff),
        sqrt_i_twist: lanes(|k| g[k].sqrt_i_twist),
        v_i: gather(|k| g[k].v_i),
        v_j: gather(|k| g[k].v_j),
        w_i: gather(|k| g[k].w_i),
        w_j: gather(|k| g[k].w_j),
        m_eff: zero.x,
        m_roll: zero.x,
        i_twist: zero.x,
        r_eff: zero.x,
    };
    if hertz {
        kin.m_eff = lanes(|k| g[k].m_eff);
        kin.m_roll = lanes(|k| g[k].m_roll);
        kin.i_twist = lanes(|k| g[k].i_twist);
        kin.r_eff = lanes(|k| g[k].r_eff);
    }
    kin
}

/// [`evaluate`] for pairs straight from the particle arrays (velocity, angular
/// velocity, radius): `pairs` are storage indices `(a, b)` with centre
/// offset `d = x_b - x_a` and its squared length `dist2`, `pc` their
/// constants. The geometry is built in lanes too, as
/// [`Geometry::particles_with`] builds it. Also returns overlap / smaller
/// radius per lane. `AUDIT` and `energy` as for [`evaluate`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn evaluate_touching<S: Packed, const AUDIT: bool>(
    simd: S,
    law: ContactLaw,
    k: &Coeffs<L>,
    (v, w, r): (&[DVec3], &[DVec3], &[f64]),
    pairs: &[(usize, usize); LANES],
    d: &[DVec3; LANES],
    dist2: [f64; LANES],
    pc: &[&PairConst; LANES],
    (h, energy): (&mut [&mut History; LANES], &mut [Audited<f64>; LANES]),
    dt: f64,
) -> ([ContactOut; LANES], [f64; LANES]) {
    in_lanes(
        simd,
        k,
        #[inline(always)]
        |k| touching::<S::L, AUDIT>(law, k, (v, w, r), (pairs, d, dist2, pc), (h, energy), dt),
    )
}

/// [`evaluate_touching`] in the lane type `X`.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn touching<X: Lane, const AUDIT: bool>(
    law: ContactLaw,
    k: &Coeffs<X>,
    (v, w, r): (&[DVec3], &[DVec3], &[f64]),
    (pairs, d, dist2, pc): (
        &[(usize, usize); LANES],
        &[DVec3; LANES],
        [f64; LANES],
        &[&PairConst; LANES],
    ),
    (h, energy): (&mut [&mut History; LANES], &mut [Audited<f64>; LANES]),
    dt: f64,
) -> ([ContactOut; LANES], [f64; LANES]) {
    // one test of the batch's 2 x LANES indices instead of one per load
    let n = v.len();
    let inside = pairs
        .iter()
        .fold(true, |ok, &(a, b)| ok & (a < n) & (b < n));
    assert!(
        inside && w.len() == n && r.len() == n,
        "pair indices out of range"
    );
    // SAFETY: both are called below with indices of `pairs` only, and
    // with `v`, `w` or `r`, all of length `n`; every index of `pairs` is
    // below `n` (asserted above, on this call's own arguments)
    let at = |s: &[DVec3], k: usize| unsafe { *s.get_unchecked(k) };
    // SAFETY: as for `at`
    let radius = |k: usize| unsafe { *r.get_unchecked(k) };
    let dist = X::from_array(dist2).sqrt();
    let radius_i: X = lanes(|k| radius(pairs[k].0));
    let radius_j = lanes(|k| radius(pairs[k].1));
    let overlap = radius_i + radius_j - dist;
    let inv = X::splat(1.0) / dist;
    let r_roll = lanes(|k| pc[k].r_roll);
    let zero = V3::zero();
    let kin = Kin {
        n: gather(|k| d[k]).scale(inv),
        r_i: zero,
        r_j: zero,
        overlap,
        radius_i,
        radius_j,
        r_roll,
        sqrt_m_eff: lanes(|k| pc[k].sqrt_m_eff),
        sqrt_i_twist: lanes(|k| pc[k].sqrt_i_twist),
        v_i: gather(|k| at(v, pairs[k].0)),
        v_j: gather(|k| at(v, pairs[k].1)),
        w_i: gather(|k| at(w, pairs[k].0)),
        w_j: gather(|k| at(w, pairs[k].1)),
        m_eff: zero.x,
        m_roll: zero.x,
        i_twist: zero.x,
        r_eff: zero.x,
    };
    let ratio = (overlap / radius_i.min(radius_j)).to_array();
    (
        run::<X, true, false, AUDIT>(law, k, &kin, h, dt, energy),
        ratio,
    )
}

/// [`law::contact`] on the lanes `kin`, with the histories `h` gathered and
/// written back (only the parts the law advances); `ALL` as in
/// [`law::contact`].
#[inline(always)]
fn run<X: Lane, const PAIR: bool, const ALL: bool, const AUDIT: bool>(
    law: ContactLaw,
    k: &Coeffs<X>,
    kin: &Kin<X>,
    h: &mut [&mut History; LANES],
    dt: f64,
    energy: &mut [Audited<f64>; LANES],
) -> [ContactOut; LANES] {
    let (o, st, e) = law::contact::<X, PAIR, ALL, AUDIT>(law, k, kin, &Lanes(h), dt);
    if let Some(e) = e {
        let terms = e.energy.terms().map(X::to_array);
        let vs = e.mechanisms.vectors().map(scatter::<X>);
        for k in 0..LANES {
            energy[k] = Audited {
                energy: StepEnergy::from_terms(terms.map(|t| t[k])),
                mechanisms: Mechanisms::from_vectors(vs.map(|v| V3::from(v[k]))),
            };
        }
    }
    let (f, ti, tj) = (scatter(o.force_i), scatter(o.torque_i), scatter(o.torque_j));
    let s = scatter(st.s);
    let fn_el = o.fn_el.to_array();
    let mut out = [ContactOut::default(); LANES];
    for k in 0..LANES {
        let hk = &mut *h[k];
        hk.s = s[k];
        hk.started = true;
        out[k] = ContactOut {
            force_i: f[k],
            torque_i: ti[k],
            torque_j: tj[k],
            fn_elastic: fn_el[k],
        };
    }
    // each part's test once per batch rather than once per lane
    let (roll, twisting, mindlin) = law::written(law);
    if roll {
        let (b, vb_prev, ab_prev) = (scatter(st.b), scatter(st.vb_prev), scatter(st.ab_prev));
        for k in 0..LANES {
            let hk = &mut *h[k];
            hk.b = b[k];
            hk.vb_prev = vb_prev[k];
            hk.ab_prev = ab_prev[k];
        }
    }
    if twisting {
        let (twist, wt_prev, at_prev) = (
            st.twist.to_array(),
            st.wt_prev.to_array(),
            st.at_prev.to_array(),
        );
        for k in 0..LANES {
            let hk = &mut *h[k];
            hk.twist = twist[k];
            hk.wt_prev = wt_prev[k];
            hk.at_prev = at_prev[k];
        }
    }
    if ALL && mindlin {
        let k_tan_prev = st.k_tan_prev.to_array();
        for k in 0..LANES {
            h[k].k_tan_prev = k_tan_prev[k];
        }
    }
    out
}

/// The histories of a batch, loaded lane by lane where the law reads them.
struct Lanes<'a, 'b>(&'a [&'b mut History; LANES]);

impl<X: Lane> Load<X> for Lanes<'_, '_> {
    #[inline(always)]
    fn started(&self) -> X::Mask {
        X::mask(std::array::from_fn(|k| self.0[k].started))
    }
    #[inline(always)]
    fn s(&self) -> V3<X> {
        gather(|k| self.0[k].s)
    }
    #[inline(always)]
    fn bending(&self) -> [V3<X>; 3] {
        let h = self.0;
        [
            gather(|k| h[k].b),
            gather(|k| h[k].vb_prev),
            gather(|k| h[k].ab_prev),
        ]
    }
    #[inline(always)]
    fn twisting(&self) -> [X; 3] {
        let h = self.0;
        [
            lanes(|k| h[k].twist),
            lanes(|k| h[k].wt_prev),
            lanes(|k| h[k].at_prev),
        ]
    }
    #[inline(always)]
    fn k_tan_prev(&self) -> X {
        lanes(|k| self.0[k].k_tan_prev)
    }
}
