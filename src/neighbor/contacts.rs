//! The contact store: every contact's history, keyed by global ids, apart
//! from the neighbour search that finds the contacts.
//!
//! The lists refer into the store by slot: a listed pair through its slot
//! in the pair region ([`PairStore`], a slot only while the pair touches),
//! a wall or mesh candidate through its own index (one history per wall
//! candidate, [`MESH_SLOTS`] per mesh candidate). Each contact's key is a
//! [`ContactKey`] of global ids, never of storage indices, so a history
//! comes out of the store as plain data ([`Contact`]) and goes back in
//! unchanged wherever its particles are stored: after a re-ordering, on
//! another owner, across a periodic seam
//! ([`super::NeighborList::take_contacts`],
//! [`super::NeighborList::put_contacts`]).
//!
//! A contact is born with [`History::default`] (and, for a pair, the
//! pair's constants, [`crate::contact::PairConst`]) and forgotten by one
//! path in the force pass, which hands the energy its springs held to the
//! energy audit ([`crate::contact::audit::discarded`]) before the slot is
//! given back or reset.

use super::NeighborList;
use super::mesh::{MESH_SLOTS, MeshHistory, MeshSlot, MeshSlots};
use super::store::{NO_SLOT, PairStore};
use crate::contact::History;
use crate::contact::history::{pair_key, wall_key};
use crate::state::Particles;
use crate::walls::WallSet;
use glam::DVec3;

/// Key of a contact by global ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ContactKey {
    /// Two particles by id, the lower first.
    Pair {
        /// The lower particle id (body i).
        i: u32,
        /// The higher particle id (body j).
        j: u32,
    },
    /// A particle and an analytic wall surface (an index into
    /// `WallSet::analytic`).
    Wall {
        /// The particle's id.
        id: u32,
        /// The surface.
        surface: u32,
    },
    /// A particle and one of its kept contacts with a mesh surface (the
    /// contact follows its normal across the mesh's triangles, edges and
    /// vertices, [`super::mesh`]).
    Mesh {
        /// The particle's id.
        id: u32,
        /// The mesh surface (an index into `WallSet::meshes`).
        surface: u32,
        /// The kept contact, below [`MESH_SLOTS`].
        slot: u8,
    },
}

impl ContactKey {
    /// The pair of particles `a`, `b` (ids, either order).
    pub fn pair(a: u32, b: u32) -> Self {
        ContactKey::Pair {
            i: a.min(b),
            j: a.max(b),
        }
    }

    /// The pair of a packed key ([`pair_key`]).
    fn from_pair_key(key: u64) -> Self {
        ContactKey::Pair {
            i: (key >> 32) as u32,
            j: key as u32,
        }
    }

    /// True if particle `id` is one of the contact's bodies.
    pub fn involves(&self, id: u32) -> bool {
        match *self {
            ContactKey::Pair { i, j } => i == id || j == id,
            ContactKey::Wall { id: p, .. } | ContactKey::Mesh { id: p, .. } => p == id,
        }
    }
}

/// One contact's history as plain data, to move or save.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Whose contact.
    pub key: ContactKey,
    /// What it remembers.
    pub hist: History,
    /// A mesh contact's last unit normal in the mesh's frame (by which the
    /// next step's contacts take it over); zero for the others.
    pub normal: DVec3,
}

/// Every contact's history: the pair region by slot, the wall and mesh
/// regions parallel to the lists' candidates.
#[derive(Clone, Debug, Default)]
pub struct ContactStore {
    /// Histories and constants of the pairs in contact.
    pub(crate) pairs: PairStore,
    /// The history of each wall candidate (`NeighborList::walls`).
    pub(crate) walls: Vec<History>,
    /// The kept contacts of each mesh candidate (`NeighborList::meshes`).
    pub(crate) meshes: Vec<MeshSlots>,
}

impl ContactStore {
    /// The pair region.
    pub fn pairs(&self) -> &PairStore {
        &self.pairs
    }

    /// The wall candidates' histories, in candidate order.
    pub fn walls(&self) -> &[History] {
        &self.walls
    }

    /// The mesh candidates' kept contacts, in candidate order.
    pub fn meshes(&self) -> &[MeshSlots] {
        &self.meshes
    }

    /// Bytes held (capacity).
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        self.pairs.bytes()
            + self.walls.capacity() * size_of::<History>()
            + self.meshes.capacity() * size_of::<MeshSlots>()
    }
}

/// The started histories of `pairs` (key order) as contacts.
fn pair_contacts(pairs: &[(u64, History)]) -> impl Iterator<Item = Contact> + '_ {
    pairs.iter().map(|&(k, hist)| Contact {
        key: ContactKey::from_pair_key(k),
        hist,
        normal: DVec3::ZERO,
    })
}

/// The started wall histories (by [`wall_key`]) as contacts.
fn wall_contacts(walls: &[(u64, History)]) -> impl Iterator<Item = Contact> + '_ {
    walls.iter().map(|&(k, hist)| Contact {
        key: ContactKey::Wall {
            id: (k >> 32) as u32,
            surface: k as u32,
        },
        hist,
        normal: DVec3::ZERO,
    })
}

