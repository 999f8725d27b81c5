//! The particle-pair contacts of a simulation as plain data, for
//! post-processing (the Python module's `Simulation.contacts`).
//!
//! The force pass keeps no per-contact forces, only each contact's
//! [`crate::contact::History`]; what is given here follows from the
//! current positions and those histories without evaluating the law
//! (which would advance the histories): the overlap, the normal, and the
//! springs' force, normal elastic (eq. 2) plus the tangential spring
//! `-k_t s` (eq. 1, its Coulomb truncation already in `s`), both of the
//! law's normal model ([`crate::contact::NormalModel::spring`]). The dashpots
//! are left out: they need the half-step velocities of the force pass.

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
        let p = &self.state.particles;
        let mut out = Vec::new();
        for (pr, &slot) in self.state.nl.pairs.iter().zip(&self.state.nl.slot) {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            // the pair's own materials' coefficients
            let t = self
                .tables
                .pp_at(self.tables.pp_index(p.material[a], p.material[b]));
            let branch = p.x[b] - p.x[a];
            let dist = branch.length();
            let d = p.radius[a] + p.radius[b] - dist;
            if d <= 0.0 || dist == 0.0 {
                continue;
            }
            let n = branch / dist;
            let r_eff = p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]);
            let spring = self.law.normal.spring(&t.0.k, d, r_eff);
            let s = if slot == NO_SLOT {
                DVec3::ZERO
            } else {
                self.state.nl.contacts.pairs.hist[slot as usize].s
            };
            out.push(PairContact {
                ids: [p.id[a], p.id[b]],
                overlap: d,
                normal: n,
                force: -spring.fn_el * n - spring.k_tan * s,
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
    use crate::contact::{ContactLaw, NormalModel, PairCoeffs};
    use crate::sim::SimParams;
    use crate::state::Particles;
    use crate::walls::WallSet;

    /// Three spheres on the x axis: 1 and 2 overlap by 0.1 mm, 0 is apart;
    /// 1 moves at `vy` (m/s) along y and spins at `w` (rad/s).
    fn pair(vy: f64, w: DVec3, law: ContactLaw, c: PairCoeffs) -> Simulation {
        let mut p = Particles::default();
        let r = 0.001;
        for (id, x) in [(2u32, 0.0), (1, 2.0 * r - 1e-4), (0, 0.01)] {
            let (v, w) = match id {
                1 => (DVec3::new(0.0, vy, 0.0), w),
                _ => (DVec3::ZERO, DVec3::ZERO),
            };
            p.push_sphere(id, DVec3::new(x, 0.0, 0.0), v, w, r, 2500.0);
        }
        let params = SimParams {
            gravity: DVec3::ZERO,
            ..SimParams::default()
        };
        Simulation::new(params, law, c, c, p, WallSet::default())
    }

    /// [`pair`] under the paper's law.
    fn row(vy: f64) -> Simulation {
        let c = PairCoeffs {
            mu_s: 0.5,
            ..PairCoeffs::hooke(1.0e4, 4.0e3, 0.5)
        };
        pair(vy, DVec3::ZERO, ContactLaw::default(), c)
    }

    /// [`pair`] under the Hertz law with rolling and twisting springs.
    fn hertz_pair(vy: f64, w: DVec3) -> (Simulation, ContactLaw) {
        let law = ContactLaw {
            normal: NormalModel::Hertz,
            ..ContactLaw::default()
        };
        let c = PairCoeffs {
            mu_s: 0.5,
            mu_r: 0.1,
            mu_t: 0.1,
            eta_r: 0.3,
            ..PairCoeffs::hertz(5.0e6, 2.0e6, 0.5)
        };
        (pair(vy, w, law, c), law)
    }

    /// `Simulation::spring_energy` is the law's stored energy: for the pair
    /// with a fresh history, the Hertz normal spring's `8/15 E* sqrt(R*)
    /// d^(5/2)`; after steps of sliding and spinning, the sum over the
    /// contacts of [`ContactLaw::stored_energy`] of their kept histories, to
    /// the bit, with every spring holding some of it.
    #[test]
    fn spring_energy_is_what_the_law_stores() {
        let (sim, _) = hertz_pair(0.0, DVec3::ZERO);
        let (r_eff, d): (f64, f64) = (0.0005, 1e-4);
        let want = 8.0 / 15.0 * 5.0e6 * f64::sqrt(r_eff) * d.powf(2.5);
        let e = sim.spring_energy();
        assert!((e - want).abs() < 1e-9 * want, "{e} against {want}");

        let (mut sim, law) = hertz_pair(0.01, DVec3::new(3.0, 0.0, 5.0));
        for _ in 0..5 {
            sim.step();
        }
        let mut by_law = crate::contact::StoredEnergy::default();
        let mut sum = 0.0;
        sim.for_each_contact(|c| {
            let e = law.stored_energy(&c.table.k, &c.hist, c.r_eff, c.overlap);
            sum += e.total();
            by_law.sliding += e.sliding;
            by_law.rolling += e.rolling;
            by_law.twisting += e.twisting;
        });
        assert_eq!(sim.spring_energy(), sum);
        assert!(by_law.sliding > 0.0 && by_law.rolling > 0.0 && by_law.twisting > 0.0);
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
        let k1 = sim.state.particles.id.iter().position(|&i| i == 1).unwrap();
        assert!((sim.state.particles.f[k1] - c.force).length() < 1e-12);

        // a sliding contact stretches the tangential spring against its motion
        sim = row(0.01);
        sim.step();
        let c = sim.pair_contacts()[0];
        assert!(c.force.y < 0.0, "{:?}", c.force);
        assert!(c.force.y.abs() <= 0.5 * c.force.x.abs() * (1.0 + 1e-12));
    }
}
