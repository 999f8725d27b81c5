//! Hopper metrics: the steady mass flow rate out of a silo through an
//! orifice, against the Beverloo correlation.
//!
//! Method (docs/reproduce.md, "Hopper discharge"):
//!
//! - The discharge starts at the removal of the wall that closes the
//!   orifice (the latest `remove_at` before the first deletion), or at the
//!   first deletion if no wall is removed. The frame at (or just before)
//!   that time is the packed bed: its mass-weighted mean particle diameter
//!   `d`, its bulk density `rho_b` (the volume of the particles whose
//!   centres lie in a measuring box, over the box's volume, times the
//!   particle density; the box is the central half of the bed's
//!   horizontal extent and runs from `2 d` above its bottom to `2 d` under
//!   its surface), and its fill height `H0` (the mean over columns `2 d`
//!   wide of the highest particle top, above the bed's lowest point).
//! - The steady window starts [`TRANSIENT`] `sqrt(D / g)` after the first
//!   row with deleted mass and ends at the last row where the mean fill
//!   height `H0 m(t) / m0` (`m` the mass in the system, `m0` its value at
//!   the start) is still above [`MIN_HEAD`] `D`: under that head the flow
//!   slows as the bed runs out (Beverloo's rate is that of a deep bed).
//! - The rate is the least-squares slope of `mass_deleted` against time
//!   over the window's rows; the two halves of the window (by time) are
//!   fitted alone, for the check that the rate does not depend on the head
//!   (Janssen).
//! - Beverloo, Leniger & van de Velde (1961):
//!   `W = C rho_b sqrt(g) (D - k d)^(5/2)` with [`BEVERLOO_C`] and
//!   [`BEVERLOO_K`].

use super::AnalysisError;
use super::frames::Frame;
use super::series::Table;
use super::stats::fit_line;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Beverloo's discharge coefficient C for free-flowing spheres: 0.58
/// (Beverloo, Leniger & van de Velde, Chem. Eng. Sci. 15 (1961) 260-269;
/// Nedderman, Tuzun, Savage & Houlsby, Chem. Eng. Sci. 37 (1982) 1597,
/// give 0.55 < C < 0.65 over the data they review).
pub const BEVERLOO_C: f64 = 0.58;

/// Beverloo's empty-annulus coefficient k for spheres: 1.5 (same
/// sources; larger, up to about 3, for angular particles).
pub const BEVERLOO_K: f64 = 1.5;

/// The start transient, in units of `sqrt(D / g)` after the first
/// deletion: the flow through the opened orifice builds up over a few
/// free-fall times of an orifice-sized arch.
pub const TRANSIENT: f64 = 5.0;

/// The window ends when the mean fill height falls below this many
/// orifice diameters.
pub const MIN_HEAD: f64 = 2.0;

/// What the hopper metrics need from the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct HopperGeometry {
    /// The outflow's name.
    pub outflow: String,
    /// The orifice's diameter D (m), as the outflow states it.
    pub orifice_diameter: f64,
    /// Unit vector against gravity.
    pub up: DVec3,
    /// |g| (m/s^2).
    pub g: f64,
    /// The walls' `remove_at` times (s): the latest before the first
    /// deletion opens the orifice.
    pub removals: Vec<f64>,
}

/// The hopper metrics of one run (`scree analyze --json`; the key names are a contract).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HopperMetrics {
    /// Steady mass flow rate over the window (kg/s).
    pub discharge_rate_kg_s: f64,
    /// The Beverloo correlation's rate (kg/s).
    pub beverloo_kg_s: f64,
    /// `discharge_rate_kg_s / beverloo_kg_s`.
    pub ratio_to_beverloo: f64,
    /// The rates over the first and second halves of the window (kg/s).
    pub rate_first_half_kg_s: f64,
    /// Rate over the second half of the window (kg/s).
    pub rate_second_half_kg_s: f64,
    /// The orifice diameter D (m).
    pub orifice_diameter_m: f64,
    /// The mass-weighted mean particle diameter d (m).
    pub particle_diameter_m: f64,
    /// Bulk density of the packed bed at the start (kg/m^3).
    pub bulk_density_kg_m3: f64,
    /// Its solid fraction.
    pub solid_fraction: f64,
    /// Beverloo's discharge coefficient C used ([`BEVERLOO_C`]).
    #[serde(rename = "C")]
    pub c: f64,
    /// Beverloo's empty-annulus coefficient k used ([`BEVERLOO_K`]).
    pub k: f64,
    /// The outflow analysed.
    pub outflow: String,
    /// When the discharge starts (s), the frame it measures the bed in (s)
    /// and the steady window (s).
    pub discharge_start_s: f64,
    /// Time of the frame the bed is measured in (s).
    pub bed_frame_s: f64,
    /// Start of the steady window (s).
    pub window_start_s: f64,
    /// End of the steady window (s).
    pub window_end_s: f64,
    /// Mean fill height of the bed at the start (m).
    pub fill_height_m: f64,
    /// Mass in the system at the start, and deleted by the end (kg).
    pub mass_initial_kg: f64,
    /// Mass deleted by the outflow by the end (kg).
    pub mass_discharged_kg: f64,
}

