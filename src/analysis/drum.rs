//! Drum metrics: where the bed is, how fast the particles spin, the kinetic
//! energy's level and oscillation, the drive torque and power.

use super::frames::Frame;
use super::series::Table;
use super::stats::{mean, quantile};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The drum as the metrics need it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrumGeometry {
    /// A point on the axis (m).
    pub center: DVec3,
    /// Unit rotation direction: the drum turns anticlockwise looking against it
    /// (the sign of the rpm is folded in).
    pub spin: DVec3,
    /// Unit vector along gravity.
    pub down: DVec3,
    /// Time the rotation starts (s).
    pub start: f64,
}

impl DrumGeometry {
    /// `(downward, sideways)` components of `x - center` in the plane normal to
    /// the axis; sideways is the direction the bottom of the drum moves.
    fn plane_coords(&self, x: DVec3) -> (f64, f64) {
        let d = x - self.center;
        let d = d - d.dot(self.spin) * self.spin;
        let down = (self.down - self.down.dot(self.spin) * self.spin).normalize_or_zero();
        let side = self.spin.cross(down);
        (d.dot(down), d.dot(side))
    }

    /// Fraction of the particles whose centre is above the axis.
    pub fn upper_half_fraction(&self, f: &Frame) -> f64 {
        if f.is_empty() {
            return f64::NAN;
        }
        let up =
            f.x.iter()
                .filter(|&&x| self.plane_coords(x).0 < 0.0)
                .count();
        up as f64 / f.len() as f64
    }

    /// Mass-weighted (radius^3) centre of the bed, `(downward, sideways)` (m).
    pub fn bed_center(&self, f: &Frame) -> (f64, f64) {
        let mut s = (0.0, 0.0, 0.0);
        for (x, r) in f.x.iter().zip(&f.radius) {
            let m = r * r * r;
            let (a, b) = self.plane_coords(*x);
            s = (s.0 + m * a, s.1 + m * b, s.2 + m);
        }
        (s.0 / s.2, s.1 / s.2)
    }

    /// Angle (degrees) of a bed centre from straight down, positive in the
    /// direction of rotation (the side the drum lifts the bed to).
    pub fn angle_deg(center: (f64, f64)) -> f64 {
        center.1.atan2(center.0).to_degrees()
    }

    /// Radial velocity (m/s, positive outwards from the axis) of each particle.
    pub fn radial_velocity(&self, f: &Frame) -> Vec<f64> {
        f.x.iter()
            .zip(&f.v)
            .map(|(x, v)| {
                let d = *x - self.center;
                let d = d - d.dot(self.spin) * self.spin;
                d.normalize_or_zero().dot(*v)
            })
            .collect()
    }
}

/// The drum metrics of one run (`scree analyze --json`; the key names are a contract).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DrumMetrics {
    /// Fraction of particles with the centre above the drum axis, mean over the frame window.
    pub upper_half_fraction: f64,
    /// Angle of the bed's centre of mass about the axis from straight down, positive in the
    /// rotation direction (degrees), of the window's mean centre.
    pub bed_angle_deg: f64,
    /// Mean |angular velocity| over particles and window frames (rad/s).
    pub mean_w: f64,
    /// Mean total kinetic energy in the series window (J).
    pub ke_mean: f64,
    /// Half the spread between the 95th and 5th percentiles of the total kinetic energy in the series window (J).
    pub ke_amplitude: f64,
    /// `ke_amplitude / ke_mean`.
    pub ke_relative_amplitude: f64,
    /// Mean torque of the bed on the drum about its axis, `DRUM_torque_axis`
    /// (N m): the reaction of what the bed receives; series window.
    pub drum_torque: f64,
    /// Mean drive power `DRUM_power` (W) that balances it, series window.
    pub drum_power: f64,
    /// Mean torque that the contact law applies to the drum about its axis,
    /// `DRUM_model_torque_axis` (N m), series window.
    pub drum_model_torque: f64,
    /// Mean drive power `DRUM_model_power` (W) that would match it.
    pub drum_model_power: f64,
    /// First and last time (s) of the frame window and number of frames in it.
    pub frame_window: [f64; 2],
    /// Frames in the window.
    pub frames_used: usize,
    /// First and last time (s) of the series window.
    pub series_window: [f64; 2],
}

