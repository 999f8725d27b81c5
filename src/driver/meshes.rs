//! The mesh files of a run being resumed: each must be where the run read
//! it from, or where `--mesh WALL=PATH` says it has moved to. Whether the
//! file found holds the same mesh is the checkpoint's to tell (its CRC32
//! of each mesh, checked in [`super::restore`]).

use crate::error::{Error, input};
use std::path::{Path, PathBuf};

/// Parses `--mesh WALL=PATH`.
pub fn parse_moved(arg: &str) -> Result<(String, PathBuf), Error> {
    match arg.split_once('=') {
        Some((wall, path)) if !wall.is_empty() && !path.is_empty() => {
            Ok((wall.to_string(), PathBuf::from(path)))
        }
        _ => Err(input(format!(
            "--mesh {arg:?}: expected WALL=PATH, the name of a mesh wall and the file its mesh has moved to"
        ))),
    }
}

/// The scenario text `text` of a run being resumed (read from `spath`: a
/// run directory's `scenario.toml` or a checkpoint) with the
/// `file` of each wall named in `moved` replaced by its new path (made
/// absolute); refuses a name that is no mesh wall, and a mesh file that is
/// not where the scenario says (a relative path taken from `spath`'s
/// folder), naming the way out.
pub fn relocate(spath: &Path, text: &str, moved: &[(String, PathBuf)]) -> Result<String, Error> {
    let mut table: toml::Table = toml::from_str(text).map_err(|source| Error::Toml {
        path: spath.to_path_buf(),
        source,
    })?;
    let walls: Vec<&mut toml::Table> = table
        .get_mut("walls")
        .and_then(|w| w.as_array_mut())
        .map(|w| w.iter_mut().filter_map(|w| w.as_table_mut()).collect())
        .unwrap_or_default();
    let name_of = |w: &toml::Table| w.get("name").and_then(|n| n.as_str()).map(str::to_string);
    let mut walls: Vec<_> = walls.into_iter().map(|w| (name_of(w), w)).collect();
    for (wall, path) in moved {
        let Some((_, w)) = walls
            .iter_mut()
            .find(|(n, w)| n.as_deref() == Some(wall.as_str()) && w.contains_key("file"))
        else {
            let meshes: Vec<_> = walls
                .iter()
                .filter(|(_, w)| w.contains_key("file"))
                .filter_map(|(n, _)| n.as_deref())
                .collect();
            return Err(input(format!(
                "--mesh {wall}=...: the run has no mesh wall `{wall}`; its mesh walls: {}",
                if meshes.is_empty() {
                    "none".to_string()
                } else {
                    meshes.join(", ")
                }
            )));
        };
        let full = std::path::absolute(path).unwrap_or_else(|_| path.clone());
        if !full.is_file() {
            return Err(input(format!(
                "--mesh {wall}={}: no such file",
                path.display()
            )));
        }
        w.insert("file".into(), full.display().to_string().into());
    }
    for (name, w) in &walls {
        let Some(file) = w.get("file").and_then(|f| f.as_str()) else {
            continue;
        };
        // as `Loaded::from_text` reads it: a relative path from DIR
        let at = spath.parent().unwrap_or(Path::new("")).join(file);
        if !at.exists() {
            let name = name.as_deref().unwrap_or("?");
            return Err(input(format!(
                "the mesh of wall `{name}` is not at {file}, where the run read it from ({}); if it has moved, resume with `--mesh {name}=NEW_PATH` (from Python: `meshes={{\"{name}\": NEW_PATH}}`; the checkpoint checks that it holds the same mesh)",
                spath.display()
            )));
        }
    }
    if moved.is_empty() {
        return Ok(text.to_string());
    }
    toml::to_string(&table).map_err(|e| input(format!("{}: {e}", spath.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_named_mesh_walls_and_names_the_way_out() {
        let dir = crate::output::test_dir("relocate");
        let mesh = dir.join("silo.stl");
        std::fs::write(&mesh, "solid x\nendsolid x\n").unwrap();
        let text = "[[walls]]\nname = \"silo\"\nfile = \"/nowhere/silo.stl\"\n\n[[walls]]\nname = \"floor\"\nkind = \"plane\"\n";
        let spath = Path::new("run/scenario.toml");
        let e = relocate(spath, text, &[]).unwrap_err().to_string();
        assert!(
            e.contains("wall `silo` is not at /nowhere/silo.stl") && e.contains("--mesh silo="),
            "{e}"
        );
        let moved = relocate(spath, text, &[("silo".into(), mesh.clone())]).unwrap();
        let t: toml::Table = toml::from_str(&moved).unwrap();
        assert_eq!(
            t["walls"][0]["file"].as_str(),
            Some(mesh.display().to_string().as_str())
        );
        let e = relocate(spath, text, &[("floor".into(), mesh.clone())])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no mesh wall `floor`; its mesh walls: silo"),
            "{e}"
        );
        let e = relocate(spath, text, &[("silo".into(), dir.join("absent.stl"))])
            .unwrap_err()
            .to_string();
        assert!(e.contains("no such file"), "{e}");
        assert!(parse_moved("silo").is_err() && parse_moved("=x").is_err());
        assert_eq!(
            parse_moved("silo=a=b.stl").unwrap().1,
            PathBuf::from("a=b.stl")
        );
    }
}
