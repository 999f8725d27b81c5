//! File reading and writing tests (in a fresh directory under the temp dir).

use super::tests::{Rng, cube};
use super::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh directory, removed when dropped.
struct Dir(PathBuf);
impl Dir {
    fn new(tag: &str) -> Dir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let p =
            std::env::temp_dir().join(format!("scree-trimesh-{}-{tag}-{n}", std::process::id()));
        std::fs::create_dir_all(&p).unwrap();
        Dir(p)
    }
    fn file(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}
impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn opts() -> MeshOptions {
    MeshOptions::default()
}

/// Loading fails (without panicking), and the message names the file.
fn fails(p: &Path) -> MeshError {
    let e = load(p, &opts()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains(&*p.to_string_lossy()), "{msg}");
    e
}

fn binary_cube(d: &Dir) -> (PathBuf, Vec<u8>) {
    let p = d.0.join("cube.stl");
    write_stl(&p, &cube(DVec3::ZERO, DVec3::new(1., 2., 3.), false)).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    (p, bytes)
}

#[test]
fn binary_round_trip_and_scale() {
    let d = Dir::new("bin");
    let (p, bytes) = binary_cube(&d);
    assert_eq!(bytes.len(), 84 + 50 * 12);
    let m = load(&p, &opts()).unwrap();
    assert_eq!((m.len(), m.vertices.len(), m.report.open_edges), (12, 8, 0));
    assert_eq!(m.report.inconsistent_edges, 0);
    assert_eq!(m.bounds(), (DVec3::ZERO, DVec3::new(1., 2., 3.)));
    let o = MeshOptions {
        scale: 0.001,
        ..opts()
    };
    let m = load(&p, &o).unwrap();
    let (lo, hi) = m.bounds();
    assert_eq!(lo, DVec3::ZERO);
    assert!(
        (hi - DVec3::new(0.001, 0.002, 0.003)).length() < 1e-15,
        "{hi}"
    );
    // The written normals follow the vertex order.
    let nx = f32::from_le_bytes(bytes[84..88].try_into().unwrap());
    let nz = f32::from_le_bytes(bytes[92..96].try_into().unwrap());
    assert_eq!((nx, nz), (0.0, -1.0));
}

#[test]
fn binary_with_solid_header_is_binary() {
    let d = Dir::new("solidbin");
    let (_, mut bytes) = binary_cube(&d);
    let head = b"solid cube exported by some CAD program";
    bytes[..head.len()].copy_from_slice(head);
    let p = d.file("solid.stl", &bytes);
    let m = load(&p, &opts()).unwrap();
    assert_eq!((m.len(), m.report.open_edges), (12, 0));
}

const ASCII: &str = "solid two
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 1 1 0
    endloop
  endfacet

  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 1 0
      vertex 0 1 0
    endloop
  endfacet
endsolid two
";

#[test]
fn ascii_stl_loads() {
    let d = Dir::new("ascii");
    let m = load(&d.file("two.stl", ASCII.as_bytes()), &opts()).unwrap();
    assert_eq!((m.len(), m.vertices.len(), m.report.open_edges), (2, 4, 4));
    assert!((m.area() - 1.0).abs() < 1e-12);
    // "solid" with no name, CRLF line ends.
    let text = ASCII
        .replace("solid two\n", "solid\n")
        .replace('\n', "\r\n");
    let m = load(&d.file("noname.stl", text.as_bytes()), &opts()).unwrap();
    assert_eq!(m.len(), 2);
}

#[test]
fn ascii_stl_error_names_the_line() {
    let d = Dir::new("asciibad");
    let text = ASCII.replace(
        "vertex 1 1 0\n      vertex 0 1 0",
        "vertex 1 1 0\n      vertex 0 one 0",
    );
    let p = d.file("bad.stl", text.as_bytes());
    let e = fails(&p);
    assert!(matches!(e, MeshError::Parse { line: Some(10), .. }), "{e}");
    assert!(e.to_string().contains("facet 1"), "{e}");
    // Cut off in the middle of a facet.
    let cut = &ASCII[..ASCII.find("endloop").unwrap()];
    let e = fails(&d.file("cut.stl", cut.as_bytes()));
    assert!(matches!(e, MeshError::Parse { .. }), "{e}");
}

