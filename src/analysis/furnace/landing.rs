//! The landing radius of the stream, per ring, from the frames during a
//! batch.
//!
//! Each particle of the batch is followed through the frames in time
//! order:
//!
//! - it is *on the chute* (or above it) while its centre is at or above
//!   the chute's tip level `z_tip = pivot_z - L cos(alpha)` less two
//!   particle diameters, `alpha` the ring's tilt from the vertical and
//!   `L` the chute length; its last frame there dates its leaving the
//!   chute, `t_exit` (its first frame if it was never seen there);
//! - it is *in flight* in a frame below that level while its vertical
//!   velocity `v_z` is below `-v_stop` (falling faster than the landing
//!   speed [`super::Options::landing_speed`]);
//! - it *lands* in the first frame below that level where `v_z >= -v_stop`
//!   (its fall stopped or reversed). Its landing radius is where the
//!   gravity-only path from its last frame in flight (centre `x0`,
//!   velocity `v0`, time `t0`) reaches the height `z1` of its centre in the
//!   landing frame: the horizontal distance from the axis of
//!   `x0 + v0 tau + g tau^2 / 2` with `tau` the later root of
//!   `z0 + v0z tau - g tau^2 / 2 = z1`, at most the time to the landing
//!   frame. Without a frame in flight (frames too sparse) it is the radius
//!   of its centre in the landing frame.
//!
//! A particle counts for the ring whose time window `[start, end]` holds
//! its `t_exit`: the frame interval `dt` dates that within `dt`, and the
//! extrapolation needs at least one frame during the fall from the tip
//! (the fall time is about `sqrt(2 h / g)` over a drop `h`).

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The landing radius of one ring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RingLanding {
    /// The chute's tilt from the vertical (degrees).
    pub tilt_deg: f64,
    /// When the chute reaches the tilt (s).
    pub start_s: f64,
    /// When it leaves it (s).
    pub end_s: f64,
    /// Particles that left the chute in the window and landed.
    pub particles: usize,
    /// Mean landing radius (m); `null` without particles.
    pub landing_radius_mean_m: Option<f64>,
    /// Population standard deviation of the landing radius (m).
    pub landing_radius_std_m: Option<f64>,
    /// Of `particles`, those seen in flight in at least one frame (their
    /// radius is extrapolated to the landing height).
    pub seen_in_flight: usize,
}

/// One particle's state while it is followed.
#[derive(Clone, Copy, Debug)]
struct Track {
    /// Its last frame on or above the chute's tip level (s).
    t_exit: f64,
    /// Its last frame in flight: time (s), centre (m), velocity (m/s).
    flight: Option<(f64, DVec3, DVec3)>,
    /// Landing radius (m) once landed.
    landed: Option<f64>,
    /// Whether `landed` was extrapolated from a frame in flight.
    extrapolated: bool,
}

/// Follows one batch's particles through its frames.
pub struct Follower {
    pivot_z: f64,
    chute_length: f64,
    /// `(tilt in degrees, start in s, end in s)` of each ring.
    rings: Vec<(f64, f64, f64)>,
    g: f64,
    stop: f64,
    // ordered by id, so that sums run in one order on every run
    tracks: std::collections::BTreeMap<u32, Track>,
}

impl Follower {
    /// A follower for a chute hinged at height `pivot_z` (m) of length
    /// `chute_length` (m), with the rings `(tilt in degrees, start, end in
    /// s)`, gravity `g` (m/s^2, along -z) and landing speed `stop` (m/s).
    pub fn new(
        pivot_z: f64,
        chute_length: f64,
        rings: Vec<(f64, f64, f64)>,
        g: f64,
        stop: f64,
    ) -> Self {
        Follower {
            pivot_z,
            chute_length,
            rings,
            g,
            stop,
            tracks: Default::default(),
        }
    }

    /// The tilt (degrees) at time `t`: the ring's whose window holds `t`,
    /// else the last ring's that started before it, else the first ring's.
    fn tilt_at(&self, t: f64) -> f64 {
        (self.rings.iter())
            .rfind(|r| r.1 <= t)
            .or(self.rings.first())
            .map_or(0.0, |r| r.0)
    }

    /// Takes one frame's state of a particle of the batch: id, time (s),
    /// centre (m), velocity (m/s), radius (m).
    pub fn see(&mut self, id: u32, t: f64, x: DVec3, v: DVec3, radius: f64) {
        let tip =
            self.pivot_z - self.chute_length * self.tilt_at(t).to_radians().cos() - 4.0 * radius;
        let tr = self.tracks.entry(id).or_insert(Track {
            t_exit: t,
            flight: None,
            landed: None,
            extrapolated: false,
        });
        if tr.landed.is_some() {
            return;
        }
        if x.z >= tip {
            tr.t_exit = t;
            tr.flight = None;
        } else if v.z < -self.stop {
            tr.flight = Some((t, x, v));
        } else {
            tr.landed = Some(match tr.flight {
                Some((t0, x0, v0)) => {
                    tr.extrapolated = true;
                    ballistic_radius(x0, v0, self.g, x.z, t - t0)
                }
                None => x.x.hypot(x.y),
            });
        }
    }

