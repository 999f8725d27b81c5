//! VTK XML UnstructuredGrid (`.vtu`) files with raw appended binary data.
//!
//! Raw appended data is read by ParaView and the `vtk` Python package at
//! disk speed and stores floats bit-exactly, unlike ascii. Layout: an XML
//! header whose `DataArray`s carry byte offsets into the `<AppendedData>`
//! block, which starts with `_` and holds, per array, a little-endian
//! `UInt64` byte count followed by the values. Offsets are computed from
//! the array sizes up front, so the file is streamed in one pass.

use super::atomic::AtomicFile;
use crate::state::Particles;
use crate::walls::Mesh;
use glam::DVec3;
use std::io::{self, Write};
use std::path::Path;

/// VTK cell type of a single point.
pub const VTK_VERTEX: u8 = 1;
/// VTK cell type of a planar polygon.
pub const VTK_POLYGON: u8 = 7;

/// The values of one `DataArray`, borrowed where possible.
enum Data<'a> {
    U16(&'a [u16]),
    U32(&'a [u32]),
    F64(&'a [f64]),
    Vec3(&'a [DVec3]),
    /// Euclidean norm of each vector (one component).
    Norm(&'a [DVec3]),
    /// `start, start + 1, ...`, `count` values.
    Iota {
        start: i64,
        count: usize,
    },
    I64(Vec<i64>),
    U32Owned(Vec<u32>),
    /// `count` copies of one byte.
    U8Fill {
        value: u8,
        count: usize,
    },
}

impl Data<'_> {
    fn vtk_type(&self) -> &'static str {
        match self {
            Data::U16(_) => "UInt16",
            Data::U32(_) | Data::U32Owned(_) => "UInt32",
            Data::F64(_) | Data::Vec3(_) | Data::Norm(_) => "Float64",
            Data::Iota { .. } | Data::I64(_) => "Int64",
            Data::U8Fill { .. } => "UInt8",
        }
    }

    fn components(&self) -> usize {
        match self {
            Data::Vec3(_) => 3,
            _ => 1,
        }
    }

    fn nbytes(&self) -> u64 {
        let n = match self {
            Data::U16(v) => 2 * v.len(),
            Data::U32(v) => 4 * v.len(),
            Data::U32Owned(v) => 4 * v.len(),
            Data::F64(v) => 8 * v.len(),
            Data::Vec3(v) => 24 * v.len(),
            Data::Norm(v) => 8 * v.len(),
            Data::Iota { count, .. } => 8 * count,
            Data::I64(v) => 8 * v.len(),
            Data::U8Fill { count, .. } => *count,
        };
        n as u64
    }

    fn write(&self, w: &mut impl Write) -> io::Result<()> {
        match self {
            Data::U16(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::U32(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::U32Owned(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::F64(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::Vec3(v) => v.iter().try_for_each(|x| {
                let mut b = [0u8; 24];
                b[..8].copy_from_slice(&x.x.to_le_bytes());
                b[8..16].copy_from_slice(&x.y.to_le_bytes());
                b[16..].copy_from_slice(&x.z.to_le_bytes());
                w.write_all(&b)
            }),
            Data::Norm(v) => v
                .iter()
                .try_for_each(|x| w.write_all(&x.length().to_le_bytes())),
            Data::Iota { start, count } => {
                (0..*count as i64).try_for_each(|k| w.write_all(&(start + k).to_le_bytes()))
            }
            Data::I64(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::U8Fill { value, count } => {
                let chunk = [*value; 4096];
                let mut left = *count;
                while left > 0 {
                    let n = left.min(chunk.len());
                    w.write_all(&chunk[..n])?;
                    left -= n;
                }
                Ok(())
            }
        }
    }
}

/// One named array of the grid.
struct Array<'a> {
    name: &'static str,
    data: Data<'a>,
}

/// The parts of one `Piece`.
struct Grid<'a> {
    n_points: usize,
    n_cells: usize,
    point_data: Vec<Array<'a>>,
    cell_data: Vec<Array<'a>>,
    points: Data<'a>,
    connectivity: Data<'a>,
    offsets: Data<'a>,
    types: Data<'a>,
}

/// What follows the appended data.
const TAIL: &[u8] = b"\n  </AppendedData>\n</VTKFile>\n";

impl Grid<'_> {
    /// The XML header, up to and including `<AppendedData encoding="raw">`.
    fn header(&self) -> String {
        let mut xml = String::with_capacity(2048);
        let mut offset = 0u64;
        let mut array = |xml: &mut String, indent: &str, name: &str, d: &Data| {
            xml.push_str(&format!(
                "{indent}<DataArray type=\"{}\" Name=\"{name}\" NumberOfComponents=\"{}\" \
                 format=\"appended\" offset=\"{offset}\"/>\n",
                d.vtk_type(),
                d.components(),
            ));
            offset += 8 + d.nbytes();
        };
        xml.push_str(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
             byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n",
        );
        xml.push_str(&format!(
            "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
            self.n_points, self.n_cells
        ));
        for (tag, arrays) in [
            ("PointData", &self.point_data),
            ("CellData", &self.cell_data),
        ] {
            xml.push_str(&format!("      <{tag}>\n"));
            for a in arrays {
                array(&mut xml, "        ", a.name, &a.data);
            }
            xml.push_str(&format!("      </{tag}>\n"));
        }
        xml.push_str("      <Points>\n");
        array(&mut xml, "        ", "Points", &self.points);
        xml.push_str("      </Points>\n      <Cells>\n");
        array(&mut xml, "        ", "connectivity", &self.connectivity);
        array(&mut xml, "        ", "offsets", &self.offsets);
        array(&mut xml, "        ", "types", &self.types);
        xml.push_str(
            "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _",
        );
        xml
    }

    /// Blocks in the order the header's offsets assume.
    fn blocks(&self) -> impl Iterator<Item = &Data<'_>> {
        self.point_data
            .iter()
            .chain(&self.cell_data)
            .map(|a| &a.data)
            .chain([&self.points, &self.connectivity, &self.offsets, &self.types])
    }

    fn write(&self, w: &mut impl Write) -> io::Result<()> {
        w.write_all(self.header().as_bytes())?;
        for d in self.blocks() {
            w.write_all(&d.nbytes().to_le_bytes())?;
            d.write(w)?;
        }
        w.write_all(TAIL)
    }

    fn write_file(&self, path: &Path) -> io::Result<()> {
        let mut f = AtomicFile::create(path)?;
        self.write(&mut f)?;
        f.commit()
    }
}

fn particle_grid(p: &Particles) -> Grid<'_> {
    let n = p.len();
    let arr = |name, data| Array { name, data };
    Grid {
        n_points: n,
        n_cells: n,
        point_data: vec![
            arr("id", Data::U32(&p.id)),
            arr("radius", Data::F64(&p.radius)),
            arr("velocity", Data::Vec3(&p.v)),
            arr("angular_velocity", Data::Vec3(&p.w)),
            arr("W", Data::Norm(&p.w)),
            arr("force", Data::Vec3(&p.f)),
            arr("coordination", Data::U32(&p.coordination)),
            arr("material", Data::U16(&p.material)),
        ],
        cell_data: Vec::new(),
        points: Data::Vec3(&p.x),
        connectivity: Data::Iota { start: 0, count: n },
        offsets: Data::Iota { start: 1, count: n },
        types: Data::U8Fill {
            value: VTK_VERTEX,
            count: n,
        },
    }
}

/// Writes the particles as one vertex cell each, atomically. Point data:
/// `id`, `radius` (m), `velocity` (m/s), `angular_velocity` (rad/s), `W`
/// (|angular velocity|, rad/s), `force` (N), `coordination`, `material`
/// (the index into the scenario's `[[materials]]`).
pub fn write_particles(path: &Path, p: &Particles) -> io::Result<()> {
    particle_grid(p).write_file(path)
}

/// Writes wall polygons (`(wall index, mesh)` as from
/// [`crate::walls::WallSet::drawn`]) atomically, with cell data `wall`.
pub fn write_walls(path: &Path, meshes: &[(u32, Mesh)]) -> io::Result<()> {
    walls_file(meshes, |g| g.write_file(path))
}

/// Bytes of the wall frame of `meshes`.
pub fn walls_frame_bytes(meshes: &[(u32, Mesh)]) -> u64 {
    walls_file(meshes, |g| {
        let mut sink = Vec::new();
        g.write(&mut sink).map(|()| sink.len() as u64)
    })
    .unwrap_or(0)
}

/// Bytes of a particle frame of `n` particles, without the particles: the
/// header of one, its blocks' bytes per particle times `n`, and the digits
/// that the counts and offsets gain.
pub fn particle_frame_bytes(n: u64) -> u64 {
    let mut one = Particles::default();
    one.push_sphere(
        0,
        glam::DVec3::ZERO,
        glam::DVec3::ZERO,
        glam::DVec3::ZERO,
        1.0,
        1.0,
    );
    let g = particle_grid(&one);
    let digits = |x: u64| x.max(1).ilog10() as u64 + 1;
    // every block grows linearly with the particles; the header's offsets
    // are the blocks' running sums (with 8-byte length prefixes)
    let (mut head, mut data) = (g.header().len() as u64 + 2 * (digits(n) - 1), 0u64);
    let (mut at_one, mut at_n) = (0u64, 0u64);
    // saturating: an estimate of too many particles is refused, not wrapped
    for d in g.blocks() {
        head = (head + digits(at_n)).saturating_sub(digits(at_one));
        let per = d.nbytes();
        let block = per.saturating_mul(n).saturating_add(8);
        at_one += 8 + per;
        at_n = at_n.saturating_add(block);
        data = data.saturating_add(block);
    }
    head.saturating_add(data).saturating_add(TAIL.len() as u64)
}

/// A wall frame's grid, given to `f`.
fn walls_file<T>(meshes: &[(u32, Mesh)], f: impl FnOnce(&Grid) -> io::Result<T>) -> io::Result<T> {
    let mut points = Vec::new();
    let mut connectivity = Vec::new();
    let mut offsets = Vec::new();
    let mut wall = Vec::new();
    for (w, m) in meshes {
        let base = points.len() as i64;
        points.extend_from_slice(&m.points);
        for poly in &m.polys {
            connectivity.extend(poly.iter().map(|&k| base + k as i64));
            offsets.push(connectivity.len() as i64);
            wall.push(*w);
        }
    }
    let n_cells = offsets.len();
    let grid = Grid {
        n_points: points.len(),
        n_cells,
        point_data: Vec::new(),
        cell_data: vec![Array {
            name: "wall",
            data: Data::U32Owned(wall),
        }],
        points: Data::Vec3(&points),
        connectivity: Data::I64(connectivity),
        offsets: Data::I64(offsets),
        types: Data::U8Fill {
            value: VTK_POLYGON,
            count: n_cells,
        },
    };
    f(&grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::test_dir;

    /// `(name, type, components, offset)` of one DataArray.
    type Header = (String, String, usize, usize);

    /// Every DataArray's header, and the appended bytes after the `_` marker.
    fn parse(bytes: &[u8]) -> (Vec<Header>, &[u8]) {
        let marker = b"<AppendedData encoding=\"raw\">\n   _";
        let pos = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .expect("appended marker");
        let xml = std::str::from_utf8(&bytes[..pos]).unwrap();
        let attr = |line: &str, key: &str| {
            let k = format!("{key}=\"");
            let s = line.find(&k).unwrap() + k.len();
            line[s..s + line[s..].find('"').unwrap()].to_string()
        };
        let arrays = xml
            .lines()
            .filter(|l| l.contains("<DataArray"))
            .map(|l| {
                (
                    attr(l, "Name"),
                    attr(l, "type"),
                    attr(l, "NumberOfComponents").parse().unwrap(),
                    attr(l, "offset").parse().unwrap(),
                )
            })
            .collect();
        (arrays, &bytes[pos + marker.len()..])
    }

    fn block(data: &[u8], offset: usize) -> &[u8] {
        let n = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
        &data[offset + 8..offset + 8 + n]
    }

    fn f64s(b: &[u8]) -> Vec<f64> {
        b.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    fn sample() -> Particles {
        let mut p = Particles::default();
        for k in 0..5u32 {
            let f = k as f64;
            p.push_sphere(
                10 + k,
                DVec3::new(f, 2.0 * f, 0.1),
                DVec3::new(0.0, f, -1.0),
                DVec3::new(3.0, 4.0 * f, 0.0),
                0.001 * (1.0 + f / 7.0),
                2500.0,
            );
            p.coordination[k as usize] = k;
            p.material[k as usize] = 4 - k as u16;
        }
        p
    }

    #[test]
    fn particle_offsets_are_contiguous_and_values_exact() {
        let p = sample();
        let path = test_dir("vtu_particles").join("p.vtu");
        write_particles(&path, &p).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let (arrays, data) = parse(&bytes);
        let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "id",
                "radius",
                "velocity",
                "angular_velocity",
                "W",
                "force",
                "coordination",
                "material",
                "Points",
                "connectivity",
                "offsets",
                "types"
            ]
        );
        // each block starts where the previous one ends
        let mut expect = 0;
        for (name, _, _, off) in &arrays {
            assert_eq!(*off, expect, "{name}");
            expect += 8 + block(data, *off).len();
        }
        assert_eq!(&data[expect..], b"\n  </AppendedData>\n</VTKFile>\n");
        let get = |name: &str| {
            let a = arrays.iter().find(|a| a.0 == name).unwrap();
            block(data, a.3)
        };
        assert_eq!(f64s(get("radius")), p.radius);
        let w = f64s(get("W"));
        for (k, wk) in w.iter().enumerate() {
            assert_eq!(*wk, p.w[k].length());
        }
        let pts = f64s(get("Points"));
        assert_eq!(pts.len(), 15);
        assert_eq!(pts[3..6], [1.0, 2.0, 0.1]);
        assert_eq!(get("types"), [VTK_VERTEX; 5]);
        let ids: Vec<u32> = get("id")
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(ids, p.id);
        let material: Vec<u16> = get("material")
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(material, p.material);
        let m = arrays.iter().find(|a| a.0 == "material").unwrap();
        assert_eq!((m.1.as_str(), m.2), ("UInt16", 1));
        let velocity = arrays.iter().find(|a| a.0 == "velocity").unwrap();
        assert_eq!((velocity.1.as_str(), velocity.2), ("Float64", 3));
    }

    #[test]
    fn empty_files_are_well_formed() {
        let dir = test_dir("vtu_empty");
        write_particles(&dir.join("p.vtu"), &Particles::default()).unwrap();
        write_walls(&dir.join("w.vtu"), &[]).unwrap();
        for f in ["p.vtu", "w.vtu"] {
            let bytes = std::fs::read(dir.join(f)).unwrap();
            let (arrays, data) = parse(&bytes);
            for (k, (_, _, _, off)) in arrays.iter().enumerate() {
                assert_eq!(*off, 8 * k);
                assert!(block(data, *off).is_empty());
            }
            assert!(
                std::str::from_utf8(&bytes)
                    .unwrap()
                    .contains("NumberOfPoints=\"0\"")
            );
        }
    }

    #[test]
    fn wall_connectivity_is_offset_per_mesh() {
        let square = Mesh {
            points: vec![DVec3::ZERO, DVec3::X, DVec3::ONE, DVec3::Y],
            polys: vec![vec![0, 1, 2, 3]],
        };
        let tri = Mesh {
            points: vec![DVec3::ZERO, DVec3::X, DVec3::Z],
            polys: vec![vec![0, 1, 2], vec![2, 1, 0]],
        };
        let path = test_dir("vtu_walls").join("w.vtu");
        write_walls(&path, &[(0, square), (3, tri)]).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let (arrays, data) = parse(&bytes);
        let get = |name: &str| block(data, arrays.iter().find(|a| a.0 == name).unwrap().3);
        let i64s = |b: &[u8]| -> Vec<i64> {
            b.chunks_exact(8)
                .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
                .collect()
        };
        assert_eq!(i64s(get("connectivity")), [0, 1, 2, 3, 4, 5, 6, 6, 5, 4]);
        assert_eq!(i64s(get("offsets")), [4, 7, 10]);
        assert_eq!(get("types"), [VTK_POLYGON; 3]);
        assert_eq!(get("wall"), [0, 0, 0, 0, 3, 0, 0, 0, 3, 0, 0, 0]);
    }
}
