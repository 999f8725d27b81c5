//! Reading a run directory's particle frames back: the `.pvd` index and
//! scree's own VTU files (raw appended binary, `UInt64` headers, little
//! endian; see [`crate::output::vtu`]). Only what scree writes is read: a
//! VTU from another program may use compression or base64 and is refused
//! with a message.

use super::AnalysisError;
use glam::DVec3;
use std::path::{Path, PathBuf};

/// The particle data of one frame, in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Simulated time (s), from the `.pvd` index (NaN if read alone).
    pub time: f64,
    /// Particle ids.
    pub id: Vec<u32>,
    /// Centres (m).
    pub x: Vec<DVec3>,
    /// Radii (m).
    pub radius: Vec<f64>,
    /// Velocities (m/s).
    pub v: Vec<DVec3>,
    /// Angular velocities (rad/s).
    pub w: Vec<DVec3>,
    /// Materials: the index into the scenario's `[[materials]]` of each
    /// particle; 0 for every particle of a frame written without a
    /// `material` array.
    pub material: Vec<u16>,
}

impl Frame {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// No particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// `(time in s, path)` of every frame listed in a `.pvd`, in file order.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>, AnalysisError> {
    let text = crate::files::read_text(path, crate::files::TABLE_CAP).map_err(|source| {
        AnalysisError::Io {
            action: "read",
            path: path.to_path_buf(),
            source,
        }
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for line in text.lines().filter(|l| l.contains("<DataSet")) {
        let t = attr(line, "timestep")
            .and_then(|s| s.parse::<f64>().ok())
            .ok_or_else(|| AnalysisError::format("a DataSet without a timestep").in_file(path))?;
        let f = attr(line, "file")
            .ok_or_else(|| AnalysisError::format("a DataSet without a file").in_file(path))?;
        out.push((t, base.join(unescape(&f))));
    }
    Ok(out)
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The value of `key="..."` in one XML tag line.
fn attr(line: &str, key: &str) -> Option<String> {
    let pat = format!(" {key}=\"");
    let s = line.find(&pat)? + pat.len();
    let e = line[s..].find('"')?;
    Some(line[s..s + e].to_string())
}

/// One `DataArray` of the header.
struct ArrayInfo {
    name: String,
    vtype: String,
    components: usize,
    offset: usize,
}

/// Reads a particle frame written by [`crate::output::vtu::write_particles`].
pub fn read_particles(path: &Path) -> Result<Frame, AnalysisError> {
    let bytes =
        crate::files::read(path, crate::files::FRAME_CAP).map_err(|source| AnalysisError::Io {
            action: "read",
            path: path.to_path_buf(),
            source,
        })?;
    parse_particles(&bytes).map_err(|e| e.in_file(path))
}

/// Parses the bytes of a particle VTU (see [`read_particles`]).
pub fn parse_particles(bytes: &[u8]) -> Result<Frame, AnalysisError> {
    parse_vtu(bytes).map_err(AnalysisError::Format)
}

/// [`parse_particles`], failing with what is missing or wrong.
fn parse_vtu(bytes: &[u8]) -> Result<Frame, String> {
    let marker = b"<AppendedData encoding=\"raw\">";
    let pos = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .ok_or("not a scree VTU: no raw <AppendedData> block")?;
    let xml = std::str::from_utf8(&bytes[..pos]).map_err(|_| "the XML header is not UTF-8")?;
    if !xml.contains("header_type=\"UInt64\"") || !xml.contains("LittleEndian") {
        return Err("not a scree VTU: expected UInt64 headers, little endian".into());
    }
    let rest = &bytes[pos + marker.len()..];
    let us = rest
        .iter()
        .position(|&b| b == b'_')
        .ok_or("no `_` marker in <AppendedData>")?;
    let data = &rest[us + 1..];
    let n: usize = xml
        .lines()
        .find(|l| l.contains("<Piece"))
        .and_then(|l| attr(l, "NumberOfPoints"))
        .and_then(|s| s.parse().ok())
        .ok_or("no NumberOfPoints")?;
    let arrays: Vec<ArrayInfo> = xml
        .lines()
        .filter(|l| l.contains("<DataArray"))
        .map(|l| {
            Ok(ArrayInfo {
                name: attr(l, "Name").ok_or("a DataArray without a Name")?,
                vtype: attr(l, "type").ok_or("a DataArray without a type")?,
                components: attr(l, "NumberOfComponents")
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(1),
                offset: attr(l, "offset")
                    .and_then(|s| s.parse().ok())
                    .ok_or("a DataArray without an offset (only appended data is read)")?,
            })
        })
        .collect::<Result<_, &str>>()?;
    let block = |name: &str, vtype: &str, comps: usize| -> Result<&[u8], String> {
        let a = arrays
            .iter()
            .find(|a| a.name == name)
            .ok_or_else(|| format!("no `{name}` array"))?;
        if a.vtype != vtype || a.components != comps {
            return Err(format!(
                "`{name}` is {} x{}, expected {vtype} x{comps}",
                a.vtype, a.components
            ));
        }
        let head = data
            .get(a.offset..a.offset + 8)
            .ok_or_else(|| format!("`{name}`: offset past the end"))?;
        let len = u64::from_le_bytes(head.try_into().expect("8 bytes")) as usize;
        let width = match vtype {
            "Float64" => 8,
            "UInt16" => 2,
            _ => 4,
        } * comps;
        if len != width * n {
            return Err(format!(
                "`{name}`: {len} bytes for {n} points, expected {}",
                width * n
            ));
        }
        data.get(a.offset + 8..a.offset + 8 + len)
            .ok_or_else(|| format!("`{name}`: the file ends inside the array"))
    };
    let f64s = |b: &[u8]| -> Vec<f64> {
        b.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect()
    };
    let vec3s = |b: &[u8]| -> Vec<DVec3> {
        f64s(b)
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect()
    };
    let material = if arrays.iter().any(|a| a.name == "material") {
        block("material", "UInt16", 1)?
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes(c.try_into().expect("2 bytes")))
            .collect()
    } else {
        vec![0; n]
    };
    Ok(Frame {
        time: f64::NAN,
        material,
        id: block("id", "UInt32", 1)?
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect(),
        x: vec3s(block("Points", "Float64", 3)?),
        radius: f64s(block("radius", "Float64", 1)?),
        v: vec3s(block("velocity", "Float64", 3)?),
        w: vec3s(block("angular_velocity", "Float64", 3)?),
    })
}

/// Every particle frame of a run directory (from `particles.pvd`), with times.
pub fn frame_index(dir: &Path) -> Result<Vec<(f64, PathBuf)>, AnalysisError> {
    read_pvd(&dir.join("particles.pvd"))
}

/// Reads the frame at `path` and stamps it with `time`.
pub fn read_frame(time: f64, path: &Path) -> Result<Frame, AnalysisError> {
    let mut f = read_particles(path)?;
    f.time = time;
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::test_dir;
    use crate::state::Particles;

    #[test]
    fn reads_back_what_the_writer_wrote_bit_for_bit() {
        let mut p = Particles::default();
        for k in 0..7u32 {
            let f = k as f64;
            p.push_sphere(
                100 + k,
                DVec3::new(0.1 * f, -f, 1.0 / (1.0 + f)),
                DVec3::new(f, 0.3, -0.7 * f),
                DVec3::new(1.0, -2.0 * f, f * f),
                0.003 + 1e-4 * f,
                2500.0,
            );
        }
        let dir = test_dir("frames_read");
        let path = dir.join("p.vtu");
        crate::output::vtu::write_particles(&path, &p).unwrap();
        let f = read_particles(&path).unwrap();
        assert_eq!(f.id, p.id);
        assert_eq!(f.x, p.x);
        assert_eq!(f.radius, p.radius);
        assert_eq!(f.v, p.v);
        assert_eq!(f.w, p.w);
        assert_eq!(f.material, p.material);

        let mut pvd = crate::output::Pvd::new(&dir.join("particles.pvd"));
        pvd.add(0.0, "p.vtu").unwrap();
        pvd.add(0.25, "p.vtu").unwrap();
        let idx = frame_index(&dir).unwrap();
        assert_eq!(idx.len(), 2);
        assert_eq!(idx[1].0, 0.25);
        assert_eq!(idx[1].1, dir.join("p.vtu"));
    }

    #[test]
    fn a_frame_without_materials_reads_as_material_0() {
        let mut p = Particles::default();
        for k in 0..3u32 {
            p.push_sphere(k, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, 0.001, 1000.0);
            p.material[k as usize] = 2;
        }
        let path = test_dir("frames_no_material").join("p.vtu");
        crate::output::vtu::write_particles(&path, &p).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(parse_particles(&bytes).unwrap().material, vec![2; 3]);
        // the array renamed (same length, so every offset holds): as if absent
        let text =
            String::from_utf8_lossy(&bytes).replace("Name=\"material\"", "Name=\"materiaX\"");
        let mut renamed = bytes.clone();
        let head = text.find("<AppendedData").unwrap();
        renamed[..head].copy_from_slice(&text.as_bytes()[..head]);
        assert_eq!(parse_particles(&renamed).unwrap().material, vec![0; 3]);
    }

    #[test]
    fn refuses_what_it_cannot_read() {
        assert!(parse_particles(b"<VTKFile>").is_err());
        let mut p = Particles::default();
        p.push_sphere(0, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, 0.001, 1000.0);
        let path = test_dir("frames_trunc").join("p.vtu");
        crate::output::vtu::write_particles(&path, &p).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let err = parse_particles(&bytes[..bytes.len() - 80])
            .unwrap_err()
            .to_string();
        assert!(err.contains("end") || err.contains("offset"), "{err}");
    }
}
