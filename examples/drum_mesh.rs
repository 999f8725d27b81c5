//! Writes the meshed drum of `scenarios/drum-60-mesh.toml`: the drum of
//! `scenarios/drum-60.toml` (inner radius 0.1485 m, length 0.2 m, axis y,
//! centred at the origin) as 128 shell facets and two end caps, binary STL
//! in metres.
//!
//! `cargo run --release --example drum_mesh -- scenarios/meshes/drum-60.stl`

use glam::DVec3;
use scree::walls::{Cylinder, tessellate, trimesh};

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/meshes/drum-60.stl".into());
    let drum = Cylinder {
        center: DVec3::ZERO,
        axis: DVec3::Y,
        radius: 0.1485,
        half_length: 0.1,
    };
    let tris = tessellate::cylinder(&drum, 128, true);
    if let Err(e) = trimesh::write_stl(std::path::Path::new(&out), &tris) {
        eprintln!("error: cannot write {out}: {e}");
        std::process::exit(1);
    }
    println!("{out}: {} triangles", tris.len());
}
