//! Round trip through the real VTK library: frames written by `OutputDir`
//! are read back by `tests/read_vtk.py` (Python `vtk` package) and compared
//! with the values written here. The interpreter is `$SCREE_PYTHON`, else
//! `python3`; `bash scripts/test.sh` sets up one that has `vtk`.
//!
//! Facts checked: every particle's position, radius, velocity, spin, force
//! and coordination, the time, and the wall meshes (points, cells, wall of
//! each cell) read back as written, for a drum with a gate removed after
//! the first frame (drawn only while present) and for an empty case.

mod support;

use glam::DVec3;
use scree::contact::{ContactLaw, PairCoeffs};
use scree::output::OutputDir;
use scree::sim::Simulation;
use scree::state::Particles;
use scree::walls::{Cylinder, Disk, Motion, Plate, Rotation, Shape, Wall, WallSet};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;
use support::{SimBuilder, plane_wall, wall};

const HINT: &str = "run `bash scripts/test.sh` (it installs vtk into .venv and sets SCREE_PYTHON)";

/// The defaults of [`SimBuilder`] (dt 1e-5 s, gravity, skin 1 mm), the
/// paper's law and Hooke coefficients.
fn sim_of(p: Particles, walls: WallSet) -> Simulation {
    SimBuilder::new()
        .law(ContactLaw::default())
        .coeffs(PairCoeffs::hooke(1e4, 3e3, 0.5))
        .particles(p)
        .walls(walls)
        .build()
}

/// 27 spheres of varied radius and spin inside a rotating drum with end
/// caps, above a floor, with a gate plate removed after the first frame.
fn drum() -> Simulation {
    let mut p = Particles::default();
    let mut id = 0;
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                let x = DVec3::new(i as f64 - 1.0, j as f64 - 1.0, k as f64 - 1.0) * 0.004;
                let w = DVec3::new(k as f64, -(i as f64), 2.0 * j as f64 + 0.5) * 3.0;
                let r = 0.0012 + 0.00002 * id as f64;
                p.push_sphere(id, x, DVec3::new(0.0, 0.01, 0.0), w, r, 2500.0);
                id += 1;
            }
        }
    }
    let axis = DVec3::Y;
    let drum = Wall {
        name: "drum".into(),
        shapes: vec![
            Shape::Cylinder(Cylinder {
                center: DVec3::ZERO,
                axis,
                radius: 0.012,
                half_length: 0.008,
            }),
            Shape::Disk(Disk {
                center: -0.008 * axis,
                normal: axis,
                radius: 0.012,
            }),
            Shape::Disk(Disk {
                center: 0.008 * axis,
                normal: -axis,
                radius: 0.012,
            }),
        ],
        motion: vec![Motion::Spin(Rotation {
            point: DVec3::ZERO,
            axis,
            omega: 3.0,
            start: 0.0,
            ramp: 0.002,
        })],
        mesh: None,
        remove_at: None,
    };
    let floor = plane_wall("floor", DVec3::new(0.0, 0.0, -0.013), DVec3::Z);
    let plate = Plate {
        center: DVec3::new(0.0, 0.0, 0.02),
        normal: DVec3::Z,
        u: DVec3::X,
        half: [0.005, 0.003],
    };
    let gate = Wall {
        remove_at: Some(0.001),
        ..wall("gate", vec![Shape::Plate(plate)])
    };
    sim_of(p, WallSet::new(vec![drum, floor, gate]))
}

fn empty() -> Simulation {
    sim_of(Particles::default(), WallSet::new(Vec::new()))
}

/// What the reader must find in one frame, from the state just written.
fn expected_frame(sim: &Simulation, plane_half: f64) -> Value {
    let p = &sim.state.particles;
    let v3 = |v: DVec3| json!([v.x, v.y, v.z]);
    let particles: serde_json::Map<String, Value> = (0..p.len())
        .map(|k| {
            let e = json!({
                "x": v3(p.x[k]),
                "radius": p.radius[k],
                "v": v3(p.v[k]),
                "w": v3(p.w[k]),
                "f": v3(p.f[k]),
                "coordination": p.coordination[k],
                "material": p.material[k],
            });
            (p.id[k].to_string(), e)
        })
        .collect();
    let meshes = sim.state.walls.drawn(plane_half);
    let mut wall = Vec::new();
    let mut cell_sizes = Vec::new();
    for (w, m) in &meshes {
        for poly in &m.polys {
            wall.push(*w);
            cell_sizes.push(poly.len());
        }
    }
    json!({
        "time": sim.time(),
        "particles": particles,
        "walls": {
            "points": meshes.iter().map(|(_, m)| m.points.len()).sum::<usize>(),
            "cell_sizes": cell_sizes,
            "wall": wall,
        },
    })
}

/// Writes `frames` frames `steps` apart into `dir`; returns the reader's case.
fn run_case(dir: &Path, mut sim: Simulation, frames: usize, steps: usize) -> Value {
    let plane_half = 0.02;
    let mut out = OutputDir::create(dir, true, plane_half).expect("create output dir");
    let mut expected = Vec::new();
    for f in 0..frames {
        if f > 0 {
            for _ in 0..steps {
                sim.step();
            }
        }
        out.write_frame(&sim).expect("write frame");
        expected.push(expected_frame(&sim, plane_half));
    }
    json!({ "dir": dir, "frames": expected })
}

#[test]
fn vtk_reads_back_what_was_written() {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("vtk_python");
    let drum_case = run_case(&root.join("drum"), drum(), 3, 150);
    let frames = drum_case["frames"].as_array().unwrap();
    assert_eq!(frames[0]["particles"].as_object().unwrap().len(), 27);
    // the gate (wall 2) is drawn in the first frame only
    assert!(
        frames[0]["walls"]["wall"]
            .as_array()
            .unwrap()
            .contains(&json!(2))
    );
    assert!(
        !frames[2]["walls"]["wall"]
            .as_array()
            .unwrap()
            .contains(&json!(2))
    );
    let empty_case = run_case(&root.join("empty"), empty(), 2, 5);

    let spec = root.join("expected.json");
    let text = serde_json::to_string(&json!({ "cases": [drum_case, empty_case] })).unwrap();
    std::fs::write(&spec, text).expect("write expected.json");

    let python = std::env::var("SCREE_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/read_vtk.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(&spec)
        .output()
        .unwrap_or_else(|e| panic!("cannot run Python interpreter {python:?}: {e}; {HINT}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "read_vtk.py failed ({}) with {python}:\n{stdout}\n{stderr}\n(if vtk is missing: {HINT})",
        out.status
    );
    println!("{stdout}");
}
