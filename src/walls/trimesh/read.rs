//! Reading STL (binary or ASCII) and OBJ files; writing binary STL.

use super::clean::build;
use super::{MeshError, MeshOptions, TriMesh};
use glam::DVec3;
use std::io::Cursor;
use std::path::Path;

/// Bytes of a binary STL header (80) plus the triangle count (4).
const HEAD: u64 = 84;
/// Bytes per binary STL triangle.
const REC: u64 = 50;

/// Reads a mesh file and builds the cleaned mesh, placed by `opts` (file
/// units times `opts.scale` give m).
///
/// The format: `.obj` (any case) is read as Wavefront OBJ, polygons
/// triangulated (fan). Anything else is STL, told apart by content: binary if
/// the file is exactly `84 + 50 n` bytes for the count `n` in its header (a
/// binary header may itself begin with "solid"), else ASCII if it begins with
/// "solid". The whole file is read into memory first, so a bogus count cannot
/// make the reader allocate or loop; no input makes this panic. Only a
/// regular file of at most [`crate::files::MESH_CAP`] bytes is read.
///
/// Errors name the path: missing or unreadable file, empty file, unknown
/// format, parse errors (with the facet and line for ASCII STL), non-finite
/// coordinates (with the triangle), nothing left after cleaning, bad `opts`.
pub fn load(path: &Path, opts: &MeshOptions) -> Result<TriMesh, MeshError> {
    let bytes =
        crate::files::read(path, crate::files::MESH_CAP).map_err(|source| MeshError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.is_empty() {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
        });
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let soup = if ext == "obj" {
        read_obj(&bytes, path)?
    } else {
        read_stl_bytes(bytes, path, ext == "stl")?
    };
    build(&soup, opts, path)
}

fn parse(path: &Path, line: Option<usize>, message: String) -> MeshError {
    MeshError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    }
}

fn to_dvec(v: stl_io::Vertex) -> DVec3 {
    DVec3::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64)
}

/// Decodes STL from the file's bytes (see [`load`] for the detection).
fn read_stl_bytes(
    mut bytes: Vec<u8>,
    path: &Path,
    stl_ext: bool,
) -> Result<Vec<[DVec3; 3]>, MeshError> {
    let len = bytes.len() as u64;
    let count = (len >= HEAD)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    let solid = bytes.starts_with(b"solid");
    if let Some(n) = count.filter(|&n| HEAD + REC * n == len) {
        // stl_io decides by the first line, so hide a "solid" header from it.
        bytes[..5].fill(0);
        let mut soup = Vec::with_capacity(n as usize);
        let mut cur = Cursor::new(bytes);
        let reader = stl_io::create_stl_reader(&mut cur)
            .map_err(|e| parse(path, None, format!("binary STL: {e}")))?;
        for (i, t) in reader.enumerate() {
            let t = t.map_err(|e| parse(path, None, format!("binary STL triangle {i}: {e}")))?;
            soup.push(t.vertices.map(to_dvec));
        }
        return Ok(soup);
    }
    if solid {
        return read_ascii(bytes, path);
    }
    let why = match count {
        None => format!(
            "{len} bytes is too short for a binary STL (84-byte header) and it does not begin with \"solid\" (ASCII STL)"
        ),
        Some(n) => format!(
            "not an ASCII STL (does not begin with \"solid\") and not a binary STL: its header counts {n} triangles, which needs {} bytes, but the file has {len} (truncated or not an STL)",
            HEAD as u128 + REC as u128 * n as u128
        ),
    };
    if stl_ext {
        Err(parse(path, None, why))
    } else {
        Err(MeshError::UnknownFormat {
            path: path.to_path_buf(),
            why: format!("expected .stl or .obj; as STL: {why}"),
        })
    }
}

