//! One range's sweep, on a thread of the team: its pairs (`pairs`), its
//! particles' walls (`walls`), their meshes (`meshes`) and gravity, then
//! their kicks
//! (`integrate::close_range`); and the buffer of what it leaves for after
//! the pass. A sweep is compiled for each instruction set and runs in the
//! one the process chose ([`crate::isa`]).

use super::near::Near;
use super::{Shared, meshes, pairs, walls};
use crate::contact::History;
use crate::contact::lanes::Packed;
use crate::energy::BodyLoads;
use crate::integrate::{self, ClosingOut};
use crate::isa::{self, Baseline};
use crate::neighbor::{MeshCandidate, MeshSlots, WallCandidate};
use crate::team::Team;
use glam::DVec3;
use std::time::Instant;

/// A range's particles `lo..lo + f.len()`, their wall candidates and their
/// part of the kicks' scratch arrays.
pub(super) struct Range<'a> {
    pub(super) lo: usize,
    pub(super) f: &'a mut [DVec3],
    pub(super) t: &'a mut [DVec3],
    pub(super) coord: &'a mut [u32],
    pub(super) cands: &'a [WallCandidate],
    /// Their histories.
    pub(super) whist: &'a mut [History],
    pub(super) mcands: &'a mut [MeshCandidate],
    /// Their histories.
    pub(super) mslots: &'a mut [MeshSlots],
    pub(super) closing: ClosingOut<'a>,
    /// The particles' mechanism loads, if the pass audits energy (else empty).
    pub(super) mech: &'a mut [BodyLoads],
}

/// What a range's sweep leaves for after the pass, and what it measured.
#[derive(Clone, Debug, Default)]
pub(super) struct RangeBuf {
    /// Pairs that started touching, with their first history.
    pub(super) births: Vec<(u32, History)>,
    /// Pairs that stopped touching.
    pub(super) deaths: Vec<u32>,
    /// New histories of cross-range pairs, by slot.
    pub(super) deferred: Vec<(u32, History)>,
    /// Loads of the range's wall contacts in candidate order, the mesh
    /// contacts' after the analytic walls'.
    pub(super) loads: Vec<walls::Load>,
    /// Scratch of the mesh contacts, and what they counted.
    pub(super) mesh: meshes::MeshScratch,
    /// The range's near list: the entries of its pairs closer than the
    /// near skin, or holding a history, at the last near build (list order).
    pub(super) near: Vec<u32>,
    pub(super) contacts: usize,
    pub(super) ratio: f64,
    /// Largest squared displacements (m^2) of the range's particles after
    /// the drift ahead, from the list build's and the near lists' positions.
    pub(super) moved2: [f64; 2],
    /// Seconds from the dispatch to the end of this range's sweep, summed
    /// since the last partition (timed with one range per thread only).
    pub(super) busy: f64,
    /// Seconds of the last sweep's stages: pairs, walls, meshes, and
    /// gravity with the kicks (integrate).
    pub(super) seconds: [f64; 4],
}

/// The ranges' sweeps: on the team, one range per thread (timed from the
/// dispatch, for the rebalancing) or handed out to whichever thread is
/// free; without one, the one range on the calling thread.
pub(super) fn sweep_all(
    team: Option<&Team>,
    sh: &Shared,
    mut ranges: Vec<Range>,
    lists: &[Vec<u32>],
    bufs: &mut [RangeBuf],
    near: Near,
) {
    let threads = team.map_or(1, Team::threads);
    let nranges = ranges.len();
    match team {
        Some(team) if threads > 1 => {
            let mut work: Vec<_> = ranges
                .into_iter()
                .zip(lists)
                .zip(bufs.iter_mut())
                .map(Some)
                .collect();
            let (start, timed) = (Instant::now(), nranges == threads);
            let one = |w: &mut Option<_>| {
                let ((rg, list), buf): ((Range, &Vec<u32>), &mut RangeBuf) =
                    w.take().expect("one sweep per range");
                sweep_chosen(sh, Some(list), near, rg, buf);
                if timed {
                    // from the dispatch: a late start counts against the thread
                    buf.busy += start.elapsed().as_secs_f64();
                }
            };
            if nranges > threads {
                team.share(&mut work, one);
            } else {
                team.each(&mut work, one);
            }
        }
        _ => {
            let rg = ranges.pop().expect("one range");
            sweep_chosen(sh, None, near, rg, &mut bufs[0]);
        }
    }
}

