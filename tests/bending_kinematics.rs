//! Bending-velocity kinematics (RSR eq. 10, SSR eq. 23, objective), the
//! partner-torque rule (eqs. 15, 24), the wall term of a rotating drum, and
//! frame objectivity. Exact kinematics: tolerances are round-off (1e-12
//! relative) unless stated.
//!
//! Facts checked: the bending velocity of each kinematics for gear-like and
//! co-rotating pairs, for a sphere rolling on a floor (and the sign of its
//! torque), on a static plane (RSR = SSR = objective) and at the bottom of
//! a turning drum (a rigid rider and a sphere rolling on the shell); the
//! torques through `contact::evaluate` (RSR none, SSR `T_j = -T_i`, both
//! opposing the spins); the drum wall's branch vector; frame objectivity
//! in rigid rotation.

mod support;

use glam::DVec3;
use scree::contact::bending::bending_velocity;
use scree::contact::{self, Bending, Damping, Geometry, History, NormalModel, PairCoeffs, Rolling};
use support::*;

const TOL: f64 = 1e-12;
const MODES: [Bending; 3] = [Bending::Rsr, Bending::Ssr, Bending::Objective];

fn close(a: DVec3, b: DVec3, scale: f64) -> bool {
    (a - b).length() <= TOL * scale
}

/// Two equal spheres, i at the origin, j at `2R x` (n = +x, r_i = R x,
/// r_j = -R x), spins about z (perpendicular to n).
///
/// Gear-like, `w_i = w0 z`, `w_j = -w0 z`: both surfaces move at `R w0 y` at
/// the contact. RSR `w_i x r_i - w_j x r_j = 0`; SSR `w_i x r_i + w_j x r_j
/// = 2 R w0 y`; objective `R_r (w_i - w_j) x n = (R/2)(2 w0) y = R w0 y`.
/// Same spin, `w_j = w0 z`: RSR `2 R w0 y`, SSR 0, objective 0.
#[test]
fn gear_like_and_co_rotating_pairs() {
    let (r, w0) = (0.01, 7.0);
    let n = DVec3::X;
    let (ri, rj, rr) = (r * n, -r * n, 0.5 * r);
    let wi = w0 * DVec3::Z;
    let s = r * w0;
    // (pair, kinematics, w_j, V_b): a zero V_b must come out exactly zero
    let cases = [
        ("gear-like", Bending::Rsr, -wi, DVec3::ZERO),
        ("gear-like", Bending::Ssr, -wi, 2.0 * s * DVec3::Y),
        ("gear-like", Bending::Objective, -wi, s * DVec3::Y),
        ("co-rotating", Bending::Rsr, wi, 2.0 * s * DVec3::Y),
        ("co-rotating", Bending::Ssr, wi, DVec3::ZERO),
        ("co-rotating", Bending::Objective, wi, DVec3::ZERO),
    ];
    for (pair, mode, wj, want) in cases {
        let vb = bending_velocity(mode, wi, ri, wj, rj, n, rr);
        if want == DVec3::ZERO {
            assert_eq!(vb, want, "{pair} {mode:?}: exactly zero");
        } else {
            assert!(close(vb, want, s), "{pair} {mode:?}: {vb:?} vs {want:?}");
        }
    }
}

