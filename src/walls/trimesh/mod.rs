//! Mesh walls: a rigid wall surface given as a triangle mesh (STL or OBJ).
//!
//! Everything here is in the mesh's reference ("body") frame, in f64 and SI
//! metres. The simulator moves a particle centre into this frame, asks
//! [`TriMesh::near`] for the candidate triangles and [`TriMesh::contacts`] for
//! the sphere's contacts with the *surface*.
//!
//! # Why contacts with the surface, not with triangles
//!
//! A sphere resting on a flat floor that happens to be tessellated touches
//! every triangle around its foot point: two along a shared edge, six around a
//! shared vertex. Summing one contact per triangle would double or sextuple the
//! force. Instead, for each triangle we find its closest point to the centre and
//! classify it as lying in the face interior, on an edge or at a vertex
//! ([`Feature`]). A feature is a contact only where the distance is a *local
//! minimum over the surface*: a face interior point always is; an edge point is
//! one only when every triangle sharing the edge finds its closest point on that
//! edge (otherwise some neighbouring face comes closer); likewise for a vertex
//! and all the triangles around it.
//!
//! On a flat tessellation exactly one feature passes, whatever the
//! triangulation: the distance from the centre to the plane's points has a
//! single minimum, the foot point, which lies in exactly one feature (a face
//! interior, an edge interior or a vertex). Every triangle containing the foot
//! point finds it as its closest point, so that feature passes, with the plane's
//! distance. Any other triangle's closest point lies on its boundary, on an edge
//! or vertex it shares with a triangle nearer the foot point, which does not
//! report that feature; so it fails. At a concave crease two faces pass (two
//! contacts, as for two planes); at a convex ridge only the edge passes (one
//! contact, at the distance to the ridge line); at a convex corner only the
//! vertex. Orientation plays no part, so inconsistently oriented meshes and
//! contacts from either side of a sheet work alike.
//!
//! Closest points within a small snap distance (`1e-9` of the longest edge)
//! of a vertex or edge are classified as that vertex or edge, so that
//! round-off cannot make two triangles disagree about a shared feature.
//!
//! # Why merge
//!
//! A finely tessellated curved or slightly creased surface can give several
//! accepted contacts whose normals differ by a fraction of a degree (a sphere in
//! a shallow valley). Physically that is one contact; counting it twice doubles
//! the stiffness. Contacts whose normals are within `smooth_angle` of a deeper
//! kept contact are therefore dropped (merged into the deeper one).

mod clean;
mod closest;
mod contacts;
mod grid;
mod pieces;
mod read;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_clean;
#[cfg(test)]
mod tests_io;
#[cfg(test)]
mod tests_sphere;

use glam::{DQuat, DVec3};
use std::path::PathBuf;

pub use clean::from_triangles;
pub use read::{load, write_stl};

use grid::Grid;

/// How a mesh file is placed in the body frame, and the contact merge angle.
///
/// A file point `p` becomes `rotate * (scale * p) + translate` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// File units to metres, applied first (e.g. 0.001 for a file in mm).
    pub scale: f64,
    /// Then this rotation about the origin (normalised on use).
    pub rotate: DQuat,
    /// Then this translation (m).
    pub translate: DVec3,
    /// Contacts whose normals differ by less than this angle (rad) are one
    /// contact: the shallower ones are dropped. Default 5 degrees.
    pub smooth_angle: f64,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            scale: 1.0,
            rotate: DQuat::IDENTITY,
            translate: DVec3::ZERO,
            smooth_angle: 5f64.to_radians(),
        }
    }
}

