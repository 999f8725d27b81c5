//! The paper's findings, each checked by one function on the matrix of
//! outcomes; a case's findings are a table of those functions.

use super::{Outcome, metric, primary_metric};
use crate::analysis::stats;

/// One checked finding of the paper.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Finding {
    /// The paper's claim.
    pub statement: String,
    /// What the runs must show for it to hold.
    pub criterion: String,
    /// The measured numbers it was judged by.
    pub numbers: String,
    /// `holds`, `does not hold` or `undetermined`.
    pub verdict: String,
}

/// A finding's check.
type Check = fn(&Matrix) -> Finding;

/// The findings of each case, in the report's order (the comparison of
/// the three switches closes every case).
const DRUM_100: &[Check] = &[drum100_centrifuge, drum100_rsr_bed_spins, wall_unbalanced];
const DRUM_60: &[Check] = &[drum60_ssr_lifts, drum60_ssr_ke_oscillates, wall_unbalanced];
const LEDGE: &[Check] = &[ledge_ssr_steeper, ledge_halved_near_rsr];

/// Evaluates the paper's findings for `case` over the outcomes.
pub fn findings(case: &str, outcomes: &[Outcome]) -> Vec<Finding> {
    let m = Matrix::new(case, outcomes);
    let table = match case {
        "drum-100" => DRUM_100,
        "drum-60" => DRUM_60,
        _ => LEDGE,
    };
    let mut out: Vec<Finding> = table.iter().map(|f| f(&m)).collect();
    out.push(bending_matters_most(&m));
    out
}

/// The outcomes by combination name, with the matched SSR/RSR pairs.
struct Matrix<'a> {
    case: &'a str,
    outcomes: &'a [Outcome],
    /// `(SSR, RSR)` combinations that differ only in bending.
    bend: Vec<(String, String)>,
}

impl<'a> Matrix<'a> {
    fn new(case: &'a str, outcomes: &'a [Outcome]) -> Self {
        Matrix {
            case,
            outcomes,
            bend: pairs("bending"),
        }
    }

    /// A metric of a combination by name (NaN if missing).
    fn get(&self, name: &str, key: &str) -> f64 {
        self.outcomes
            .iter()
            .find(|o| o.combo.name == name)
            .map_or(f64::NAN, |o| metric(o, key))
    }

    /// `a 0.123 vs b 0.456; ...` for the pairs.
    fn fmt_pairs(&self, key: &str, ps: &[(String, String)]) -> String {
        ps.iter()
            .map(|(a, b)| format!("{a} {:.3} vs {b} {:.3}", self.get(a, key), self.get(b, key)))
            .collect::<Vec<_>>()
            .join("; ")
    }

    /// Whether `f(SSR value, RSR value)` holds for every bending pair.
    fn every_bend_pair(&self, key: &str, f: impl Fn(f64, f64) -> bool) -> Option<bool> {
        all(self
            .bend
            .iter()
            .map(|(s, r)| cmp(self.get(s, key), self.get(r, key), &f))
            .collect())
    }
}

/// The pairs of combinations that differ only in `vary` (bending, damping
/// or twisting), the first with SSR, NRD or twisting on.
fn pairs(vary: &str) -> Vec<(String, String)> {
    let mut v = Vec::new();
    for x in ["nrd", "rd"] {
        for y in ["ssr", "rsr"] {
            for z in ["twist", "notwist"] {
                let n = format!("{x}-{y}-{z}");
                let (a, b) = match vary {
                    "bending" if y == "ssr" => (n.clone(), format!("{x}-rsr-{z}")),
                    "damping" if x == "nrd" => (n.clone(), format!("rd-{y}-{z}")),
                    "twisting" if z == "twist" => (n.clone(), format!("{x}-{y}-notwist")),
                    _ => continue,
                };
                v.push((a, b));
            }
        }
    }
    v
}