/// The same gear-like pair through the full law (`contact::evaluate`, EPSD,
/// first step: `b = V_b dt`, `F_b = -(k_r V_b dt + nu_r V_b)`,
/// `nu_r = 2 eta_r sqrt(k_r m_r*)`, `m_r* = 1.4 m/2`). The contact point does
/// not slip (v_t = 0), so sliding adds nothing and spins along z have no
/// twist about n = x. RSR: no torque at all. SSR: `T_i = r_i x F_b`,
/// `T_j = r_j x F_b = -T_i` (eq. 24), opposing both spins.
#[test]
fn gear_like_pair_through_evaluate() {
    let (r, w0, m, dt) = (0.01, 7.0, 0.01, 1e-6);
    let i = 0.4 * m * r * r;
    let n = DVec3::X;
    let mut c = PairCoeffs::hooke(1e5, 8e4, 0.5);
    (c.mu_s, c.mu_r, c.mu_t, c.eta_r) = (0.5, 10.0, 0.1, 0.3);
    let g = Geometry::particles(
        n,
        1e-5,
        (r, m, i, DVec3::ZERO, w0 * DVec3::Z),
        (r, m, i, DVec3::ZERO, -w0 * DVec3::Z),
    );
    let eval = |b| {
        let l = law(NormalModel::Hooke, Damping::Rd, Rolling::Epsd, b, true);
        contact::evaluate(l, &c, &g, &mut History::default(), dt)
    };
    let o = eval(Bending::Rsr);
    assert_eq!(
        o.torque_i,
        DVec3::ZERO,
        "RSR gear-like: torque exactly zero"
    );
    assert_eq!(o.torque_j, DVec3::ZERO);
    let o = eval(Bending::Ssr);
    let (kr, nur) = (8e4, 2.0 * 0.3 * (8e4f64 * 0.7 * m).sqrt());
    let vb = 2.0 * r * w0 * DVec3::Y;
    let fb = -(kr * dt + nur) * vb;
    let ti = (r * n).cross(fb);
    assert!(
        close(o.torque_i, ti, ti.length()),
        "{:?} vs {ti:?}",
        o.torque_i
    );
    assert!(close(o.torque_j, -ti, ti.length()));
    assert!(o.torque_i.dot(DVec3::Z) < 0.0, "opposes w_i = +w0 z");
    assert!(o.torque_j.dot(DVec3::Z) > 0.0, "opposes w_j = -w0 z");
}

/// The spec's sign check: a sphere rolling at `v` in +x on a static floor,
/// `n = -z`, `r_i = -R z`, `w_i = (v/R) y` (no slip: `v + w_i x r_i = 0`).
/// `V_b = w_i x r_i = -v x`; the damping part of `F_b` is `-nu_r V_b = +nu_r v x`
/// and `T_i = r_i x F_b = -R nu_r v y`, opposing the spin. With `k_r` tiny the
/// first EPSD step leaves (essentially) only the damping part. Same for every kinematics
/// (static wall: `w_j = 0`).
#[test]
fn rolling_on_floor_sign() {
    let (r, v, m) = (0.01, 0.3, 0.01);
    let n = -DVec3::Z;
    let mut c = PairCoeffs::hooke(1e5, 8e4, 0.5);
    // k_r tiny against the damping: the first step's F_b = -(k_r V_b dt + nu_r V_b)
    // is all but its damping part
    (c.mu_s, c.mu_r, c.eta_r, c.kr) = (0.5, 10.0, 0.7, Some(1e-3));
    let g = Geometry::wall(
        (n, 1e-6),
        (r, m, 0.4 * m * r * r, v * DVec3::X, (v / r) * DVec3::Y),
        (
            DVec3::new(0.3, -0.2, 0.0),
            DVec3::ZERO, // r_j = p - c_w of a static plane
            DVec3::ZERO,
        ),
    );
    for b in MODES {
        let vb = bending_velocity(b, g.w_i, g.r_i, g.w_j, g.r_j, n, g.r_roll);
        assert!(close(vb, -v * DVec3::X, v), "{b:?}: V_b = {vb:?}");
        let c2 = c;
        let nu = 2.0 * c2.eta_r * (1e-3f64 * 1.4 * m).sqrt();
        let l = law(NormalModel::Hooke, Damping::Rd, Rolling::Epsd, b, false);
        let dt = 1e-6;
        let o = contact::evaluate(l, &c2, &g, &mut History::default(), dt);
        let fb = -(1e-3 * dt + nu) * vb; // = +nu v x (1 + k_r dt / nu)
        assert!(fb.x > 0.0);
        let want = -r * (1e-3 * dt + nu) * v * DVec3::Y; // -R nu v y
        assert!(
            close(o.torque_i, want, want.length()),
            "{b:?}: {:?}",
            o.torque_i
        );
        assert!(o.torque_i.y < 0.0, "opposes w_i = (v/R) y");
    }
}

