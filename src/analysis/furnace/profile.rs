//! The burden surface profile h(r) and the radial and circumferential
//! bins every furnace metric shares.
//!
//! Radial bin `i` holds the particles whose centre lies at a horizontal
//! distance `r = sqrt(x^2 + y^2)` from the furnace axis (the z axis) with
//! `i w <= r < (i + 1) w`, `w` the bin width (m). Sector `s` of `n` holds
//! those whose azimuth `theta = atan2(y, x)`, taken in `[0, 2 pi)`, has
//! `s 2 pi / n <= theta < (s + 1) 2 pi / n`: sector 0 starts at +x and the
//! sectors follow counter-clockwise seen from above.

use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The radial and circumferential bins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bins {
    /// Width of a radial bin (m).
    pub width: f64,
    /// Number of radial bins (they cover `0 <= r < count * width`).
    pub count: usize,
    /// Number of equal circumferential sectors.
    pub sectors: usize,
}

impl Bins {
    /// Bins of `width` (m) out to `radius` (m), the last one cut at it.
    pub fn new(width: f64, radius: f64, sectors: usize) -> Self {
        let count = ((radius / width).ceil() as usize).max(1);
        Bins {
            width,
            count,
            sectors: sectors.max(1),
        }
    }

    /// The radial bin of a point, if it lies inside the bins.
    pub fn radial(&self, x: DVec3) -> Option<usize> {
        let r = x.x.hypot(x.y);
        let i = (r / self.width).floor();
        (i >= 0.0 && (i as usize) < self.count).then_some(i as usize)
    }

    /// The sector of a point (sector 0 for a point on the axis).
    pub fn sector(&self, x: DVec3) -> usize {
        let t = x.y.atan2(x.x).rem_euclid(TAU);
        ((t / TAU * self.sectors as f64) as usize).min(self.sectors - 1)
    }

    /// The centre radius (m) of each radial bin.
    pub fn centres(&self) -> Vec<f64> {
        (0..self.count)
            .map(|i| (i as f64 + 0.5) * self.width)
            .collect()
    }
}

/// A burden surface profile: heights above the stock level (m) per radial
/// bin, `None` where a bin holds no particle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// h(r) (m): the mean over the sectors that hold a particle in the
    /// bin of each sector's highest particle top `z + radius`, minus the
    /// stock level; `null` where no sector does.
    pub height_m: Vec<Option<f64>>,
    /// h(r) of each sector alone (m), `sector_height_m[s][i]` for sector
    /// `s` and radial bin `i`; `null` where the sector's bin is empty.
    pub sector_height_m: Vec<Vec<Option<f64>>>,
}

/// The profile of the particles `(centre, radius)`, above `stock_level` (m).
pub fn profile(
    particles: impl Iterator<Item = (DVec3, f64)>,
    bins: &Bins,
    stock_level: f64,
) -> Profile {
    let mut top = vec![vec![f64::NEG_INFINITY; bins.count]; bins.sectors];
    for (x, r) in particles {
        if let Some(i) = bins.radial(x) {
            let s = bins.sector(x);
            top[s][i] = top[s][i].max(x.z + r);
        }
    }
    let sector_height_m: Vec<Vec<Option<f64>>> = top
        .iter()
        .map(|row| {
            row.iter()
                .map(|&t| t.is_finite().then_some(t - stock_level))
                .collect()
        })
        .collect();
    let height_m = (0..bins.count)
        .map(|i| {
            let hs: Vec<f64> = sector_height_m.iter().filter_map(|s| s[i]).collect();
            (!hs.is_empty()).then(|| hs.iter().sum::<f64>() / hs.len() as f64)
        })
        .collect();
    Profile {
        height_m,
        sector_height_m,
    }
}