/// `Some(true)` if all hold, `None` if any is undetermined.
fn all(v: Vec<Option<bool>>) -> Option<bool> {
    v.into_iter().try_fold(true, |acc, x| x.map(|b| acc && b))
}

/// `f(a, b)` when both are finite.
fn cmp(a: f64, b: f64, f: &dyn Fn(f64, f64) -> bool) -> Option<bool> {
    (a.is_finite() && b.is_finite()).then(|| f(a, b))
}

fn verdict(ok: Option<bool>) -> String {
    match ok {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "undetermined",
    }
    .into()
}

fn drum100_centrifuge(m: &Matrix) -> Finding {
    let key = "upper_half_fraction";
    Finding {
        statement: "100 rpm: under SSR most particles ride round the wall (the drum is a centrifuge)".into(),
        criterion: "every SSR combination has upper_half_fraction >= 0.3 (a full ring round the wall gives 0.5, a bed at the bottom about 0) and above its RSR counterpart".into(),
        numbers: format!("upper_half_fraction: {}", m.fmt_pairs(key, &m.bend)),
        verdict: verdict(m.every_bend_pair(key, |a, b| a >= 0.3 && a > b)),
    }
}

fn drum100_rsr_bed_spins(m: &Matrix) -> Finding {
    let ok = all(m
        .bend
        .iter()
        .map(|(s, r)| {
            let uh = m.get(r, "upper_half_fraction");
            let (ws, wr) = (m.get(s, "mean_w"), m.get(r, "mean_w"));
            cmp(uh, wr / ws, &|uh, ratio| uh < 0.15 && ratio >= 2.0)
        })
        .collect());
    Finding {
        statement: "100 rpm: under RSR the bed stays at the bottom, spinning much faster".into(),
        criterion: "every RSR combination has upper_half_fraction < 0.15 and mean_w at least twice its SSR counterpart's".into(),
        numbers: format!(
            "upper_half_fraction (RSR): {}; mean_w (rad/s): {}",
            m.bend
                .iter()
                .map(|(_, r)| format!("{r} {:.3}", m.get(r, "upper_half_fraction")))
                .collect::<Vec<_>>()
                .join(", "),
            m.fmt_pairs("mean_w", &m.bend)
        ),
        verdict: verdict(ok),
    }
}

fn drum60_ssr_lifts(m: &Matrix) -> Finding {
    let ok = all(m
        .bend
        .iter()
        .map(|(s, r)| {
            let up = cmp(
                m.get(s, "bed_angle_deg"),
                m.get(r, "bed_angle_deg"),
                &|a, b| a > b,
            );
            let spin = cmp(m.get(s, "mean_w"), m.get(r, "mean_w"), &|a, b| a < b);
            up.zip(spin).map(|(a, b)| a && b)
        })
        .collect());
    Finding {
        statement: "60 rpm: SSR lifts the bed higher, with less spin, than RSR".into(),
        criterion: "in every damping/twisting pair, SSR's bed_angle_deg is larger and its mean_w smaller than RSR's".into(),
        numbers: format!(
            "bed_angle_deg: {}; mean_w (rad/s): {}",
            m.fmt_pairs("bed_angle_deg", &m.bend),
            m.fmt_pairs("mean_w", &m.bend)
        ),
        verdict: verdict(ok),
    }
}

fn drum60_ssr_ke_oscillates(m: &Matrix) -> Finding {
    let key = "ke_relative_amplitude";
    Finding {
        statement: "60 rpm: SSR's kinetic energy shows periodic maxima and minima; RSR's rises to a steady level".into(),
        criterion: "in every damping/twisting pair, SSR's ke_relative_amplitude (oscillation half-range / mean after spin-up) is at least 1.5 times RSR's".into(),
        numbers: format!("ke_relative_amplitude: {}", m.fmt_pairs(key, &m.bend)),
        verdict: verdict(m.every_bend_pair(key, |a, b| a >= 1.5 * b)),
    }
}