/// Static plane (`w_j = 0`): RSR and SSR are the same for any spin and any
/// `r_j`; the objective form `(w_i - 0) x R n` too, since `R_r = R_i`.
#[test]
fn static_plane_rsr_equals_ssr() {
    let r = 0.004;
    let n = DVec3::new(0.2, -0.3, -1.0).normalize();
    for k in 0..20 {
        let t = k as f64;
        let w = DVec3::new(t.sin() * 30.0, (1.3 * t).cos() * 20.0, 5.0 - t);
        let rj = DVec3::new(t, -2.0 * t, 0.5);
        let a = bending_velocity(Bending::Rsr, w, r * n, DVec3::ZERO, rj, n, r);
        let b = bending_velocity(Bending::Ssr, w, r * n, DVec3::ZERO, rj, n, r);
        let o = bending_velocity(Bending::Objective, w, r * n, DVec3::ZERO, rj, n, r);
        assert_eq!(a, b);
        assert!(close(a, o, w.length() * r));
    }
}

/// A drum of radius `R_d` turning at `W z` about the z axis; a particle of
/// radius `r` at the bottom, centre `(0, -(R_d - r), 0)`: `n = -y`,
/// `r_i = r n`, `r_j = p - c_w = R_d n`, `w_j = W z`. `z x n = x`.
///
/// (a) riding rigidly with the drum, `w_i = W z` (at rest in the drum frame;
///     no bending velocity should act):
///     RSR `W (r - R_d) x` (nonzero: magnitude `W (R_d - r)`),
///     SSR `W (r + R_d) x` (nonzero), objective `(w_i - W) x r_i = 0`.
/// (b) spinning in place at the bottom with its surface moving with the
///     wall, `w_i x r_i = W x r_j`, i.e. `w_i = (R_d / r) W z` (it rolls on
///     the drum, relative to the drum frame):
///     RSR `0` (nothing resists it: the paper's drum bed that spins at the
///     bottom), SSR `2 R_d W x`, objective `(R_d - r) W x` (the rolling rate
///     relative to the wall).
/// So SSR and objective both resist (b); only the objective form leaves the
/// rigid rider (a) alone; RSR resists (a) but not (b).
#[test]
fn drum_wall_bending_velocity() {
    let (rd, r, w) = (0.1485, 0.007, 2.0 * std::f64::consts::PI);
    let n = -DVec3::Y;
    let (ri, rj, wj) = (r * n, rd * n, w * DVec3::Z);
    let s = rd * w;
    let rider = w * DVec3::Z;
    let roller = (rd / r) * w * DVec3::Z;
    assert!(
        close(roller.cross(ri), wj.cross(rj), s),
        "(b): surface moves with the wall"
    );
    // (case, kinematics, w_i, V_b, exactly: the rider's objective zero is exact)
    let cases = [
        ("(a)", Bending::Rsr, rider, w * (r - rd) * DVec3::X, false),
        ("(a)", Bending::Ssr, rider, w * (r + rd) * DVec3::X, false),
        ("(a)", Bending::Objective, rider, DVec3::ZERO, true),
        ("(b)", Bending::Rsr, roller, DVec3::ZERO, false),
        ("(b)", Bending::Ssr, roller, 2.0 * rd * w * DVec3::X, false),
        (
            "(b)",
            Bending::Objective,
            roller,
            (rd - r) * w * DVec3::X,
            false,
        ),
    ];
    for (case, mode, wi, want, exactly) in cases {
        let vb = bending_velocity(mode, wi, ri, wj, rj, n, r);
        if exactly {
            assert_eq!(vb, want, "{case} {mode:?}");
        } else {
            assert!(close(vb, want, s), "{case} {mode:?}: {vb:?} vs {want:?}");
        }
    }
}

/// The drum cases through a running simulation's geometry: a particle
/// touching a turning `Cylinder` wall gets `r_j = p - c_w` with `|r_j| = R_d`
/// (not `r`, and not measured from the particle), checked by the RSR torque
/// being zero in case (b) and nonzero in case (a).
#[test]
fn drum_wall_through_evaluate() {
    let (rd, r, w, m) = (0.1485, 0.007, 2.0 * std::f64::consts::PI, 0.006);
    let n = -DVec3::Y;
    let mut c = PairCoeffs::hooke(1.6e4, 6154.0, 0.5);
    (c.mu_r, c.eta_r) = (10.0, 1.5);
    for (wi, rsr_zero) in [(w * DVec3::Z, false), ((rd / r) * w * DVec3::Z, true)] {
        // v_i = 0 in (b); in (a) the centre moves with the drum: v = W x x
        let v = if rsr_zero {
            DVec3::ZERO
        } else {
            (w * DVec3::Z).cross(DVec3::new(0.0, -(rd - r), 0.0))
        };
        let g = Geometry::wall(
            (n, 1e-6),
            (r, m, 0.4 * m * r * r, v, wi),
            (rd * n, DVec3::ZERO, w * DVec3::Z),
        );
        let l = law(
            NormalModel::Hooke,
            Damping::Rd,
            Rolling::Epsd,
            Bending::Rsr,
            false,
        );
        let o = contact::evaluate(l, &c, &g, &mut History::default(), 1e-5);
        assert_eq!(
            o.torque_i == DVec3::ZERO,
            rsr_zero,
            "case {wi:?}: {:?}",
            o.torque_i
        );
    }
}

