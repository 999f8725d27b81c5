//! What the force pass checks of its inputs before the sweeps: the part of
//! what their unchecked reads rest on (`pairs.rs`) that public code can
//! change. O(1) per pass; a broken input panics here, naming it, instead
//! of reading out of bounds.

use crate::neighbor::NeighborList;
use crate::state::Particles;

/// Asserts one entry per particle in every particle array, neighbour lists
/// built for these particles (their pairs index particles below
/// [`NeighborList::build_positions`]'s length), and the lists' pairs,
/// slots and store of matching lengths.
pub(super) fn check(p: &Particles, nl: &NeighborList) {
    let n = p.len();
    let lens = [
        ("x", p.x.len()),
        ("v", p.v.len()),
        ("w", p.w.len()),
        ("f", p.f.len()),
        ("t", p.t.len()),
        ("radius", p.radius.len()),
        ("mass", p.mass.len()),
        ("inertia", p.inertia.len()),
        ("coordination", p.coordination.len()),
        ("material", p.material.len()),
    ];
    for (name, len) in lens {
        assert!(
            len == n,
            "the force pass: particle array `{name}` holds {len} entries for {n} particles"
        );
    }
    let built = nl.build_positions().len();
    assert!(
        built == n,
        "the force pass: the neighbour lists were built for {built} particles, not {n} \
         (build them first)"
    );
    assert!(
        nl.slot.len() == nl.pairs.len()
            && nl.contacts.pairs.pconst.len() == nl.contacts.pairs.hist.len()
            && nl.contacts.walls.len() == nl.walls.len()
            && nl.contacts.meshes.len() == nl.meshes.len(),
        "the force pass: the neighbour list's pairs, slots or contact store differ in length"
    );
}

#[cfg(test)]
mod tests {
    use crate::contact::{ContactLaw, PairCoeffs, Tables};
    use crate::forces::{self, ForcePass, PassOptions, WallLoads};
    use crate::integrate::VelocityAtForce;
    use crate::neighbor::NeighborList;
    use crate::state::Particles;
    use crate::walls::WallSet;
    use glam::DVec3;
    use std::panic::{AssertUnwindSafe, catch_unwind};

    /// Two spheres of radius 1 mm, `gap` (m) apart (negative: overlapping).
    fn two(gap: f64) -> Particles {
        let mut p = Particles::default();
        for (id, x) in [(0, 0.0), (1, 2e-3 + gap)] {
            let x = DVec3::new(x, 0.0, 0.0);
            p.push_sphere(id, x, DVec3::ZERO, DVec3::ZERO, 1e-3, 2500.0);
        }
        p
    }

    fn built(p: &Particles) -> NeighborList {
        let mut nl = NeighborList::new(1e-3);
        nl.build(p, &WallSet::default());
        nl
    }

    /// One force pass over `p` with the lists `nl`; the panic's message if
    /// it panics.
    fn pass(pass: &mut ForcePass, p: &mut Particles, nl: &mut NeighborList) -> Option<String> {
        let c = PairCoeffs::hooke(1e4, 4e3, 0.5);
        let opt = PassOptions {
            team: None,
            batched: true,
            share_min: usize::MAX,
            near_fraction: 0.0,
            near_tuned: false,
            near_moved2: None,
            kick: None,
            drift: None,
            audit: false,
            velocity: VelocityAtForce::HalfStep,
        };
        let loads = WallLoads {
            force: &mut [],
            torque: &mut [],
            model_torque: &mut [],
        };
        let law = ContactLaw::default();
        let tables = Tables::single(&c, &c);
        let step = (1e-6, DVec3::ZERO);
        let walls = WallSet::default();
        let run = || forces::compute(pass, law, &tables, step, opt, p, nl, &walls, loads);
        let e = catch_unwind(AssertUnwindSafe(run)).err()?;
        let s = e.downcast_ref::<String>().cloned();
        Some(s.unwrap_or_else(|| e.downcast_ref::<&str>().unwrap_or(&"?").to_string()))
    }

    #[test]
    fn consistent_inputs_give_the_contact() {
        let mut p = two(-1e-5);
        let mut nl = built(&p);
        assert_eq!(pass(&mut ForcePass::default(), &mut p, &mut nl), None);
        assert!(p.f[0].x < 0.0 && p.f[1].x > 0.0, "{:?}", p.f);
    }

    #[test]
    fn a_short_particle_array_panics_naming_it() {
        let mut p = two(-1e-5);
        let mut nl = built(&p);
        p.radius.pop();
        let e = pass(&mut ForcePass::default(), &mut p, &mut nl).expect("a panic");
        assert!(
            e.contains("particle array `radius` holds 1 entries for 2 particles"),
            "{e}"
        );
    }

    #[test]
    fn lists_of_fewer_particles_are_built_anew() {
        let mut p = two(-1e-5);
        let mut nl = built(&p);
        // a third sphere touching the second, which the lists do not hold
        let x = DVec3::new(4e-3 - 2e-5, 0.0, 0.0);
        p.push_sphere(2, x, DVec3::ZERO, DVec3::ZERO, 1e-3, 2500.0);
        assert_eq!(pass(&mut ForcePass::default(), &mut p, &mut nl), None);
        assert_eq!(nl.len(), 3);
        assert!(p.f[2].x > 0.0, "the new sphere's contact: {:?}", p.f);
    }

    #[test]
    fn a_pair_without_a_slot_panics() {
        let mut p = two(-1e-5);
        let mut nl = built(&p);
        nl.pairs.push([u32::MAX, 0]);
        let e = pass(&mut ForcePass::default(), &mut p, &mut nl).expect("a panic");
        assert!(
            e.contains("pairs, slots or contact store differ in length"),
            "{e}"
        );
    }

    #[test]
    fn a_pass_given_another_list_partitions_it() {
        let (mut p, mut apart) = (two(-1e-5), two(1e-2));
        let (mut nl, mut other) = (built(&p), built(&apart));
        assert_eq!((nl.pairs.len(), other.pairs.len()), (1, 0));
        let mut fp = ForcePass::default();
        assert_eq!(pass(&mut fp, &mut p, &mut nl), None);
        // the same build count, another list: its own partition, no contact
        assert_eq!(nl.builds(), other.builds());
        assert_eq!(pass(&mut fp, &mut apart, &mut other), None);
        assert_eq!(apart.f, vec![DVec3::ZERO; 2]);
        // and back: the first list's contact again
        assert_eq!(pass(&mut fp, &mut p, &mut nl), None);
        assert!(p.f[0].x < 0.0 && p.f[1].x > 0.0, "{:?}", p.f);
    }
}
