//! The kicks that end a force pass ([`crate::forces`]): the step's closing
//! kick `v += f/m h`, `w += t/I h` and, in a span of steps, the next step's
//! opening kick and drift `x += v dt`, done by each range of the pass once
//! its particles' forces are complete ([`close_range`]).
//!
//! They write into scratch arrays ([`FusedKicks`]) that replace the
//! particles' velocities after the pass (other ranges read this step's
//! velocities until then) and wait, for the drift ahead, until the step
//! loop takes them ([`FusedKicks::take_drift`]). The operations are those
//! of [`super::kick`] and [`super::kick_drift`], so the bits are the same,
//! without a pass and a dispatch of their own.

use super::{kicked, kicked_by, measured_from, raised};
use crate::isa::Simd;
use crate::state::Particles;
use glam::DVec3;

/// The scratch arrays of the fused kicks, kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct FusedKicks {
    /// Kicked velocities (m/s) and angular velocities (rad/s), swapped with
    /// the particles' after a pass that kicks.
    kicked: (Vec<DVec3>, Vec<DVec3>),
    /// The next step's drift done ahead: positions (m), velocities (m/s),
    /// angular velocities (rad/s), for [`FusedKicks::take_drift`].
    ahead: (Vec<DVec3>, Vec<DVec3>, Vec<DVec3>),
    /// What that drift measured (as [`super::kick_drift`] returns it),
    /// while it waits to be taken.
    moved2: Option<(f64, Option<f64>)>,
    /// The pass in progress kicks, drifts ahead, and measures the drift
    /// from the near lists' positions.
    doing: (bool, bool, bool),
}

/// What the kicks of a pass do, the same for each of its ranges.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closing<'a> {
    /// The closing kick's `h` (s).
    h: f64,
    /// The next step's `dt` (s), if the pass drifts ahead.
    dt: Option<f64>,
    /// Positions to measure the drift ahead from: the list build's and the
    /// near lists' (each empty: not measured), as [`measured_from`] gives
    /// them.
    since: &'a [DVec3],
    near: &'a [DVec3],
}

/// One range's part of the scratch arrays (each empty where not used).
pub(crate) struct ClosingOut<'a> {
    /// Kicked velocities and angular velocities.
    kicked: (&'a mut [DVec3], &'a mut [DVec3]),
    /// Positions, velocities and angular velocities after the drift ahead.
    ahead: (&'a mut [DVec3], &'a mut [DVec3], &'a mut [DVec3]),
}

/// The scratch arrays of a pass, handed out range by range in storage
/// order ([`ClosingParts::next`]).
pub(crate) struct ClosingParts<'a> {
    out: ClosingOut<'a>,
    /// The pass kicks; drifts ahead.
    on: (bool, bool),
}

impl<'a> ClosingParts<'a> {
    /// The part of the next `n` particles.
    pub(crate) fn next(&mut self, n: usize) -> ClosingOut<'a> {
        let (nk, na) = (if self.on.0 { n } else { 0 }, if self.on.1 { n } else { 0 });
        let (kv, kw) = &mut self.out.kicked;
        let (xa, va, wa) = &mut self.out.ahead;
        ClosingOut {
            kicked: (cut(kv, nk), cut(kw, nk)),
            ahead: (cut(xa, na), cut(va, na), cut(wa, na)),
        }
    }
}

impl FusedKicks {
    /// Bytes held by the scratch arrays.
    pub(crate) fn bytes(&self) -> usize {
        (self.kicked.0.capacity()
            + self.kicked.1.capacity()
            + self.ahead.0.capacity()
            + self.ahead.1.capacity()
            + self.ahead.2.capacity())
            * size_of::<DVec3>()
    }