/// Why a mesh could not be read or built. Every message names the file (or
/// `<triangles>` for [`from_triangles`]) and what is wrong with it.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("mesh file {}: cannot read: {source}", path.display())]
    Io {
        /// The mesh file.
        path: PathBuf,
        /// The read error.
        #[source]
        source: std::io::Error,
    },
    #[error("mesh file {}: the file is empty", path.display())]
    /// The file holds no bytes.
    Empty {
        /// The mesh file.
        path: PathBuf,
    },
    #[error("mesh file {}: unknown format: {why}", path.display())]
    /// The file is not a readable STL or OBJ file.
    UnknownFormat {
        /// The mesh file.
        path: PathBuf,
        /// What was expected and what the file looks like.
        why: String,
    },
    /// The file's contents do not parse in its format.
    #[error("mesh file {}: parse error{}: {message}", path.display(), line.map(|l| format!(" at line {l}")).unwrap_or_default())]
    Parse {
        /// The mesh file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What does not parse.
        message: String,
    },
    #[error("mesh {}: triangle {triangle} (0-based, in input order) has a non-finite coordinate", path.display())]
    /// A vertex coordinate is NaN or infinite.
    NonFinite {
        /// The mesh file.
        path: PathBuf,
        /// The triangle holding it (0-based, in input order).
        triangle: usize,
    },
    /// No triangle is left after cleaning (or none was read).
    #[error("mesh {}: {}", path.display(), no_triangles(*read, *degenerate, *duplicate))]
    NoTriangles {
        /// The mesh file.
        path: PathBuf,
        /// Triangles in the input.
        read: usize,
        /// Of them, dropped as degenerate.
        degenerate: usize,
        /// Of them, dropped as duplicates.
        duplicate: usize,
    },
    #[error("mesh {}: bad options: {why}", path.display())]
    /// The mesh options are invalid.
    BadOptions {
        /// The mesh file.
        path: PathBuf,
        /// Which option and why.
        why: String,
    },
}

fn no_triangles(read: usize, degenerate: usize, duplicate: usize) -> String {
    if read == 0 {
        "contains no triangles".to_string()
    } else {
        format!(
            "no triangles left after cleaning ({read} read, {degenerate} degenerate, {duplicate} duplicate)"
        )
    }
}

/// What cleaning found and did. Lengths in m, area in m^2.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct MeshReport {
    /// Triangles in the input.
    pub triangles_read: usize,
    /// Dropped: two corners merged, or thinner than the merge tolerance.
    pub degenerate_dropped: usize,
    /// Dropped: same vertex set as an earlier triangle (either orientation).
    pub duplicate_dropped: usize,
    /// Input corners mapped onto an earlier vertex (exact copies included): a
    /// triangle soup of a closed cube (36 corners, 8 vertices) reports 28.
    pub vertices_merged: usize,
    /// Edges used by one triangle only (a hole or the rim of an open surface).
    pub open_edges: usize,
    /// Edges used by more than two triangles.
    pub nonmanifold_edges: usize,
    /// Shared edges whose two triangles traverse it in the same direction
    /// (their normals disagree). Harmless for contacts, which ignore orientation.
    pub inconsistent_edges: usize,
    /// Total area after cleaning (m^2).
    pub area: f64,
    /// Bounding box corners after cleaning (m).
    pub min: DVec3,
    /// Highest corner of the bounding box (m).
    pub max: DVec3,
    /// Pieces far from the rest (a stray triangle), if any.
    pub far: Option<FarPieces>,
}

/// The pieces of a mesh (triangles joined through shared vertices) whose
/// bounding box lies farther from the main piece's (the one with the most
/// triangles) than 100 times the larger of the two boxes' diagonals.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct FarPieces {
    /// How many such pieces, and their triangles.
    pub pieces: usize,
    /// Triangles in them.
    pub triangles: usize,
    /// The first of their triangles (0-based, in input order).
    pub first_triangle: usize,
    /// The smallest gap between such a piece's box and the main piece's (m).
    pub gap: f64,
    /// The main piece's largest extent (m).
    pub main_extent: f64,
}

/// Which part of the surface a contact point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Feature {
    /// Interior of a triangle (triangle index).
    Face(u32),
    /// An edge (edge id, see [`TriMesh::edge`]).
    Edge(u32),
    /// A vertex (index into [`TriMesh::vertices`]).
    Vertex(u32),
}

