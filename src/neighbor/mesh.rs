//! Particle-mesh candidates: per particle and mesh surface, the triangles
//! within reach at the last list build and the surface's contacts with
//! their histories.
//!
//! A contact with a mesh belongs to the surface, not to a triangle: a
//! candidate keeps up to [`MESH_SLOTS`] contacts, each with its normal in
//! the mesh's own frame, and a step's contacts take over the histories of
//! the previous step's by nearest normal ([`MeshSlots::assign`]). A
//! sphere rolling across an internal edge keeps its springs whichever
//! triangle, edge or vertex its contact point lies on, and the histories
//! are keyed by `(particle id, surface, slot)`, so they survive list
//! rebuilds, re-ordering and checkpoints.

use crate::contact::History;
use crate::contact::history::wall_key;
use glam::DVec3;

/// Contacts one particle can keep with one mesh surface (a sphere in the
/// corner of a box touches three faces); more are evaluated without
/// history and counted ([`crate::sim::Simulation::mesh_overflow`]).
pub const MESH_SLOTS: usize = 4;

/// Two normals closer than this angle's cosine (60 degrees) may be the
/// same contact on consecutive steps; the nearest pair is matched first.
const MATCH_COS: f64 = 0.5;

/// One kept contact: its normal in the mesh frame and its history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshSlot {
    /// Unit normal from the sphere towards the surface, in the mesh frame.
    pub n: DVec3,
    /// The contact's history (tangential, rolling and twisting springs).
    pub hist: History,
}

/// A particle near a mesh surface. Its contacts' histories are in a
/// parallel list of the store ([`MeshSlots`], `ContactStore::meshes`), read only
/// when it touches or holds a history: a step walks the small candidates.
#[derive(Clone, Copy, Debug)]
pub struct MeshCandidate {
    /// Storage index of the particle.
    pub particle: u32,
    /// Global id of the particle (the history key).
    pub id: u32,
    /// Index into `WallSet::meshes`.
    pub surface: u32,
    /// Start of the candidate's triangles in `NeighborList::mesh_tris`.
    pub tri_start: u32,
    /// Number of the candidate's triangles there.
    pub tri_len: u32,
    /// Bit `s` set if slot `s` of its [`MeshSlots`] holds a started history.
    pub live: u8,
}

/// The kept contacts of one [`MeshCandidate`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshSlots(pub [MeshSlot; MESH_SLOTS]);

/// A mesh contact history as saved: key ([`wall_key`] of particle id and
/// surface), slot, normal in the mesh frame, history.
pub type MeshHistory = (u64, u8, [f64; 3], History);

impl MeshCandidate {
    /// The key of this candidate's histories.
    pub fn key(&self) -> u64 {
        wall_key(self.id, self.surface)
    }
}

impl MeshSlots {
    /// The [`MeshCandidate::live`] mask of these slots.
    pub fn live(&self) -> u8 {
        (self.0.iter().enumerate())
            .filter(|(_, s)| s.hist.started)
            .fold(0, |m, (k, _)| m | 1 << k)
    }

    /// Matches this step's contacts (unit normals `n` in the mesh frame)
    /// to the kept slots: the closest pair of a started slot and a contact
    /// first, while their normals are within 60 degrees; then each
    /// remaining contact takes the first free slot. Returns per contact its
    /// slot, or `None` if no slot is left, and forgets (through `forget`,
    /// then resets) every started slot that no contact took. `live` is
    /// [`Self::live`]: with one started slot and one contact near it (the
    /// common case), that is the answer without the search.
    pub fn assign(
        &mut self,
        n: &[DVec3],
        out: &mut [Option<usize>],
        live: u8,
        mut forget: impl FnMut(&History),
    ) {
        let out = &mut out[..n.len()];
        out.fill(None);
        if let ([n0], 1) = (n, live.count_ones()) {
            let s = live.trailing_zeros() as usize;
            if self.0[s].n.dot(*n0) > MATCH_COS {
                out[0] = Some(s);
                return;
            }
        }
        let mut taken = [false; MESH_SLOTS];
        loop {
            let mut best: Option<(f64, usize, usize)> = None;
            for (s, slot) in self.0.iter().enumerate() {
                if taken[s] || !slot.hist.started {
                    continue;
                }
                for (c, nc) in n.iter().enumerate() {
                    let d = slot.n.dot(*nc);
                    if out[c].is_none() && d > MATCH_COS && best.is_none_or(|b| d > b.0) {
                        best = Some((d, s, c));
                    }
                }
            }
            let Some((_, s, c)) = best else { break };
            taken[s] = true;
            out[c] = Some(s);
        }
        for (s, slot) in self.0.iter_mut().enumerate() {
            if !taken[s] && slot.hist.started {
                forget(&slot.hist);
                *slot = MeshSlot::default();
            }
        }
        for (c, o) in out.iter_mut().enumerate() {
            if o.is_none()
                && let Some(s) = (0..MESH_SLOTS).find(|&s| !taken[s])
            {
                taken[s] = true;
                *o = Some(s);
                self.0[s] = MeshSlot {
                    n: n[c],
                    hist: History::default(),
                };
            }
        }
    }

