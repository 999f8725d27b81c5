//! The particle-pair contacts of a simulation as plain data, for
//! post-processing (the Python module's `Simulation.contacts`).
//!
//! The force pass keeps no per-contact forces, only each contact's
//! [`crate::contact::History`]; what is given here follows from the
//! current positions and those histories without evaluating the law
//! (which would advance the histories): the overlap, the normal, and the
//! springs' force, normal elastic (eq. 2) plus the tangential spring
//! `-k_t s` (eq. 1, its Coulomb truncation already in `s`). The dashpots
//! are left out: they need the half-step velocities of the force pass.

use crate::contact::NormalModel;
use crate::neighbor::NO_SLOT;
use crate::sim::Simulation;
use glam::DVec3;

/// One particle pair in contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairContact {
    /// Global ids, the lower first (body i).
    pub ids: [u32; 2],
    /// Overlap (m), positive.
    pub overlap: f64,
    /// Unit normal from i to j.
    pub normal: DVec3,
    /// The springs' force on i (N): `-F_n n - k_t s`; j receives the opposite.
    pub force: DVec3,
}

impl Simulation {
    /// The listed particle pairs that overlap at the current positions,
    /// by their ids (the lower first, then the higher).
    pub fn pair_contacts(&self) -> Vec<PairContact> {
        let p = &self.particles;
        let mut out = Vec::new();
        for (pr, &slot) in self.nl.pairs.iter().zip(&self.nl.slot) {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            // the pair's own materials' coefficients
            let c = self.tables.pp(p.material[a], p.material[b]);
            let branch = p.x[b] - p.x[a];
            let dist = branch.length();
            let d = p.radius[a] + p.radius[b] - dist;
            if d <= 0.0 || dist == 0.0 {
                continue;
            }
            let n = branch / dist;
            let r_eff = p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]);
            let (f_n, k_tan) = match self.law.normal {
                NormalModel::Hooke => (c.kn * d, c.ks),
                NormalModel::Hertz => {
                    let a = (r_eff * d).sqrt();
                    (4.0 / 3.0 * c.e_star * a * d, 8.0 * c.g_star * a)
                }
            };
            let s = if slot == NO_SLOT {
                DVec3::ZERO
            } else {
                self.nl.contacts.pairs.hist[slot as usize].s
            };
            out.push(PairContact {
                ids: [p.id[a], p.id[b]],
                overlap: d,
                normal: n,
                force: -f_n * n - k_tan * s,
            });
        }
        // appended pairs follow the build's (`NeighborList::pairs`)
        out.sort_unstable_by_key(|c| c.ids);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{ContactLaw, PairCoeffs};
    use crate::sim::SimParams;
    use crate::state::Particles;
    use crate::walls::WallSet;

    /// Three spheres on the x axis: 1 and 2 overlap by 0.1 mm, 0 is apart.
    fn row(vy: f64) -> Simulation {
        let mut p = Particles::default();
        let r = 0.001;
        for (id, x) in [(2u32, 0.0), (1, 2.0 * r - 1e-4), (0, 0.01)] {
            let v = DVec3::new(0.0, if id == 1 { vy } else { 0.0 }, 0.0);
            p.push_sphere(id, DVec3::new(x, 0.0, 0.0), v, DVec3::ZERO, r, 2500.0);
        }
        let params = SimParams {
            gravity: DVec3::ZERO,
            ..SimParams::default()
        };
        let c = PairCoeffs {
            mu_s: 0.5,
            ..PairCoeffs::hooke(1.0e4, 4.0e3, 0.5)
        };
        let law = ContactLaw::default();
        Simulation::new(params, law, c, c, p, WallSet::default())
    }

    #[test]
    fn the_overlapping_pair_with_its_spring_force() {
        let mut sim = row(0.0);
        let cs = sim.pair_contacts();
        assert_eq!(cs.len(), 1);
        let c = cs[0];
        assert_eq!(c.ids, [1, 2]);
        assert!((c.overlap - 1e-4).abs() < 1e-12);
        // from 1 (at x = 1.9 mm) to 2 (at 0)
        assert_eq!(c.normal, DVec3::new(-1.0, 0.0, 0.0));
        // kn d pushing 1 away from 2, no tangential spring yet
        assert!((c.force - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-9);
        // what the force pass put on the particle at rest (no dashpot
        // force), to rounding
        let k1 = sim.particles.id.iter().position(|&i| i == 1).unwrap();
        assert!((sim.particles.f[k1] - c.force).length() < 1e-12);

        // a sliding contact stretches the tangential spring against its motion
        sim = row(0.01);
        sim.step();
        let c = sim.pair_contacts()[0];
        assert!(c.force.y < 0.0, "{:?}", c.force);
        assert!(c.force.y.abs() <= 0.5 * c.force.x.abs() * (1.0 + 1e-12));
    }
}