/// The started mesh histories as contacts.
fn mesh_contacts(meshes: &[MeshHistory]) -> impl Iterator<Item = Contact> + '_ {
    meshes.iter().map(|&(k, slot, n, hist)| Contact {
        key: ContactKey::Mesh {
            id: (k >> 32) as u32,
            surface: k as u32,
            slot,
        },
        hist,
        normal: DVec3::from_array(n),
    })
}

/// Contacts split by kind into the packed keys the list builds carry
/// histories over by: pairs, walls, meshes. A mesh slot at or above
/// [`MESH_SLOTS`] is dropped.
fn split(contacts: &[Contact]) -> Histories {
    let mut h = Histories::default();
    for c in contacts {
        match c.key {
            ContactKey::Pair { i, j } => h.pairs.push((pair_key(i, j), c.hist)),
            ContactKey::Wall { id, surface } => h.walls.push((wall_key(id, surface), c.hist)),
            ContactKey::Mesh { id, surface, slot } if (slot as usize) < MESH_SLOTS => {
                let key = wall_key(id, surface);
                h.meshes.push((key, slot, c.normal.to_array(), c.hist));
            }
            ContactKey::Mesh { .. } => {}
        }
    }
    h
}

/// Takes particle `id`'s started mesh contacts out of `slots` (of a
/// candidate of surface `surface`) into `out`, leaving the slots empty.
fn take_mesh(slots: &mut MeshSlots, id: u32, surface: u32, out: &mut Vec<Contact>) {
    for (s, slot) in slots.0.iter_mut().enumerate() {
        if slot.hist.started {
            out.push(Contact {
                key: ContactKey::Mesh {
                    id,
                    surface,
                    slot: s as u8,
                },
                hist: slot.hist,
                normal: slot.n,
            });
            *slot = MeshSlot::default();
        }
    }
}

impl NeighborList {
    /// Every started contact as plain data: pairs by key, then wall
    /// contacts by key, then mesh contacts by key and slot.
    pub fn contacts(&self) -> Vec<Contact> {
        let h = self.histories();
        (pair_contacts(&h.pairs))
            .chain(wall_contacts(&h.walls))
            .chain(mesh_contacts(&h.meshes))
            .collect()
    }

    /// Takes every started contact of particle `id` out of the store (its
    /// pairs, walls and meshes), as plain data in the order of
    /// [`Self::contacts`]: the particle leaves with its histories, to an
    /// owner or an image elsewhere. The lists stay valid: the pairs go
    /// on as if they had never touched.
    pub fn take_contacts(&mut self, id: u32) -> Vec<Contact> {
        let mut out = Vec::new();
        let mut taken = Vec::new();
        for s in self.slot.iter_mut() {
            if *s == NO_SLOT {
                continue;
            }
            let key = self.contacts.pairs.key[*s as usize];
            let c = ContactKey::pair((key >> 32) as u32, key as u32);
            if c.involves(id) {
                let h = self.contacts.pairs.hist[*s as usize];
                if h.started {
                    taken.push((key, h));
                }
                self.contacts.pairs.release(*s);
                *s = NO_SLOT;
            }
        }
        taken.sort_unstable_by_key(|e| e.0);
        out.extend(pair_contacts(&taken));
        for (c, h) in self.walls.iter().zip(&mut self.contacts.walls) {
            if c.id == id && h.started {
                out.push(Contact {
                    key: ContactKey::Wall {
                        id,
                        surface: c.surface,
                    },
                    hist: *h,
                    normal: DVec3::ZERO,
                });
                *h = History::default();
            }
        }
        for (c, m) in self.meshes.iter_mut().zip(&mut self.contacts.meshes) {
            if c.id == id {
                take_mesh(m, id, c.surface, &mut out);
                c.live = 0;
            }
        }
        out
    }

    /// Puts `contacts` (from [`Self::take_contacts`] or [`Self::contacts`],
    /// of this or another store) into the store and builds the lists for
    /// `p` and `walls` with them and every history already held: each
    /// contact whose particles are in `p` (by id) and within reach goes on
    /// with its history unchanged, the others are dropped, as at a build.
    /// A contact already held is replaced.
    pub fn put_contacts(&mut self, p: &Particles, walls: &WallSet, contacts: &[Contact]) {
        let mut h = self.histories();
        let new = split(contacts);
        merge(&mut h.pairs, new.pairs, |e| e.0);
        merge(&mut h.walls, new.walls, |e| e.0);
        merge(&mut h.meshes, new.meshes, |e| (e.0, e.1));
        self.build_with(p, walls, &h.pairs, &h.walls, &h.meshes);
    }

    /// The started histories by key, sorted, for checkpoints.
    pub fn histories(&self) -> Histories {
        Histories {
            pairs: self.contacts.pairs.started_by_key(),
            walls: self.wall_histories(),
            meshes: self.mesh_histories(),
        }
    }

