//! Closed forms, the Jacobi integral and symmetry of the chute model.

use super::*;

const PATHS: [Path; 3] = [
    Path::Line(Friction::Sum),
    Path::Line(Friction::Vector),
    Path::Round,
];

fn lab(alpha_deg: f64, omega: f64, mu: f64, path: Path) -> Model {
    Model {
        alpha: alpha_deg.to_radians(),
        omega,
        length: 0.6,
        offset: 0.1,
        floor_depth: 0.075,
        radius: 0.0025,
        mu,
        s0: 0.12,
        v0: 0.3,
        pivot_height: 1.5,
        gravity: 9.81,
        path,
    }
}

/// The exit state and landing of a sphere sliding at the constant
/// acceleration `acc` along a chute at rest, then falling freely.
fn closed_form(m: &Model, acc: f64) -> (f64, f64, DVec3, f64) {
    let (es, en, _) = m.axes();
    let end = m.offset + m.length;
    let ve = (m.v0 * m.v0 + 2.0 * acc * (end - m.s0)).sqrt();
    let te = (ve - m.v0) / acc;
    let xe = DVec3::new(0.0, 0.0, m.pivot_height) + end * es + m.centre_offset() * en;
    let v = ve * es;
    let (g, drop) = (m.gravity, xe.z - m.radius);
    let tau = (v.z + (v.z * v.z + 2.0 * g * drop).sqrt()) / g;
    let land = xe + v * tau - 0.5 * g * tau * tau * DVec3::Z;
    (ve, te, xe, land.x.hypot(land.y))
}

/// Without rotation or friction every model slides at `g cos a` and
/// then follows the parabola: exit speed, time and point, landing
/// radius to 1e-9.
#[test]
fn frictionless_chute_at_rest_is_uniform_acceleration_then_a_parabola() {
    for path in PATHS {
        for deg in [20.0, 35.0, 50.0] {
            let m = lab(deg, 0.0, 0.0, path);
            let f = m.fly().unwrap();
            let (ve, te, xe, r) = closed_form(&m, m.gravity * m.alpha.cos());
            let what = format!("{path:?} at {deg} degrees");
            assert!(
                (f.exit_speed - ve).abs() < 1e-9 * ve,
                "{what}: {}",
                f.exit_speed
            );
            assert!(
                (f.exit_time - te).abs() < 1e-9 * te,
                "{what}: {}",
                f.exit_time
            );
            assert!((f.exit_position - xe).length() < 1e-9, "{what}");
            assert!((f.landing_radius - r).abs() < 1e-9 * r, "{what}");
            assert!(f.landing_azimuth.abs() < 1e-12 && f.exit_angle == 0.0);
            assert!((f.landing_point.z - m.radius).abs() < 1e-12);
        }
    }
}

/// With friction on a chute at rest the sphere slides at
/// `g (cos a - mu sin a)` in every model (no side load, so the two
/// line forms agree and the round model stays on the lowest line).
#[test]
fn friction_on_a_chute_at_rest_slides_at_the_incline_rate() {
    for path in PATHS {
        let m = lab(35.0, 0.0, 0.4, path);
        let f = m.fly().unwrap();
        let acc = m.gravity * (m.alpha.cos() - 0.4 * m.alpha.sin());
        let (ve, te, _, r) = closed_form(&m, acc);
        assert!((f.exit_speed - ve).abs() < 1e-9 * ve, "{path:?}");
        assert!((f.exit_time - te).abs() < 1e-9 * te, "{path:?}");
        assert!((f.landing_radius - r).abs() < 1e-9 * r, "{path:?}");
    }
}