    /// Starts a pass over `n` particles that ends with the closing kick for
    /// `kick`'s `h` (s) and, with it, the next step's kick and drift for
    /// `drift`'s `dt` (s), measured from the positions `since` and `near`
    /// as [`super::kick_drift`] measures; forgets the drift the last pass
    /// did ahead. Returns what each range's kicks do (`None`: none) and the
    /// scratch arrays to hand out to the ranges.
    pub(crate) fn begin<'s, 'm>(
        &'s mut self,
        n: usize,
        (kick, drift): (Option<f64>, Option<f64>),
        (since, near): (&'m [DVec3], &'m [DVec3]),
    ) -> (Option<Closing<'m>>, ClosingParts<'s>) {
        let drift = drift.filter(|_| kick.is_some());
        let (kick_on, ahead_on) = (kick.is_some(), drift.is_some());
        self.moved2 = None;
        let (since, near) = measured_from(n, since, near);
        self.doing = (kick_on, ahead_on, !near.is_empty());
        let (kv, kw) = &mut self.kicked;
        let (xa, va, wa) = &mut self.ahead;
        let out = ClosingOut {
            kicked: (sized(kv, n, kick_on), sized(kw, n, kick_on)),
            ahead: (
                sized(xa, n, ahead_on),
                sized(va, n, ahead_on),
                sized(wa, n, ahead_on),
            ),
        };
        let closing = kick.map(|h| Closing {
            h,
            dt: drift,
            since,
            near,
        });
        let parts = ClosingParts {
            out,
            on: (kick_on, ahead_on),
        };
        (closing, parts)
    }

    /// Ends the pass: the kicked velocities replace the particles' `v`
    /// and `w`, and the largest of the ranges' displacements `moved2` (as
    /// [`close_range`] returns them) is kept with the drift ahead.
    pub(crate) fn end(
        &mut self,
        (v, w): (&mut Vec<DVec3>, &mut Vec<DVec3>),
        moved2: impl Iterator<Item = [f64; 2]>,
    ) {
        let (kick_on, ahead_on, near_measured) = self.doing;
        if kick_on {
            std::mem::swap(v, &mut self.kicked.0);
            std::mem::swap(w, &mut self.kicked.1);
        }
        if ahead_on {
            // the largest over the ranges: the same whichever range found it
            let (mut m0, mut m1) = (0.0f64, 0.0f64);
            for m in moved2 {
                (m0, m1) = (raised(m0, m[0]), raised(m1, m[1]));
            }
            self.moved2 = Some((m0, near_measured.then_some(m1)));
        }
    }

    /// Forgets the drift the last pass did ahead.
    pub(crate) fn drop_drift(&mut self) {
        self.moved2 = None;
    }

    /// Puts the drift that the last pass did ahead into the particles'
    /// positions and velocities and returns what it measured, as
    /// [`super::kick_drift`] would have; `None` (and nothing changed) if
    /// there is none.
    pub(crate) fn take_drift(&mut self, p: &mut Particles) -> Option<(f64, Option<f64>)> {
        let moved2 = self.moved2.take()?;
        std::mem::swap(&mut p.x, &mut self.ahead.0);
        std::mem::swap(&mut p.v, &mut self.ahead.1);
        std::mem::swap(&mut p.w, &mut self.ahead.2);
        Some(moved2)
    }
}

/// The kicks of one range of a force pass, particles `lo..lo + f.len()`,
/// once their forces and torques `(f, t)` are complete: their closing kick
/// into `out`, and the next step's kick and drift too if the pass drifts
/// ahead, from this step's `(x, v, w)` and the masses and inertias `(m, I)`
/// (the arrays of all particles). Returns the largest squared
/// displacements (m^2) of the range's particles after the drift ahead,
/// from the list build's and the near lists' positions (0 where not
/// measured).
pub(crate) fn close_range<S: Simd>(
    simd: S,
    c: &Closing,
    out: ClosingOut,
    lo: usize,
    (x, v, w): (&[DVec3], &[DVec3], &[DVec3]),
    (f, t): (&[DVec3], &[DVec3]),
    (m, inertia): (&[f64], &[f64]),
) -> [f64; 2] {
    simd.run(
        #[inline(always)]
        || {
            let hi = lo + f.len();
            let (m, inertia) = (&m[lo..hi], &inertia[lo..hi]);
            let (v, w) = (&v[lo..hi], &w[lo..hi]);
            let ClosingOut {
                kicked: (kv, kw),
                ahead,
            } = out;
            if let Some(dt) = c.dt {
                let measure = (c.since.get(lo..hi), c.near.get(lo..hi));
                let measure = (measure.0.unwrap_or_default(), measure.1.unwrap_or_default());
                let state = (&x[lo..hi], v, w);
                kick_then_kick_drift(
                    simd,
                    (kv, kw),
                    ahead,
                    state,
                    (f, t),
                    (m, inertia),
                    (c.h, dt),
                    measure,
                )
            } else {
                let it = kv.iter_mut().zip(kw.iter_mut()).zip(f.iter().zip(t.iter()));
                let body = (v.iter().zip(w)).zip(m.iter().zip(inertia));
                for (((kv, kw), (f, t)), ((v, w), (m, i))) in it.zip(body) {
                    (*kv, *kw) = kicked((*v, *w), (*f, *t), (*m, *i), c.h);
                }
                [0.0; 2]
            }
        },
    )
}

