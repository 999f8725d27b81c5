//! Per-contact history: the state a contact carries from step to step.
//!
//! A history belongs to a pair of bodies, keyed by global ids (two particle
//! ids, or a particle id and a wall-surface index), never by storage index, so
//! it survives neighbour-list rebuilds and particle re-ordering. Vectors are
//! expressed from the point of view of the pair's first body `i` (the lower
//! particle id), so a re-ordering can never flip their sign.

use super::real::{Real, V3, select_with};
use glam::DVec3;
use std::ops::{Add, Mul, Sub};

/// Everything one contact remembers. Plain `Copy` data (a GPU port mirrors it).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct History {
    /// Tangential spring displacement `s` (m), eq. 1.
    pub s: DVec3,
    /// Bending (rolling) spring displacement `b` (m), eq. 11.
    pub b: DVec3,
    /// Bending velocity of the previous step (m/s), for the Taylor update.
    pub vb_prev: DVec3,
    /// Bending acceleration of the previous step (m/s^2), for the Taylor update.
    pub ab_prev: DVec3,
    /// Twist angle about the normal (rad), eq. 19.
    pub twist: f64,
    /// Twisting rate of the previous step (rad/s).
    pub wt_prev: f64,
    /// Twisting angular acceleration of the previous step (rad/s^2).
    pub at_prev: f64,
    /// Tangential stiffness of the previous step (N/m); the Hertz-Mindlin
    /// spring rescales `s` when it stiffens so that it cannot create energy.
    pub k_tan_prev: f64,
    /// False until the contact's first evaluation (then the "previous" rates are unset).
    pub started: bool,
}

/// Key of a particle-particle history: the two global ids, lower first.
#[inline]
pub fn pair_key(id_a: u32, id_b: u32) -> u64 {
    let (lo, hi) = if id_a < id_b {
        (id_a, id_b)
    } else {
        (id_b, id_a)
    };
    ((lo as u64) << 32) | hi as u64
}

/// Key of a wall-particle history: particle id and wall-surface index.
#[inline]
pub fn wall_key(id: u32, surface: u32) -> u64 {
    ((id as u64) << 32) | surface as u64
}

/// Rotates a history vector into the tangent plane of the current normal,
/// keeping its length (the paper's "rotate, then increment" rule for eq. 1):
/// a zero vector stays as it is, one along `n` becomes zero.
#[inline(always)]
pub fn rotate_into_plane<R: Real>(v: V3<R>, n: V3<R>) -> V3<R> {
    let len2 = v.length_squared();
    select_with(
        len2.eq0(),
        #[inline(always)]
        || v,
        #[inline(always)]
        || {
            let p = project(v, n);
            let p2 = p.length_squared();
            select_with(
                p2.eq0(),
                V3::zero,
                #[inline(always)]
                || p.scale((len2 / p2).sqrt()),
            )
        },
    )
}

/// The tangential part `v - (v . n) n` of `v`.
#[inline(always)]
pub fn project<R: Real>(v: V3<R>, n: V3<R>) -> V3<R> {
    v - n.scale(v.dot(n))
}

/// Third-order Taylor increment of a displacement from its rate (eq. 11 / eq. 19):
/// `x += V dt + A dt^2/2 + (A - A_prev) dt^2/6`, with `A = (V - V_prev)/dt`.
/// Returns `(increment, A)`; `T` is a number or a vector of `R`.
#[inline(always)]
pub fn taylor_increment<R: Real, T>(rate: T, rate_prev: T, acc_prev: T, dt: f64) -> (T, T)
where
    T: Copy + Sub<Output = T> + Add<Output = T> + Mul<R, Output = T>,
{
    let acc = (rate - rate_prev) * R::splat(1.0 / dt);
    let inc = rate * R::splat(dt)
        + acc * R::splat(0.5 * dt * dt)
        + (acc - acc_prev) * R::splat(dt * dt / 6.0);
    (inc, acc)
}
