//! A mesh wall's triangles, shared between copies of the wall set, in
//! their pose: the [`Shape::Mesh`] of a `kind = "mesh"` wall.

use super::trimesh::TriMesh;
use super::{Mesh, Shape};
use glam::{DQuat, DVec3};
use std::sync::Arc;

/// A mesh wall's triangles and where they are: `x -> q x + t` from the
/// mesh's reference frame, and the reference ball that holds them. The
/// triangles are shared (cloning the shape to move it copies no triangle).
#[derive(Clone, Debug)]
pub struct MeshShape {
    /// The triangles, in the mesh's reference frame.
    pub mesh: Arc<TriMesh>,
    /// Rotation from the reference frame to the world.
    pub q: DQuat,
    /// Translation (m) from the reference frame to the world.
    pub t: DVec3,
    /// Centre (m, reference frame) of a ball holding the mesh.
    pub center: DVec3,
    /// Radius (m) of that ball.
    pub radius: f64,
}

impl PartialEq for MeshShape {
    /// The same triangles (the same shared mesh) in the same pose.
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.mesh, &o.mesh)
            && (self.q, self.t, self.center, self.radius) == (o.q, o.t, o.center, o.radius)
    }
}

impl MeshShape {
    /// The reference-frame point at the world point `x`.
    #[inline]
    pub fn to_mesh(&self, x: DVec3) -> DVec3 {
        self.q.inverse() * (x - self.t)
    }

    /// The world point at the reference-frame point `x`.
    #[inline]
    pub fn to_world(&self, x: DVec3) -> DVec3 {
        self.q * x + self.t
    }
}

/// A mesh wall's triangles, shared between copies of the wall set, with
/// a digest of their coordinates (a checkpoint resumes only on the same
/// mesh).
#[derive(Clone, Debug)]
pub struct MeshData {
    /// The triangles, in the mesh's reference frame (shared with its shape).
    pub mesh: Arc<TriMesh>,
    /// CRC-32 of the vertices' and triangles' bytes.
    pub digest: u32,
    /// The file it was read from, for messages.
    pub source: String,
}

impl MeshData {
    /// The mesh read from `source`, with its digest.
    pub fn new(mesh: TriMesh, source: String) -> Self {
        let mut h = crc32fast::Hasher::new();
        for v in &mesh.vertices {
            for c in v.to_array() {
                h.update(&c.to_le_bytes());
            }
        }
        for t in &mesh.triangles {
            for i in t {
                h.update(&i.to_le_bytes());
            }
        }
        MeshData {
            digest: h.finalize(),
            mesh: Arc::new(mesh),
            source,
        }
    }

    /// The shape of this mesh at rest.
    pub fn shape(&self) -> Shape {
        let (center, radius) = self.mesh.bounding_sphere();
        Shape::Mesh(MeshShape {
            mesh: Arc::clone(&self.mesh),
            q: DQuat::IDENTITY,
            t: DVec3::ZERO,
            center,
            radius,
        })
    }
}

impl PartialEq for MeshData {
    fn eq(&self, o: &Self) -> bool {
        self.digest == o.digest && self.mesh.len() == o.mesh.len()
    }
}

impl MeshShape {
    /// The triangles in this pose, for display.
    pub fn triangles(&self) -> Mesh {
        let mesh = &self.mesh;
        Mesh {
            points: mesh.vertices.iter().map(|&v| self.to_world(v)).collect(),
            polys: mesh.triangles.iter().map(|t| t.to_vec()).collect(),
        }
    }
}
