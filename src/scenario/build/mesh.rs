//! The validator of `kind = "mesh"` walls: the file (read and cleaned by
//! [`crate::walls::trimesh`]), its scale and placement.

use super::check::{Check, join};
use crate::scenario::load::Seg;
use crate::scenario::schema::WallSpec;
use crate::walls::MeshData;
use crate::walls::trimesh::{self, MeshOptions};
use glam::{DQuat, DVec3};
use std::path::Path;

/// The keys that only a mesh wall reads, and whether `w` sets each.
pub(super) fn mesh_keys(w: &WallSpec) -> [(&'static str, bool); 6] {
    [
        ("file", w.file.is_some()),
        ("scale", w.scale.is_some()),
        ("rotate_axis", w.rotate_axis.is_some()),
        ("rotate_degrees", w.rotate_degrees.is_some()),
        ("translate", w.translate.is_some()),
        ("smooth_angle", w.smooth_angle.is_some()),
    ]
}

/// The mesh of a `kind = "mesh"` wall, read from its file (a relative
/// path was made absolute against the scenario file's folder when the
/// scenario was read).
pub(super) fn mesh(c: &mut Check, base: &[Seg], w: &WallSpec, why: &str) -> Option<MeshData> {
    let file = c.required(join(base, &["file"]), w.file.as_ref().map(|_| ()), why);
    let before = c.issues.len();
    let scale = w.scale.map_or(1.0, |s| {
        c.range(
            join(base, &["scale"]),
            s,
            0.0,
            true,
            1e6,
            " m per file unit",
        )
    });
    let rotate = match (w.rotate_axis, w.rotate_degrees) {
        (None, None) => DQuat::IDENTITY,
        (Some(a), Some(deg)) => {
            let axis = c.direction(join(base, &["rotate_axis"]), a);
            let deg = c.range(
                join(base, &["rotate_degrees"]),
                deg,
                -1e6,
                false,
                1e6,
                " degrees",
            );
            DQuat::from_axis_angle(axis, deg.to_radians())
        }
        (Some(_), None) => {
            c.bad(
                join(base, &["rotate_degrees"]),
                "missing; required with rotate_axis",
            );
            DQuat::IDENTITY
        }
        (None, Some(_)) => {
            c.bad(
                join(base, &["rotate_axis"]),
                "missing; required with rotate_degrees",
            );
            DQuat::IDENTITY
        }
    };
    let translate = w
        .translate
        .map_or(DVec3::ZERO, |t| c.vec3(join(base, &["translate"]), t));
    let smooth = w.smooth_angle.map_or(5.0, |a| {
        c.range(
            join(base, &["smooth_angle"]),
            a,
            0.0,
            false,
            90.0,
            " degrees",
        )
    });
    file?;
    let path = w.file.as_deref()?;
    // a placement refused above is reported once, on its key: the file is
    // still read, for its own problems, with the identity placement
    let placed = c.issues.len() == before;
    let opts = if placed {
        MeshOptions {
            scale,
            rotate,
            translate,
            smooth_angle: smooth.to_radians(),
        }
    } else {
        MeshOptions::default()
    };
    match trimesh::load(Path::new(path), &opts) {
        Ok(m) => placed.then(|| MeshData::new(m, path.to_string())),
        Err(e) => {
            c.bad(join(base, &["file"]), e.to_string());
            None
        }
    }
}
