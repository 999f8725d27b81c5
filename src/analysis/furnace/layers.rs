//! What a batch leaves on the burden, from its particles in the frame at
//! the end of the batch: mass in annuli and sectors, the ore/coke ratio,
//! and the mean particle diameter against radius.

use super::profile::Bins;
use glam::DVec3;
use std::f64::consts::PI;

/// One particle as these metrics see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grain {
    /// Centre (m).
    pub x: DVec3,
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg): `4/3 pi radius^3` times its material's density.
    pub mass: f64,
}

impl Grain {
    /// A sphere of `radius` (m) and `density` (kg/m^3) at `x` (m).
    pub fn new(x: DVec3, radius: f64, density: f64) -> Self {
        Grain {
            x,
            radius,
            mass: 4.0 / 3.0 * PI * radius.powi(3) * density,
        }
    }
}

/// Mass (kg) in each radial bin (annuli of equal width).
pub fn mass_by_radius(grains: &[Grain], bins: &Bins) -> Vec<f64> {
    let mut m = vec![0.0; bins.count];
    for g in grains {
        if let Some(i) = bins.radial(g.x) {
            m[i] += g.mass;
        }
    }
    m
}

/// Mass in each sector and its non-uniformity.
#[derive(Clone, Debug, PartialEq)]
pub struct SectorMass {
    /// Mass (kg) in each sector.
    pub mass: Vec<f64>,
    /// `(max - min) / mean` of the sector masses; `None` for no mass.
    pub range_ratio: Option<f64>,
    /// Coefficient of variation: the population standard deviation of the
    /// sector masses over their mean; `None` for no mass.
    pub cv: Option<f64>,
}

/// The sector masses of `grains` (those inside the bins' radius).
pub fn sector_mass(grains: &[Grain], bins: &Bins) -> SectorMass {
    let mut mass = vec![0.0; bins.sectors];
    for g in grains.iter().filter(|g| bins.radial(g.x).is_some()) {
        mass[bins.sector(g.x)] += g.mass;
    }
    let n = mass.len() as f64;
    let mean = mass.iter().sum::<f64>() / n;
    let (lo, hi) = mass
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m), b.max(m))
        });
    let var = mass.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / n;
    let ok = mean > 0.0;
    SectorMass {
        range_ratio: ok.then(|| (hi - lo) / mean),
        cv: ok.then(|| var.sqrt() / mean),
        mass,
    }
}

/// `a / b` bin by bin, `None` where `b` is missing or not positive or `a`
/// is missing.
pub fn ratio(a: &[Option<f64>], b: &[Option<f64>]) -> Vec<Option<f64>> {
    a.iter()
        .zip(b)
        .map(|(a, b)| match (a, b) {
            (Some(a), Some(b)) if *b > 0.0 => Some(a / b),
            _ => None,
        })
        .collect()
}

/// Mean particle diameter against radius, and the segregation index.
#[derive(Clone, Debug, PartialEq)]
pub struct Segregation {
    /// Number-mean diameter d(r) (m) of the grains in each radial bin;
    /// `None` for an empty bin.
    pub diameter: Vec<Option<f64>>,
    /// Number-mean diameter d_all (m) of all grains in the bins.
    pub all: Option<f64>,
    /// `S(r) = (d(r) - d_all) / d_all` per bin.
    pub index: Vec<Option<f64>>,
}