/// `a - b` bin by bin, `None` where either is missing.
pub fn difference(a: &[Option<f64>], b: &[Option<f64>]) -> Vec<Option<f64>> {
    a.iter().zip(b).map(|(a, b)| Some((*a)? - (*b)?)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cone of spheres of radius `r` on a cubic lattice of spacing `2 r`:
    /// every lattice sphere whose top lies under `z = height - r tan(angle)`.
    fn cone(r: f64, height: f64, angle_deg: f64) -> Vec<(DVec3, f64)> {
        let slope = angle_deg.to_radians().tan();
        let base = height / slope;
        let d = 2.0 * r;
        let n = (base / d).ceil() as i64 + 1;
        let mut out = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                let (x, y) = (i as f64 * d, j as f64 * d);
                let surface = height - x.hypot(y) * slope;
                let mut k = 0;
                while (k as f64 + 1.0) * d <= surface + 1e-12 {
                    out.push((DVec3::new(x, y, 1.0 + r + k as f64 * d), r));
                    k += 1;
                }
            }
        }
        out
    }

    #[test]
    fn a_cone_of_spheres_returns_its_shape() {
        // a 30 degree cone 0.3 m high of 5 mm spheres on a stock level at z = 1 m
        let (r, height, angle) = (0.005, 0.3, 30.0_f64);
        let pile = cone(r, height, angle);
        let bins = Bins::new(4.0 * r, 0.7, 8);
        let p = profile(pile.iter().cloned(), &bins, 1.0);
        let slope = angle.to_radians().tan();
        // the stacked tops lie at most one sphere (2 r) under the cone, and
        // a bin's highest sphere at most one bin width (times the slope)
        // inside its bin: tolerance 2 r + w tan(angle)
        let tol = 2.0 * r + bins.width * slope;
        let mut checked = 0;
        for (i, rc) in bins.centres().iter().enumerate() {
            let exact = height - rc * slope;
            match p.height_m[i] {
                Some(h) if exact > 2.0 * r + tol => {
                    assert!(
                        (h - exact).abs() <= tol,
                        "bin {i} at {rc} m: {h} against {exact}"
                    );
                    for s in 0..8 {
                        let hs = p.sector_height_m[s][i].expect("every sector holds spheres");
                        assert!((hs - exact).abs() <= tol, "sector {s} bin {i}: {hs}");
                    }
                    checked += 1;
                }
                Some(h) => assert!(h <= exact.max(0.0) + tol, "bin {i}: {h} above the cone"),
                None => assert!(
                    exact < tol,
                    "bin {i} at {rc} m is empty under a {exact} m cone"
                ),
            }
        }
        assert!(checked > 15, "only {checked} bins checked");
        // beyond the foot of the cone there is nothing: missing, not zero
        let foot = (height / slope / bins.width).ceil() as usize + 1;
        assert!(p.height_m[foot..].iter().all(Option::is_none));
        // the fitted angle of the flank is the cone's within 1.5 degrees
        let pts: Vec<(f64, f64)> = (bins.centres().iter().zip(&p.height_m))
            .filter(|(rc, h)| h.is_some() && **rc > 0.05 && **rc < 0.4)
            .map(|(rc, h)| (*rc, h.unwrap()))
            .collect();
        let (n, sx, sy) = (
            pts.len() as f64,
            pts.iter().map(|p| p.0).sum::<f64>(),
            pts.iter().map(|p| p.1).sum::<f64>(),
        );
        let sxx: f64 = pts.iter().map(|p| p.0 * p.0).sum();
        let sxy: f64 = pts.iter().map(|p| p.0 * p.1).sum();
        let fitted = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
        let a = fitted.atan().to_degrees();
        assert!((a - angle).abs() < 1.5, "flank at {a} degrees");
    }

    #[test]
    fn sectors_and_bins_are_where_the_docs_say() {
        let b = Bins::new(0.1, 1.0, 8);
        assert_eq!(b.count, 10);
        assert_eq!(b.sector(DVec3::new(1.0, 0.01, 0.0)), 0);
        assert_eq!(b.sector(DVec3::new(0.01, 1.0, 0.0)), 1);
        assert_eq!(b.sector(DVec3::new(-0.01, 1.0, 0.0)), 2);
        assert_eq!(b.sector(DVec3::new(1.0, -0.01, 0.0)), 7);
        assert_eq!(b.radial(DVec3::new(0.25, 0.0, 5.0)), Some(2));
        assert_eq!(b.radial(DVec3::new(1.05, 0.0, 0.0)), None);
        let d = difference(&[Some(1.0), None, Some(3.0)], &[Some(0.5), Some(1.0), None]);
        assert_eq!(d, vec![Some(0.5), None, None]);
    }
}