/// Frictionless on a turning chute, the Jacobi integral at the exit
/// equals its value at the start (to 1e-9 of `g length`), for the
/// line and the round model, at 8 and 14 rpm either way round.
#[test]
fn frictionless_turning_chute_keeps_the_jacobi_integral() {
    for path in [Path::Line(Friction::Sum), Path::Round] {
        for rpm in [8.0, -8.0, 14.0] {
            let w = rpm * std::f64::consts::TAU / 60.0;
            let m = lab(30.0, w, 0.0, path);
            let f = m.fly().unwrap();
            let (es, en, _) = m.axes();
            let start = m.jacobi(m.s0 * es + m.centre_offset() * en, m.v0 * es);
            let back = glam::DQuat::from_rotation_z(-w * f.exit_time);
            let x = back * (f.exit_position - DVec3::new(0.0, 0.0, m.pivot_height));
            let v = back * f.exit_velocity - w * DVec3::Z.cross(x);
            let end = m.jacobi(x, v);
            let scale = m.gravity * m.length;
            assert!(
                (end - start).abs() < 1e-9 * scale,
                "{path:?} at {rpm} rpm: {start} J/kg, then {end}"
            );
            assert!((v.length() - f.exit_speed).abs() < 1e-12);
            assert!(f.min_normal > 0.0);
        }
    }
}

/// Coriolis pushes the sphere to -y on a chute turning anticlockwise
/// (seen from above) and to +y turning clockwise; the paths mirror
/// each other in the plane y = 0.
#[test]
fn turning_either_way_gives_mirrored_paths() {
    for mu in [0.0, 0.4] {
        let w = 14.0 * std::f64::consts::TAU / 60.0;
        let a = lab(20.0, w, mu, Path::Round).fly().unwrap();
        let b = lab(20.0, -w, mu, Path::Round).fly().unwrap();
        assert!(a.exit_angle < -0.1, "{}", a.exit_angle);
        assert!((a.exit_angle + b.exit_angle).abs() < 1e-12);
        assert!((a.landing_radius - b.landing_radius).abs() < 1e-12);
        assert!((a.landing_azimuth + b.landing_azimuth).abs() < 1e-12);
        assert!(a.landing_azimuth > 0.0);
    }
}

/// At 14 rpm the vector form loads the chute less than the sum form, so
/// the sphere leaves faster; every friction form leaves slower than
/// without friction, the round model too.
#[test]
fn friction_forms_are_ordered() {
    let w = 14.0 * std::f64::consts::TAU / 60.0;
    let r = |path| lab(30.0, w, 0.4, path).fly().unwrap();
    let (sum, vector, round) = (
        r(Path::Line(Friction::Sum)),
        r(Path::Line(Friction::Vector)),
        r(Path::Round),
    );
    assert!(vector.exit_speed > sum.exit_speed);
    let free = lab(30.0, w, 0.0, Path::Line(Friction::Sum)).fly().unwrap();
    assert!(free.exit_speed > vector.exit_speed);
    assert!(round.exit_speed < free.exit_speed);
}

/// Friction above `cot a` holds a sphere started at rest; bad inputs
/// are refused, with a reason, not a panic.
#[test]
fn stuck_and_refused_inputs_are_errors() {
    for path in PATHS {
        let m = Model {
            v0: 0.0,
            ..lab(30.0, 0.0, 2.0, path)
        };
        assert!(matches!(m.fly(), Err(NoFlight::Stuck { .. })), "{path:?}");
        // started fast, it slows and stops
        let m = Model { v0: 1.0, ..m };
        assert!(matches!(m.fly(), Err(NoFlight::Stuck { .. })), "{path:?}");
        let m = Model {
            v0: -1.0,
            ..lab(30.0, 0.0, 0.0, path)
        };
        assert!(matches!(m.fly(), Err(NoFlight::BackOut { .. })), "{path:?}");
        let m = Model {
            pivot_height: 0.1,
            ..lab(30.0, 0.0, 0.0, path)
        };
        assert_eq!(m.fly(), Err(NoFlight::BelowSurface));
        for bad in [
            Model {
                alpha: f64::NAN,
                ..m
            },
            Model { s0: 0.0, ..m },
            Model { length: 0.0, ..m },
            Model { mu: -1.0, ..m },
        ] {
            assert!(matches!(bad.fly(), Err(NoFlight::Input(_))), "{bad:?}");
        }
    }
    let thin = Model {
        radius: 0.1,
        ..lab(30.0, 0.0, 0.0, Path::Round)
    };
    assert!(matches!(thin.fly(), Err(NoFlight::Input(_))));
    // a fast turn throws the sphere over the rim
    let spill = lab(20.0, 6.0, 0.0, Path::Round);
    assert!(matches!(spill.fly(), Err(NoFlight::Spilled { .. })));
}
