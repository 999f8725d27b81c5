//! The contact kernel for [`LANES`] contacts at once: particle pairs
//! ([`evaluate_touching`]) and wall contacts ([`evaluate`] with `PAIR =
//! false`).
//!
//! One contact of the full model is a single long dependency chain (three
//! square roots, divisions, the limit tests), so a scalar loop leaves most
//! of the core idle. Here every quantity is a lane array, one contact per
//! lane, written so that the compiler emits packed AVX instructions and the
//! chains of [`LANES`] contacts run side by side.
//!
//! It is the same law as [`super::evaluate_with`] with the linear (Hooke)
//! normal model, `PAIR = true` for pairs and `PAIR = false` (the general
//! branch vectors) for walls, operation for operation: the same
//! association of every sum and product, and a branch where the scalar
//! code branches becomes a per-lane select of values computed either way.
//! IEEE arithmetic is exact per lane, so the results have the same bits
//! (`tests` below check it over randomised contacts that take every branch).
//! Laws it does not cover ([`supports`]) use the scalar kernel.

// lane loops index several lane arrays in step
#![allow(clippy::needless_range_loop)]

use super::Rolling;
use super::{
    Bending, ContactLaw, ContactOut, Damping, Geometry, History, NormalModel, PairConst, PairTable,
};
use glam::DVec3;
use std::ops::{Add, Div, Mul, Neg, Sub};
use wide::f64x4;

/// Contacts per batch.
pub const LANES: usize = 4;

/// True if [`evaluate`] implements `law` (else use the scalar kernel).
pub fn supports(law: ContactLaw) -> bool {
    law.normal == NormalModel::Hooke && matches!(law.rolling, Rolling::Epsd | Rolling::None)
}

/// One f64 per lane (a packed AVX register where the target has AVX).
#[derive(Clone, Copy, Debug, PartialEq)]
struct L(f64x4);

/// A lane mask: all bits set where true.
#[derive(Clone, Copy, Debug)]
struct M(f64x4);

impl L {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        L(f64x4::splat(v))
    }
    #[inline(always)]
    fn from_array(a: [f64; LANES]) -> Self {
        L(f64x4::from(a))
    }
    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        self.0.to_array()
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        L(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        L(self.0.abs())
    }
    /// `f64::max(self, 0.0)` per lane (NaN gives 0, like `f64::max`).
    #[inline(always)]
    fn max0(self) -> Self {
        L(self.0.max(f64x4::ZERO))
    }
    /// `f64::copysign(self, sign)` per lane, for `self >= 0`.
    #[inline(always)]
    fn copysign_of(self, sign: L) -> Self {
        L(self.0.abs() | (sign.0 & f64x4::splat(-0.0)))
    }
    #[inline(always)]
    fn gt(self, b: L) -> M {
        M(self.0.simd_gt(b.0))
    }
    #[inline(always)]
    fn eq0(self) -> M {
        M(self.0.simd_eq(f64x4::ZERO))
    }
}