/// The steady window of a discharge and the rates fitted over it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discharge {
    /// Time of the first row with deleted mass (s).
    pub first_deletion: f64,
    /// Start of the steady window (s).
    pub start: f64,
    /// End of the steady window (s).
    pub end: f64,
    /// Slopes of the deleted mass over the window and its halves (kg/s).
    pub rate: f64,
    /// Rate over the first half of the window (kg/s).
    pub first_half: f64,
    /// Rate over the second half of the window (kg/s).
    pub second_half: f64,
}

/// Finds the steady window in the columns `t` (s), `deleted` and
/// `in_system` (kg) and fits it. The window opens `transient` (s) after
/// the first row with deleted mass and closes at the last row whose mass
/// in the system is still at least `min_mass` (kg).
pub fn steady_discharge(
    t: &[f64],
    deleted: &[f64],
    in_system: &[f64],
    transient: f64,
    min_mass: f64,
) -> Result<Discharge, AnalysisError> {
    let first = (0..t.len()).find(|&k| deleted[k] > 0.0).ok_or_else(|| {
        AnalysisError::unfit(
            "nothing was deleted: the orifice never opened or the outflow is elsewhere",
        )
    })?;
    let start = t[first] + transient;
    let rows: Vec<usize> = (first..t.len())
        .filter(|&k| t[k] >= start)
        .take_while(|&k| in_system[k] >= min_mass)
        .collect();
    if rows.len() < 8 {
        return Err(AnalysisError::Unfit(format!(
            "the steady window has {} series rows (at least 8 needed): the bed runs under the minimum head too soon after the transient, or series rows are too far apart",
            rows.len()
        )));
    }
    let end = t[*rows.last().expect("not empty")];
    let fit = |ks: &[usize]| -> Result<f64, AnalysisError> {
        let x: Vec<f64> = ks.iter().map(|&k| t[k]).collect();
        let y: Vec<f64> = ks.iter().map(|&k| deleted[k]).collect();
        fit_line(&x, &y)
            .map(|f| f.slope)
            .ok_or_else(|| AnalysisError::unfit("cannot fit the deleted mass"))
    };
    let mid = 0.5 * (start + end);
    let (a, b): (Vec<usize>, Vec<usize>) = rows.iter().partition(|&&k| t[k] < mid);
    Ok(Discharge {
        first_deletion: t[first],
        start,
        end,
        rate: fit(&rows)?,
        first_half: fit(&a)?,
        second_half: fit(&b)?,
    })
}

/// The Beverloo rate (kg/s) for bulk density `rho_b` (kg/m^3), gravity `g`
/// (m/s^2), orifice `big_d` and particle `d` diameters (m); zero when the
/// orifice is no wider than `k d`.
pub fn beverloo(c: f64, k: f64, rho_b: f64, g: f64, big_d: f64, d: f64) -> f64 {
    c * rho_b * g.sqrt() * (big_d - k * d).max(0.0).powf(2.5)
}

/// The packed bed of a frame, as the metrics need it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bed {
    /// Mass-weighted mean diameter (m).
    pub diameter: f64,
    /// Solid fraction in the measuring box.
    pub solid_fraction: f64,
    /// Mean fill height above the bed's lowest point (m).
    pub fill_height: f64,
}

/// The mass-weighted mean diameter (m) of spheres of radii `r` (m) and one density.
pub fn mass_mean_diameter(r: &[f64]) -> f64 {
    let r3: f64 = r.iter().map(|r| r.powi(3)).sum();
    r.iter().map(|r| 2.0 * r.powi(4)).sum::<f64>() / r3
}