/// Decodes ASCII STL. On an error, reports the facet (0-based) being read and
/// the line it starts on (stl_io reads 7 non-blank lines per facet).
fn read_ascii(mut bytes: Vec<u8>, path: &Path) -> Result<Vec<[DVec3; 3]>, MeshError> {
    // stl_io wants "solid " with a space; "solid" alone (no name) is legal.
    if bytes.get(5).is_some_and(|c| *c != b' ') {
        bytes.insert(5, b' ');
    }
    let mut soup = Vec::new();
    let result = {
        let mut cur = Cursor::new(&bytes[..]);
        match stl_io::create_stl_reader(&mut cur) {
            Err(e) => Err(e),
            Ok(reader) => {
                let mut res = Ok(());
                for t in reader {
                    match t {
                        Ok(t) => soup.push(t.vertices.map(to_dvec)),
                        Err(e) => {
                            res = Err(e);
                            break;
                        }
                    }
                }
                res
            }
        }
    };
    match result {
        Ok(()) => Ok(soup),
        Err(e) => {
            let k = soup.len();
            // Line of the (7k + 2)-th non-blank line: where facet k begins.
            let want = 7 * k + 2;
            let mut seen = 0;
            let mut line = None;
            for (i, l) in bytes.split(|c| *c == b'\n').enumerate() {
                if l.iter().any(|c| !c.is_ascii_whitespace()) {
                    seen += 1;
                    if seen == want {
                        line = Some(i + 1);
                        break;
                    }
                }
            }
            let at = if line.is_some() {
                format!("ASCII STL facet {k} (0-based), which begins on that line")
            } else {
                format!("ASCII STL, at the end of the file after {k} facets")
            };
            Err(parse(path, line, format!("{at}: {e}")))
        }
    }
}

/// Decodes OBJ: every model's faces, triangulated; materials are not read.
fn read_obj(bytes: &[u8], path: &Path) -> Result<Vec<[DVec3; 3]>, MeshError> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let mut buf = Lines {
        bytes,
        pos: 0,
        newlines: 0,
    };
    let (models, _materials) =
        tobj::load_obj_buf(&mut buf, &opts, |_| Err(tobj::LoadError::OpenFileFailed)).map_err(
            |e| {
                use tobj::LoadError as L;
                // Errors raised while parsing the line just read; the others
                // (index bounds, polygons) surface when an object is closed.
                let here = matches!(
                    e,
                    L::ReadError
                        | L::UnrecognizedCharacter
                        | L::PositionParseError
                        | L::ColorParseError
                        | L::NormalParseError
                        | L::TexcoordParseError
                        | L::FaceParseError
                        | L::MaterialParseError
                        | L::InvalidObjectName
                        | L::ScalingByZeroError
                );
                let out_of_bounds = matches!(
                    e,
                    L::FaceVertexOutOfBounds
                        | L::FaceTexCoordOutOfBounds
                        | L::FaceNormalOutOfBounds
                );
                match bad_index(bytes).filter(|_| out_of_bounds) {
                    Some((line, why)) => parse(path, Some(line), format!("OBJ: {why}")),
                    None => parse(path, here.then(|| buf.line()), format!("OBJ: {e}")),
                }
            },
        )?;
    let mut soup = Vec::new();
    for m in &models {
        let pos = &m.mesh.positions;
        let vertex = |i: u32| -> Option<DVec3> {
            let i = i as usize;
            let p = pos.get(3 * i..3 * i + 3)?;
            Some(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        };
        for f in m.mesh.indices.chunks(3) {
            let t = match f {
                [a, b, c] => [vertex(*a), vertex(*b), vertex(*c)],
                _ => [None; 3],
            };
            match t {
                [Some(a), Some(b), Some(c)] => soup.push([a, b, c]),
                _ => {
                    return Err(parse(
                        path,
                        None,
                        format!(
                            "OBJ: face {} of object \"{}\" refers to a missing vertex",
                            soup.len(),
                            m.name
                        ),
                    ));
                }
            }
        }
    }
    Ok(soup)
}