/// Frames in the last `span` seconds up to the last frame, not before `not_before`;
/// the last frame alone if none.
pub fn window(frames: &[(f64, std::path::PathBuf)], span: f64, not_before: f64) -> Vec<usize> {
    let Some(last) = frames.last().map(|f| f.0) else {
        return Vec::new();
    };
    let lo = (last - span).max(not_before) - 1e-9;
    let ks: Vec<usize> = (0..frames.len()).filter(|&k| frames[k].0 >= lo).collect();
    if ks.is_empty() {
        vec![frames.len() - 1]
    } else {
        ks
    }
}

/// Start of the series window: after the rotation start, skipping the
/// spin-up transient (0.5 s, or half the rotation time if shorter).
pub fn series_window_start(start: f64, end: f64) -> f64 {
    start + (0.5f64).min(0.5 * (end - start).max(0.0))
}

/// Computes the metrics from the window's frames and the series (`wall`: the drum's name).
pub fn metrics(g: &DrumGeometry, frames: &[Frame], series: &Table, wall: &str) -> DrumMetrics {
    let uh: Vec<f64> = frames.iter().map(|f| g.upper_half_fraction(f)).collect();
    let centers: Vec<(f64, f64)> = frames.iter().map(|f| g.bed_center(f)).collect();
    let c = (
        mean(&centers.iter().map(|c| c.0).collect::<Vec<_>>()),
        mean(&centers.iter().map(|c| c.1).collect::<Vec<_>>()),
    );
    let ws: Vec<f64> = frames
        .iter()
        .flat_map(|f| f.w.iter().map(|w| w.length()))
        .collect();
    let time = series.column("time").unwrap_or(&[]);
    let end = time.last().copied().unwrap_or(f64::NAN);
    let t0 = series_window_start(g.start, end);
    let pick = |name: &str| -> Vec<f64> {
        series.column(name).map_or_else(Vec::new, |col| {
            col.iter()
                .zip(time)
                .filter(|(_, t)| **t >= t0 - 1e-9)
                .map(|(v, _)| *v)
                .collect()
        })
    };
    let ke = pick("ke_total");
    let ke_mean = mean(&ke);
    let ke_amplitude = 0.5 * (quantile(&ke, 0.95) - quantile(&ke, 0.05));
    DrumMetrics {
        upper_half_fraction: mean(&uh),
        bed_angle_deg: DrumGeometry::angle_deg(c),
        mean_w: mean(&ws),
        ke_mean,
        ke_amplitude,
        ke_relative_amplitude: ke_amplitude / ke_mean,
        drum_torque: mean(&pick(&format!("{wall}_torque_axis"))),
        drum_power: mean(&pick(&format!("{wall}_power"))),
        drum_model_torque: mean(&pick(&format!("{wall}_model_torque_axis"))),
        drum_model_power: mean(&pick(&format!("{wall}_model_power"))),
        frame_window: [
            frames.first().map_or(f64::NAN, |f| f.time),
            frames.last().map_or(f64::NAN, |f| f.time),
        ],
        frames_used: frames.len(),
        series_window: [t0, end],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> DrumGeometry {
        // the scenarios' drum: axis along y, anticlockwise seen from the front (spin -y)
        DrumGeometry {
            center: DVec3::ZERO,
            spin: -DVec3::Y,
            down: -DVec3::Z,
            start: 2.0,
        }
    }

    fn frame(points: &[(f64, f64)], w: f64) -> Frame {
        Frame {
            time: 0.0,
            id: (0..points.len() as u32).collect(),
            x: points
                .iter()
                .map(|&(x, z)| DVec3::new(x, 0.05, z))
                .collect(),
            radius: vec![0.007; points.len()],
            v: points.iter().map(|&(x, z)| DVec3::new(x, 0.0, z)).collect(),
            w: vec![DVec3::new(0.0, w, 0.0); points.len()],
            material: vec![0; points.len()],
        }
    }

    #[test]
    fn ring_is_half_up_and_a_lifted_bed_has_a_positive_angle() {
        let g = geom();
        let ring: Vec<(f64, f64)> = (0..360)
            .map(|k| {
                let a = (k as f64 + 0.5).to_radians();
                (0.14 * a.cos(), 0.14 * a.sin())
            })
            .collect();
        assert!((g.upper_half_fraction(&frame(&ring, 1.0)) - 0.5).abs() < 1e-12);
        // a clump 30 degrees from the bottom towards +x: the side the bottom moves to
        let a = 30f64.to_radians();
        let clump = vec![(0.1 * a.sin(), -0.1 * a.cos()); 5];
        let f = frame(&clump, 2.0);
        assert!((DrumGeometry::angle_deg(g.bed_center(&f)) - 30.0).abs() < 1e-9);
        assert_eq!(g.upper_half_fraction(&f), 0.0);
        // turning the other way makes the same clump lag: negative angle
        let h = DrumGeometry {
            spin: DVec3::Y,
            ..g
        };
        assert!((DrumGeometry::angle_deg(h.bed_center(&f)) + 30.0).abs() < 1e-9);
        // radial velocity: v = x here, so v_r = |x| in the plane
        let vr = g.radial_velocity(&f);
        assert!((vr[0] - 0.1).abs() < 1e-12);
    }

    #[test]
    fn metrics_from_synthetic_frames_and_series() {
        let g = geom();
        let f = frame(&[(0.0, -0.1), (0.0, 0.1)], 3.0);
        // KE: flat 1 J before the start, then 2 +- 1 J sine after 2.5 s
        let mut csv = String::from(
            "time,ke_total,drum_torque_axis,drum_power,drum_model_torque_axis,drum_model_power\n",
        );
        for k in 0..=400 {
            let t = k as f64 * 0.01;
            let ke = if t < 2.5 { 1.0 } else { 2.0 + (40.0 * t).sin() };
            let p = if t >= 2.0 { 3.0 } else { 0.0 };
            csv.push_str(&format!("{t},{ke},0.5,{p},0.75,{}\n", 1.5 * p));
        }
        let s = Table::parse(&csv).unwrap();
        let m = metrics(&g, &[f.clone(), f], &s, "drum");
        assert_eq!(m.upper_half_fraction, 0.5);
        assert_eq!(m.mean_w, 3.0);
        assert_eq!(m.frames_used, 2);
        assert_eq!(m.series_window, [2.5, 4.0]);
        assert!((m.ke_mean - 2.0).abs() < 0.05, "{}", m.ke_mean);
        assert!((m.ke_amplitude - 0.98).abs() < 0.05, "{}", m.ke_amplitude);
        assert_eq!(m.drum_torque, 0.5);
        assert_eq!(m.drum_power, 3.0);
        assert_eq!((m.drum_model_torque, m.drum_model_power), (0.75, 4.5));
        let json = serde_json::to_value(&m).unwrap();
        for k in [
            "upper_half_fraction",
            "bed_angle_deg",
            "mean_w",
            "ke_mean",
            "ke_amplitude",
        ] {
            assert!(json.get(k).is_some(), "{k}");
        }
    }

    #[test]
    fn window_takes_the_last_second_after_the_start() {
        let frames: Vec<(f64, std::path::PathBuf)> =
            (0..=12).map(|k| (0.5 * k as f64, "f".into())).collect();
        assert_eq!(window(&frames, 1.0, 2.0), vec![10, 11, 12]);
        assert_eq!(window(&frames, 10.0, 5.2), vec![11, 12]);
        assert_eq!(window(&frames, 1.0, 99.0), vec![12]);
    }
}