/// `a` with one entry per particle (`n`) if `on`, else none of it.
fn sized(a: &mut Vec<DVec3>, n: usize, on: bool) -> &mut [DVec3] {
    if on {
        a.resize(n, DVec3::ZERO);
        &mut a[..]
    } else {
        &mut a[..0]
    }
}

/// The first `k` items of `s`, leaving the rest in `s`.
fn cut<'a, T>(s: &mut &'a mut [T], k: usize) -> &'a mut [T] {
    s.split_off_mut(..k).expect("a part within the arrays")
}

/// A step's closing kick and the next step's kick and drift, for
/// particles `(x, v, w)` under forces and torques `(f, t)` with masses and
/// inertias `(m, I)`: writes the kicked velocities to `kicked` and the
/// kicked-again velocities and drifted positions to `ahead`, leaving the
/// inputs as they are. The same bits as [`kicked`] followed by
/// [`super::kick_drift`] (the same forces kick twice, so `h/m` and `h/I` are
/// divided out once). `since` and `near` are the positions to measure the
/// displacements from, each empty or one per particle as
/// [`measured_from`] gives them; returns the two largest squared
/// displacements (m^2; 0 where not measured).
#[allow(clippy::too_many_arguments)]
fn kick_then_kick_drift<S: Simd>(
    simd: S,
    (kv, kw): (&mut [DVec3], &mut [DVec3]),
    (xa, va, wa): (&mut [DVec3], &mut [DVec3], &mut [DVec3]),
    (x, v, w): (&[DVec3], &[DVec3], &[DVec3]),
    (f, t): (&[DVec3], &[DVec3]),
    (mass, inertia): (&[f64], &[f64]),
    (h, dt): (f64, f64),
    (since, near): (&[DVec3], &[DVec3]),
) -> [f64; 2] {
    let (sm, m) = (!since.is_empty(), !near.is_empty());
    let out = ((kv, kw), (xa, va, wa));
    let inp = ((x, v, w), (f, t), (mass, inertia));
    let zero = || std::iter::repeat(&DVec3::ZERO);
    simd.run(
        #[inline(always)]
        || match (sm, m) {
            (true, true) => twice::<true, true>(out, inp, (h, dt), since.iter(), near.iter()),
            (true, false) => twice::<true, false>(out, inp, (h, dt), since.iter(), zero()),
            _ => twice::<false, false>(out, inp, (h, dt), zero(), zero()),
        },
    )
}

/// Particles whose kick factors [`twice`] divides out in one loop.
pub(super) const KICK_CHUNK: usize = 64;

