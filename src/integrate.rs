//! Velocity Verlet for translation and rotation (spheres: isotropic inertia).
//!
//! A step is `kick(dt/2) + drift(dt) -> forces -> kick(dt/2)`. Forces that
//! depend on velocity (dashpots, friction) see the half-step velocity, as in
//! LAMMPS and LIGGGHTS. Each pass is one parallel loop over all arrays of a
//! particle (one fork-join, not one per array); below `CHUNK` particles it
//! runs on the calling thread.

use crate::state::Particles;
use rayon::prelude::*;

const CHUNK: usize = 4096;

/// `v += f/m h`, `w += t/I h`.
pub fn kick(p: &mut Particles, h: f64) {
    let Particles {
        v,
        w,
        f,
        t,
        mass,
        inertia,
        ..
    } = p;
    v.par_iter_mut()
        .zip(w.par_iter_mut())
        .zip(f.par_iter().zip(t.par_iter()))
        .zip(mass.par_iter().zip(inertia.par_iter()))
        .with_min_len(CHUNK)
        .for_each(|(((v, w), (f, t)), (m, i))| {
            *v += *f * (h / m);
            *w += *t * (h / i);
        });
}

/// The first half of a step: `kick(h)` then `x += v dt`, in one pass.
pub fn kick_drift(p: &mut Particles, h: f64, dt: f64) {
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
    x.par_iter_mut()
        .zip(v.par_iter_mut().zip(w.par_iter_mut()))
        .zip(f.par_iter().zip(t.par_iter()))
        .zip(mass.par_iter().zip(inertia.par_iter()))
        .with_min_len(CHUNK)
        .for_each(|(((x, (v, w)), (f, t)), (m, i))| {
            *v += *f * (h / m);
            *w += *t * (h / i);
            *x += *v * dt;
        });
}