#[test]
fn obj_quad_is_two_triangles() {
    let d = Dir::new("obj");
    let text = "# a unit square and a triangle\nmtllib missing.mtl\no sq\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n";
    let m = load(&d.file("sq.OBJ", text.as_bytes()), &opts()).unwrap();
    assert_eq!((m.len(), m.vertices.len()), (3, 5));
    assert!((m.area() - 1.5).abs() < 1e-12);
    assert_eq!(m.report.open_edges, 5);
    let e = fails(&d.file("bad.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 9\n"));
    assert!(matches!(e, MeshError::Parse { .. }), "{e}");
    // an index out of range names the face and its line
    for (text, line, said) in [
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n# x\nf 2 3 9\n",
            6,
            "face 2 (1-based, counting `f` lines) refers to vertex 9: the file has 3 vertex",
        ),
        (
            "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 0\no b\nf 1 2 3\n",
            5,
            "face 1 (1-based, counting `f` lines) refers to vertex 0: OBJ indices start at 1",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
            4,
            "face 1 (1-based, counting `f` lines) refers to vertex -4: a relative index",
        ),
    ] {
        let e = fails(&d.file("idx.obj", text.as_bytes()));
        assert!(
            matches!(e, MeshError::Parse { line: Some(l), .. } if l == line),
            "{e}"
        );
        assert!(e.to_string().contains(said), "{e}");
    }
    for text in [
        "v 0 0 0\n# c\nv 1 x 0\nv 1 1 0\nf 1 2 3\n",
        "v 0 0 0\n\nv 1 x 0",
    ] {
        let e = fails(&d.file("bad.obj", text.as_bytes()));
        assert!(matches!(e, MeshError::Parse { line: Some(3), .. }), "{e}");
        assert!(e.to_string().contains("line 3"), "{e}");
    }
}

#[test]
fn bad_files_are_errors_naming_the_path() {
    let d = Dir::new("bad");
    let e = fails(&d.0.join("nope.stl"));
    assert!(matches!(e, MeshError::Io { .. }), "{e}");
    let e = fails(&d.file("empty.stl", b""));
    assert!(matches!(e, MeshError::Empty { .. }), "{e}");
    assert!(e.to_string().contains("empty"), "{e}");
    let e = fails(&d.file("empty.obj", b""));
    assert!(matches!(e, MeshError::Empty { .. }), "{e}");
    // Truncated binary.
    let (_, bytes) = binary_cube(&d);
    let e = fails(&d.file("cut.stl", &bytes[..bytes.len() - 7]));
    assert!(matches!(e, MeshError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("truncated"), "{e}");
    // A header claiming 4 billion triangles.
    let mut huge = vec![0u8; 84 + 50];
    huge[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
    fails(&d.file("huge.stl", &huge));
    // Zero triangles, correctly sized.
    let e = fails(&d.file("zero.stl", &[0u8; 84]));
    assert!(matches!(e, MeshError::NoTriangles { .. }), "{e}");
    // Garbage, under several names; short files too.
    let mut rng = Rng(7);
    for len in [1usize, 5, 83, 84, 85, 1000, 4096] {
        let g: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        for name in ["g.stl", "g.obj", "g.bin", "g"] {
            let _ = load(&d.file(name, &g), &opts());
        }
        let mut g = g;
        g[0] = b'x';
        let e = fails(&d.file("g.stl", &g));
        assert!(matches!(e, MeshError::Parse { .. }), "{len}: {e}");
        let e = fails(&d.file("g.dat", &g));
        assert!(matches!(e, MeshError::UnknownFormat { .. }), "{len}: {e}");
    }
    // "solid" followed by garbage.
    let e = fails(&d.file("sg.stl", b"solid x\n\xff\xfe garbage\n"));
    assert!(matches!(e, MeshError::Parse { .. }), "{e}");
}

#[test]
fn nan_in_binary_names_the_triangle() {
    let d = Dir::new("nan");
    let (_, mut bytes) = binary_cube(&d);
    // Triangle 5, second vertex, y coordinate.
    let at = 84 + 50 * 5 + 12 + 12 + 4;
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let e = fails(&d.file("nan.stl", &bytes));
    assert!(matches!(e, MeshError::NonFinite { triangle: 5, .. }), "{e}");
    assert!(e.to_string().contains("triangle 5"), "{e}");
}

/// Random OBJ-like and STL-like text: errors or meshes, never a panic
/// (`SCREE_FUZZ=200000` for a longer run).
#[test]
fn fuzzed_text_never_panics() {
    let d = Dir::new("fuzz");
    let words = [
        "v",
        "f",
        "vt",
        "vn",
        "o",
        "g",
        "s",
        "usemtl",
        "mtllib",
        "solid",
        "facet",
        "normal",
        "outer",
        "loop",
        "vertex",
        "endloop",
        "endfacet",
        "endsolid",
        "0",
        "1",
        "-1",
        "2",
        "3",
        "1e40",
        "-1e-40",
        "nan",
        "inf",
        "1/2/3",
        "1//2",
        "-2/1",
        "4294967296",
        "0.5",
        "x",
        "#",
        "\\",
        "\t",
    ];
    let mut rng = Rng(11);
    let n: usize = std::env::var("SCREE_FUZZ")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    for i in 0..n {
        let mut text = String::new();
        if i % 2 == 0 {
            text.push_str("solid f\n");
        }
        for _ in 0..rng.next() % 40 {
            for _ in 0..1 + rng.next() % 5 {
                text.push_str(words[(rng.next() % words.len() as u64) as usize]);
                text.push(' ');
            }
            text.push('\n');
        }
        for name in ["f.obj", "f.stl"] {
            let _ = load(&d.file(name, text.as_bytes()), &opts());
        }
    }
}
