//! The figures of a reproduced case: kinetic-energy plots (the paper's
//! Figs. 10-17 and 4e), histograms of the last frames (Fig. 9), the
//! ledge's surface profiles, and pictures of every combination.

use super::{Bounds, Curve, Hist, PictureOptions, View};
use crate::analysis::paper::Outcome;
use crate::analysis::{AnalysisError, Case, stats};
use crate::walls::WallSet;
use std::path::Path;

/// `(path relative to the report's directory, caption)` of each figure.
type Figures = Vec<(String, String)>;

/// One histogram's data: colour index, name, counts, range.
type HistData = (usize, String, Vec<usize>, f64, f64);

/// Draws the plots into `plots`; returns `(path relative to DIR, caption)` of each.
pub fn figures(case: &str, outcomes: &[Outcome], plots: &Path) -> Result<Figures, AnalysisError> {
    let mut figs = Vec::new();
    ke_figures(case, outcomes, plots, &mut figs)?;
    histograms(case, outcomes, plots, &mut figs)?;
    if case == "ledge" {
        ledge_profiles(outcomes, plots, &mut figs)?;
    }
    Ok(figs)
}

/// The case's name in plot titles.
fn speed(case: &str) -> &'static str {
    match case {
        "drum-60" => "60 rpm drum",
        "drum-100" => "100 rpm drum",
        _ => "ledge",
    }
}

/// Kinetic energy against time of some combinations (all if `names` is empty).
fn ke_curves<'a>(outcomes: &'a [Outcome], names: &[&str]) -> Vec<Curve<'a>> {
    outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| names.is_empty() || names.contains(&o.combo.name.as_str()))
        .map(|(k, o)| {
            let t = o.run.series.column("time").unwrap_or(&[]);
            let e = o.run.series.column("ke_total").unwrap_or(&[]);
            Curve {
                name: &o.combo.label,
                points: t.iter().cloned().zip(e.iter().cloned()).collect(),
                color: k,
            }
        })
        .collect()
}

/// The kinetic-energy plots: all combinations, then one switch at a time.
fn ke_figures(
    case: &str,
    outcomes: &[Outcome],
    plots: &Path,
    figs: &mut Figures,
) -> Result<(), AnalysisError> {
    let speed = speed(case);
    let (fig_all, fig_pair) = match case {
        "drum-60" => ("Fig. 10", ["Fig. 11", "Fig. 12", "Fig. 13"]),
        "drum-100" => ("Fig. 14", ["Fig. 15", "Fig. 16", "Fig. 17"]),
        _ => ("", ["", "", ""]),
    };
    let mut plot =
        |file: &str, title: String, names: &[&str], caption: String| -> Result<(), AnalysisError> {
            let curves = ke_curves(outcomes, names);
            super::line_plot(
                &plots.join(file),
                &title,
                "time (s)",
                "total kinetic energy (J)",
                &curves,
            )?;
            figs.push((format!("plots/{file}"), caption));
            Ok(())
        };
    plot(
        "ke_all.png",
        format!("Total kinetic energy, {speed}, all combinations"),
        &[],
        format!("total kinetic energy against time, every combination {fig_all}"),
    )?;
    plot(
        "ke_bending.png",
        format!("{speed}: NRD Twist, SSR vs RSR"),
        &["nrd-ssr-twist", "nrd-rsr-twist"],
        format!("SSR against RSR (NRD, twisting on) {}", fig_pair[0]),
    )?;
    plot(
        "ke_twisting.png",
        format!("{speed}: NRD SSR, twisting on vs off"),
        &["nrd-ssr-twist", "nrd-ssr-notwist"],
        format!("twisting on against off (NRD SSR) {}", fig_pair[1]),
    )?;
    plot(
        "ke_damping.png",
        format!("{speed}: SSR Twist, NRD vs RD"),
        &["nrd-ssr-twist", "rd-ssr-twist"],
        format!("NRD against RD (SSR, twisting on) {}", fig_pair[2]),
    )?;
    if case == "ledge" {
        plot(
            "ke_halved.png",
            "ledge: RD Twist, SSR, SSR with coefficients/2, RSR".into(),
            &["rd-ssr-twist", "rd-ssr-twist-half", "rd-rsr-twist"],
            "SSR with halved rolling and twisting coefficients against SSR and RSR (RD, twisting on; Fig. 4e)".into(),
        )?;
    }
    Ok(())
}

