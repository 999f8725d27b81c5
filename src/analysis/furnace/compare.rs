//! What the bending model changes in a furnace charge, against the
//! run-to-run spread: `scree reproduce furnace` runs each bending model on
//! several seeds ([`crate::analysis::paper::FURNACE_SEEDS`]); this compares
//! each model with the first (SSR) on three results: the landing radius of
//! every ring, the burden profile h(r) after every batch, and the radial
//! ore/coke mass ratio.
//!
//! For one result, at each of its points `p` (a ring, or a batch's radial
//! bin), with the mean `x_M` and sample standard deviation `s_M` of model
//! `M` over its `n_M` seeds and the same of the reference `R`:
//!
//! - the difference is `d_p = x_M - x_R`;
//! - its standard error is `e_p = sqrt(s_M^2 / n_M + s_R^2 / n_R)`, the
//!   spread two means of independent seeds would show by chance;
//! - over the points, `D = rms(d_p)` and `E = rms(e_p)`; the model changes
//!   the result where `D > 2 E` (about the 95 % level for a single point,
//!   on normal spreads), else its effect is within the run-to-run spread.
//!
//! Points where a seed has no value (an empty bin) are left out; a
//! comparison needs two seeds of each model.

use super::FurnaceMetrics;
use serde::Serialize;

/// One run: its bending model, seed and metrics.
pub struct Run<'a> {
    /// `ssr`, `rsr` or `objective`.
    pub bending: &'a str,
    /// Its seed.
    pub seed: u64,
    /// Its furnace metrics.
    pub metrics: &'a FurnaceMetrics,
}

/// A result's points of one run, `None` where it has no value.
type Points = Vec<Option<f64>>;

/// One model's mean and spread over its seeds, per point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The bending model.
    pub bending: String,
    /// Its seeds.
    pub seeds: Vec<u64>,
    /// Mean over the seeds per point (`null` where a seed has no value).
    pub mean: Vec<Option<f64>>,
    /// Sample standard deviation over the seeds per point.
    pub std: Vec<Option<f64>>,
}

/// How one model changes one result against the reference model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effect {
    /// `landing_radius_m`, `profile_height_m` or `oc_mass_ratio`.
    pub quantity: String,
    /// The model compared.
    pub bending: String,
    /// The reference model.
    pub reference: String,
    /// Points compared.
    pub points: usize,
    /// `D`, the rms difference of the means (the quantity's unit).
    pub rms_difference: f64,
    /// `E`, the rms standard error of that difference (same unit).
    pub rms_standard_error: f64,
    /// The largest `|d_p|` (same unit).
    pub max_difference: f64,
    /// `D / E`.
    pub ratio: f64,
    /// `D > 2 E`: the model changes the result beyond the run-to-run spread.
    pub changes: bool,
}

/// One result: its points' labels, each model's spread, each effect.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Quantity {
    /// As in [`Effect::quantity`].
    pub quantity: String,
    /// What each point is (`coke ring 1 (38 deg)`, `ore r = 0.05 m`).
    pub points: Vec<String>,
    /// Each model's mean and spread.
    pub models: Vec<Spread>,
    /// Each model against the reference.
    pub effects: Vec<Effect>,
}

/// The three results of `runs` compared, the reference being the bending
/// model of the first run.
pub fn compare(runs: &[Run]) -> Vec<Quantity> {
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    let m = first.metrics;
    let mut rings = Vec::new();
    for b in &m.batches {
        for (j, r) in b.rings.iter().enumerate() {
            rings.push(format!("{} ring {} ({} deg)", b.name, j + 1, r.tilt_deg));
        }
    }
    let bins = |name: &str| -> Vec<String> {
        (m.bin_radius_m.iter())
            .map(|r| format!("{name} r = {r:.4} m"))
            .collect()
    };
    let profile: Vec<String> = m.batches.iter().flat_map(|b| bins(&b.name)).collect();
    let landing = |f: &FurnaceMetrics| -> Points {
        (f.batches.iter())
            .flat_map(|b| b.rings.iter().map(|r| r.landing_radius_mean_m))
            .collect()
    };
    let heights = |f: &FurnaceMetrics| -> Points {
        (f.batches.iter())
            .flat_map(|b| b.profile.height_m.clone())
            .collect()
    };
    let oc = |f: &FurnaceMetrics| -> Points { f.ore_coke.oc_mass_ratio.clone() };
    vec![
        quantity("landing_radius_m", rings, runs, landing),
        quantity("profile_height_m", profile, runs, heights),
        quantity("oc_mass_ratio", bins("O/C"), runs, oc),
    ]
}