/// The first face of an OBJ text with an index out of range, as tobj
/// checks them when an object ends (an `o` or `g` line, or the end of the
/// file): its line (1-based) and what is wrong, naming the face (1-based,
/// counting `f` lines) and the index as written. Relative (negative)
/// indices count back from the elements read before the face.
fn bad_index(bytes: &[u8]) -> Option<(usize, String)> {
    const KIND: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    const TAG: [&str; 3] = ["v", "vt", "vn"];
    let mut count = [0usize; 3];
    // (line, face, component, as written, resolved 0-based index)
    let mut pending: Vec<(usize, usize, usize, isize, Option<usize>)> = Vec::new();
    let mut faces = 0;
    let check = |pending: &mut Vec<(usize, usize, usize, isize, Option<usize>)>,
                 count: &[usize; 3]| {
        let bad = pending.iter().find(|(.., j, _, at)| {
            // tobj reads texture and normal indices only where the file has some
            (*j == 0 || count[*j] > 0) && at.is_none_or(|i| i >= count[*j])
        });
        let found = bad.map(|&(line, face, j, x, _)| {
            let why = if x == 0 {
                "OBJ indices start at 1".to_string()
            } else if x < 0 {
                "a relative index before the first one".to_string()
            } else {
                format!(
                    "the file has {} {} (`{}` lines) when its object ends",
                    count[j], KIND[j], TAG[j]
                )
            };
            (
                line,
                format!(
                    "face {face} (1-based, counting `f` lines) refers to {} {x}: {why}",
                    KIND[j]
                ),
            )
        });
        pending.clear();
        found
    };
    for (i, l) in bytes.split(|c| *c == b'\n').enumerate() {
        let text = String::from_utf8_lossy(l);
        let mut words = text.split_whitespace();
        match words.next() {
            Some("v") => count[0] += 1,
            Some("vt") => count[1] += 1,
            Some("vn") => count[2] += 1,
            Some("o" | "g") => {
                if let Some(bad) = check(&mut pending, &count) {
                    return Some(bad);
                }
            }
            Some("f") => {
                faces += 1;
                for w in words {
                    for (j, part) in w.split('/').enumerate().take(3) {
                        let Ok(x) = part.parse::<isize>() else {
                            continue;
                        };
                        let at = match x {
                            0 => None,
                            x if x < 0 => count[j].checked_sub(x.unsigned_abs()),
                            x => Some(x as usize - 1),
                        };
                        pending.push((i + 1, faces, j, x, at));
                    }
                }
            }
            _ => {}
        }
    }
    check(&mut pending, &count)
}

/// A byte slice read line by line that counts the lines consumed, so that an
/// OBJ parse error can be given a line number (tobj reports none).
struct Lines<'a> {
    bytes: &'a [u8],
    pos: usize,
    newlines: usize,
}

impl Lines<'_> {
    /// 1-based line of the last line consumed.
    fn line(&self) -> usize {
        let ended = self.pos > 0 && self.bytes[self.pos - 1] == b'\n';
        self.newlines + usize::from(!ended)
    }
}

impl std::io::Read for Lines<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let n = out.len().min(self.bytes.len() - self.pos);
        out[..n].copy_from_slice(&self.bytes[self.pos..self.pos + n]);
        std::io::BufRead::consume(self, n);
        Ok(n)
    }
}

impl std::io::BufRead for Lines<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(&self.bytes[self.pos..])
    }
    fn consume(&mut self, n: usize) {
        let end = (self.pos + n).min(self.bytes.len());
        self.newlines += self.bytes[self.pos..end]
            .iter()
            .filter(|c| **c == b'\n')
            .count();
        self.pos = end;
    }
}

/// Writes a binary STL (f32 coordinates, m as given) with each normal from
/// the vertex order (right-hand rule; zero for a degenerate triangle).
pub fn write_stl(path: &Path, tris: &[[DVec3; 3]]) -> std::io::Result<()> {
    let f = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
    let out: Vec<stl_io::Triangle> = tris
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new(f((t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero())),
            vertices: t.map(|v| stl_io::Vertex::new(f(v))),
        })
        .collect();
    let mut file = std::fs::File::create(path)?;
    stl_io::write_stl(&mut file, out.iter())
}
