//! Plots against time and histograms ([`line_plot`], [`histogram_plot`]).

use super::{FONT, ensure_font, err};
use crate::analysis::AnalysisError;
use plotters::prelude::*;
use std::path::Path;

/// Distinct line colours.
pub fn palette(k: usize) -> RGBColor {
    const P: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    P[k % P.len()]
}

/// Range of finite values, widened if degenerate.
fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo.partial_cmp(&hi).is_none_or(|o| o.is_gt()) {
        (0.0, 1.0)
    } else if hi - lo < 1e-300 {
        (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
    } else {
        (lo, hi)
    }
}

/// One named curve of a plot.
pub struct Curve<'a> {
    /// Legend label.
    pub name: &'a str,
    /// The points `(x, y)`, in plot units.
    pub points: Vec<(f64, f64)>,
    /// Index into [`palette`].
    pub color: usize,
}

/// Curves on common axes, with a legend at the upper left, into a PNG at `path`.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<(), AnalysisError> {
    line_plot_at(
        path,
        title,
        x_label,
        y_label,
        curves,
        SeriesLabelPosition::UpperLeft,
    )
}

/// [`line_plot`] with the legend at `legend`, for curves that fill the upper left.
pub fn line_plot_at(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    legend: SeriesLabelPosition,
) -> Result<(), AnalysisError> {
    ensure_font();
    let (x0, x1) = range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)));
    let (y0, y1) = range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)));
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    let e = err(path);
    root.fill(&WHITE).map_err(&e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..(y1 + 0.05 * (y1 - y0)))
        .map_err(&e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(&e)?;
    for c in curves {
        let col = palette(c.color);
        chart
            .draw_series(LineSeries::new(
                c.points.iter().cloned().filter(|p| p.1.is_finite()),
                col.stroke_width(2),
            ))
            .map_err(&e)?
            .label(c.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .position(legend)
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(&e)?;
    root.present().map_err(&e)?;
    Ok(())
}

/// One named histogram: counts of equal bins over `[lo, hi]`.
pub struct Hist<'a> {
    /// Legend label.
    pub name: &'a str,
    /// Counts per bin.
    pub counts: Vec<usize>,
    /// Lower edge of the first bin.
    pub lo: f64,
    /// Upper edge of the last bin.
    pub hi: f64,
    /// Index into [`palette`].
    pub color: usize,
}

/// Histograms overlaid as step outlines (fraction of particles per bin).
pub fn histogram_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    hists: &[Hist],
) -> Result<(), AnalysisError> {
    let curves: Vec<Curve> = hists
        .iter()
        .map(|h| {
            let n = h.counts.len().max(1);
            let total = h.counts.iter().sum::<usize>().max(1) as f64;
            let width = (h.hi - h.lo) / n as f64;
            let mut pts = vec![(h.lo, 0.0)];
            for (k, &c) in h.counts.iter().enumerate() {
                let f = c as f64 / total;
                pts.push((h.lo + k as f64 * width, f));
                pts.push((h.lo + (k + 1) as f64 * width, f));
            }
            pts.push((h.hi, 0.0));
            Curve {
                name: h.name,
                points: pts,
                color: h.color,
            }
        })
        .collect();
    line_plot(path, title, x_label, "fraction of particles", &curves)
}