impl M {
    #[inline(always)]
    fn from_bools(b: [bool; LANES]) -> Self {
        M(f64x4::from(
            b.map(|t| if t { f64::from_bits(u64::MAX) } else { 0.0 }),
        ))
    }
    #[inline(always)]
    fn select(self, a: L, b: L) -> L {
        L(self.0.select(a.0, b.0))
    }
    #[inline(always)]
    fn select3(self, a: V, b: V) -> V {
        V {
            x: self.select(a.x, b.x),
            y: self.select(a.y, b.y),
            z: self.select(a.z, b.z),
        }
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for L {
            type Output = L;
            #[inline(always)]
            fn $f(self, b: L) -> L {
                L(self.0 $op b.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for L {
    type Output = L;
    #[inline(always)]
    fn neg(self) -> L {
        L(-self.0)
    }
}

/// A vector per lane.
#[derive(Clone, Copy, Debug)]
struct V {
    x: L,
    y: L,
    z: L,
}

impl V {
    const ZERO: V = V {
        x: L(f64x4::ZERO),
        y: L(f64x4::ZERO),
        z: L(f64x4::ZERO),
    };
    #[inline(always)]
    fn gather(f: impl Fn(usize) -> DVec3) -> V {
        let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for k in 0..LANES {
            let d = f(k);
            (x[k], y[k], z[k]) = (d.x, d.y, d.z);
        }
        V {
            x: L::from_array(x),
            y: L::from_array(y),
            z: L::from_array(z),
        }
    }
    /// The lanes as vectors.
    #[inline(always)]
    fn lanes(&self) -> [DVec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|k| DVec3::new(x[k], y[k], z[k]))
    }
    /// glam's order: `(x x' + y y') + z z'`.
    #[inline(always)]
    fn dot(self, b: V) -> L {
        self.x * b.x + self.y * b.y + self.z * b.z
    }
    #[inline(always)]
    fn length_squared(self) -> L {
        self.dot(self)
    }
    /// glam's order: `(y z' - y' z, z x' - z' x, x y' - x' y)`.
    #[inline(always)]
    fn cross(self, b: V) -> V {
        V {
            x: self.y * b.z - b.y * self.z,
            y: self.z * b.x - b.z * self.x,
            z: self.x * b.y - b.x * self.y,
        }
    }
    #[inline(always)]
    fn scale(self, s: L) -> V {
        V {
            x: s * self.x,
            y: s * self.y,
            z: s * self.z,
        }
    }
    #[inline(always)]
    fn div(self, s: L) -> V {
        V {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
}

impl Add for V {
    type Output = V;
    #[inline(always)]
    fn add(self, b: V) -> V {
        V {
            x: self.x + b.x,
            y: self.y + b.y,
            z: self.z + b.z,
        }
    }
}

impl Sub for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, b: V) -> V {
        V {
            x: self.x - b.x,
            y: self.y - b.y,
            z: self.z - b.z,
        }
    }
}

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        V {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

/// [`history::rotate_into_plane`] per lane.
#[inline(always)]
fn rotate_into_plane(v: V, n: V) -> V {
    let len2 = v.length_squared();
    let p = v - n.scale(v.dot(n));
    let p2 = p.length_squared();
    let r = p.scale((len2 / p2).sqrt());
    len2.eq0().select3(v, p2.eq0().select3(V::ZERO, r))
}

/// `v - (v . n) n`.
#[inline(always)]
fn project(v: V, n: V) -> V {
    v - n.scale(v.dot(n))
}

/// The kinematics of [`LANES`] contacts, one per lane.
#[derive(Clone, Copy)]
struct Inputs {
    n: V,
    /// Branch vectors, read by the general (wall) form only.
    r_i: V,
    r_j: V,
    overlap: L,
    radius_i: L,
    radius_j: L,
    r_roll: L,
    sqrt_m_eff: L,
    sqrt_i_twist: L,
    v_i: V,
    v_j: V,
    w_i: V,
    w_j: V,
}

/// Evaluates [`LANES`] touching contacts and advances their histories:
/// the same bits as [`super::evaluate_with::<PAIR>`] on each. Particle
/// pairs (`PAIR`, geometries from [`Geometry::particles_with`]) or wall
/// contacts (geometries from [`Geometry::wall`]); `law` must satisfy
/// [`supports`].
#[inline(always)]
pub fn evaluate<const PAIR: bool>(
    law: ContactLaw,
    t: &PairTable,
    g: &[Geometry; LANES],
    h: &mut [&mut History; LANES],
    dt: f64,
) -> [ContactOut; LANES] {
    kernel::<PAIR>(law, t, &inputs_of::<PAIR>(g), h, dt)
}

/// The lanes of `g`; the branch vectors only for the general form.
#[inline(always)]
fn inputs_of<const PAIR: bool>(g: &[Geometry; LANES]) -> Inputs {
    let lanes = |f: &dyn Fn(usize) -> f64| L::from_array(std::array::from_fn(f));
    let (r_i, r_j) = if PAIR {
        (V::ZERO, V::ZERO)
    } else {
        (V::gather(|k| g[k].r_i), V::gather(|k| g[k].r_j))
    };
    Inputs {
        n: V::gather(|k| g[k].n),
        r_i,
        r_j,
        overlap: lanes(&|k| g[k].overlap),
        radius_i: lanes(&|k| g[k].radius_i),
        radius_j: lanes(&|k| g[k].radius_j),
        r_roll: lanes(&|k| g[k].r_roll),
        sqrt_m_eff: lanes(&|k| g[k].sqrt_m_eff),
        sqrt_i_twist: lanes(&|k| g[k].sqrt_i_twist),
        v_i: V::gather(|k| g[k].v_i),
        v_j: V::gather(|k| g[k].v_j),
        w_i: V::gather(|k| g[k].w_i),
        w_j: V::gather(|k| g[k].w_j),
    }
}

/// [`evaluate`] for pairs straight from the particle arrays (velocity, angular
/// velocity, radius): `pairs` are storage indices `(a, b)` with centre
/// offset `d = x_b - x_a` and its squared length `dist2`, `pc` their
/// constants. The geometry is built in lanes too, as
/// [`Geometry::particles_with`] builds it. Also returns overlap / smaller
/// radius per lane.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_touching(
    law: ContactLaw,
    t: &PairTable,
    (v, w, r): (&[DVec3], &[DVec3], &[f64]),
    pairs: &[(usize, usize); LANES],
    d: &[DVec3; LANES],
    dist2: [f64; LANES],
    pc: &[&PairConst; LANES],
    h: &mut [&mut History; LANES],
    dt: f64,
) -> ([ContactOut; LANES], [f64; LANES]) {
    let lanes = |f: &dyn Fn(usize) -> f64| L::from_array(std::array::from_fn(f));
    // one test of the batch's 2 x LANES indices instead of one per load
    let n = v.len();
    let inside = pairs
        .iter()
        .fold(true, |ok, &(a, b)| ok & (a < n) & (b < n));
    assert!(
        inside && w.len() == n && r.len() == n,
        "pair indices out of range"
    );
    // SAFETY: both are called below with indices of `pairs` only, all
    // below the arrays' common length `n` (asserted above)
    let at = |s: &[DVec3], k: usize| unsafe { *s.get_unchecked(k) };
    let radius = |k: usize| unsafe { *r.get_unchecked(k) };
    let dist = L::from_array(dist2).sqrt();
    let radius_i = lanes(&|k| radius(pairs[k].0));
    let radius_j = lanes(&|k| radius(pairs[k].1));
    let overlap = radius_i + radius_j - dist;
    let inv = L::splat(1.0) / dist;
    let inp = Inputs {
        n: V::gather(|k| d[k]).scale(inv),
        r_i: V::ZERO,
        r_j: V::ZERO,
        overlap,
        radius_i,
        radius_j,
        r_roll: lanes(&|k| pc[k].r_roll),
        sqrt_m_eff: lanes(&|k| pc[k].sqrt_m_eff),
        sqrt_i_twist: lanes(&|k| pc[k].sqrt_i_twist),
        v_i: V::gather(|k| at(v, pairs[k].0)),
        v_j: V::gather(|k| at(v, pairs[k].1)),
        w_i: V::gather(|k| at(w, pairs[k].0)),
        w_j: V::gather(|k| at(w, pairs[k].1)),
    };
    let ratio = L(overlap.0 / radius_i.0.min(radius_j.0)).to_array();
    (kernel::<true>(law, t, &inp, h, dt), ratio)
}

/// The law on [`LANES`] contacts; `PAIR` as in [`super::evaluate_with`].
#[inline(always)]
fn kernel<const PAIR: bool>(
    law: ContactLaw,
    t: &PairTable,
    inp: &Inputs,
    h: &mut [&mut History; LANES],
    dt: f64,
) -> [ContactOut; LANES] {
    debug_assert!(supports(law));
    let c = &t.c;
    let lanes = |f: &dyn Fn(usize) -> f64| L::from_array(std::array::from_fn(f));
    let Inputs {
        n,
        r_i,
        r_j,
        overlap,
        radius_i,
        radius_j,
        r_roll,
        sqrt_m_eff: sm,
        sqrt_i_twist: sqrt_it,
        v_i,
        v_j,
        w_i,
        w_j,
    } = *inp;
    let started = M::from_bools(std::array::from_fn(|k| h[k].started));
    let dtl = L::splat(dt);

    // normal (eq. 2) and the dashpots (eqs. 3, 12, 20), Hooke
    let fn_el = L::splat(c.kn) * overlap;
    let k_tan = L::splat(c.ks);
    let k_t = match c.kt {
        Some(kt) => L::splat(kt),
        None => L::splat(c.ks) * r_roll * r_roll,
    };
    let nu_t = match c.kt {
        Some(_) => L::splat(t.a_t),
        None => L::splat(t.a_t) * r_roll,
    } * sqrt_it;
    let nu_n = L::splat(t.a_n) * sm;
    let nu_s = L::splat(t.a_s) * sm;
    let nu_r = L::splat(t.a_r) * sm;
    let k_r = L::splat(c.kr.unwrap_or(c.ks));

    // contact-point velocity, normal damping (eqs. 26-27)
    let rw = w_i.scale(radius_i) + w_j.scale(radius_j);
    let v_c = if PAIR {
        (v_i - v_j) + rw.cross(n)
    } else {
        (v_i + w_i.cross(r_i)) - (v_j + w_j.cross(r_j))
    };
    let v_n = v_c.dot(n);
    let damp = nu_n * v_n;
    let damp = match law.damping {
        Damping::Rd => damp,
        Damping::Nrd => damp.max0(),
    };
    let f_norm = fn_el + damp;
    let mut force_i = n.scale(-f_norm);

    // sliding (eq. 1)
    let v_t = v_c - n.scale(v_n);
    let s0 = V::gather(|k| h[k].s);
    let mut s = rotate_into_plane(s0, n) + v_t.scale(dtl);
    let mut f_t = s.scale(-k_tan) - v_t.scale(nu_s);
    let limit = L::splat(c.mu_s) * fn_el;
    let mag2 = f_t.length_squared();
    let slip = mag2.gt(limit * limit);
    let f_lim = f_t.scale(limit / mag2.sqrt());
    f_t = slip.select3(f_lim, f_t);
    s = slip.select3((-f_lim).div(k_tan), s);
    force_i = force_i + f_t;
    let (mut torque_i, mut torque_j) = if PAIR {
        let q = n.cross(f_t);
        (q.scale(radius_i), q.scale(radius_j))
    } else {
        (r_i.cross(f_t), r_j.cross(-f_t))
    };

    // rolling: EPSD (eqs. 9-16) with the bending kinematics of eq. 4-8
    let mut b_new = V::gather(|k| h[k].b);
    let mut vb_prev = V::gather(|k| h[k].vb_prev);
    let mut ab_prev = V::gather(|k| h[k].ab_prev);
    if law.rolling == Rolling::Epsd {
        let limit = L::splat(c.mu_r) * r_roll * fn_el;
        let vb = if PAIR {
            match law.bending {
                Bending::Rsr => rw.cross(n),
                Bending::Ssr => (w_i.scale(radius_i) - w_j.scale(radius_j)).cross(n),
                Bending::Objective => (w_i - w_j).cross(n).scale(r_roll),
            }
        } else {
            // bending::bending_velocity
            let v = match law.bending {
                Bending::Rsr => w_i.cross(r_i) - w_j.cross(r_j),
                Bending::Ssr => w_i.cross(r_i) + w_j.cross(r_j),
                Bending::Objective => (w_i - w_j).cross(n).scale(r_roll),
            };
            project(v, n)
        };
        let vp = started.select3(vb_prev, vb);
        let ap = started.select3(ab_prev, V::ZERO);
        // history::taylor_increment on the projected previous rates
        let (rate_prev, acc_prev) = (project(vp, n), project(ap, n));
        let acc = (vb - rate_prev).scale(L::splat(1.0 / dt));
        let inc = vb.scale(dtl)
            + acc.scale(L::splat(0.5 * dt * dt))
            + (acc - acc_prev).scale(L::splat(dt * dt / 6.0));
        b_new = rotate_into_plane(b_new, n) + inc;
        vb_prev = vb;
        ab_prev = acc;
        let mut f_b = -(b_new.scale(k_r) + vb.scale(nu_r));
        let arm = match law.bending {
            Bending::Objective => r_roll,
            _ => radius_i,
        };
        let mag2 = f_b.length_squared();
        let roll = (mag2 * arm * arm).gt(limit * limit);
        let f_lim = f_b.scale(limit / (arm * mag2.sqrt()));
        f_b = roll.select3(f_lim, f_b);
        b_new = roll.select3((-f_lim).div(k_r), b_new);
        let (ti, tj) = if PAIR {
            let q = n.cross(f_b);
            match law.bending {
                Bending::Rsr => (q.scale(radius_i), q.scale(radius_j)),
                Bending::Ssr => (q.scale(radius_i), q.scale(-radius_j)),
                Bending::Objective => (q.scale(r_roll), q.scale(-r_roll)),
            }
        } else {
            // bending::bending_torques
            match law.bending {
                Bending::Rsr => (r_i.cross(f_b), -r_j.cross(f_b)),
                Bending::Ssr => (r_i.cross(f_b), r_j.cross(f_b)),
                Bending::Objective => {
                    let t = n.scale(r_roll).cross(f_b);
                    (t, -t)
                }
            }
        };
        torque_i = torque_i + ti;
        torque_j = torque_j + tj;
    }

    // twisting (eqs. 17-22)
    let mut twist = lanes(&|k| h[k].twist);
    let mut wt_prev = lanes(&|k| h[k].wt_prev);
    let mut at_prev = lanes(&|k| h[k].at_prev);
    if law.twisting {
        let wt = (w_i - w_j).dot(n);
        let wp = started.select(wt_prev, wt);
        let ap = started.select(at_prev, L::splat(0.0));
        let acc = (wt - wp) * L::splat(1.0 / dt);
        let inc = wt * dtl + acc * L::splat(0.5 * dt * dt) + (acc - ap) * L::splat(dt * dt / 6.0);
        twist = twist + inc;
        wt_prev = wt;
        at_prev = acc;
        let tq = -(k_t * twist + nu_t * wt);
        let limit = L::splat(c.mu_t) * r_roll * fn_el;
        let over = tq.abs().gt(limit);
        let t_lim = limit.copysign_of(tq);
        let tq = over.select(t_lim, tq);
        twist = over.select(-t_lim / k_t, twist);
        let tv = n.scale(tq);
        torque_i = torque_i + tv;
        torque_j = torque_j - tv;
    }

    let (s, f, ti, tj) = (
        s.lanes(),
        force_i.lanes(),
        torque_i.lanes(),
        torque_j.lanes(),
    );
    let (b_new, vb_prev, ab_prev) = (b_new.lanes(), vb_prev.lanes(), ab_prev.lanes());
    let (twist, wt_prev, at_prev) = (twist.to_array(), wt_prev.to_array(), at_prev.to_array());
    let fn_el = fn_el.to_array();
    let mut out = [ContactOut::default(); LANES];
    for k in 0..LANES {
        let hk = &mut *h[k];
        hk.s = s[k];
        if law.rolling == Rolling::Epsd {
            hk.b = b_new[k];
            hk.vb_prev = vb_prev[k];
            hk.ab_prev = ab_prev[k];
        }
        if law.twisting {
            hk.twist = twist[k];
            hk.wt_prev = wt_prev[k];
            hk.at_prev = at_prev[k];
        }
        hk.started = true;
        out[k] = ContactOut {
            force_i: f[k],
            torque_i: ti[k],
            torque_j: tj[k],
            fn_elastic: fn_el[k],
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::{PairCoeffs, evaluate_with};
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn vec3(rng: &mut ChaCha8Rng, s: f64) -> DVec3 {
        DVec3::new(
            rng.random_range(-s..s),
            rng.random_range(-s..s),
            rng.random_range(-s..s),
        )
    }

    /// A random touching pair, its history (fresh, small or at a limit) and coefficients.
    fn contact(rng: &mut ChaCha8Rng) -> (Geometry, History) {
        let n = vec3(rng, 1.0).normalize();
        let (ra, rb) = (rng.random_range(3e-3..8e-3), rng.random_range(3e-3..8e-3));
        let m = |r: f64| 4500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let (ma, mb) = (m(ra), m(rb));
        let (ia, ib) = (0.4 * ma * ra * ra, 0.4 * mb * rb * rb);
        let pc = PairConst::new((ra, ma, ia), (rb, mb, ib));
        // spin and speed scales spread so that some contacts slide, roll or
        // twist past their limits and others stick
        let vs = 10f64.powf(rng.random_range(-4.0..0.5));
        let g = Geometry::particles_with(
            n,
            rng.random_range(1e-8..1e-4),
            (ra, ma, ia, vec3(rng, vs), vec3(rng, vs * 100.0)),
            (rb, mb, ib, vec3(rng, vs), vec3(rng, vs * 100.0)),
            &pc,
        );
        let mut h = History::default();
        match rng.random_range(0..4) {
            0 => {}
            1 => {
                h.started = true;
            }
            _ => {
                h.started = true;
                let hs = 10f64.powf(rng.random_range(-9.0..-4.0));
                h.s = vec3(rng, hs);
                h.b = vec3(rng, hs);
                h.vb_prev = vec3(rng, vs);
                h.ab_prev = vec3(rng, vs * 1e3);
                h.twist = rng.random_range(-1e-3..1e-3);
                h.wt_prev = rng.random_range(-vs * 100.0..vs * 100.0);
                h.at_prev = rng.random_range(-1e3..1e3);
                if rng.random_range(0..8) == 0 {
                    h.s = DVec3::ZERO;
                }
                if rng.random_range(0..8) == 0 {
                    h.b = n * 1e-6; // rotates to zero length
                }
            }
        }
        (g, h)
    }

    /// A random wall contact (a static or a rotating wall, its lever arm
    /// off the normal) and its history.
    fn wall_contact(rng: &mut ChaCha8Rng) -> (Geometry, History) {
        let (pair, h) = contact(rng);
        let r = pair.radius_i;
        let m = 4500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let vs = pair.v_i.length().max(1e-6);
        let omega = match rng.random_range(0..3) {
            0 => DVec3::ZERO,
            _ => vec3(rng, vs * 50.0),
        };
        let g = Geometry::wall(
            pair.n,
            pair.overlap,
            r,
            m,
            0.4 * m * r * r,
            pair.v_i,
            pair.w_i,
            vec3(rng, 0.5),
            omega,
        );
        (g, h)
    }

    fn coeffs(rng: &mut ChaCha8Rng) -> PairCoeffs {
        let mut c = PairCoeffs::hooke(
            10f64.powf(rng.random_range(3.0..6.0)),
            10f64.powf(rng.random_range(2.5..5.5)),
            rng.random_range(0.1..0.95),
        );
        c.mu_s = rng.random_range(0.0..0.8);
        c.mu_r = rng.random_range(0.0..0.3);
        c.mu_t = rng.random_range(0.0..0.3);
        c.eta_r = rng.random_range(0.0..1.5);
        if rng.random_range(0..3) == 0 {
            c.kr = Some(10f64.powf(rng.random_range(2.0..5.0)));
        }
        if rng.random_range(0..3) == 0 {
            c.kt = Some(10f64.powf(rng.random_range(-3.0..0.0)));
        }
        c
    }

    fn bits(o: &ContactOut, h: &History) -> Vec<u64> {
        let mut v: Vec<u64> = [
            o.force_i, o.torque_i, o.torque_j, h.s, h.b, h.vb_prev, h.ab_prev,
        ]
        .iter()
        .flat_map(|d| d.to_array())
        .map(f64::to_bits)
        .collect();
        v.extend(
            [o.fn_elastic, h.twist, h.wt_prev, h.at_prev]
                .iter()
                .map(|x| x.to_bits()),
        );
        v.push(h.started as u64);
        v
    }

    /// [`evaluate`] for pairs or for walls.
    type Packed = fn(
        ContactLaw,
        &PairTable,
        &[Geometry; LANES],
        &mut [History; LANES],
        f64,
    ) -> [ContactOut; LANES];

    /// The packed kernel `batch` against the scalar law (`PAIR` as the
    /// contacts `make` builds) over 3,000 batches of random contacts in
    /// every law: the same bits in every lane, and each limit (sliding,
    /// twisting, rolling) engaged in a fair share of them.
    fn same_bits_in_every_branch<const PAIR: bool>(
        seed: u64,
        make: fn(&mut ChaCha8Rng) -> (Geometry, History),
        batch: Packed,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut engaged = [0usize; 3];
        for round in 0..3000 {
            let law = ContactLaw {
                normal: NormalModel::Hooke,
                damping: [Damping::Rd, Damping::Nrd][round % 2],
                rolling: [Rolling::Epsd, Rolling::None][(round / 2) % 5 / 4],
                bending: [Bending::Rsr, Bending::Ssr, Bending::Objective][(round / 3) % 3],
                twisting: round % 7 != 0,
            };
            assert!(supports(law));
            let t = PairTable::new(&coeffs(&mut rng));
            let dt = [1e-6, 1e-5][round % 2];
            let cs: Vec<(Geometry, History)> = (0..LANES).map(|_| make(&mut rng)).collect();
            let g: [Geometry; LANES] = std::array::from_fn(|k| cs[k].0);
            let mut hb: [History; LANES] = std::array::from_fn(|k| cs[k].1);
            let out = batch(law, &t, &g, &mut hb, dt);
            for k in 0..LANES {
                let mut hs = cs[k].1;
                let o = evaluate_with::<PAIR>(law, &t, &g[k], &mut hs, dt);
                assert_eq!(
                    bits(&out[k], &hb[k]),
                    bits(&o, &hs),
                    "round {round} lane {k} {law:?}\nbatch {:?} {:?}\nscalar {o:?} {hs:?}",
                    out[k],
                    hb[k]
                );
                // count the limits the scalar kernel hit, to know the test reaches them
                let fn_el = o.fn_elastic;
                let f_t = o.force_i - o.force_i.dot(g[k].n) * g[k].n;
                if f_t.length() >= t.c.mu_s * fn_el * (1.0 - 1e-12) && t.c.mu_s > 0.0 {
                    engaged[0] += 1;
                }
                if law.twisting
                    && (hs.twist * t.c.kt.unwrap_or(t.c.ks * g[k].r_roll * g[k].r_roll)).abs()
                        >= t.c.mu_t * g[k].r_roll * fn_el * (1.0 - 1e-12)
                {
                    engaged[1] += 1;
                }
                if law.rolling == Rolling::Epsd && hs.b.length() > 0.0 {
                    let kr = t.c.kr.unwrap_or(t.c.ks);
                    let arm = if law.bending == Bending::Objective {
                        g[k].r_roll
                    } else {
                        g[k].radius_i
                    };
                    let f_el = kr * hs.b.length();
                    if f_el * arm >= t.c.mu_r * g[k].r_roll * fn_el * 0.999 {
                        engaged[2] += 1;
                    }
                }
            }
        }
        // every limit taken in a fair share of the contacts
        assert!(
            engaged.iter().all(|&e| e > 300),
            "limits engaged: {engaged:?}"
        );
    }

    #[test]
    fn same_bits_as_the_scalar_kernel_in_every_branch() {
        same_bits_in_every_branch::<true>(7, contact, |law, t, g, h, dt| {
            evaluate::<true>(law, t, g, &mut h.each_mut(), dt)
        });
    }

    #[test]
    fn walls_same_bits_as_the_scalar_kernel_in_every_branch() {
        same_bits_in_every_branch::<false>(11, wall_contact, |law, t, g, h, dt| {
            evaluate::<false>(law, t, g, &mut h.each_mut(), dt)
        });
    }

    #[test]
    #[should_panic(expected = "pair indices out of range")]
    fn touching_pairs_with_an_index_past_the_arrays_are_refused() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let t = PairTable::new(&coeffs(&mut rng));
        let n = 20;
        let (v, w, r) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n], vec![1e-3; n]);
        // the last lane's second body is one past the end
        let pairs: [(usize, usize); LANES] =
            std::array::from_fn(|k| (k, if k == LANES - 1 { n } else { k + LANES }));
        let d = [DVec3::new(0.0, 0.0, 1.9e-3); LANES];
        let pc = PairConst::new((1e-3, 1e-5, 1e-12), (1e-3, 1e-5, 1e-12));
        let mut h = [History::default(); LANES];
        let law = ContactLaw::default();
        assert!(supports(law));
        evaluate_touching(
            law,
            &t,
            (&v, &w, &r),
            &pairs,
            &d,
            [3.61e-6; LANES],
            &[&pc; LANES],
            &mut h.each_mut(),
            1e-5,
        );
    }
}
