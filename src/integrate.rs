//! Velocity Verlet for translation and rotation (spheres: isotropic inertia).
//!
//! A step is `kick(dt/2) -> drift(dt) -> forces -> kick(dt/2)`. Forces that
//! depend on velocity (dashpots, friction) see the half-step velocity, as in
//! LAMMPS and LIGGGHTS.

use crate::state::Particles;
use rayon::prelude::*;

const CHUNK: usize = 1024;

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
        .with_min_len(CHUNK)
        .zip(f.par_iter())
        .zip(mass.par_iter())
        .for_each(|((v, f), m)| *v += *f * (h / m));
    w.par_iter_mut()
        .with_min_len(CHUNK)
        .zip(t.par_iter())
        .zip(inertia.par_iter())
        .for_each(|((w, t), i)| *w += *t * (h / i));
}

/// `x += v dt`.
pub fn drift(p: &mut Particles, dt: f64) {
    let Particles { x, v, .. } = p;
    x.par_iter_mut()
        .with_min_len(CHUNK)
        .zip(v.par_iter())
        .for_each(|(x, v)| *x += *v * dt);
}