/// [`kick_then_kick_drift`], measuring from `since` (with `S`) and `near`
/// (with `N`).
#[allow(clippy::type_complexity)]
#[inline(always)]
fn twice<'s, const S: bool, const N: bool>(
    ((kv, kw), (xa, va, wa)): (
        (&mut [DVec3], &mut [DVec3]),
        (&mut [DVec3], &mut [DVec3], &mut [DVec3]),
    ),
    ((x, v, w), (f, t), (mass, inertia)): (
        (&[DVec3], &[DVec3], &[DVec3]),
        (&[DVec3], &[DVec3]),
        (&[f64], &[f64]),
    ),
    (h, dt): (f64, f64),
    since: impl Iterator<Item = &'s DVec3>,
    near: impl Iterator<Item = &'s DVec3>,
) -> [f64; 2] {
    let out = (kv.iter_mut().zip(kw.iter_mut())).zip(xa.iter_mut().zip(va.iter_mut().zip(wa)));
    let body = (x.iter().zip(v.iter().zip(w))).zip(f.iter().zip(t));
    let mut it = out.zip(body).zip(since.zip(near));
    let (mut m0, mut m1) = (0.0f64, 0.0f64);
    // the factors h/m and h/I a chunk at a time, in a loop of their own
    // that the compiler turns into packed divisions
    let (mut qm, mut qi) = ([0.0; KICK_CHUNK], [0.0; KICK_CHUNK]);
    for (mc, ic) in mass.chunks(KICK_CHUNK).zip(inertia.chunks(KICK_CHUNK)) {
        for ((qm, qi), (m, i)) in qm.iter_mut().zip(qi.iter_mut()).zip(mc.iter().zip(ic)) {
            (*qm, *qi) = (h / *m, h / *i);
        }
        let chunk = it.by_ref().take(mc.len()).zip(qm.iter().zip(&qi));
        for ((((kvw, (xa, (va, wa))), ((x, (v, w)), (f, t))), (x0, x1)), (qm, qi)) in chunk {
            let q = (*qm, *qi);
            let (v1, w1) = kicked_by((*v, *w), (*f, *t), q);
            (*kvw.0, *kvw.1) = (v1, w1);
            let (v2, w2) = kicked_by((v1, w1), (*f, *t), q);
            let xn = *x + v2 * dt;
            (*xa, *va, *wa) = (xn, v2, w2);
            if S {
                m0 = raised(m0, (xn - *x0).length_squared());
            }
            if N {
                m1 = raised(m1, (xn - *x1).length_squared());
            }
        }
    }
    [m0, m1]
}

#[cfg(test)]
mod tests {
    use super::super::tests::bed;
    use super::super::{kick, kick_drift};
    use super::*;
    use crate::isa::{Avx2, Baseline};

    #[test]
    fn the_fused_kicks_give_the_bits_of_a_kick_then_a_kick_and_drift() {
        fused_bits(Baseline);
        if let Some(avx2) = Avx2::new() {
            fused_bits(avx2);
        }
    }

    /// The test's body, compiled for `simd`'s instruction set.
    fn fused_bits<S: Simd>(simd: S) {
        let n = 300;
        let (h, dt) = (5e-6, 1e-5);
        let since = bed(n).x;
        let near: Vec<DVec3> = since.iter().map(|x| *x * 0.999).collect();
        for (s, m) in [
            (&since[..], &near[..]),
            (&since[..], &[][..]),
            (&[][..], &[][..]),
        ] {
            // reference: the closing kick in place, then the next kick and drift
            let mut want = bed(n);
            kick(&mut want, h, None);
            let kicked = (want.v.clone(), want.w.clone());
            let moved = kick_drift(&mut want, h, dt, s, m, None);

            let p = bed(n);
            let zero = || vec![DVec3::splat(f64::NAN); n];
            let (mut kv, mut kw, mut xa, mut va, mut wa) = (zero(), zero(), zero(), zero(), zero());
            let got = kick_then_kick_drift(
                simd,
                (&mut kv, &mut kw),
                (&mut xa, &mut va, &mut wa),
                (&p.x, &p.v, &p.w),
                (&p.f, &p.t),
                (&p.mass, &p.inertia),
                (h, dt),
                measured_from(n, s, m),
            );
            assert_eq!((kv, kw), kicked);
            assert_eq!((xa, va, wa), (want.x, want.v, want.w));
            assert_eq!(got[0].to_bits(), moved.0.to_bits());
            assert_eq!(got[1].to_bits(), moved.1.unwrap_or(0.0).to_bits());
            assert_eq!(got[0] > 0.0, !s.is_empty());
            // the inputs are left as they were
            assert_eq!(p, bed(n));
        }
    }
}
