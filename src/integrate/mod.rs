//! Velocity Verlet for translation and rotation (spheres: isotropic inertia).
//!
//! A step is `kick(dt/2) + drift(dt) -> forces -> kick(dt/2)`. The force
//! pass of step n+1 finds the positions `x(n+1)` and the half-step velocity
//! `v(n+1/2)`; which velocity the contact law sees is [`VelocityAtForce`]
//! (docs/model.md, "The velocity the contact law sees"). Each pass is one
//! loop over all arrays of a particle (one dispatch to the step's
//! [`Team`], not one per array); below [`PARALLEL_MIN`] particles, or
//! without a team, it runs on the calling thread. Every particle's update
//! is independent, so the split cannot change a bit.
//!
//! The drift also measures how far the particles moved since the last
//! neighbour-list build (the Verlet rebuild test) and since the last build
//! of the force pass's near lists, while it has the positions in hand: the
//! tests are then no separate passes over the state.
//!
//! The force pass ends with the step's closing kick and, in a span of
//! steps, the next step's opening kick and drift, range by range
//! (`fused.rs`): the same operations, so the same bits, in the pass's own
//! parallel region.

mod fused;

pub(crate) use fused::{Closing, ClosingOut, FusedKicks, close_range};

use crate::state::Particles;
use crate::team::Team;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The velocity that the contact law of step n+1 reads (`run.velocity_at_force`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityAtForce {
    /// The half-step velocity `v(n+1/2)`, as LAMMPS and LIGGGHTS: half a
    /// step behind the positions, so a contact whose load accelerates its
    /// particle at `a` reads a false approach speed `a dt/2`.
    #[default]
    HalfStep,
    /// `v(n+1/2) + a(n) dt/2` with `a(n)` the particle's last acceleration
    /// `f(n)/m` (and `w(n+1/2) + t(n)/I dt/2`): the velocity at the
    /// positions' time to first order, exact under a steady acceleration.
    Synchronized,
}

/// Particles from which a pass is split over the team's threads. The
/// drum and the ledge (1,600-1,700 particles) gain from the split on two
/// threads against a threshold of 4096 (docs/performance.md): a dispatch
/// costs less than the half of a pass it saves them.
pub const PARALLEL_MIN: usize = 1024;

/// One thread's share of the particle arrays.
struct Part<'a> {
    x: &'a mut [DVec3],
    v: &'a mut [DVec3],
    w: &'a mut [DVec3],
    f: &'a [DVec3],
    t: &'a [DVec3],
    mass: &'a [f64],
    inertia: &'a [f64],
    /// Positions at the last list build (empty: not measured).
    since: &'a [DVec3],
    /// Positions at the last near-list build (empty: not measured; only
    /// measured with `since`).
    near: &'a [DVec3],
    /// Largest squared displacements from `since` and `near` after the
    /// drift (m^2).
    moved2: [f64; 2],
}

impl<'a> Part<'a> {
    /// The first `k` particles and the rest.
    fn split_at(self, k: usize) -> (Part<'a>, Part<'a>) {
        let (x0, x1) = self.x.split_at_mut(k);
        let (v0, v1) = self.v.split_at_mut(k);
        let (w0, w1) = self.w.split_at_mut(k);
        let (f0, f1) = self.f.split_at(k);
        let (t0, t1) = self.t.split_at(k);
        let (m0, m1) = self.mass.split_at(k);
        let (i0, i1) = self.inertia.split_at(k);
        let split = |a: &'a [DVec3]| if a.is_empty() { (a, a) } else { a.split_at(k) };
        let ((s0, s1), (n0, n1)) = (split(self.since), split(self.near));
        let head = Part {
            x: x0,
            v: v0,
            w: w0,
            f: f0,
            t: t0,
            mass: m0,
            inertia: i0,
            since: s0,
            near: n0,
            moved2: [0.0; 2],
        };
        let tail = Part {
            x: x1,
            v: v1,
            w: w1,
            f: f1,
            t: t1,
            mass: m1,
            inertia: i1,
            since: s1,
            near: n1,
            moved2: [0.0; 2],
        };
        (head, tail)
    }