/// Measures the bed of `f` (see the module's method), `up` against gravity.
pub fn bed(f: &Frame, up: DVec3) -> Result<Bed, AnalysisError> {
    if f.is_empty() {
        return Err(AnalysisError::unfit("the bed's frame has no particles"));
    }
    let (u, v) = up.any_orthonormal_pair();
    let diameter = mass_mean_diameter(&f.radius);
    let lo = (0..f.len())
        .map(|k| f.x[k].dot(up) - f.radius[k])
        .fold(f64::INFINITY, f64::min);
    let (mut umin, mut umax, mut vmin, mut vmax) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for x in &f.x {
        umin = umin.min(x.dot(u));
        umax = umax.max(x.dot(u));
        vmin = vmin.min(x.dot(v));
        vmax = vmax.max(x.dot(v));
    }
    // columns 2 d wide: the surface is the mean of their highest tops
    let w = 2.0 * diameter;
    let (nu, nv) = (
        ((umax - umin) / w).floor() as usize + 1,
        ((vmax - vmin) / w).floor() as usize + 1,
    );
    let mut top = vec![f64::NEG_INFINITY; nu * nv];
    for k in 0..f.len() {
        let i = (((f.x[k].dot(u) - umin) / w) as usize).min(nu - 1);
        let j = (((f.x[k].dot(v) - vmin) / w) as usize).min(nv - 1);
        let h = f.x[k].dot(up) + f.radius[k] - lo;
        top[i * nv + j] = top[i * nv + j].max(h);
    }
    let tops: Vec<f64> = top.into_iter().filter(|h| h.is_finite()).collect();
    let fill_height = tops.iter().sum::<f64>() / tops.len() as f64;
    let (cu, cv) = (0.5 * (umin + umax), 0.5 * (vmin + vmax));
    let (hu, hv) = (0.25 * (umax - umin), 0.25 * (vmax - vmin));
    let (z0, z1) = (2.0 * diameter, fill_height - 2.0 * diameter);
    if z1 <= z0 || hu <= 0.0 || hv <= 0.0 {
        return Err(AnalysisError::Unfit(format!(
            "the bed ({fill_height} m high) is too small for a measuring box 2 d = {w} m inside it"
        )));
    }
    let inside: f64 = (0..f.len())
        .filter(|&k| {
            let z = f.x[k].dot(up) - lo;
            (f.x[k].dot(u) - cu).abs() <= hu
                && (f.x[k].dot(v) - cv).abs() <= hv
                && z >= z0
                && z <= z1
        })
        .map(|k| 4.0 / 3.0 * std::f64::consts::PI * f.radius[k].powi(3))
        .sum();
    Ok(Bed {
        diameter,
        solid_fraction: inside / (4.0 * hu * hv * (z1 - z0)),
        fill_height,
    })
}

/// The time the discharge starts: the latest wall removal at or before the
/// first deletion, or the first deletion.
pub fn discharge_start(removals: &[f64], first_deletion: f64) -> f64 {
    removals
        .iter()
        .cloned()
        .filter(|&t| t <= first_deletion)
        .reduce(f64::max)
        .unwrap_or(first_deletion)
}

/// The columns the metrics read.
pub(crate) struct Columns<'a> {
    pub t: &'a [f64],
    pub deleted: &'a [f64],
    pub in_system: &'a [f64],
}

impl<'a> Columns<'a> {
    pub(crate) fn of(s: &'a Table) -> Result<Self, AnalysisError> {
        let col = |n: &str| {
            s.column(n).ok_or_else(|| {
                AnalysisError::Format(format!(
                    "series.csv has no `{n}` column (a run without outflows?)"
                ))
            })
        };
        Ok(Columns {
            t: col("time")?,
            deleted: col("mass_deleted")?,
            in_system: col("mass_in_system")?,
        })
    }
}