    /// The landing radius of each ring.
    pub fn rings(&self) -> Vec<RingLanding> {
        self.rings
            .iter()
            .map(|&(tilt, start, end)| {
                let hits: Vec<(f64, bool)> = (self.tracks.values())
                    .filter(|t| t.t_exit >= start && t.t_exit <= end)
                    .filter_map(|t| t.landed.map(|r| (r, t.extrapolated)))
                    .collect();
                let n = hits.len();
                let mean = (n > 0).then(|| hits.iter().map(|h| h.0).sum::<f64>() / n as f64);
                let std = mean.map(|m| {
                    (hits.iter().map(|h| (h.0 - m).powi(2)).sum::<f64>() / n as f64).sqrt()
                });
                RingLanding {
                    tilt_deg: tilt,
                    start_s: start,
                    end_s: end,
                    particles: n,
                    landing_radius_mean_m: mean,
                    landing_radius_std_m: std,
                    seen_in_flight: hits.iter().filter(|h| h.1).count(),
                }
            })
            .collect()
    }
}

/// The horizontal distance from the z axis at which the gravity-only path
/// from `x0` with velocity `v0` reaches the height `z1` on its way down,
/// flying at most `max_t` (s).
pub fn ballistic_radius(x0: DVec3, v0: DVec3, g: f64, z1: f64, max_t: f64) -> f64 {
    let disc = v0.z * v0.z + 2.0 * g * (x0.z - z1);
    let tau = if g > 0.0 && disc >= 0.0 {
        ((v0.z + disc.sqrt()) / g).clamp(0.0, max_t.max(0.0))
    } else {
        max_t.max(0.0)
    };
    let p = x0 + v0 * tau;
    p.x.hypot(p.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_thrown_from_a_tip_lands_where_the_parabola_says() {
        // from (1, 0, 2) at (2, 1, -3) m/s, to z = 0.5: t solves
        // 2 - 3 t - g t^2 / 2 = 0.5
        let g = 9.81;
        let t = (-3.0 + (9.0f64 + 2.0 * g * 1.5).sqrt()) / g;
        let want = (1.0 + 2.0 * t).hypot(t);
        let r = ballistic_radius(
            DVec3::new(1.0, 0.0, 2.0),
            DVec3::new(2.0, 1.0, -3.0),
            g,
            0.5,
            1.0,
        );
        assert!((r - want).abs() < 1e-12, "{r} vs {want}");
        // capped at the time to the landing frame
        let r = ballistic_radius(
            DVec3::new(1.0, 0.0, 2.0),
            DVec3::new(2.0, 0.0, -3.0),
            g,
            0.5,
            0.01,
        );
        assert!((r - 1.02).abs() < 1e-12);
    }

    #[test]
    fn particles_are_counted_for_the_ring_they_left_the_chute_in() {
        // chute 1 m long hinged at z = 3; rings at 30 degrees (0-1 s) and
        // 45 degrees (1-2 s); frames every 0.05 s
        let g = 9.81;
        let mut f = Follower::new(3.0, 1.0, vec![(30.0, 0.0, 1.0), (45.0, 1.0, 2.0)], g, 0.3);
        // particle k leaves the tip at time t_k from radius R_k with speed
        // (v_r, -v_z) and falls to the surface z = 0.5, where it stops
        let drop = |f: &mut Follower, id: u32, t_exit: f64, tilt: f64| {
            let a = f64::to_radians(tilt);
            let (rt, zt) = (a.sin(), 3.0 - a.cos());
            let (vr, vz) = (2.0 * a.sin(), -2.0 * a.cos());
            let fall = (vz + (vz * vz + 2.0 * g * (zt - 0.5)).sqrt()) / g;
            let mut t = t_exit - 0.2;
            while t < t_exit + fall + 0.3 {
                let s = t - t_exit;
                let (x, v) = if s <= 0.0 {
                    (DVec3::new(rt, 0.0, zt + 0.5), DVec3::new(0.0, 0.0, -1.0))
                } else if s < fall {
                    (
                        DVec3::new(rt + vr * s, 0.0, zt + vz * s - g * s * s / 2.0),
                        DVec3::new(vr, 0.0, vz - g * s),
                    )
                } else {
                    (DVec3::new(rt + vr * fall + 0.1, 0.0, 0.5), DVec3::ZERO)
                };
                f.see(id, t, x, v, 0.005);
                t += 0.05;
            }
            rt + vr * fall
        };
        let r30 = drop(&mut f, 1, 0.5, 30.0);
        let r30b = drop(&mut f, 2, 0.6, 30.0);
        let r45 = drop(&mut f, 3, 1.5, 45.0);
        let rings = f.rings();
        assert_eq!((rings[0].particles, rings[1].particles), (2, 1));
        assert_eq!(rings[0].seen_in_flight, 2);
        // exact to the frame interval's share of the last flight segment:
        // the path is a parabola, so the extrapolation is exact
        assert!((rings[0].landing_radius_mean_m.unwrap() - r30).abs() < 1e-9);
        assert!((r30 - r30b).abs() < 1e-12);
        assert!(rings[0].landing_radius_std_m.unwrap() < 1e-9);
        assert!((rings[1].landing_radius_mean_m.unwrap() - r45).abs() < 1e-9);
        assert!(r45 > r30 + 0.2);
    }
}
