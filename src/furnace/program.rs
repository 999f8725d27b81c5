//! The charging program in time: when each batch is fed, when the chute
//! is at each ring's tilt, and the tilt program that drives the chute.
//!
//! A batch's stream reaches the chute `transit` seconds after it enters
//! the feeder. Its first ring starts when its stream arrives, and never
//! before the chute has tilted there from the previous batch's last ring;
//! each ring lasts its rotations at the chute's speed, `n 60 / |rpm|`; the
//! chute tilts from one ring to the next at `tilt_speed` while the stream
//! goes on. The feed lasts from the first ring's start to the last ring's
//! end, shifted back by the transit, at the rate that charges the batch's
//! mass in that time.

use super::Ring;

/// What the program needs of one batch.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchPlan {
    /// Requested feed start (s); `None`: after the previous batch's feed plus `gap`.
    pub start: Option<f64>,
    /// Pause after the previous batch's feed (s), without `start`.
    pub gap: f64,
    /// Mass (kg).
    pub mass: f64,
    /// `(tilt in degrees from the vertical, rotations)` per ring.
    pub rings: Vec<(f64, f64)>,
}

/// One batch in time.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchTimes {
    /// Time the feed starts at the feeder's top (s).
    pub feed_start: f64,
    /// Time it ends (s).
    pub feed_end: f64,
    /// Feed rate (kg/s).
    pub mass_rate: f64,
    /// The rings, in time.
    pub rings: Vec<Ring>,
}

/// The whole program.
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    /// The batches, in order.
    pub batches: Vec<BatchTimes>,
    /// The chute's tilt program, `[time (s), tilt (degrees)]`, strictly
    /// increasing in time, linear in between and held outside.
    pub tilt: Vec<[f64; 2]>,
}

/// A batch whose requested start comes before the previous batch's feed
/// has ended: `(batch index, previous feed end in s)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap(pub usize, pub f64);

/// The fall time (s) of a particle entering at `speed` (m/s, downwards)
/// over `height` (m) under gravity `g` (m/s^2):
/// `t = (-v + sqrt(v^2 + 2 g h)) / g`.
pub fn fall_time(speed: f64, height: f64, g: f64) -> f64 {
    (-speed + (speed * speed + 2.0 * g * height).sqrt()) / g
}

/// The program of `batches` for a chute at `rpm` (rev/min, signed) tilting
/// at `tilt_speed` (degrees/s), with streams that take `transit` (s) from
/// the feeder's top to the chute. Rings need positive rotations and
/// batches at least one ring (the scenario's validator sees to both).
pub fn timeline(
    batches: &[BatchPlan],
    rpm: f64,
    tilt_speed: f64,
    transit: f64,
) -> Result<Timeline, Overlap> {
    let period = 60.0 / rpm.abs();
    let moving = |from: f64, to: f64| (to - from).abs() / tilt_speed;
    let mut out = Vec::with_capacity(batches.len());
    let mut tilt: Vec<[f64; 2]> = Vec::new();
    // the chute's last ring: (its end in s, its tilt) and the last feed's end
    let mut last: Option<(f64, f64)> = None;
    let mut fed_until = 0.0;
    for (b, plan) in batches.iter().enumerate() {
        let first = plan.rings.first().map_or(0.0, |r| r.0);
        let requested = match plan.start {
            Some(s) if s < fed_until => return Err(Overlap(b, fed_until)),
            Some(s) => s,
            None => fed_until + plan.gap,
        };
        // the chute must have reached the first tilt when the stream arrives
        let ready = last.map_or(0.0, |(end, at)| end + moving(at, first));
        let mut t = (requested + transit).max(ready);
        let feed_start = t - transit;
        match last {
            None => tilt.push([0.0, first]),
            Some((end, at)) if at != first => {
                push(&mut tilt, [end.max(t - moving(at, first)), at]);
                push(&mut tilt, [t, first]);
            }
            Some(_) => {}
        }
        let mut rings = Vec::with_capacity(plan.rings.len());
        let start = t;
        for (j, &(deg, n)) in plan.rings.iter().enumerate() {
            if j > 0 {
                let prev = plan.rings[j - 1].0;
                t += moving(prev, deg);
                push(&mut tilt, [t, deg]);
            }
            let end = t + n * period;
            rings.push(Ring {
                tilt_deg: deg,
                rotations: n,
                start: t,
                end,
            });
            push(&mut tilt, [end, deg]);
            t = end;
        }
        let feed_end = t - transit;
        out.push(BatchTimes {
            feed_start,
            feed_end,
            mass_rate: plan.mass / (t - start),
            rings,
        });
        last = plan.rings.last().map(|r| (t, r.0));
        fed_until = feed_end;
    }
    Ok(Timeline { batches: out, tilt })
}