/// The metrics of a run: its series, and `frame_at(t)` giving the frame
/// at or just before `t` (s); `density` is the particles' (kg/m^3).
pub fn metrics(
    g: &HopperGeometry,
    s: &Table,
    frame_at: impl Fn(f64) -> Result<Frame, AnalysisError>,
    density: f64,
) -> Result<HopperMetrics, AnalysisError> {
    let c = Columns::of(s)?;
    let first = (0..c.t.len())
        .find(|&k| c.deleted[k] > 0.0)
        .ok_or_else(|| {
            AnalysisError::unfit(
                "nothing was deleted: the orifice never opened or the outflow is elsewhere",
            )
        })?;
    let t_open = discharge_start(&g.removals, c.t[first]);
    let f = frame_at(t_open)?;
    let b = bed(&f, g.up)?;
    let k0 = (0..c.t.len()).rfind(|&k| c.t[k] <= t_open).unwrap_or(0);
    let m0 = c.in_system[k0];
    let min_mass = m0 * MIN_HEAD * g.orifice_diameter / b.fill_height;
    let transient = TRANSIENT * (g.orifice_diameter / g.g).sqrt();
    let w = steady_discharge(c.t, c.deleted, c.in_system, transient, min_mass)?;
    let rho_b = b.solid_fraction * density;
    let bev = beverloo(
        BEVERLOO_C,
        BEVERLOO_K,
        rho_b,
        g.g,
        g.orifice_diameter,
        b.diameter,
    );
    Ok(HopperMetrics {
        discharge_rate_kg_s: w.rate,
        beverloo_kg_s: bev,
        ratio_to_beverloo: w.rate / bev,
        rate_first_half_kg_s: w.first_half,
        rate_second_half_kg_s: w.second_half,
        orifice_diameter_m: g.orifice_diameter,
        particle_diameter_m: b.diameter,
        bulk_density_kg_m3: rho_b,
        solid_fraction: b.solid_fraction,
        c: BEVERLOO_C,
        k: BEVERLOO_K,
        outflow: g.outflow.clone(),
        discharge_start_s: t_open,
        bed_frame_s: f.time,
        window_start_s: w.start,
        window_end_s: w.end,
        fill_height_m: b.fill_height,
        mass_initial_kg: m0,
        mass_discharged_kg: c.deleted.last().cloned().unwrap_or(0.0),
    })
}