/// Histograms of the last frames of NRD SSR Twist and NRD RSR Twist: W
/// for all cases, radial velocity for the drum (Fig. 9).
fn histograms(
    case: &str,
    outcomes: &[Outcome],
    plots: &Path,
    figs: &mut Figures,
) -> Result<(), AnalysisError> {
    let speed = speed(case);
    let pick = ["nrd-ssr-twist", "nrd-rsr-twist"];
    let mut w_sets = Vec::new();
    let mut vr_sets = Vec::new();
    for (k, o) in outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| pick.contains(&o.combo.name.as_str()))
    {
        let f = o.run.frame(o.run.frames.len() - 1)?;
        w_sets.push((
            k,
            &o.combo.label,
            f.w.iter().map(|w| w.length()).collect::<Vec<f64>>(),
        ));
        if let Ok(Case::Drum { geometry, .. }) = o.run.case() {
            vr_sets.push((k, &o.combo.label, geometry.radial_velocity(&f)));
        }
    }
    if !w_sets.is_empty() {
        draw_histogram(
            &plots.join("hist_w.png"),
            &format!("{speed}: particle angular speed W at the end"),
            "W (rad/s)",
            bin(&w_sets, false),
        )?;
        figs.push((
            "plots/hist_w.png".into(),
            "histogram of the particles' angular speed W in the last frame, NRD SSR Twist against NRD RSR Twist".into(),
        ));
    }
    if !vr_sets.is_empty() {
        draw_histogram(
            &plots.join("hist_radial_velocity.png"),
            &format!("{speed}: radial velocity at the end"),
            "radial velocity (m/s, outwards)",
            bin(&vr_sets, true),
        )?;
        figs.push((
            "plots/hist_radial_velocity.png".into(),
            "histogram of the particles' radial velocity in the last frame, NRD SSR Twist against NRD RSR Twist (Fig. 9)".into(),
        ));
    }
    Ok(())
}

/// 40 bins over one range for all sets: up to the 99.5 % quantile of
/// |value|, from 0 or, `symmetric`, from minus that.
fn bin(sets: &[(usize, &String, Vec<f64>)], symmetric: bool) -> Vec<HistData> {
    let all: Vec<f64> = sets.iter().flat_map(|s| s.2.iter().cloned()).collect();
    let hi = stats::quantile(&all.iter().map(|x| x.abs()).collect::<Vec<_>>(), 0.995).max(1e-9);
    let lo = if symmetric { -hi } else { 0.0 };
    sets.iter()
        .map(|s| (s.0, s.1.clone(), stats::histogram(&s.2, lo, hi, 40), lo, hi))
        .collect()
}

fn draw_histogram(
    path: &Path,
    title: &str,
    x: &str,
    hs: Vec<HistData>,
) -> Result<(), AnalysisError> {
    let h: Vec<Hist> = hs
        .iter()
        .map(|h| Hist {
            name: &h.1,
            counts: h.2.clone(),
            lo: h.3,
            hi: h.4,
            color: h.0,
        })
        .collect();
    super::histogram_plot(path, title, x, &h)
}

/// The binned top-surface profiles of every ledge combination.
fn ledge_profiles(
    outcomes: &[Outcome],
    plots: &Path,
    figs: &mut Figures,
) -> Result<(), AnalysisError> {
    let mut curves = Vec::new();
    for (k, o) in outcomes.iter().enumerate() {
        if let Ok(Case::Ledge { geometry }) = o.run.case() {
            let f = o.run.frame(o.run.frames.len() - 1)?;
            let on = geometry.on_ledge(&f);
            let r = on.iter().map(|&i| f.radius[i]).sum::<f64>() / on.len().max(1) as f64;
            let p = geometry.profile(&f, &on, 2.0 * r.max(1e-6));
            curves.push(Curve {
                name: &o.combo.label,
                points: p.s.iter().cloned().zip(p.h.iter().cloned()).collect(),
                color: k,
            });
        }
    }
    super::line_plot(
        &plots.join("ledge_profiles.png"),
        "ledge: pile surface on the fixed section",
        "across the ledge (m)",
        "surface height above the ledge (m)",
        &curves,
    )?;
    figs.push((
        "plots/ledge_profiles.png".into(),
        "the binned top-surface profiles the angles of repose are fitted to".into(),
    ));
    Ok(())
}