    /// `v += f/m h`, `w += t/I h`, then `x += v dt` if `dt` is given
    /// (and the largest squared displacements from `since` and `near`
    /// into `moved2`).
    #[inline]
    fn pass(&mut self, h: f64, dt: Option<f64>) {
        let (since, near) = (self.since, self.near);
        match dt {
            Some(dt) if !since.is_empty() && !near.is_empty() => {
                self.drift::<true, true>(h, dt, since.iter(), near.iter())
            }
            Some(dt) if !since.is_empty() => {
                self.drift::<true, false>(h, dt, since.iter(), std::iter::repeat(&DVec3::ZERO))
            }
            Some(dt) => {
                let none = || std::iter::repeat(&DVec3::ZERO);
                self.drift::<false, false>(h, dt, none(), none())
            }
            None => {
                let it = self
                    .v
                    .iter_mut()
                    .zip(self.w.iter_mut())
                    .zip(self.f.iter().zip(self.t.iter()))
                    .zip(self.mass.iter().zip(self.inertia.iter()));
                for (((v, w), (f, t)), (m, i)) in it {
                    (*v, *w) = kicked((*v, *w), (*f, *t), (*m, *i), h);
                }
            }
        }
    }

    /// The kick and drift, measuring the displacements from `since` (with
    /// `S`) and `near` (with `N`).
    #[inline(always)]
    fn drift<'s, const S: bool, const N: bool>(
        &mut self,
        h: f64,
        dt: f64,
        since: impl Iterator<Item = &'s DVec3>,
        near: impl Iterator<Item = &'s DVec3>,
    ) {
        let it = self
            .v
            .iter_mut()
            .zip(self.w.iter_mut())
            .zip(self.f.iter().zip(self.t.iter()))
            .zip(self.mass.iter().zip(self.inertia.iter()))
            .zip(self.x.iter_mut())
            .zip(since.zip(near));
        let (mut m0, mut m1) = (0.0f64, 0.0f64);
        for (((((v, w), (f, t)), (m, i)), x), (x0, x1)) in it {
            (*v, *w) = kicked((*v, *w), (*f, *t), (*m, *i), h);
            *x += *v * dt;
            if S {
                m0 = raised(m0, (*x - *x0).length_squared());
            }
            if N {
                m1 = raised(m1, (*x - *x1).length_squared());
            }
        }
        self.moved2 = [m0, m1];
    }
}

/// One particle's kick, `v += f/m h` and `w += t/I h`: the operations of
/// every kick, the force pass's included, so each gives the same bits.
#[inline(always)]
fn kicked(
    (v, w): (DVec3, DVec3),
    (f, t): (DVec3, DVec3),
    (m, i): (f64, f64),
    h: f64,
) -> (DVec3, DVec3) {
    kicked_by((v, w), (f, t), (h / m, h / i))
}

/// [`kicked`] with its factors `(h/m, h/I)` (s/kg, s/(kg m^2)) given.
#[inline(always)]
fn kicked_by(
    (v, w): (DVec3, DVec3),
    (f, t): (DVec3, DVec3),
    (qm, qi): (f64, f64),
) -> (DVec3, DVec3) {
    (v + f * qm, w + t * qi)
}

/// `m` raised to `d` if larger: one max instruction, where `f64::max`
/// (which must handle a NaN `m`) puts a compare and a blend on a
/// loop-carried chain; the same value for `m` starting at 0 (a NaN `d` is
/// skipped by both).
#[inline(always)]
pub(crate) fn raised(m: f64, d: f64) -> f64 {
    if d > m { d } else { m }
}

/// The positions a drift of `n` particles measures from: the list build's
/// `since` if it holds one per particle, the near lists' `near` too if so
/// (each empty when not measured).
fn measured_from<'a>(
    n: usize,
    since: &'a [DVec3],
    near: &'a [DVec3],
) -> (&'a [DVec3], &'a [DVec3]) {
    let since = if since.len() == n { since } else { &[] };
    let near = if near.len() == n && !since.is_empty() {
        near
    } else {
        &[]
    };
    (since, near)
}

