//! One outflow: particles whose centre is inside it leave the run.

use crate::insert::Region;
use glam::DVec3;

/// Where particles are deleted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drain {
    /// Centre inside the region.
    Region(Region),
    /// Centre behind the plane through `point`, against the unit `normal`.
    Below {
        /// A point on the plane (m).
        point: DVec3,
        /// Unit normal, pointing away from the deleting side.
        normal: DVec3,
    },
}

/// An outflow as the scenario defines it.
#[derive(Clone, Debug, PartialEq)]
pub struct Outflow {
    /// The outflow's name, unique among the outflows.
    pub name: String,
    /// Where it deletes particles.
    pub drain: Drain,
    /// The orifice it drains (m), for the Beverloo comparison.
    pub orifice_diameter: Option<f64>,
}

impl Outflow {
    /// True if a particle centred at `x` is to be deleted.
    #[inline]
    pub fn takes(&self, x: DVec3) -> bool {
        match self.drain {
            Drain::Below { point, normal } => (x - point).dot(normal) < 0.0,
            Drain::Region(Region::Box { min, max }) => x.cmpge(min).all() && x.cmple(max).all(),
            Drain::Region(Region::Cylinder {
                center,
                axis,
                radius,
                half_length,
            }) => {
                let d = x - center;
                let a = d.dot(axis);
                a.abs() <= half_length && (d - axis * a).length_squared() <= radius * radius
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drains_test_the_centre() {
        let below = Outflow {
            name: "out".into(),
            drain: Drain::Below {
                point: DVec3::new(0.0, 0.0, -1.0),
                normal: DVec3::Z,
            },
            orifice_diameter: None,
        };
        assert!(below.takes(DVec3::new(5.0, 3.0, -1.0001)));
        assert!(!below.takes(DVec3::new(5.0, 3.0, -0.9999)));
        let cyl = Outflow {
            drain: Drain::Region(Region::Cylinder {
                center: DVec3::ZERO,
                axis: DVec3::X,
                radius: 0.1,
                half_length: 0.5,
            }),
            ..below
        };
        assert!(cyl.takes(DVec3::new(0.49, 0.0, 0.099)));
        assert!(!cyl.takes(DVec3::new(0.51, 0.0, 0.0)));
        assert!(!cyl.takes(DVec3::new(0.0, 0.08, 0.08)));
    }
}