/// Appends `p` to the program: nothing if it already ends at that time,
/// and a hold at one tilt stays two points long.
fn push(tilt: &mut Vec<[f64; 2]>, p: [f64; 2]) {
    match tilt.as_mut_slice() {
        [.., q] if q[0] >= p[0] => {}
        [.., a, b] if a[1] == p[1] && b[1] == p[1] => b[0] = p[0],
        _ => tilt.push(p),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(start: Option<f64>, gap: f64, rings: &[(f64, f64)]) -> BatchPlan {
        BatchPlan {
            start,
            gap,
            mass: 6.0,
            rings: rings.to_vec(),
        }
    }

    #[test]
    fn rings_last_their_rotations_and_the_chute_tilts_between() {
        // 30 rpm: 2 s per rotation; 10 deg/s
        let p = [plan(None, 0.0, &[(40.0, 2.0), (30.0, 1.0)])];
        let tl = timeline(&p, 30.0, 10.0, 0.5).unwrap();
        let b = &tl.batches[0];
        assert_eq!(b.feed_start, 0.0);
        assert_eq!((b.rings[0].start, b.rings[0].end), (0.5, 4.5));
        // 10 degrees at 10 deg/s: 1 s of tilting, then one rotation
        assert_eq!((b.rings[1].start, b.rings[1].end), (5.5, 7.5));
        assert_eq!(b.feed_end, 7.0);
        // 6 kg over the 7 s from the first ring's start to the last's end
        assert!((b.mass_rate - 6.0 / 7.0).abs() < 1e-15);
        assert_eq!(
            tl.tilt,
            vec![[0.0, 40.0], [4.5, 40.0], [5.5, 30.0], [7.5, 30.0]]
        );
    }

    #[test]
    fn a_batch_waits_for_the_chute_and_never_overlaps_the_one_before() {
        let p = [
            plan(None, 0.0, &[(40.0, 1.0)]),
            plan(None, 0.0, &[(20.0, 1.0), (20.0, 1.0)]),
        ];
        let tl = timeline(&p, -60.0, 10.0, 0.25).unwrap();
        let (a, b) = (&tl.batches[0], &tl.batches[1]);
        assert_eq!(a.rings[0].end, 1.25);
        // 20 degrees take 2 s: the second stream is held until the chute is there
        assert_eq!(b.rings[0].start, 3.25);
        assert_eq!(b.feed_start, 3.0);
        // the same tilt twice: no move, the rings follow each other
        assert_eq!(b.rings[1].start, b.rings[0].end);
        assert_eq!(
            tl.tilt,
            vec![[0.0, 40.0], [1.25, 40.0], [3.25, 20.0], [5.25, 20.0]]
        );
        assert!(tl.tilt.windows(2).all(|w| w[0][0] < w[1][0]));
        let late = [
            plan(None, 0.0, &[(40.0, 1.0)]),
            plan(Some(0.5), 0.0, &[(40.0, 1.0)]),
        ];
        assert_eq!(timeline(&late, 60.0, 10.0, 0.0), Err(Overlap(1, 1.0)));
    }

    #[test]
    fn a_gap_and_a_start_move_the_feed() {
        let p = [
            plan(Some(2.0), 0.0, &[(30.0, 1.0)]),
            plan(None, 1.5, &[(30.0, 1.0)]),
        ];
        let tl = timeline(&p, 60.0, 10.0, 0.0).unwrap();
        assert_eq!(tl.batches[0].feed_start, 2.0);
        assert_eq!(tl.batches[0].feed_end, 3.0);
        assert_eq!(tl.batches[1].feed_start, 4.5);
    }

    #[test]
    fn fall_time_solves_the_free_fall() {
        let t = fall_time(1.0, 2.0, 9.81);
        assert!((1.0 * t + 0.5 * 9.81 * t * t - 2.0).abs() < 1e-12);
        assert_eq!(fall_time(3.0, 0.0, 9.81), 0.0);
    }
}
