//! Storage of the particle-pair contacts that touch: their histories and
//! per-pair constants, one slot each.
//!
//! A listed pair costs 12 bytes (its two indices and a slot index); only
//! a pair in contact takes a slot (key, history,
//! constants: 184 bytes). Most listed pairs are not touching (the
//! skin lists neighbours before they meet), so this keeps a 2-million
//! particle box within memory. Slots are taken when a pair starts touching
//! and given back when it separates; at every list build the live slots are
//! re-packed in key order, so the force loop, which walks pairs in key
//! order, reads the slots nearly sequentially. Which slot a contact gets
//! never enters the physics, so the slot order may differ between the
//! serial and the parallel force pass without changing a bit of the result.

use crate::contact::{History, PairConst};

/// Slot index of a listed pair that is not in contact.
pub const NO_SLOT: u32 = u32::MAX;

/// Key of a free slot (no pair key is this: ids are below `u32::MAX`).
pub const FREE_KEY: u64 = u64::MAX;

/// The live contacts of the particle-pair list, structure of arrays by slot.
#[derive(Clone, Debug, Default)]
pub struct PairStore {
    /// Pair key ([`crate::contact::history::pair_key`]) of each slot; `u64::MAX` when free.
    pub key: Vec<u64>,
    /// History of each slot.
    pub hist: Vec<History>,
    /// Constants of each slot's pair.
    pub pconst: Vec<PairConst>,
    /// Free slots, taken last-in first-out.
    free: Vec<u32>,
}

impl PairStore {
    /// Slots in use.
    pub fn live(&self) -> usize {
        self.key.len() - self.free.len()
    }

    /// Slots allocated (live or free).
    pub fn len(&self) -> usize {
        self.key.len()
    }

    /// Whether no slot is allocated.
    pub fn is_empty(&self) -> bool {
        self.key.is_empty()
    }

    /// True if slot `s` holds a contact.
    #[inline]
    pub fn is_live(&self, s: usize) -> bool {
        self.key[s] != FREE_KEY
    }

    /// Takes a slot for the pair `key` with a fresh history.
    #[inline]
    pub fn acquire(&mut self, key: u64, pconst: PairConst) -> u32 {
        if let Some(s) = self.free.pop() {
            let k = s as usize;
            self.key[k] = key;
            self.hist[k] = History::default();
            self.pconst[k] = pconst;
            s
        } else {
            self.push(key, History::default(), pconst)
        }
    }

    /// Gives slot `s` back.
    #[inline]
    pub fn release(&mut self, s: u32) {
        self.key[s as usize] = FREE_KEY;
        self.free.push(s);
    }

    /// Appends a live slot.
    pub fn push(&mut self, key: u64, hist: History, pconst: PairConst) -> u32 {
        let s = self.key.len() as u32;
        self.key.push(key);
        self.hist.push(hist);
        self.pconst.push(pconst);
        s
    }

    /// Empties the store, keeping its capacity.
    pub fn clear(&mut self) {
        self.key.clear();
        self.hist.clear();
        self.pconst.clear();
        self.free.clear();
    }

    /// Keeps only the slots `order` names, in that order: new slot `j` is
    /// old slot `order[j]`. Returns, per old slot, its new index
    /// ([`NO_SLOT`] for those dropped).
    ///
    /// In place (cycle by cycle, every slot moved once): the store is most
    /// of a large case's memory, and this needs no second copy of it.
    ///
    /// # Panics
    /// If `order` names a slot twice or one out of range.
    pub fn permute(&mut self, order: &[u32]) -> Vec<u32> {
        let n = self.key.len();
        let m = order.len();
        let mut new_of = vec![NO_SLOT; n];
        for (j, &s) in order.iter().enumerate() {
            assert!(new_of[s as usize] == NO_SLOT, "slot {s} named twice");
            new_of[s as usize] = j as u32;
        }
        // the dropped slots go after the kept ones, then are cut off
        let mut dest = new_of.clone();
        for (next, d) in (m as u32..).zip(dest.iter_mut().filter(|d| **d == NO_SLOT)) {
            *d = next;
        }
        for s in 0..n {
            // what sits at `s` belongs at `dest[s]`: swap it there, until
            // `s` holds its own
            while dest[s] as usize != s {
                let d = dest[s] as usize;
                self.key.swap(s, d);
                self.hist.swap(s, d);
                self.pconst.swap(s, d);
                dest.swap(s, d);
            }
        }
        self.key.truncate(m);
        self.hist.truncate(m);
        self.pconst.truncate(m);
        self.free.clear();
        new_of
    }

