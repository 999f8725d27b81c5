//! Near lists: between list builds a range's sweep walks only the entries
//! of its list that were closer than a near skin (a fraction of the Verlet
//! skin) or held a history when it last walked the whole list, until a
//! particle has moved half the near skin (the drift measures the
//! displacements, [`super::PassOptions::near_moved2`]): the pairs that can
//! touch, in list order, so the same bits with fewer distance tests. The
//! fraction is tuned from the entries walked ([`NearTune`]).

use super::{ForcePass, PassOptions};
use crate::neighbor::NeighborList;
use glam::DVec3;

/// Default near skin as a fraction of the Verlet skin
/// (`Tuning::near_fraction`).
pub const NEAR_FRACTION: f64 = 0.1;

/// A sweep's use of its near list ([`ForcePass::near_mode`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Near {
    /// Walk the whole list.
    Off,
    /// Walk the whole list and keep the pairs closer than this gap (m),
    /// and those holding a history, as the near list.
    Build(f64),
    /// Walk the near list.
    Use,
}

/// The near skin's fraction `f` of the Verlet skin, tuned at every
/// near-list build from what the lists cost since the last one (which
/// skin is used never changes a bit of the result; see
/// `ForcePass::near_mode`).
///
/// Lists held for `T` steps cost the walk of the whole list at their
/// build (`L` entries) and `T` walks of the `H` entries kept: `(w L + T H)
/// / (T + 1)` per step, an entry walked at a build weighted
/// [`NearTune::BUILD_WEIGHT`] (weighted 1, the tuning settled on a
/// thinner skin and the drum ran slower on two threads for the same
/// instructions per step; docs/performance.md). A thicker near skin keeps
/// more pairs that do not touch (`H` up) and lasts longer (`T` up); where
/// the balance lies
/// depends on the flow (a slow pile wants a thin skin, a tumbling drum a
/// thicker one) and on how the gaps are distributed, so `f` climbs the
/// measured cost instead of a model of it: each build steps `f` by a
/// factor [`NearTune::STEP`] in the direction that lowered the cost last
/// time, and turns back when the cost went up, within 1/32 to 4 times (at
/// most 0.9) the given fraction. The counts are those of the pass, not
/// times, so the tuning is the same on every run of a scenario with the
/// same thread count.
#[derive(Clone, Copy, Debug, Default)]
pub struct NearTune {
    /// The fraction the lists in use were built with (0: not started).
    pub(super) f: f64,
    /// The fraction given, the tuning's start.
    given: f64,
    tuned: bool,
    /// Steps that used the lists since their build.
    steps: u64,
    /// At the lists' build: entries walked (`L`) and kept (`H`); `L` is 0
    /// before the first build.
    walked: usize,
    held: usize,
    /// Entries per step of the lists before these (0: none measured).
    cost: f64,
    /// The last step made `f` larger.
    up: bool,
}

impl NearTune {
    /// Factor of one tuning step.
    pub const STEP: f64 = 1.25;
    /// Cost of an entry walked at a build against one of a near list.
    pub const BUILD_WEIGHT: f64 = 2.0;

    /// The fraction the lists in use were built with, starting (again)
    /// from `given` if that changed.
    pub(super) fn fraction(&mut self, given: f64, tuned: bool) -> f64 {
        if self.f <= 0.0 || self.given != given || self.tuned != tuned {
            *self = NearTune {
                f: given,
                given,
                tuned,
                ..NearTune::default()
            };
        }
        self.f
    }

    /// The fraction for lists built now, from what the last ones cost.
    pub(super) fn retuned(&mut self) -> f64 {
        if self.tuned && self.walked > 0 {
            let walk = Self::BUILD_WEIGHT * self.walked as f64;
            let cost = (walk + self.steps as f64 * self.held as f64) / (self.steps + 1) as f64;
            if self.cost > 0.0 && cost > self.cost {
                self.up = !self.up;
            }
            self.cost = cost;
            let f = if self.up {
                self.f * Self::STEP
            } else {
                self.f / Self::STEP
            };
            self.f = f.clamp(self.given / 32.0, (4.0 * self.given).min(0.9));
        }
        self.f
    }