/// Pictures of every combination at the end and at `times` into `dir`,
/// on one colour scale and one frame of view; returns paths relative to
/// the report's directory.
pub fn draw_pictures(
    outcomes: &[Outcome],
    times: &[f64],
    dir: &Path,
) -> Result<Vec<String>, AnalysisError> {
    let view = View::front();
    // frames to draw: (outcome, frame index, suffix)
    let mut todo = Vec::new();
    for (k, o) in outcomes.iter().enumerate() {
        let last = o.run.frames.len() - 1;
        todo.push((k, last, "end".to_string()));
        for &t in times {
            if let Some(i) = o.run.frame_near(t) {
                todo.push((k, i, format!("t{:.2}", o.run.frames[i].0)));
            }
        }
    }
    let mut frames = Vec::new();
    for (k, i, s) in &todo {
        frames.push((*k, s.clone(), outcomes[*k].run.frame(*i)?));
    }
    let all_w: Vec<f64> = frames
        .iter()
        .flat_map(|f| f.2.w.iter().map(|w| w.length()))
        .collect();
    let w_max = stats::quantile(&all_w, 0.99).max(1.0);
    let mut b = Bounds::empty();
    for o in outcomes {
        let mut walls = WallSet::new(o.run.loaded.setup.walls.clone());
        walls.update(0.0);
        b.add_walls(&walls, &view);
        b.add_frame(&o.run.frame(0)?, &view);
    }
    for f in &frames {
        b.add_frame(&f.2, &view);
    }
    let bounds = b.padded(0.03);
    let mut out = Vec::new();
    for (k, suffix, f) in frames {
        let o = &outcomes[k];
        let mut walls = WallSet::new(o.run.loaded.setup.walls.clone());
        walls.update(f.time);
        let file = format!("{}_{suffix}.png", o.combo.name);
        super::picture(
            &dir.join(&file),
            &f,
            &walls,
            &PictureOptions {
                view,
                bounds,
                w_max,
                width: 560,
                title: format!("{}, t = {:.2} s", o.combo.label, f.time),
            },
        )?;
        out.push(format!("pictures/{file}"));
    }
    Ok(out)
}

/// The flow rate of a hopper run against time, into a PNG at `path`: the
/// deleted mass's centred difference over 0.1 s, the rate fitted over the
/// steady window and its halves, and the Beverloo rate.
pub fn hopper_discharge(
    path: &Path,
    series: &crate::analysis::Table,
    m: &crate::analysis::HopperMetrics,
) -> Result<(), AnalysisError> {
    use crate::analysis::hopper;
    let c = hopper::Columns::of(series)?;
    let end = c.t.last().cloned().unwrap_or(0.0);
    let mid = 0.5 * (m.window_start_s + m.window_end_s);
    let flat = |a: f64, b: f64, y: f64| vec![(a, y), (b, y)];
    let fit = format!("steady window: {:.4} kg/s", m.discharge_rate_kg_s);
    let bev = format!(
        "Beverloo, C = {}, k = {}: {:.4} kg/s",
        m.c, m.k, m.beverloo_kg_s
    );
    let curves = [
        Curve {
            name: "flow rate (0.1 s differences)",
            points: hopper::rate_curve(c.t, c.deleted, 0.1),
            color: 0,
        },
        Curve {
            name: &bev,
            points: flat(m.discharge_start_s, end, m.beverloo_kg_s),
            color: 1,
        },
        Curve {
            name: &fit,
            points: flat(m.window_start_s, m.window_end_s, m.discharge_rate_kg_s),
            color: 2,
        },
        Curve {
            name: "window halves",
            points: vec![
                (m.window_start_s, m.rate_first_half_kg_s),
                (mid, m.rate_first_half_kg_s),
                (mid, m.rate_second_half_kg_s),
                (m.window_end_s, m.rate_second_half_kg_s),
            ],
            color: 3,
        },
    ];
    // the rate fills the upper left; the space under the plateau is empty
    super::line_plot_at(
        path,
        &format!(
            "Silo discharge, D = {:.1} mm, d = {:.2} mm",
            1e3 * m.orifice_diameter_m,
            1e3 * m.particle_diameter_m
        ),
        "time (s)",
        "mass flow rate (kg/s)",
        &curves,
        plotters::prelude::SeriesLabelPosition::LowerMiddle,
    )
}
