use super::*;
use crate::contact::{ContactLaw, PairCoeffs};
use crate::sim::SimParams;
use crate::walls::{Plane, Shape, Wall, WallSet};
use glam::DVec3;

pub(crate) fn small_sim() -> Simulation {
    let mut p = Particles::default();
    for k in 0..6 {
        let x = DVec3::new(2e-5 * k as f64, 0.0, 0.001 + 0.002 * k as f64);
        p.push_sphere(k, x, DVec3::X * 0.1, DVec3::ZERO, 0.001, 2500.0);
    }
    let floor = Wall {
        name: "floor".into(),
        shapes: vec![Shape::Plane(Plane {
            point: DVec3::ZERO,
            normal: DVec3::Z,
        })],
        motion: Vec::new(),
        mesh: None,
        remove_at: None,
    };
    let mut c = PairCoeffs::hooke(1e4, 3e3, 0.5);
    c.mu_s = 0.5;
    c.mu_r = 0.1;
    c.mu_t = 0.1;
    Simulation::new(
        SimParams::default(),
        ContactLaw::default(),
        c,
        c,
        p,
        WallSet::new(vec![floor]),
    )
}

#[test]
fn round_trips_and_resumes_bit_identically() {
    let mut a = small_sim();
    for _ in 0..200 {
        a.step();
    }
    let ck = Checkpoint::capture(&a, OutputState::default(), "x = 1\n");
    assert!(
        ck.meta.pair_histories > 0 && ck.meta.wall_histories > 0,
        "{:?} {}",
        ck.meta,
        a.last.contacts
    );
    let back = Checkpoint::decode(&ck.encode()).unwrap();
    assert_eq!(back, ck);
    let mut b = Simulation::restore(
        a.params,
        a.law,
        a.tables.clone(),
        back.body.particles.clone(),
        WallSet::new(a.state.walls.walls.clone()),
        back.meta.step,
        &back.body.pair_hist,
        &back.body.wall_hist,
        &back.body.mesh_hist,
        back.body.last.clone(),
    );
    assert_eq!(b.last, a.last);
    for _ in 0..300 {
        a.step();
        b.step();
    }
    assert_eq!(a.state.particles, b.state.particles);
    assert_eq!(a.state.nl.histories(), b.state.nl.histories());
    assert_eq!(a.last, b.last);
}

#[test]
fn refuses_damage_version_and_scenario() {
    let ck = Checkpoint::capture(&small_sim(), OutputState::default(), "a = 1\n");
    let bytes = ck.encode();
    for cut in [0, 10, PREFIX, bytes.len() - 1] {
        let e = Checkpoint::decode(&bytes[..cut]).unwrap_err();
        assert!(matches!(e, CheckpointError::Damaged(_)), "{cut}: {e}");
    }
    let mut flipped = bytes.clone();
    let k = bytes.len() - 40;
    flipped[k] ^= 0x10;
    let e = Checkpoint::decode(&flipped).unwrap_err();
    assert!(e.to_string().contains("checksum"), "{e}");

    let mut other = ck.clone();
    other.meta.scree_version = "0.0.1".into();
    let e = Checkpoint::decode(&other.encode()).unwrap_err();
    assert!(e.to_string().contains("scree 0.0.1"), "{e}");

    let e = ck.check_scenario("a = 2\nb = 3\n").unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("a: checkpoint 1, now 2") && s.contains("b: checkpoint absent, now 3"),
        "{s}"
    );
    ck.check_scenario("a = 1\n").unwrap();
}

#[test]
fn scenario_check_ignores_formatting_and_mesh_paths_only() {
    let text = "[[walls]]\nname = \"silo\"\nfile = \"/old/silo.stl\"\nscale = 1.0\n";
    let ck = Checkpoint::capture(&small_sim(), OutputState::default(), text);
    // moved mesh file, reformatted text: the same scenario (the mesh's
    // CRC32 is checked when the state is restored)
    ck.check_scenario("# moved\n[[walls]]\nname = 'silo'\nfile = '/new/silo.stl'\nscale = 1.0\n")
        .unwrap();
    let e = ck
        .check_scenario("[[walls]]\nname = \"silo\"\nfile = \"/new/silo.stl\"\nscale = 2.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("walls[0].scale: checkpoint 1.0, now 2.0"), "{e}");
    assert!(!e.contains("file"), "{e}");
}

#[test]
fn implausible_counts_are_refused_before_decoding() {
    let mut ck = Checkpoint::capture(&small_sim(), OutputState::default(), "");
    ck.meta.particles = u64::MAX / 3;
    let e = Checkpoint::decode(&ck.encode()).unwrap_err();
    assert!(e.to_string().contains("cannot fit"), "{e}");
}