    /// Lists were built: `walked` entries, `held` kept.
    pub(super) fn built(&mut self, walked: usize, held: usize) {
        (self.steps, self.walked, self.held) = (0, walked, held);
    }

    /// A pass used the lists.
    pub(super) fn used(&mut self) {
        self.steps += 1;
    }
}

impl ForcePass {
    /// This pass's use of the near lists ([`ForcePass::near_mode`]), their
    /// skin retuned when they are built, and the count of entries its
    /// sweeps will test.
    pub(super) fn near_for(&mut self, nl: &NeighborList, x: &[DVec3], opt: &PassOptions) -> Near {
        let near_skin = if opt.near_fraction < 1.0 {
            nl.skin * self.near_tune.fraction(opt.near_fraction, opt.near_tuned)
        } else {
            0.0
        };
        let near = match self.near_mode(x, near_skin, opt.near_moved2) {
            Near::Build(_) => {
                // built with the retuned skin, which the next steps measure against
                self.near_built = nl.skin * self.near_tune.retuned();
                Near::Build(self.near_built)
            }
            m => m,
        };
        self.tested = match near {
            Near::Use => self.bufs.iter().map(|b| b.near.len()).sum(),
            // one range: no lists, every pair
            _ if self.lists.is_empty() => nl.pairs.len(),
            _ => self.lists.iter().map(Vec::len).sum(),
        };
        near
    }

    /// After the sweeps: what the near lists cost this pass, for the tuning.
    pub(super) fn near_counted(&mut self, near: Near) {
        match near {
            Near::Build(_) => self
                .near_tune
                .built(self.tested, self.bufs.iter().map(|b| b.near.len()).sum()),
            Near::Use => self.near_tune.used(),
            Near::Off => {}
        }
    }