    /// Forgets every slot (through `forget`): the particle left the
    /// surface's reach, or the surface was removed.
    pub fn forget_all(&mut self, mut forget: impl FnMut(&History)) {
        for slot in &mut self.0 {
            if slot.hist.started {
                forget(&slot.hist);
                *slot = MeshSlot::default();
            }
        }
    }

    /// The started slots as saved, under `key` ([`MeshCandidate::key`]).
    pub fn histories(&self, key: u64, out: &mut Vec<MeshHistory>) {
        for (s, slot) in self.0.iter().enumerate() {
            if slot.hist.started {
                out.push((key, s as u8, slot.n.to_array(), slot.hist));
            }
        }
    }
}

/// The slots saved under `key` in `old` (sorted by key and slot).
pub fn slots_of(old: &[MeshHistory], key: u64) -> MeshSlots {
    let mut slots = MeshSlots::default();
    let from = old.partition_point(|e| e.0 < key);
    for e in old[from..].iter().take_while(|e| e.0 == key) {
        if let Some(s) = slots.0.get_mut(e.1 as usize) {
            *s = MeshSlot {
                n: DVec3::from_array(e.2),
                hist: e.3,
            };
        }
    }
    slots
}

#[cfg(test)]
mod tests {
    use super::*;

    fn started() -> History {
        History {
            started: true,
            twist: 1.0,
            ..Default::default()
        }
    }

    fn cand() -> MeshSlots {
        MeshSlots::default()
    }

    /// Contacts keep the slot whose normal is nearest, new ones take free
    /// slots, and a slot no contact takes is forgotten.
    #[test]
    fn contacts_take_over_the_nearest_history() {
        let mut c = cand();
        c.0[0] = MeshSlot {
            n: -DVec3::Z,
            hist: started(),
        };
        c.0[1] = MeshSlot {
            n: DVec3::X,
            hist: started(),
        };
        let mut out = [None; 3];
        let mut forgotten = 0;
        // the floor's normal turned a little; the side wall's is gone; a new one along y
        let n = [DVec3::Y, DVec3::new(0.05, 0.0, -1.0).normalize()];
        c.assign(&n, &mut out, c.live(), |_| forgotten += 1);
        assert_eq!(out[..2], [Some(1), Some(0)]);
        assert_eq!(forgotten, 1);
        assert!(c.0[0].hist.started && !c.0[1].hist.started);
        assert_eq!(c.0[1].n, DVec3::Y);
    }

    /// One contact going on keeps its slot; one far from the only kept
    /// normal (90 degrees) is a new contact, the old one forgotten.
    #[test]
    fn one_contact_keeps_or_starts_its_history() {
        let mut c = cand();
        c.0[1] = MeshSlot {
            n: -DVec3::Z,
            hist: started(),
        };
        let mut out = [None; 1];
        let mut forgotten = 0;
        c.assign(
            &[DVec3::new(0.01, 0.0, -1.0).normalize()],
            &mut out,
            c.live(),
            |_| forgotten += 1,
        );
        assert_eq!((out, forgotten), ([Some(1)], 0));
        c.assign(&[DVec3::X], &mut out, c.live(), |_| forgotten += 1);
        assert_eq!((out, forgotten), ([Some(0)], 1));
        assert_eq!(
            c.live(),
            0,
            "the new contact's history starts at its evaluation"
        );
    }

    /// More contacts than slots: the extra ones get none.
    #[test]
    fn contacts_beyond_the_slots_get_none() {
        let mut c = cand();
        let n = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z];
        let mut out = [None; 5];
        c.assign(&n, &mut out, c.live(), |_| {});
        assert_eq!(out, [Some(0), Some(1), Some(2), Some(3), None]);
    }

    /// Saved slots come back in their places.
    #[test]
    fn histories_round_trip_by_key_and_slot() {
        let mut c = cand();
        c.0[2] = MeshSlot {
            n: DVec3::Y,
            hist: started(),
        };
        let mut saved = Vec::new();
        c.histories(42, &mut saved);
        assert_eq!(saved.len(), 1);
        assert_eq!(c.live(), 0b100);
        assert_eq!(slots_of(&saved, 42), c);
        assert_eq!(slots_of(&saved, 43), MeshSlots::default());
    }
}
