//! Ledge metrics: the angles of repose of the pile left on the fixed ledge
//! section, and its mass.
//!
//! Method (docs/reproduce.md): the particles on the ledge are those whose
//! centre lies above the ledge plane and within its outline (widened by the
//! particle's radius). They are binned by their coordinate across the ledge
//! (bins about one mean radius wide); the surface height of a bin is the
//! highest particle top `h + r` in it. The crest is the highest bin. On each
//! side, the slope region is the bins between the ledge edge and the crest
//! whose surface height lies between 10 % and 90 % of the way from that
//! side's lowest bin to the crest, taken from the edge inwards up to the
//! first bin above that band (so a flat top's bumps are not fitted); a least-squares line through them gives
//! the slope `b`, the angle `atan(|b|)` and its standard error
//! `se(b) / (1 + b^2)` (from the fit's residuals). Fewer than 3 bins in a
//! slope region give no angle.

use super::frames::Frame;
use super::stats::fit_line;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The fixed ledge section as the metrics need it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LedgeGeometry {
    /// Centre of the section (m).
    pub center: DVec3,
    /// Unit vector across the ledge (the profile's abscissa).
    pub u: DVec3,
    /// Unit vector along the ledge's depth.
    pub v: DVec3,
    /// Unit upward normal (against gravity).
    pub up: DVec3,
    /// Half extents along `u` and `v` (m).
    pub half: [f64; 2],
}

/// One side's fit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlopeFit {
    /// Angle of the fitted slope (degrees).
    pub angle_deg: f64,
    /// Its standard error (degrees).
    pub angle_se_deg: f64,
    /// Bins in the fit.
    pub bins: usize,
}

/// The surface profile: bin centres across the ledge (m) and surface heights above it (m; NaN: empty bin).
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Bin centres across the ledge (m).
    pub s: Vec<f64>,
    /// Surface height above the ledge per bin (m; NaN: empty bin).
    pub h: Vec<f64>,
}

/// The ledge metrics of one run (`scree analyze --json`; the key names are a contract).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LedgeMetrics {
    /// Angle of repose of the pile's left (-u) side (degrees); null when it cannot be fitted.
    pub repose_angle_left_deg: Option<f64>,
    /// Its standard error (degrees).
    pub repose_angle_left_se_deg: Option<f64>,
    /// Angle of repose of the right (+u) side (degrees).
    pub repose_angle_right_deg: Option<f64>,
    /// Its standard error (degrees).
    pub repose_angle_right_se_deg: Option<f64>,
    /// Mean of the two sides (degrees).
    pub repose_angle_mean_deg: Option<f64>,
    /// Mass of the particles on the fixed section (kg).
    pub mass_on_ledge_kg: f64,
    /// Number of particles on the fixed section.
    pub particles_on_ledge: usize,
    /// Highest surface point above the ledge (m).
    pub pile_height: f64,
    /// Bins used by each side's fit.
    pub bins_left: usize,
    /// Bins used by the right side's fit.
    pub bins_right: usize,
    /// Time of the frame analysed (s).
    pub frame_time: f64,
}

impl LedgeGeometry {
    /// Indices of the particles resting on the section.
    pub fn on_ledge(&self, f: &Frame) -> Vec<usize> {
        (0..f.len())
            .filter(|&k| {
                let d = f.x[k] - self.center;
                let r = f.radius[k];
                d.dot(self.up) > 0.0
                    && d.dot(self.u).abs() <= self.half[0] + r
                    && d.dot(self.v).abs() <= self.half[1] + r
            })
            .collect()
    }

    /// The surface profile of the particles `on` with about `bin` (m) wide bins.
    pub fn profile(&self, f: &Frame, on: &[usize], bin: f64) -> Profile {
        let nb = ((2.0 * self.half[0] / bin).round() as usize).max(1);
        let width = 2.0 * self.half[0] / nb as f64;
        let mut h = vec![f64::NAN; nb];
        for &k in on {
            let d = f.x[k] - self.center;
            let b = ((d.dot(self.u) + self.half[0]) / width).floor();
            let b = (b.max(0.0) as usize).min(nb - 1);
            let top = d.dot(self.up) + f.radius[k];
            if h[b].is_nan() || top > h[b] {
                h[b] = top;
            }
        }
        let s = (0..nb)
            .map(|b| -self.half[0] + (b as f64 + 0.5) * width)
            .collect();
        Profile { s, h }
    }
}

/// Fits both sides of a profile: `(left, right)`.
pub fn fit_sides(p: &Profile) -> (Option<SlopeFit>, Option<SlopeFit>) {
    let Some(crest) = (0..p.h.len())
        .filter(|&k| p.h[k].is_finite())
        .max_by(|&a, &b| p.h[a].total_cmp(&p.h[b]))
    else {
        return (None, None);
    };
    let top = p.h[crest];
    let side = |ks: Vec<usize>| -> Option<SlopeFit> {
        let ks: Vec<usize> = ks.into_iter().filter(|&k| p.h[k].is_finite()).collect();
        let low = ks.iter().map(|&k| p.h[k]).fold(f64::INFINITY, f64::min);
        let (lo, hi) = (low + 0.1 * (top - low), low + 0.9 * (top - low));
        // contiguous from the edge: stop at the first bin above the band
        let mut sel = Vec::new();
        for k in ks {
            if p.h[k] > hi {
                break;
            }
            if p.h[k] >= lo {
                sel.push(k);
            }
        }
        let xs: Vec<f64> = sel.iter().map(|&k| p.s[k]).collect();
        let ys: Vec<f64> = sel.iter().map(|&k| p.h[k]).collect();
        let fit = fit_line(&xs, &ys)?;
        let b = fit.slope.abs();
        Some(SlopeFit {
            angle_deg: b.atan().to_degrees(),
            angle_se_deg: (fit.slope_se / (1.0 + b * b)).to_degrees(),
            bins: fit.n,
        })
    };
    (
        side((0..=crest).collect()),
        side((crest..p.h.len()).rev().collect()),
    )
}