    /// The keys of the started histories, sorted, each with its slot.
    pub fn started_keys(&self) -> Vec<(u64, u32)> {
        let mut out: Vec<(u64, u32)> = (self.key.iter().zip(&self.hist).enumerate())
            .filter(|(_, (k, h))| **k != FREE_KEY && h.started)
            .map(|(s, (k, _))| (*k, s as u32))
            .collect();
        // keys are unique: the slot never decides
        out.sort_unstable_by_key(|e| e.0);
        out
    }

    /// The started histories by key, sorted by key.
    pub fn started_by_key(&self) -> Vec<(u64, History)> {
        (self.started_keys().into_iter())
            .map(|(k, s)| (k, self.hist[s as usize]))
            .collect()
    }

    /// Bytes held (capacity).
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        self.key.capacity() * size_of::<u64>()
            + self.hist.capacity() * size_of::<History>()
            + self.pconst.capacity() * size_of::<PairConst>()
            + self.free.capacity() * size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pc() -> PairConst {
        PairConst::new((1e-3, 1e-5, 1e-12), (1e-3, 1e-5, 1e-12))
    }

    #[test]
    fn released_slots_are_reused_and_not_reported() {
        let mut s = PairStore::default();
        let a = s.acquire(5, pc());
        let b = s.acquire(3, pc());
        s.hist[a as usize].started = true;
        s.hist[b as usize].started = true;
        s.hist[b as usize].twist = 0.25;
        assert_eq!(s.live(), 2);
        s.release(a);
        assert_eq!(s.live(), 1);
        assert!(!s.is_live(a as usize));
        assert_eq!(s.started_by_key().len(), 1);
        assert_eq!(s.started_by_key()[0].0, 3);
        // the freed slot comes back fresh, not with the old history
        s.hist[a as usize].twist = 9.0;
        let c = s.acquire(7, pc());
        assert_eq!(c, a);
        assert_eq!(s.hist[c as usize], History::default());
        assert_eq!(s.len(), 2);
        // sorted by key, started only
        s.hist[c as usize].started = true;
        let keys: Vec<u64> = s.started_by_key().iter().map(|e| e.0).collect();
        assert_eq!(keys, vec![3, 7]);
    }

    #[test]
    fn permute_keeps_the_named_slots_in_the_given_order() {
        let mut s = PairStore::default();
        for key in [10, 11, 12, 13] {
            let k = s.acquire(key, pc());
            s.hist[k as usize].twist = key as f64;
        }
        s.release(1);
        let new_of = s.permute(&[3, 0, 2]);
        assert_eq!(new_of, vec![1, NO_SLOT, 2, 0]);
        assert_eq!(s.key, vec![13, 10, 12]);
        assert_eq!(
            s.hist.iter().map(|h| h.twist).collect::<Vec<_>>(),
            [13.0, 10.0, 12.0]
        );
        assert_eq!((s.live(), s.len()), (3, 3));
        // the free list went with the dropped slot: a new pair appends
        assert_eq!(s.acquire(20, pc()), 3);
    }

    #[test]
    fn permute_in_place_matches_a_copy() {
        // long cycles, fixed points and dropped slots mixed
        let n = 1000u32;
        let mut s = PairStore::default();
        for key in 0..n as u64 {
            let k = s.acquire(key, pc());
            s.hist[k as usize].twist = key as f64;
            s.pconst[k as usize].m_eff = key as f64;
        }
        let order: Vec<u32> = (0..n)
            .map(|j| (j * 397 + 11) % n)
            .filter(|s| s % 7 != 3)
            .collect();
        let copy = s.clone();
        let new_of = s.permute(&order);
        assert_eq!(s.len(), order.len());
        for (j, &o) in order.iter().enumerate() {
            let o = o as usize;
            assert_eq!(s.key[j], copy.key[o]);
            assert_eq!(s.hist[j], copy.hist[o]);
            assert_eq!(s.pconst[j].m_eff, copy.pconst[o].m_eff);
            assert_eq!(new_of[o], j as u32);
        }
        assert_eq!(
            new_of.iter().filter(|&&j| j == NO_SLOT).count(),
            (n as usize) - order.len()
        );
    }
}