/// Runs the pass; returns the largest squared displacements from `since`
/// and `near` (0 when not measured).
fn run(
    p: &mut Particles,
    h: f64,
    dt: Option<f64>,
    (since, near): (&[DVec3], &[DVec3]),
    team: Option<&Team>,
) -> [f64; 2] {
    let Particles {
        x,
        v,
        w,
        f,
        t,
        mass,
        inertia,
        ..
    } = p;
    let whole = Part {
        x,
        v,
        w,
        f,
        t,
        mass,
        inertia,
        since,
        near,
        moved2: [0.0; 2],
    };
    let Some(team) = team.filter(|_| whole.v.len() >= PARALLEL_MIN) else {
        let mut whole = whole;
        whole.pass(h, dt);
        return whole.moved2;
    };
    let per = whole.v.len().div_ceil(team.threads());
    let mut parts = Vec::with_capacity(team.threads());
    let mut rest = whole;
    while !rest.v.is_empty() {
        let k = per.min(rest.v.len());
        let (head, tail) = rest.split_at(k);
        parts.push(head);
        rest = tail;
    }
    team.each(&mut parts, |part| part.pass(h, dt));
    // maxima: the same whichever part found them
    let max = |j: usize| parts.iter().map(|part| part.moved2[j]).fold(0.0, f64::max);
    [max(0), max(1)]
}

/// The velocities `v + f/m h` and angular velocities `w + t/I h` of every
/// particle into `out`, the particles unchanged: at the start of step n+1's
/// force pass, with `h = dt/2`, `f(n)` still in `f` and `v(n+1/2)` in `v`,
/// [`VelocityAtForce::Synchronized`]'s velocities (the operations of a kick).
pub(crate) fn kicked_into(p: &Particles, h: f64, out: (&mut Vec<DVec3>, &mut Vec<DVec3>)) {
    let (ov, ow) = out;
    let n = p.len();
    ov.resize(n, DVec3::ZERO);
    ow.resize(n, DVec3::ZERO);
    let outs = ov
        .chunks_mut(fused::KICK_CHUNK)
        .zip(ow.chunks_mut(fused::KICK_CHUNK));
    let (mass, inertia) = (
        p.mass.chunks(fused::KICK_CHUNK),
        p.inertia.chunks(fused::KICK_CHUNK),
    );
    let (mut qm, mut qi) = ([0.0; fused::KICK_CHUNK], [0.0; fused::KICK_CHUNK]);
    let mut k = 0;
    for ((ov, ow), (mc, ic)) in outs.zip(mass.zip(inertia)) {
        // the factors in a loop of their own: packed divisions
        for ((qm, qi), (m, i)) in qm.iter_mut().zip(qi.iter_mut()).zip(mc.iter().zip(ic)) {
            (*qm, *qi) = (h / *m, h / *i);
        }
        let n = mc.len();
        let vw = p.v[k..k + n].iter().zip(&p.w[k..k + n]);
        let ft = p.f[k..k + n].iter().zip(&p.t[k..k + n]);
        let dst = ov.iter_mut().zip(ow.iter_mut());
        for ((((ov, ow), (v, w)), (f, t)), q) in dst.zip(vw).zip(ft).zip(qm.iter().zip(&qi)) {
            (*ov, *ow) = kicked_by((*v, *w), (*f, *t), (*q.0, *q.1));
        }
        k += n;
    }
}

/// `v += f/m h`, `w += t/I h`.
pub fn kick(p: &mut Particles, h: f64, team: Option<&Team>) {
    run(p, h, None, (&[], &[]), team);
}