/// The metrics of the frame `f` (`density` in kg/m^3 for the mass).
pub fn metrics(g: &LedgeGeometry, f: &Frame, density: f64) -> LedgeMetrics {
    let on = g.on_ledge(f);
    let mean_r = if on.is_empty() {
        f.radius.iter().sum::<f64>() / f.len().max(1) as f64
    } else {
        on.iter().map(|&k| f.radius[k]).sum::<f64>() / on.len() as f64
    };
    // one radius per bin: a pile on the paper's 0.1 m ledge is only some ten
    // diameters wide, and diameter-wide bins leave a steep side two bins
    let p = g.profile(f, &on, mean_r.max(1e-6));
    let (l, r) = fit_sides(&p);
    let mass = on
        .iter()
        .map(|&k| density * 4.0 / 3.0 * std::f64::consts::PI * f.radius[k].powi(3))
        .sum();
    let mean = match (l, r) {
        (Some(a), Some(b)) => Some(0.5 * (a.angle_deg + b.angle_deg)),
        _ => None,
    };
    LedgeMetrics {
        repose_angle_left_deg: l.map(|s| s.angle_deg),
        repose_angle_left_se_deg: l.map(|s| s.angle_se_deg),
        repose_angle_right_deg: r.map(|s| s.angle_deg),
        repose_angle_right_se_deg: r.map(|s| s.angle_se_deg),
        repose_angle_mean_deg: mean,
        mass_on_ledge_kg: mass,
        particles_on_ledge: on.len(),
        pile_height: p
            .h
            .iter()
            .cloned()
            .filter(|h| h.is_finite())
            .fold(0.0, f64::max),
        bins_left: l.map_or(0, |s| s.bins),
        bins_right: r.map_or(0, |s| s.bins),
        frame_time: f.time,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> LedgeGeometry {
        LedgeGeometry {
            center: DVec3::new(0.0, 0.02, 0.10),
            u: DVec3::X,
            v: DVec3::Y,
            up: DVec3::Z,
            half: [0.05, 0.02],
        }
    }

    /// Spheres of radius `r` on a square lattice filling the region under
    /// `h(s)` on the ledge, plus some off it (below, beside).
    fn pile(r: f64, h: impl Fn(f64) -> f64) -> Frame {
        let mut f = Frame::default();
        let mut push = |x: DVec3| {
            f.id.push(f.x.len() as u32);
            f.x.push(x);
            f.radius.push(r);
            f.v.push(DVec3::ZERO);
            f.w.push(DVec3::ZERO);
        };
        let d = 2.0 * r;
        let mut s = -0.05 + r;
        while s <= 0.05 - r + 1e-12 {
            let mut z = r;
            while z + r <= h(s) + 1e-12 {
                for y in [0.01, 0.03] {
                    push(DVec3::new(s, y, 0.10 + z));
                }
                z += d;
            }
            s += d;
        }
        push(DVec3::new(0.12, 0.02, 0.02)); // on the floor
        push(DVec3::new(0.0, 0.02, 0.05)); // under the ledge
        f
    }

    #[test]
    fn triangle_pile_gives_its_angle_on_both_sides() {
        for deg in [25.0f64, 35.0] {
            let t = deg.to_radians().tan();
            let f = pile(0.001, |s| (0.05 - s.abs()) * t);
            let m = metrics(&geom(), &f, 2500.0);
            let (l, r) = (
                m.repose_angle_left_deg.unwrap(),
                m.repose_angle_right_deg.unwrap(),
            );
            assert!((l - deg).abs() < 2.0, "left {l} for {deg}");
            assert!((r - deg).abs() < 2.0, "right {r} for {deg}");
            assert!(m.repose_angle_left_se_deg.unwrap() < 1.0);
            assert_eq!(m.particles_on_ledge, f.len() - 2);
            let mass = (f.len() - 2) as f64 * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-9;
            assert!((m.mass_on_ledge_kg - mass).abs() < 1e-12);
        }
    }

    #[test]
    fn asymmetric_trapezoid_and_empty_ledge() {
        // left 40 degrees, right 20 degrees, flat top at 25 mm
        let (tl, tr) = (40f64.to_radians().tan(), 20f64.to_radians().tan());
        let f = pile(0.0008, |s| {
            let l = (s + 0.05) * tl;
            let r = (0.05 - s) * tr;
            l.min(r).min(0.025)
        });
        let m = metrics(&geom(), &f, 1000.0);
        assert!(
            (m.repose_angle_left_deg.unwrap() - 40.0).abs() < 3.0,
            "{m:?}"
        );
        assert!(
            (m.repose_angle_right_deg.unwrap() - 20.0).abs() < 2.0,
            "{m:?}"
        );
        let e = metrics(&geom(), &pile(0.001, |_| 0.0), 1000.0);
        assert_eq!(e.particles_on_ledge, 0);
        assert!(e.repose_angle_left_deg.is_none() && e.repose_angle_mean_deg.is_none());
        let json = serde_json::to_value(&e).unwrap();
        assert!(json["repose_angle_left_deg"].is_null());
        assert_eq!(json["mass_on_ledge_kg"], 0.0);
    }
}