fn quantity(
    name: &str,
    labels: Vec<String>,
    runs: &[Run],
    of: impl Fn(&FurnaceMetrics) -> Points,
) -> Quantity {
    let mut models: Vec<&str> = Vec::new();
    for r in runs {
        if !models.contains(&r.bending) {
            models.push(r.bending);
        }
    }
    let spreads: Vec<Spread> = models
        .iter()
        .map(|&b| {
            let mine: Vec<&Run> = runs.iter().filter(|r| r.bending == b).collect();
            let values: Vec<Points> = mine.iter().map(|r| of(r.metrics)).collect();
            let (mean, std) = (0..labels.len())
                .map(|p| {
                    let xs: Option<Vec<f64>> =
                        values.iter().map(|v| v.get(p).copied().flatten()).collect();
                    match xs {
                        Some(xs) if !xs.is_empty() => {
                            let n = xs.len() as f64;
                            let mu = xs.iter().sum::<f64>() / n;
                            let var = xs.iter().map(|x| (x - mu).powi(2)).sum::<f64>()
                                / (n - 1.0).max(1.0);
                            (Some(mu), (xs.len() > 1).then(|| var.sqrt()))
                        }
                        _ => (None, None),
                    }
                })
                .unzip();
            Spread {
                bending: b.to_string(),
                seeds: mine.iter().map(|r| r.seed).collect(),
                mean,
                std,
            }
        })
        .collect();
    let effects = spreads
        .iter()
        .skip(1)
        .map(|m| effect(name, &spreads[0], m))
        .collect();
    Quantity {
        quantity: name.to_string(),
        points: labels,
        models: spreads,
        effects,
    }
}

fn effect(name: &str, reference: &Spread, m: &Spread) -> Effect {
    let (nr, nm) = (reference.seeds.len() as f64, m.seeds.len() as f64);
    let (mut d2, mut e2, mut max, mut points) = (0.0, 0.0, 0.0f64, 0);
    for p in 0..m.mean.len() {
        if let (Some(xm), Some(xr), Some(sm), Some(sr)) =
            (m.mean[p], reference.mean[p], m.std[p], reference.std[p])
        {
            let d = xm - xr;
            d2 += d * d;
            e2 += sm * sm / nm + sr * sr / nr;
            max = max.max(d.abs());
            points += 1;
        }
    }
    let n = points.max(1) as f64;
    let (d, e) = ((d2 / n).sqrt(), (e2 / n).sqrt());
    // seeds that agree exactly (no spread): any difference is a change
    let ratio = match (points, d > 0.0, e > 0.0) {
        (0, _, _) => f64::NAN,
        (_, _, true) => d / e,
        (_, true, false) => f64::INFINITY,
        (_, false, false) => 0.0,
    };
    Effect {
        quantity: name.to_string(),
        bending: m.bending.clone(),
        reference: reference.bending.clone(),
        points,
        rms_difference: d,
        rms_standard_error: e,
        max_difference: max,
        ratio,
        changes: points > 0 && d > 2.0 * e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spread(b: &str, rows: &[&[f64]]) -> Spread {
        let runs: Vec<Points> = rows
            .iter()
            .map(|r| r.iter().map(|&x| Some(x)).collect())
            .collect();
        let n = rows.len() as f64;
        let p = rows[0].len();
        let mean: Vec<Option<f64>> = (0..p)
            .map(|k| Some(runs.iter().map(|r| r[k].unwrap()).sum::<f64>() / n))
            .collect();
        let std = (0..p)
            .map(|k| {
                let mu = mean[k].unwrap();
                Some(
                    (runs
                        .iter()
                        .map(|r| (r[k].unwrap() - mu).powi(2))
                        .sum::<f64>()
                        / (n - 1.0))
                        .sqrt(),
                )
            })
            .collect();
        Spread {
            bending: b.into(),
            seeds: (1..=rows.len() as u64).collect(),
            mean,
            std,
        }
    }

    #[test]
    fn an_offset_beyond_the_spread_changes_the_result_and_noise_does_not() {
        // three seeds each; the reference's points scatter by 0.01
        let r = spread("ssr", &[&[1.00, 2.00], &[1.01, 2.01], &[0.99, 1.99]]);
        let far = spread("rsr", &[&[1.10, 2.10], &[1.11, 2.11], &[1.09, 2.09]]);
        let near = spread(
            "objective",
            &[&[1.005, 1.995], &[0.995, 2.005], &[1.0, 2.0]],
        );
        let e = effect("x", &r, &far);
        // d = 0.1 at both points; se = sqrt(2 * 0.01^2 / 3)
        assert!((e.rms_difference - 0.1).abs() < 1e-12);
        assert!((e.rms_standard_error - (2.0 * 1e-4 / 3.0f64).sqrt()).abs() < 1e-12);
        assert!(e.changes && e.points == 2);
        let e = effect("x", &r, &near);
        assert!(!e.changes, "{e:?}");
        assert!(e.rms_difference < 1e-12 + 0.005);
    }

    #[test]
    fn points_without_a_value_in_some_seed_are_left_out() {
        let r = Spread {
            bending: "ssr".into(),
            seeds: vec![1, 2],
            mean: vec![Some(1.0), None],
            std: vec![Some(0.1), None],
        };
        let m = Spread {
            bending: "rsr".into(),
            seeds: vec![1, 2],
            mean: vec![Some(1.5), Some(9.0)],
            std: vec![Some(0.1), Some(0.1)],
        };
        let e = effect("x", &r, &m);
        assert_eq!(e.points, 1);
        assert!((e.max_difference - 0.5).abs() < 1e-12);
        // no spread and no difference (a ratio of nothing to nothing): no change
        let zero = |b: &str| Spread {
            bending: b.into(),
            seeds: vec![1, 2],
            mean: vec![Some(0.0)],
            std: vec![Some(0.0)],
        };
        let e = effect("x", &zero("ssr"), &zero("rsr"));
        assert_eq!((e.ratio, e.changes), (0.0, false));
    }
}