/// The first half of a step: `kick(h)` then `x += v dt`, in one pass.
/// Returns the largest squared displacement (m^2) of a particle from its
/// position in `since` (the positions at the last list build), and, if
/// measured, from its position in `near` (the positions at the last build
/// of the force pass's near lists). Unless `since` holds one position per
/// particle (nothing built yet, particles added since), nothing is
/// measured and it returns `(0, None)`; the second is measured only if
/// `near` holds one position per particle too.
pub fn kick_drift(
    p: &mut Particles,
    h: f64,
    dt: f64,
    since: &[DVec3],
    near: &[DVec3],
    team: Option<&Team>,
) -> (f64, Option<f64>) {
    let (since, near) = measured_from(p.len(), since, near);
    let [m0, m1] = run(p, h, Some(dt), (since, near), team);
    (m0, (!near.is_empty()).then_some(m1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles with distinct, awkward values in every array.
    pub(super) fn bed(n: usize) -> Particles {
        let mut p = Particles::default();
        for k in 0..n {
            let s = k as f64;
            let v = DVec3::new(0.1 * s.sin(), 0.3 * s.cos(), -0.01 * s);
            p.push_sphere(k as u32, v * 3.0, v, v * 17.0, 1e-3 + 1e-7 * s, 2500.0);
            p.f[k] = DVec3::new(s.cos(), -s, 1.0 / (1.0 + s)) * 1e-3;
            p.t[k] = DVec3::new(s.sqrt(), 0.5, -s.cos()) * 1e-7;
        }
        p
    }

    #[test]
    fn split_passes_give_the_serial_bits() {
        // above PARALLEL_MIN, and not a multiple of the thread count
        let n = PARALLEL_MIN * 2 + 7;
        for threads in [2, 3] {
            let team = Team::new(threads);
            let (mut serial, mut split) = (bed(n), bed(n));
            let since = bed(n).x;
            let near: Vec<DVec3> = since.iter().map(|x| *x * 0.999).collect();
            let m_serial = kick_drift(&mut serial, 5e-6, 1e-5, &since, &near, None);
            let m_split = kick_drift(&mut split, 5e-6, 1e-5, &since, &near, Some(&team));
            assert_eq!(
                m_serial.0.to_bits(),
                m_split.0.to_bits(),
                "{threads} threads"
            );
            let bits = |m: (f64, Option<f64>)| m.1.map(f64::to_bits);
            assert_eq!(bits(m_serial), bits(m_split), "{threads} threads");
            kick(&mut serial, 5e-6, None);
            kick(&mut split, 5e-6, Some(&team));
            assert_eq!(serial, split, "{threads} threads");
            // and every particle moved (no part skipped)
            assert!(serial.x.iter().zip(&bed(n).x).all(|(a, b)| a != b));
        }
    }

    #[test]
    fn drift_measures_the_largest_displacement() {
        let n = PARALLEL_MIN * 2 + 7;
        let team = Team::new(2);
        for far in [3, n / 2 + 1, n - 1] {
            let (mut p, since) = (bed(n), bed(n).x);
            // one particle far faster than the rest, in either thread's part
            for (k, v) in p.v.iter_mut().enumerate() {
                *v = DVec3::new(0.01 * (k % 7) as f64, 0.0, -0.02);
            }
            p.v[far] = DVec3::new(0.0, 0.0, -40.0);
            let mut q = p.clone();
            // the near positions a little off the build's, for one particle
            let mut near = since.clone();
            let odd = (far + n / 3) % n;
            near[odd] += DVec3::new(0.0, 0.5, 0.0);
            let (m, m_near) = kick_drift(&mut p, 0.0, 1e-3, &since, &near, Some(&team));
            let moved = |from: &[DVec3]| {
                (0..n)
                    .map(|k| (since[k] + q.v[k] * 1e-3 - from[k]).length_squared())
                    .fold(0.0, f64::max)
            };
            let (expect, expect_near) = (moved(&since), moved(&near));
            assert!((m - expect).abs() <= 1e-12 * expect, "{m} vs {expect}");
            assert!((m - 0.04f64.powi(2)).abs() < 1e-6, "{m}");
            let m_near = m_near.expect("near measured");
            assert!((m_near - expect_near).abs() <= 1e-12 * expect_near);
            assert!(
                m_near > 0.2,
                "{m_near}: the shifted particle's 0.5 m counts"
            );
            // without one position per particle: not measured
            assert_eq!(kick_drift(&mut q, 0.0, 1e-3, &[], &near, None), (0.0, None));
            let short = kick_drift(&mut q, 0.0, 1e-3, &since[1..], &near, None);
            assert_eq!(short, (0.0, None));
            assert!(
                kick_drift(&mut q, 0.0, 1e-3, &since, &near[1..], None)
                    .1
                    .is_none()
            );
        }
    }
}