    /// What the sweeps do with their near lists this step: keep using them
    /// while no particle has moved half the near skin `near_skin` (m) since
    /// they were built, else build them anew (off for a skin not above 0).
    ///
    /// A pair left out had a gap of at least `near_skin` at the build, so
    /// it cannot touch before one of its bodies has moved half of that: the
    /// near list holds every pair that can touch, in list order, and the
    /// sweep over it evaluates the same contacts in the same order as a
    /// sweep over the whole list (same bits), with fewer distance tests.
    ///
    /// `moved2` is the largest squared displacement (m^2) from
    /// [`ForcePass::near_positions`] if the drift measured it; else the
    /// positions are scanned here. (The two differ only for a NaN
    /// position, which the scan counts as moved and the drift's maximum
    /// skips; a run stops on it at its next blow-up check either way.)
    fn near_mode(&mut self, x: &[DVec3], near_skin: f64, moved2: Option<f64>) -> Near {
        if near_skin.is_nan() || near_skin <= 0.0 {
            return Near::Off;
        }
        // 0.49: a margin for the rounding of the distances
        let limit = (0.49 * near_skin) * (0.49 * near_skin);
        // lists built with another skin (a given fraction changed) cannot
        // be measured against this one
        let valid = self.near_valid
            && self.near_built == near_skin
            && self.near_from.len() == x.len()
            && match moved2 {
                Some(m) => m < limit,
                None => {
                    (x.iter().zip(&self.near_from)).all(|(a, b)| (*a - *b).length_squared() < limit)
                }
            };
        if valid {
            return Near::Use;
        }
        self.near_from.clear();
        self.near_from.extend_from_slice(x);
        self.near_valid = true;
        self.near_built = near_skin;
        Near::Build(near_skin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_near_skin_climbs_to_the_cheapest_fraction() {
        // a model flow: lists of fraction f last 2000 f steps and keep
        // 900 + 30000 f of the 6000 listed pairs; cheapest near
        // f = sqrt(2 * 6000 / (2000 * 30000)) = 0.014 with builds weighted 2
        assert_eq!(NearTune::BUILD_WEIGHT, 2.0);
        let held = |f: f64| (900.0 + 30000.0 * f) as usize;
        let lasts = |f: f64| (2000.0 * f) as u64;
        let cost = |f: f64| {
            let t = lasts(f) as f64;
            (2.0 * 6000.0 + t * held(f) as f64) / (t + 1.0)
        };
        let best = (1..=9000).map(|k| k as f64 * 1e-4);
        let best = best.min_by(|a, b| cost(*a).total_cmp(&cost(*b))).unwrap();
        assert!((best - 0.014).abs() < 2e-3, "{best}");
        for tuned in [true, false] {
            let mut nt = NearTune::default();
            let mut seen = Vec::new();
            for _ in 0..120 {
                let f = nt.fraction(0.1, tuned);
                assert_eq!(nt.retuned(), nt.fraction(0.1, tuned));
                let f_new = nt.fraction(0.1, tuned);
                // one step per build once a cost was measured
                let stepped = f_new == f * NearTune::STEP || f_new == f / NearTune::STEP;
                assert!(stepped || seen.is_empty() || !tuned, "{f} -> {f_new}");
                nt.built(6000, held(f_new));
                (0..lasts(f_new)).for_each(|_| nt.used());
                seen.push(f_new);
            }
            let last = &seen[80..];
            if tuned {
                // it stays within a step or two of the cheapest, wherever it started
                let s2 = NearTune::STEP * NearTune::STEP;
                assert!(
                    last.iter().all(|f| *f > best / s2 && *f < best * s2),
                    "{last:?}"
                );
                let mean = last.iter().map(|f| cost(*f)).sum::<f64>() / last.len() as f64;
                assert!(mean < 1.05 * cost(best), "{mean} vs {}", cost(best));
            } else {
                assert!(seen.iter().all(|f| *f == 0.1), "fixed: {seen:?}");
            }
        }
        // a new given fraction starts over from it
        let mut nt = NearTune::default();
        nt.fraction(0.1, true);
        nt.built(6000, 4000);
        assert!(nt.retuned() < 0.1);
        assert_eq!(nt.fraction(0.2, true), 0.2);
    }

    #[test]
    fn near_lists_are_kept_until_a_particle_moves_half_the_near_skin() {
        let mut p = ForcePass::default();
        let mut x = vec![DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0)];
        let skin = 1e-3;
        assert_eq!(p.near_mode(&x, 0.0, None), Near::Off);
        assert_eq!(p.near_mode(&x, f64::NAN, None), Near::Off);
        assert_eq!(p.near_mode(&x, skin, None), Near::Build(skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Use);
        assert_eq!(p.near_positions(), &x[..]);
        // lists of another skin are not measured against this one: built
        assert_eq!(p.near_mode(&x, 2.0 * skin, None), Near::Build(2.0 * skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Build(skin));
        assert_eq!(p.near_mode(&x, skin, None), Near::Use);
        // either particle, just under 0.49 of the skin: kept; at it: built
        for k in [0, 1] {
            x[k].y += 0.4899 * skin;
            assert_eq!(p.near_mode(&x, skin, None), Near::Use, "particle {k}");
            x[k].y += 0.001 * skin;
            assert_eq!(
                p.near_mode(&x, skin, None),
                Near::Build(skin),
                "particle {k}"
            );
            // measured from the new build
            assert_eq!(p.near_mode(&x, skin, None), Near::Use, "particle {k}");
        }
        // the drift's measure, when given, decides instead of a scan
        let at = (0.49 * skin) * (0.49 * skin);
        assert_eq!(p.near_mode(&x, skin, Some(at * 0.999)), Near::Use);
        assert_eq!(p.near_mode(&x, skin, Some(at)), Near::Build(skin));
        // a new partition (list build) or particle count: built, whatever
        // the measure says
        p.near_valid = false;
        assert_eq!(p.near_mode(&x, skin, Some(0.0)), Near::Build(skin));
        x.push(DVec3::ONE);
        assert_eq!(p.near_mode(&x, skin, Some(0.0)), Near::Build(skin));
    }
}