fn ledge_ssr_steeper(m: &Matrix) -> Finding {
    let key = "repose_angle_mean_deg";
    Finding {
        statement: "Ledge: SSR gives a higher angle of repose than RSR".into(),
        criterion: "in every damping/twisting pair, SSR's repose_angle_mean_deg (mean of the two sides) is larger".into(),
        numbers: format!("repose_angle_mean_deg: {}", m.fmt_pairs(key, &m.bend)),
        verdict: verdict(m.every_bend_pair(key, |a, b| a > b)),
    }
}

fn ledge_halved_near_rsr(m: &Matrix) -> Finding {
    let key = "repose_angle_mean_deg";
    let (h, s, r) = (
        m.get("rd-ssr-twist-half", key),
        m.get("rd-ssr-twist", key),
        m.get("rd-rsr-twist", key),
    );
    let ok = (h.is_finite() && s.is_finite() && r.is_finite())
        .then(|| (h - r).abs() < 0.5 * (s - r).abs());
    Finding {
        statement: "Ledge: SSR with halved rolling and twisting coefficients is close to RSR (Fig. 4e)".into(),
        criterion: "|angle(rd-ssr-twist-half) - angle(rd-rsr-twist)| < half of |angle(rd-ssr-twist) - angle(rd-rsr-twist)|".into(),
        numbers: format!("repose_angle_mean_deg: rd-ssr-twist-half {h:.2}, rd-ssr-twist {s:.2}, rd-rsr-twist {r:.2}"),
        verdict: verdict(ok),
    }
}

/// Not a finding of the paper: its RSR and SSR forms give the drum a
/// rolling torque that is not the reaction of the bed's (docs/model.md).
fn wall_unbalanced(m: &Matrix) -> Finding {
    let dev = |name: &str| {
        let (b, t) = (m.get(name, "drum_torque"), m.get(name, "drum_model_torque"));
        (t - b) / b.abs()
    };
    let ok = all(m
        .outcomes
        .iter()
        .map(|o| {
            let d = dev(&o.combo.name);
            d.is_finite().then_some(d.abs() > 0.05)
        })
        .collect());
    Finding {
        statement: "At the drum wall, RSR and SSR do not balance angular momentum: the torque the contact law puts on the drum is not the reaction of the torque the bed receives (scree's audit, not in the paper)".into(),
        criterion: "in every combination the mean model torque (drum_model_torque) departs from the balanced torque (drum_torque) by more than 5 % of it".into(),
        numbers: m
            .outcomes
            .iter()
            .map(|o| {
                let n = &o.combo.name;
                let (b, t) = (m.get(n, "drum_torque"), m.get(n, "drum_model_torque"));
                format!("{n} balanced {b:.3} N m, model {t:.3} N m ({:.2} times)", t / b)
            })
            .collect::<Vec<_>>()
            .join("; "),
        verdict: verdict(ok),
    }
}

fn bending_matters_most(m: &Matrix) -> Finding {
    let key = primary_metric(m.case);
    let effect = |vary: &str| -> f64 {
        let d: Vec<f64> = pairs(vary)
            .iter()
            .map(|(a, b)| (m.get(a, key) - m.get(b, key)).abs())
            .collect();
        stats::mean(&d)
    };
    let (eb, ed, et) = (effect("bending"), effect("damping"), effect("twisting"));
    Finding {
        statement: "Damping mode (RD/NRD) and twisting change the results less than the bending kinematics (RSR/SSR) do".into(),
        criterion: format!("the mean change of {key} from switching damping, and from switching twisting, are each smaller than from switching bending (means over the four matched pairs)"),
        numbers: format!("mean |change| of {key}: bending {eb:.3}, damping {ed:.3}, twisting {et:.3}"),
        verdict: verdict(cmp(eb, ed.max(et), &|b, o| o < b)),
    }
}