/// One sphere-surface contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshHit {
    /// Unit normal from the sphere centre towards the surface point. For a
    /// centre on the surface (within the snap distance), the triangle's unit
    /// normal towards the surface from the centre's side; exactly on it, minus
    /// the triangle's normal (see [`TriMesh::contacts`]).
    pub n: DVec3,
    /// Radius minus distance (m), > 0.
    pub overlap: f64,
    /// The closest surface point (m).
    pub p: DVec3,
    /// The part of the surface the point lies on.
    pub feature: Feature,
}

/// One triangle's closest point to a sphere centre, before the local-minimum test.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Candidate {
    pub feature: Feature,
    pub tri: u32,
    pub q: DVec3,
    pub dist: f64,
}

/// Reusable buffers for [`TriMesh::contacts`]; keep one per thread so the hot
/// path allocates nothing once they have grown.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    pub(crate) cands: Vec<Candidate>,
}

/// A cleaned triangle mesh with its topology and a uniform grid for queries.
#[derive(Clone, Debug)]
pub struct TriMesh {
    /// Vertex positions in the body frame (m), merged and compacted.
    pub vertices: Vec<DVec3>,
    /// Triangles as vertex indices, in input order less the dropped ones.
    pub triangles: Vec<[u32; 3]>,
    /// What cleaning found.
    pub report: MeshReport,
    /// Edge ids of triangle edges (v0,v1), (v1,v2), (v2,v0).
    pub(crate) tri_edges: Vec<[u32; 3]>,
    /// Edge endpoints (sorted vertex pair).
    pub(crate) edges: Vec<[u32; 2]>,
    /// Triangles per edge.
    pub(crate) edge_valence: Vec<u32>,
    /// Triangles per vertex.
    pub(crate) vertex_valence: Vec<u32>,
    /// Unit normal per triangle, from the vertex order.
    pub(crate) normals: Vec<DVec3>,
    /// `n . a` of each triangle's plane (m), for the plane-distance reject.
    pub(crate) offsets: Vec<f64>,
    /// Smallest height of each triangle (m), `2 A / longest edge`.
    pub(crate) min_height: Vec<f64>,
    /// Per triangle, each edge's in-plane inward unit normal and offset
    /// `[m, m . a]`: a point `s = m . a - m . x` outside an edge is at
    /// least `sqrt(d^2 + s^2)` from the triangle (`d` its plane distance).
    pub(crate) edge_planes: Vec<[[f64; 4]; 3]>,
    pub(crate) grid: Grid,
    /// Snap distance (m): closest points this near a vertex or edge are on it.
    pub(crate) snap: f64,
    /// Cosine of `smooth_angle`.
    pub(crate) cos_smooth: f64,
    pub(crate) sphere: (DVec3, f64),
}

impl TriMesh {
    /// Triangles after cleaning.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Never true for a mesh that was built successfully.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Minimum and maximum corner of the bounding box (m).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.report.min, self.report.max)
    }

    /// Centre (m) and radius (m) of a sphere containing every vertex: the box
    /// centre and the largest vertex distance from it.
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        self.sphere
    }

    /// Total surface area (m^2).
    pub fn area(&self) -> f64 {
        self.report.area
    }

    /// Corner positions of triangle `t` (m).
    pub fn triangle(&self, t: u32) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t as usize];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Unit normal of triangle `t` from its vertex order (right-hand rule).
    pub fn normal(&self, t: u32) -> DVec3 {
        self.normals[t as usize]
    }

    /// Number of distinct edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The two vertex indices (ascending) of edge `e`, as in [`Feature::Edge`].
    pub fn edge(&self, e: u32) -> [u32; 2] {
        self.edges[e as usize]
    }

    /// Snap distance (m) used to classify closest points.
    pub fn snap(&self) -> f64 {
        self.snap
    }

    /// Heap bytes held (by capacity), for memory reports.
    pub fn bytes(&self) -> usize {
        fn cap<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        cap(&self.vertices)
            + cap(&self.triangles)
            + cap(&self.tri_edges)
            + cap(&self.edges)
            + cap(&self.edge_valence)
            + cap(&self.offsets)
            + cap(&self.min_height)
            + cap(&self.edge_planes)
            + cap(&self.vertex_valence)
            + cap(&self.normals)
            + self.grid.bytes()
    }
}
