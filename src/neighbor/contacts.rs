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

use super::mesh::{MESH_SLOTS, MeshHistory, MeshSlot, MeshSlots};
use super::store::PairStore;
use crate::contact::History;
use crate::contact::history::{pair_key, wall_key};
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
    /// `WallSet::surfaces`).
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
        /// The mesh surface (an index into `WallSet::surfaces`).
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
pub(super) fn pair_contacts(pairs: &[(u64, History)]) -> impl Iterator<Item = Contact> + '_ {
    pairs.iter().map(|&(k, hist)| Contact {
        key: ContactKey::from_pair_key(k),
        hist,
        normal: DVec3::ZERO,
    })
}

/// The started wall histories (by [`wall_key`]) as contacts.
pub(super) fn wall_contacts(walls: &[(u64, History)]) -> impl Iterator<Item = Contact> + '_ {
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
pub(super) fn mesh_contacts(meshes: &[MeshHistory]) -> impl Iterator<Item = Contact> + '_ {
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
pub(super) fn split(contacts: &[Contact]) -> super::Histories {
    let mut h = super::Histories::default();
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
pub(super) fn take_mesh(slots: &mut MeshSlots, id: u32, surface: u32, out: &mut Vec<Contact>) {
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