/// The flow rate against time (kg/s), as the centred difference of the
/// deleted mass over `span` (s), for the figure.
pub fn rate_curve(t: &[f64], deleted: &[f64], span: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let (mut a, mut b) = (0usize, 0usize);
    for k in 0..t.len() {
        while t[a] < t[k] - 0.5 * span {
            a += 1;
        }
        while b + 1 < t.len() && t[b + 1] <= t[k] + 0.5 * span {
            b += 1;
        }
        if t[b] > t[a] {
            out.push((t[k], (deleted[b] - deleted[a]) / (t[b] - t[a])));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth pseudo-random number in [-1, 1) from `k`.
    fn jitter(k: usize) -> f64 {
        let x = (k as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let x = (x ^ (x >> 31)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// A discharge sampled every 10 ms: closed until 0.53 s, then
    /// `rate(t, m)` (kg/s, `m` the mass still in) until the bed is empty;
    /// the deleted mass counted in particles of 0.16 g with a few
    /// particles of noise a row; `m0` kg at the start.
    fn series(m0: f64, rate: impl Fn(f64, f64) -> f64) -> Table {
        let mp = 1.6e-4;
        let (mut t, mut out) = (0.0, 0.0);
        let mut rows = (Vec::new(), Vec::new(), Vec::new());
        let h = 1e-4;
        for k in 0..800 {
            let t_row = k as f64 * 0.01;
            while t < t_row - 1e-12 {
                let w = if t < 0.53 { 0.0 } else { rate(t, m0 - out) };
                out = (out + w * h).min(m0);
                t += h;
            }
            let counted = if out > 0.0 {
                ((out / mp).floor() + (3.0 * jitter(k)).round()).clamp(1.0, m0 / mp) * mp
            } else {
                0.0
            };
            rows.0.push(t_row);
            rows.1.push(counted);
            rows.2.push(m0 - counted);
        }
        Table {
            names: vec![
                "time".into(),
                "mass_deleted".into(),
                "mass_in_system".into(),
            ],
            columns: vec![rows.0, rows.1, rows.2],
        }
    }

    fn fit(s: &Table, transient: f64, min_mass: f64) -> Discharge {
        let c = Columns::of(s).unwrap();
        steady_discharge(c.t, c.deleted, c.in_system, transient, min_mass).unwrap()
    }

    /// A burst at three times the rate for 0.2 s after the opening, then 0.3
    /// kg/s until 0.4 kg are left, then a decay: the window skips both and
    /// the fit recovers the steady rate to 1 %, in both halves.
    #[test]
    fn skips_the_transient_and_the_emptying_bed() {
        let w = 0.3;
        let s = series(1.2, |t, m| {
            if t < 0.73 {
                3.0 * w
            } else if m > 0.4 {
                w
            } else {
                w * m / 0.4
            }
        });
        let d = fit(&s, 0.3, 0.45);
        assert!((d.first_deletion - 0.54).abs() < 1e-9, "{d:?}");
        assert!((d.start - 0.84).abs() < 1e-9, "{d:?}");
        // 0.45 kg left at 0.53 + 0.2 + (1.2 - 0.18 - 0.45) / 0.3 = 2.63 s
        assert!((d.end - 2.63).abs() < 0.015, "{d:?}");
        for r in [d.rate, d.first_half, d.second_half] {
            assert!((r - w).abs() < 0.01 * w, "{r} against {w}: {d:?}");
        }
        // the same series fitted from the first deletion, or down to the
        // empty bed, is off by more than 3 %
        let early = fit(&s, 0.0, 0.45);
        assert!((early.rate - w).abs() > 0.03 * w, "{early:?}");
        let late = fit(&s, 0.3, 0.05);
        assert!((late.rate - w).abs() > 0.03 * w, "{late:?}");
    }

    /// A rate that grows linearly in time: each half's fit gives that
    /// half's mean rate.
    #[test]
    fn halves_are_fitted_apart() {
        let s = series(10.0, |t, _| 0.2 * (1.0 + 0.2 * (t - 3.0)));
        let d = fit(&s, 0.47, 1.0);
        assert!(
            (d.start - 1.01).abs() < 1e-9 && (d.end - 7.99).abs() < 1e-9,
            "{d:?}"
        );
        let mean = |a: f64, b: f64| 0.2 * (1.0 + 0.2 * (0.5 * (a + b) - 3.0));
        let mid = 0.5 * (d.start + d.end);
        assert!(
            (d.first_half - mean(d.start, mid)).abs() < 0.005 * 0.2,
            "{d:?}"
        );
        assert!(
            (d.second_half - mean(mid, d.end)).abs() < 0.005 * 0.2,
            "{d:?}"
        );
        assert!(d.second_half > 1.3 * d.first_half);
    }

    #[test]
    fn refuses_a_closed_orifice_and_a_short_window() {
        let s = series(1.0, |_, _| 0.0);
        let c = Columns::of(&s).unwrap();
        assert!(steady_discharge(c.t, c.deleted, c.in_system, 0.3, 0.1).is_err());
        let s = series(0.2, |_, _| 1.0);
        let c = Columns::of(&s).unwrap();
        let e = steady_discharge(c.t, c.deleted, c.in_system, 0.05, 0.1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("window"), "{e}");
        let bare = Table {
            names: vec!["time".into()],
            columns: vec![vec![0.0]],
        };
        let e = Columns::of(&bare).err().unwrap().to_string();
        assert!(e.contains("mass_deleted"), "{e}");
    }

    #[test]
    fn beverloo_and_the_opening() {
        // 0.58 * 1500 * sqrt(9.81) * (0.035 - 1.5 * 0.005)^2.5
        let w = beverloo(0.58, 1.5, 1500.0, 9.81, 0.035, 0.005);
        assert!((w - 0.341_740).abs() < 1e-5, "{w}");
        assert_eq!(beverloo(0.58, 1.5, 1500.0, 9.81, 0.007, 0.005), 0.0);
        assert_eq!(discharge_start(&[0.2, 0.5, 3.0], 0.53), 0.5);
        assert_eq!(discharge_start(&[], 0.53), 0.53);
        assert!((mass_mean_diameter(&[1.0, 2.0]) - 34.0 / 9.0).abs() < 1e-12);
    }

    /// A simple cubic lattice of touching spheres (solid fraction pi/6)
    /// whose measuring box edges fall between lattice planes, so that the
    /// count is exact; the fill height is the lattice's.
    #[test]
    fn bed_of_a_cubic_lattice() {
        let r = 0.0025;
        let a = 2.0 * r;
        let (n, nz) = (23, 30);
        let mut f = Frame::default();
        for i in 0..n {
            for j in 0..n {
                for k in 0..nz {
                    f.id.push(f.x.len() as u32);
                    f.x.push(DVec3::new(i as f64 * a, j as f64 * a, 0.1 + k as f64 * a));
                    f.radius.push(r);
                    f.v.push(DVec3::ZERO);
                    f.w.push(DVec3::ZERO);
                }
            }
        }
        let b = bed(&f, DVec3::Z).unwrap();
        assert!((b.diameter - a).abs() < 1e-15);
        assert!((b.fill_height - nz as f64 * a).abs() < 1e-12, "{b:?}");
        let phi = std::f64::consts::PI / 6.0;
        assert!((b.solid_fraction - phi).abs() < 1e-9 * phi, "{b:?}");
    }
}
