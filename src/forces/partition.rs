//! The pass's particle ranges: contiguous storage ranges (spatially
//! compact after cell re-ordering) cut by a cost model (listed pairs, last
//! contacts, wall candidates) at each list build, with each range's list
//! of the pairs it sweeps.
//!
//! With one range per thread, each thread's share of the cost is corrected
//! at each partition from the measured times ([`ForcePass::rebalance`]);
//! from [`SHARE_MIN`] particles, [`RANGES_PER_THREAD`] equal ranges per
//! thread are handed out to whichever thread is free. Which range a
//! particle falls in never changes a bit of the result.

use super::{ForcePass, RangeBuf};
use crate::neighbor::{NO_SLOT, NeighborList};
use glam::DVec3;

/// Default particle count from which the pass is cut into
/// [`RANGES_PER_THREAD`] ranges per thread, handed out dynamically
/// (`Tuning::share_min`).
pub const SHARE_MIN: usize = 16384;
/// Ranges per thread for a large pass.
pub const RANGES_PER_THREAD: usize = 4;

/// Entry flag: the pair's body i (lower id) is in the sweep's range; the
/// range owns the pair.
pub(super) const SIDE_I: u32 = 1 << 31;
/// Entry flag: body j is in the sweep's range.
pub(super) const SIDE_J: u32 = 1 << 30;
/// Entry bits holding the pair index.
pub(super) const INDEX: u32 = SIDE_J - 1;

/// The ranges of a pass over `n` particles on `threads` threads: large
/// cases get more ranges than threads, handed out to whichever thread is
/// free (one slowed by the machine takes fewer); small ones one range per
/// thread (more cuts would mean more pairs evaluated twice), sized from
/// the measured times.
pub(super) fn range_count(threads: usize, n: usize, share_min: usize) -> usize {
    if threads > 1 && n >= share_min {
        RANGES_PER_THREAD * threads
    } else {
        threads
    }
}

impl ForcePass {
    /// Splits the particles into `ranges` ranges (`balance`: one range per
    /// thread, re-balanced from the measured times) and lists each range's
    /// pairs; groups the store's slots by owning range. Particles appended
    /// to the lists since ([`NeighborList::append`]) extend the partition
    /// instead ([`Self::extend`]). `x` are the positions (m).
    pub(super) fn partition(
        &mut self,
        nl: &mut NeighborList,
        (x, coord): (&[DVec3], &[u32]),
        ranges: usize,
        balance: bool,
    ) {
        let n = coord.len();
        let key = (nl.generation, ranges, n);
        if self.made_for == Some(key) {
            return;
        }
        if let Some((made, r, n0)) = self.made_for
            && nl.extended_from == Some(made)
            && r == ranges
            && n0 < n
        {
            self.extend(nl, x, n0);
            return;
        }
        assert!(nl.pairs.len() < INDEX as usize, "too many listed pairs");
        self.bufs.resize_with(ranges, RangeBuf::default);
        if balance && self.made_for.map(|(_, t, _)| t) == Some(ranges) {
            self.rebalance();
        } else {
            self.shares = vec![1.0 / ranges as f64; ranges];
        }
        for b in &mut self.bufs {
            b.busy = 0.0;
        }
        self.made_for = Some(key);
        self.pairs_made = nl.pairs.len();
        self.near_valid = false;
        self.bounds.clear();
        if ranges == 1 {
            // one sweep over all pairs, no lists
            self.bounds.extend([0, n]);
            self.lists.clear();
            return;
        }
        // cost model: a listed pair's distance test, a contact's law
        // (about 12 tests; `coord` is the last evaluation's count), a
        // wall candidate's distance query
        let weight = |k: usize| {
            nl.pair_count[k] as usize
                + 12 * coord[k] as usize
                + 4 * (nl.wall_start[k + 1] - nl.wall_start[k]) as usize
                + 2
        };
        let total: usize = (0..n).map(weight).sum();
        // thread t's range ends where the running weight reaches the sum of
        // the shares up to t
        let mut cut = 0.0;
        let cuts: Vec<f64> = self.shares[..ranges - 1]
            .iter()
            .map(|s| {
                cut += s * total as f64;
                cut
            })
            .collect();
        self.bounds.push(0);
        self.weights.clear();
        let mut acc = 0usize;
        let mut from = 0usize;
        for k in 0..n {
            let t = self.bounds.len();
            if t < ranges && acc as f64 >= cuts[t - 1] {
                self.bounds.push(k);
                self.weights.push((acc - from) as f64);
                from = acc;
            }
            acc += weight(k);
        }
        while self.bounds.len() <= ranges {
            self.bounds.push(n);
            self.weights.push((acc - from) as f64);
            from = acc;
        }
        let mut owner = vec![0u32; n];
        for t in 0..ranges {
            owner[self.bounds[t]..self.bounds[t + 1]].fill(t as u32);
        }
        self.lists.resize_with(ranges, Vec::new);
        for l in &mut self.lists {
            l.clear();
        }
        for (k, &[a, b]) in nl.pairs.iter().enumerate() {
            let (ta, tb) = (owner[a as usize] as usize, owner[b as usize] as usize);
            let k = k as u32;
            if ta == tb {
                self.lists[ta].push(k | SIDE_I | SIDE_J);
            } else {
                self.lists[ta].push(k | SIDE_I);
                self.lists[tb].push(k | SIDE_J);
            }
        }
        // The store comes packed in key order, which interleaves the
        // ranges (ids are not in storage order), so two ranges would
        // write histories into the same cache lines. Regrouped thread by
        // thread, each in its list order: a faster pass on two threads
        // (docs/performance.md).
        let mut order = Vec::with_capacity(nl.contacts.pairs.live());
        for l in &self.lists {
            for &e in l.iter().filter(|&&e| e & SIDE_I != 0) {
                let s = nl.slot[(e & INDEX) as usize];
                if s != NO_SLOT {
                    order.push(s);
                }
            }
        }
        debug_assert_eq!(order.len(), nl.contacts.pairs.live());
        let new_of = nl.contacts.pairs.permute(&order);
        for s in nl.slot.iter_mut().filter(|s| **s != NO_SLOT) {
            *s = new_of[*s as usize];
        }
    }

