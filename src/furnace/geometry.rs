//! The chute trough and other generated furnace meshes.

use glam::DVec3;

/// Cross-section of the chute's trough.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A half circle of diameter `width`.
    Semicircle,
    /// A flat floor `width` wide with side walls `depth` high.
    Rectangle {
        /// Side-wall height (m).
        depth: f64,
    },
}

/// A chute trough.
#[derive(Clone, Debug, PartialEq)]
pub struct Chute {
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Cross-section.
    pub profile: Profile,
    /// Distance from the pivot to the upper end (m).
    pub offset: f64,
    /// Facets across the profile.
    pub segments: usize,
}

impl Chute {
    /// Triangles in the reference pose.
    pub fn triangles(&self) -> Vec<[DVec3; 3]> {
        let n = self.segments.max(2);
        let r = 0.5 * self.width;
        let section: Vec<(f64, f64)> = (0..=n)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / n as f64;
                (-r * a.sin(), r * a.cos())
            })
            .collect();
        let (z0, z1) = (-self.offset, -self.offset - self.length);
        let mut out = Vec::new();
        for w in section.windows(2) {
            let (a, b) = (w[0], w[1]);
            let p = |(x, y): (f64, f64), z| DVec3::new(x, y, z);
            out.push([p(a, z0), p(b, z0), p(b, z1)]);
            out.push([p(a, z0), p(b, z1), p(a, z1)]);
        }
        out
    }

    /// Distance from the trough axis to the floor's lowest line (m).
    pub fn floor_depth(&self) -> f64 {
        match self.profile {
            Profile::Semicircle => 0.5 * self.width,
            Profile::Rectangle { depth } => depth,
        }
    }
}
