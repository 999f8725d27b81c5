//! Twisting friction (eqs. 17-22) against the rigid-body result.
//!
//! A sphere (R = 10 mm, 2500 kg/m^3) resting on a floor (Hooke k_n = 1e5 N/m,
//! static overlap), spinning at w0 = 10 rad/s about the vertical (along n,
//! so no sliding and no bending velocity). With twisting on, the torque is
//! held at its limit `mu_t R_r m g` (R_r = R for a wall) while it turns, so
//! `I dw/dt = -mu_t R m g` and it stops at `t = I w0 / (mu_t R_r m g)
//! = 0.4 R w0 / (mu_t g)`. Tolerance 3 % (measured: first step with w_z <= 0).
//!
//! Facts checked: the spin stops at that time (two cases of `mu_t` and
//! rolling resistance) and stays stopped; with twisting off it is unchanged.

mod support;

use glam::DVec3;
use scree::contact::{Bending, Damping, NormalModel, Rolling};
use support::*;

const R: f64 = 0.01;
const W0: f64 = 10.0;

fn spin(twisting: bool, rolling: Rolling, mu_t: f64, t_end: f64) -> (Option<f64>, f64) {
    let c = hooke(1e5, 0.5, 0.5, 0.1, mu_t, 1.5);
    let l = law(
        NormalModel::Hooke,
        Damping::Rd,
        rolling,
        Bending::Ssr,
        twisting,
    );
    let gravity = DVec3::new(0.0, 0.0, -G);
    let mut sim = resting_on_floor(c, gravity, R, 2500.0, DVec3::ZERO, W0 * DVec3::Z)
        .law(l)
        .dt(1e-5)
        .build();
    let mut stop = None;
    while sim.time() < t_end {
        sim.step();
        if stop.is_none() && sim.state.particles.w[0].z <= 0.0 {
            stop = Some(sim.time());
        }
    }
    (stop, sim.state.particles.w[0].z)
}

#[test]
fn twisting_stops_spin_at_analytic_time() {
    for (mu_t, rolling) in [(0.1, Rolling::Epsd), (0.05, Rolling::None)] {
        let t = 0.4 * R * W0 / (mu_t * G);
        let (stop, w_end) = spin(true, rolling, mu_t, 1.3 * t);
        let stop = stop.expect("spin should stop");
        eprintln!(
            "mu_t {mu_t}: stop {stop:.5} s vs {t:.5} ({:.2e}); w_z at 1.3 t: {w_end:.2e}",
            rel_err(stop, t)
        );
        assert!(rel_err(stop, t) < 0.03);
        assert!(
            w_end.abs() < 1e-3,
            "stays stopped (spring + dashpot hold it)"
        );
    }
}

/// Twisting off: nothing acts on a spin along the normal (no slip, no
/// bending velocity), so w_z is unchanged to round-off (1e-12 relative).
#[test]
fn no_twisting_keeps_spinning() {
    let (stop, w_end) = spin(false, Rolling::Epsd, 0.1, 0.06);
    eprintln!("twisting off: w_z {w_end}");
    assert!(stop.is_none());
    assert!(rel_err(w_end, W0) < 1e-12);
}