/// Frame objectivity: two touching spheres in rigid-body rotation together,
/// `w_i = w_j = W`, `v = W x x`. The relative angular velocity is zero, so a
/// frame-indifferent law gives no bending and no twisting torque.
/// - objective `R_r (w_i - w_j) x n = 0`: zero torque;
/// - SSR `W x (R_i - R_j) n`: zero for equal radii only;
/// - RSR `W x (R_i + R_j) n`: nonzero, `|V_b| = (R_i + R_j) |W x n|`;
/// - twisting `(w_i - w_j) . n = 0` under every kinematics.
///
/// Sliding is switched off (`mu_s = 0`): with branch vectors `R n` the
/// contact-point velocity in rigid rotation is `d W x n`, O(overlap), a
/// separate matter. Several steps with the pair rotated rigidly each step
/// (n turning, EPSD history carried): the objective torques stay exactly
/// zero, not merely small.
#[test]
fn rigid_rotation_objectivity() {
    let dt = 1e-5;
    let wv = DVec3::new(0.3, -1.2, 2.5);
    let mut c = PairCoeffs::hooke(1e5, 8e4, 0.5);
    (c.mu_s, c.mu_r, c.mu_t, c.eta_r) = (0.0, 0.1, 0.1, 1.5);
    for (ra, rb) in [(0.01, 0.01), (0.01, 0.006)] {
        let (ma, mb) = (sphere_mass(ra, 2500.0), sphere_mass(rb, 2500.0));
        let d = 1e-5;
        for mode in MODES {
            let l = law(NormalModel::Hooke, Damping::Rd, Rolling::Epsd, mode, true);
            let mut h = History::default();
            let mut max_t = 0.0f64;
            let mut twist_max = 0.0f64;
            for k in 0..50 {
                let q = glam::DQuat::from_scaled_axis(wv * (k as f64 * dt));
                let n = q * DVec3::new(1.0, 0.5, -0.2).normalize();
                let xi = q * DVec3::new(0.1, 0.0, 0.0);
                let xj = xi + (ra + rb - d) * n;
                let g = Geometry::particles(
                    n,
                    d,
                    (ra, ma, 0.4 * ma * ra * ra, wv.cross(xi), wv),
                    (rb, mb, 0.4 * mb * rb * rb, wv.cross(xj), wv),
                );
                let vb = bending_velocity(mode, wv, g.r_i, wv, g.r_j, n, g.r_roll);
                let want = match mode {
                    Bending::Objective => DVec3::ZERO,
                    Bending::Ssr => (ra - rb) * wv.cross(n),
                    Bending::Rsr => (ra + rb) * wv.cross(n),
                };
                assert!(
                    close(vb, want, wv.length() * ra),
                    "{mode:?}: {vb:?} vs {want:?}"
                );
                let o = contact::evaluate(l, &c, &g, &mut h, dt);
                max_t = max_t.max(o.torque_i.length()).max(o.torque_j.length());
                twist_max = twist_max.max(h.twist.abs());
            }
            assert_eq!(twist_max, 0.0, "twisting: (w_i - w_j) . n = 0");
            let zero = mode == Bending::Objective || (mode == Bending::Ssr && ra == rb);
            if zero {
                assert!(max_t <= 1e-18, "{mode:?} {ra} {rb}: torque {max_t}");
            } else {
                assert!(
                    max_t > 1e-6,
                    "{mode:?} {ra} {rb}: torque {max_t} should act"
                );
            }
        }
    }
}