/// [`sweep`] in the instruction set the process chose, auditing if the
/// pass does.
fn sweep_chosen(sh: &Shared, list: Option<&[u32]>, near: Near, rg: Range, buf: &mut RangeBuf) {
    match (isa::chosen_avx2(), sh.audit) {
        (Some(avx2), true) => sweep::<_, true>(avx2, sh, list, near, rg, buf),
        (Some(avx2), false) => sweep::<_, false>(avx2, sh, list, near, rg, buf),
        (None, true) => sweep::<_, true>(Baseline, sh, list, near, rg, buf),
        (None, false) => sweep::<_, false>(Baseline, sh, list, near, rg, buf),
    }
}

/// One range's part: its pairs in key order (`list`, or all pairs when
/// `None`; its near list when `near` says so), then its particles' walls
/// and gravity, then (if the pass kicks) their kicks. With `AUDIT`, each
/// particle's energy of the pass into its [`BodyLoads::energy`]. Compiled
/// for `simd`'s instruction set.
fn sweep<S: Packed, const AUDIT: bool>(
    simd: S,
    sh: &Shared,
    list: Option<&[u32]>,
    near: Near,
    rg: Range,
    buf: &mut RangeBuf,
) {
    simd.run_apart(
        #[inline(always)]
        || {
            let t0 = Instant::now();
            buf.births.clear();
            buf.deaths.clear();
            buf.deferred.clear();
            buf.loads.clear();
            rg.f.fill(DVec3::ZERO);
            rg.t.fill(DVec3::ZERO);
            rg.coord.fill(0);
            let Range {
                lo,
                f,
                t,
                coord,
                cands,
                whist,
                mcands,
                mslots,
                closing,
                mech,
            } = rg;
            if AUDIT {
                mech.fill(BodyLoads::default());
            }
            let counts =
                pairs::sweep::<S, AUDIT>(simd, sh, list, near, (lo, f, t, coord), mech, buf);
            let t1 = Instant::now();
            let wall = (cands, whist);
            let counts =
                walls::sweep::<S, AUDIT>(simd, sh, wall, (lo, f, t, coord), mech, buf, counts);
            let t2 = Instant::now();
            let ((contacts, ratio), t3) = if mcands.is_empty() {
                (counts, t2)
            } else {
                let mesh = (mcands, mslots);
                let c =
                    meshes::sweep::<S, AUDIT>(simd, sh, mesh, (lo, f, t, coord), mech, buf, counts);
                (c, Instant::now())
            };
            let n = f.len();
            for (fk, m) in f.iter_mut().zip(&sh.m[lo..lo + n]) {
                *fk += sh.gravity * *m;
            }
            if AUDIT {
                // the forces are complete: each particle's energy of the pass,
                // with the leapfrog's term from the acceleration the law's
                // velocities do not hold (all of this step's at the half
                // step; its change since the last step when synchronized)
                for (k, b) in mech.iter_mut().enumerate() {
                    let (m, inertia) = (sh.m[lo + k], sh.inertia[lo + k]);
                    let (mut a, mut alpha) = (f[k] / m, t[k] / inertia);
                    if let Some(h) = sh.synced_h {
                        let j = lo + k;
                        a -= (sh.vc[j] - sh.v[j]) / h;
                        alpha -= (sh.wc[j] - sh.w[j]) / h;
                    }
                    b.energy = b.pass_energy(a, alpha, sh.dt);
                }
            }
            if let Some(c) = &sh.closing {
                // the particles' forces are complete: the closing kick, and the
                // next step's kick and drift if asked for
                let state = (sh.x, sh.v, sh.w);
                let body = (sh.m, sh.inertia);
                buf.moved2 = integrate::close_range(simd, c, closing, lo, state, (f, t), body);
            }
            buf.contacts = contacts;
            buf.ratio = ratio;
            let secs = |a: Instant, b: Instant| (b - a).as_secs_f64();
            buf.seconds = [
                secs(t0, t1),
                secs(t1, t2),
                secs(t2, t3),
                secs(t3, Instant::now()),
            ];
        },
    )
}