/// The segregation of `grains` over the radial bins.
pub fn segregation(grains: &[Grain], bins: &Bins) -> Segregation {
    let mut sum = vec![0.0; bins.count];
    let mut n = vec![0usize; bins.count];
    for g in grains {
        if let Some(i) = bins.radial(g.x) {
            sum[i] += 2.0 * g.radius;
            n[i] += 1;
        }
    }
    let total: usize = n.iter().sum();
    let all = (total > 0).then(|| sum.iter().sum::<f64>() / total as f64);
    let diameter: Vec<Option<f64>> = (sum.iter().zip(&n))
        .map(|(s, &k)| (k > 0).then(|| s / k as f64))
        .collect();
    let index = diameter
        .iter()
        .map(|d| Some(((*d)? - all?) / all?))
        .collect();
    Segregation {
        diameter,
        all,
        index,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::furnace::profile::{difference, profile};

    /// Flat layers on a square lattice of spacing `2 r` inside a circle of
    /// radius `big`: `(layers, radius, density)` stacked from z = 0.
    fn bed(big: f64, layers: &[(usize, f64, f64)]) -> Vec<Vec<Grain>> {
        let mut out = Vec::new();
        let mut z0 = 0.0;
        for &(k, r, rho) in layers {
            let d = 2.0 * r;
            let n = (big / d) as i64;
            let mut g = Vec::new();
            for i in -n..=n {
                for j in -n..=n {
                    let (x, y) = (i as f64 * d + r, j as f64 * d + r);
                    if x.hypot(y) < big {
                        for l in 0..k {
                            g.push(Grain::new(DVec3::new(x, y, z0 + r + l as f64 * d), r, rho));
                        }
                    }
                }
            }
            z0 += k as f64 * d;
            out.push(g);
        }
        out
    }

    #[test]
    fn a_layered_bed_returns_its_layers_and_ratios() {
        // coke: 6 layers of 10 mm spheres at 1050 kg/m^3 (60 mm); ore: 4
        // layers of 10 mm at 3500 (40 mm); on a stock level at z = 0
        let r = 0.005;
        let layers = bed(0.5, &[(6, r, 1050.0), (4, r, 3500.0)]);
        let bins = Bins::new(0.05, 0.45, 8);
        let all: Vec<Grain> = layers.concat();
        let h1 = profile(layers[0].iter().map(|g| (g.x, g.radius)), &bins, 0.0);
        let h2 = profile(all.iter().map(|g| (g.x, g.radius)), &bins, 0.0);
        let coke = h1.height_m.clone();
        let ore = difference(&h2.height_m, &h1.height_m);
        for i in 0..bins.count {
            // lattice tops are exact: thicknesses to rounding
            assert!((coke[i].unwrap() - 0.06).abs() < 1e-12, "coke in bin {i}");
            assert!((ore[i].unwrap() - 0.04).abs() < 1e-12, "ore in bin {i}");
        }
        let t = ratio(&ore, &coke);
        let (mc, mo) = (
            mass_by_radius(&layers[0], &bins),
            mass_by_radius(&layers[1], &bins),
        );
        let m = ratio(
            &mo.iter().map(|&x| Some(x)).collect::<Vec<_>>(),
            &mc.iter().map(|&x| Some(x)).collect::<Vec<_>>(),
        );
        // the same columns in both layers: O/C by mass is (3500 * 4) /
        // (1050 * 6) in every annulus, by thickness 4 / 6
        for i in 0..bins.count {
            assert!((t[i].unwrap() - 4.0 / 6.0).abs() < 1e-12);
            assert!((m[i].unwrap() - 3500.0 * 4.0 / (1050.0 * 6.0)).abs() < 1e-12);
        }
        // an annulus holds its area's share of the mass, packed at the
        // simple cubic fraction pi / 6: pi (r_o^2 - r_i^2) t rho pi / 6,
        // within 5 % (the lattice's columns counted in an annulus five
        // spacings wide)
        for (i, &mass) in mc.iter().enumerate().skip(1) {
            let (ri, ro) = (i as f64 * bins.width, (i + 1) as f64 * bins.width);
            let want = PI * (ro * ro - ri * ri) * 0.06 * 1050.0 * PI / 6.0;
            assert!(
                (mass / want - 1.0).abs() < 0.05,
                "bin {i}: {mass} vs {want}"
            );
        }
    }

    #[test]
    fn an_uneven_bed_has_its_sector_masses() {
        // sector s holds s + 1 grains of 1 kg, at 22.5 degrees into it
        let bins = Bins::new(0.1, 1.0, 8);
        let mut g = Vec::new();
        for s in 0..8 {
            let a = (s as f64 + 0.5) * PI / 4.0;
            for k in 0..=s {
                let rr = 0.2 + 0.05 * k as f64;
                g.push(Grain {
                    x: DVec3::new(rr * a.cos(), rr * a.sin(), 0.1),
                    radius: 0.01,
                    mass: 1.0,
                });
            }
        }
        // and one outside the throat, not counted
        g.push(Grain {
            x: DVec3::new(1.5, 0.0, 0.0),
            radius: 0.01,
            mass: 100.0,
        });
        let m = sector_mass(&g, &bins);
        assert_eq!(m.mass, (1..=8).map(|k| k as f64).collect::<Vec<_>>());
        // mean 4.5, range 7, population variance (8^2 - 1) / 12 = 5.25
        assert!((m.range_ratio.unwrap() - 7.0 / 4.5).abs() < 1e-12);
        assert!((m.cv.unwrap() - 5.25f64.sqrt() / 4.5).abs() < 1e-12);
        let none = sector_mass(&[], &bins);
        assert_eq!((none.range_ratio, none.cv), (None, None));
    }

    #[test]
    fn segregation_index_of_fines_inside_and_coarse_outside() {
        let bins = Bins::new(0.1, 0.3, 8);
        let g = [
            Grain::new(DVec3::new(0.05, 0.0, 0.0), 0.005, 1000.0),
            Grain::new(DVec3::new(0.0, 0.05, 0.0), 0.005, 1000.0),
            Grain::new(DVec3::new(0.25, 0.0, 0.0), 0.02, 1000.0),
        ];
        let s = segregation(&g, &bins);
        let all = (0.01 + 0.01 + 0.04) / 3.0;
        assert!((s.all.unwrap() - all).abs() < 1e-15);
        assert_eq!(s.diameter[1], None);
        assert_eq!(s.index[1], None);
        assert!((s.index[0].unwrap() - (0.01 - all) / all).abs() < 1e-12);
        assert!((s.index[2].unwrap() - (0.04 - all) / all).abs() < 1e-12);
    }
}