    /// The started mesh-contact histories, sorted by key and slot.
    pub(super) fn mesh_histories(&self) -> Vec<MeshHistory> {
        let mut out = Vec::new();
        for (c, s) in self.meshes.iter().zip(&self.contacts.meshes) {
            s.histories(c.key(), &mut out);
        }
        out.sort_unstable_by_key(|e| (e.0, e.1));
        out
    }

    /// The started wall-contact histories by key, sorted.
    pub(super) fn wall_histories(&self) -> Vec<(u64, History)> {
        let mut w: Vec<(u64, History)> = self
            .walls
            .iter()
            .zip(&self.contacts.walls)
            .filter(|(_, h)| h.started)
            .map(|(c, h)| (wall_key(c.id, c.surface), *h))
            .collect();
        w.sort_unstable_by_key(|e| e.0);
        w
    }
}

/// `old` (sorted by `key`, keys unique) with `new`'s entries put in,
/// replacing those of the same key; sorted by `key` after.
fn merge<T, K: Ord>(old: &mut Vec<T>, mut new: Vec<T>, key: impl Fn(&T) -> K) {
    new.sort_by_key(&key);
    new.dedup_by(|a, b| key(a) == key(b));
    old.retain(|e| new.binary_search_by_key(&key(e), &key).is_err());
    old.append(&mut new);
    old.sort_by_key(key);
}

/// The started contact histories of a neighbour list, each sorted by key.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Histories {
    /// Pair histories by [`pair_key`].
    pub pairs: Vec<(u64, History)>,
    /// Wall-contact histories by [`wall_key`].
    pub walls: Vec<(u64, History)>,
    /// Mesh-contact histories by [`wall_key`] and slot.
    pub meshes: Vec<MeshHistory>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn started(twist: f64) -> History {
        History {
            started: true,
            twist,
            ..Default::default()
        }
    }

    /// A pair key is the same either way round and names both bodies only.
    #[test]
    fn pair_keys_are_symmetric() {
        assert_eq!(ContactKey::pair(7, 3), ContactKey::Pair { i: 3, j: 7 });
        assert_eq!(ContactKey::pair(3, 7), ContactKey::pair(7, 3));
        let k = ContactKey::pair(3, 7);
        assert!(k.involves(3) && k.involves(7) && !k.involves(5));
        let w = ContactKey::Wall { id: 5, surface: 3 };
        assert!(w.involves(5) && !w.involves(3));
    }

    /// Contacts split into the packed keys and back are what they were,
    /// kind by kind; a mesh slot beyond the kept ones is dropped.
    #[test]
    fn contacts_round_trip_through_the_packed_keys() {
        let n = DVec3::new(0.0, 0.6, -0.8);
        let given = vec![
            Contact {
                key: ContactKey::pair(9, 2),
                hist: started(1.0),
                normal: DVec3::ZERO,
            },
            Contact {
                key: ContactKey::Wall { id: 4, surface: 1 },
                hist: started(2.0),
                normal: DVec3::ZERO,
            },
            Contact {
                key: ContactKey::Mesh {
                    id: 4,
                    surface: 2,
                    slot: 3,
                },
                hist: started(3.0),
                normal: n,
            },
        ];
        let mut all = given.clone();
        all.push(Contact {
            key: ContactKey::Mesh {
                id: 4,
                surface: 2,
                slot: MESH_SLOTS as u8,
            },
            hist: started(4.0),
            normal: n,
        });
        let h = split(&all);
        assert_eq!(h.pairs, vec![(pair_key(2, 9), started(1.0))]);
        assert_eq!(h.meshes.len(), 1);
        let back: Vec<Contact> = (pair_contacts(&h.pairs))
            .chain(wall_contacts(&h.walls))
            .chain(mesh_contacts(&h.meshes))
            .collect();
        assert_eq!(back, given);
    }

    /// Entries put in replace those of the same key; the rest stay, in key
    /// order.
    #[test]
    fn merge_replaces_by_key() {
        let mut old = vec![(1u64, 'a'), (3, 'b'), (5, 'c')];
        merge(&mut old, vec![(4, 'x'), (3, 'y')], |e| e.0);
        assert_eq!(old, vec![(1, 'a'), (3, 'y'), (4, 'x'), (5, 'c')]);
    }

    /// Taking a candidate's mesh contacts returns its started slots with
    /// their normals and leaves every slot empty.
    #[test]
    fn taking_mesh_contacts_empties_the_slots() {
        let mut slots = MeshSlots::default();
        slots.0[2] = MeshSlot {
            n: DVec3::Z,
            hist: started(5.0),
        };
        slots.0[0].n = DVec3::X;
        let mut out = Vec::new();
        take_mesh(&mut slots, 8, 1, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(
            out[0].key,
            ContactKey::Mesh {
                id: 8,
                surface: 1,
                slot: 2
            }
        );
        assert_eq!((out[0].normal, out[0].hist), (DVec3::Z, started(5.0)));
        assert_eq!(slots.live(), 0);
        assert_eq!(slots.0[2], MeshSlot::default());
    }
}