    /// Extends the partition made for `n0` particles to those that the
    /// lists hold now, appended since (positions `x`, m): the new particles
    /// join the last range, and each range's list, and its near list if
    /// in use, gets the appended pairs with a body in the range at its end
    /// (in key order, the order the force pass needs; the near lists keep
    /// them all, as the new particles' positions join those the near lists
    /// are measured from).
    #[inline(never)]
    fn extend(&mut self, nl: &NeighborList, x: &[DVec3], n0: usize) {
        let n = x.len();
        let ranges = self.bounds.len() - 1;
        self.bounds[ranges] = n;
        let inner = &self.bounds[1..ranges];
        let owner = |k: u32| inner.partition_point(|&b| b <= k as usize);
        for (k, &[a, b]) in nl.pairs.iter().enumerate().skip(self.pairs_made) {
            let (ta, tb, k) = (owner(a), owner(b), k as u32);
            let entries = if ta == tb {
                [(ta, k | SIDE_I | SIDE_J), (usize::MAX, 0)]
            } else {
                [(ta, k | SIDE_I), (tb, k | SIDE_J)]
            };
            for (t, e) in entries.into_iter().filter(|e| e.0 != usize::MAX) {
                if let Some(l) = self.lists.get_mut(t) {
                    l.push(e);
                }
                if self.near_valid {
                    self.bufs[t].near.push(e);
                }
            }
        }
        if self.near_valid {
            self.near_from.extend_from_slice(&x[n0..]);
        }
        self.pairs_made = nl.pairs.len();
        self.made_for = Some((nl.generation, ranges, n));
    }

    /// Moves the shares toward equal finishing times: thread `t` did weight
    /// `W_t` in `T_t` seconds, so a range it finishes as fast as the others
    /// has weight in proportion to `W_t / T_t`. Half way there per
    /// partition (the times are noisy and the ranges' costs change as the
    /// cut moves), and no thread below half or above 1.5 times an equal
    /// share. Which particles a thread gets never changes a bit of the
    /// result, only who waits for whom.
    fn rebalance(&mut self) {
        let threads = self.bufs.len();
        if threads < 2
            || self.weights.len() != threads
            || self.bufs.iter().any(|b| b.busy <= 0.0)
            || self.weights.iter().any(|&w| w <= 0.0)
        {
            return;
        }
        let total_w: f64 = self.weights.iter().sum();
        let rate: Vec<f64> = self
            .weights
            .iter()
            .zip(&self.bufs)
            .map(|(w, b)| w / b.busy)
            .collect();
        let total_rate: f64 = rate.iter().sum();
        let equal = 1.0 / threads as f64;
        for ((share, w), r) in self.shares.iter_mut().zip(&self.weights).zip(&rate) {
            let fit = (r / total_rate).clamp(0.5 * equal, 1.5 * equal);
            *share = 0.5 * (w / total_w + fit);
        }
        let sum: f64 = self.shares.iter().sum();
        for s in &mut self.shares {
            *s /= sum;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass_with(busy: &[f64], weights: &[f64]) -> ForcePass {
        let n = busy.len();
        let mut p = ForcePass {
            shares: vec![1.0 / n as f64; n],
            weights: weights.to_vec(),
            ..ForcePass::default()
        };
        p.bufs = busy
            .iter()
            .map(|&b| RangeBuf {
                busy: b,
                ..RangeBuf::default()
            })
            .collect();
        p
    }

    #[test]
    fn rebalance_moves_work_to_the_faster_thread() {
        // thread 0 took twice as long for the same weight: it runs at half
        // the speed, so a third of the work would finish together; half way
        // from 1/2 there is 5/12
        let mut p = pass_with(&[2.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert!((p.shares[0] - 5.0 / 12.0).abs() < 1e-12, "{:?}", p.shares);
        assert!((p.shares[1] - 7.0 / 12.0).abs() < 1e-12, "{:?}", p.shares);
        // balanced already: unchanged
        let mut p = pass_with(&[1.0, 1.0, 1.0], &[2.0, 1.0, 1.0]);
        p.shares = vec![0.5, 0.25, 0.25];
        // thread 0 did twice the weight in the same time: keep
        p.rebalance();
        for (s, e) in p.shares.iter().zip([0.5, 0.25, 0.25]) {
            assert!((s - e).abs() < 1e-12, "{:?}", p.shares);
        }
        // a thread stalled by something else: no more than 1.5 equal shares
        // for the other, and nothing measured: no change
        let mut p = pass_with(&[100.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert!((p.shares[1] - 0.5 * (0.5 + 0.75)).abs() < 1e-12);
        let mut p = pass_with(&[0.0, 1.0], &[1.0, 1.0]);
        p.rebalance();
        assert_eq!(p.shares, vec![0.5, 0.5]);
    }
}
