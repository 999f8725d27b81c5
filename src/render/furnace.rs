//! The furnace figures of `scree analyze`: the burden surface profile
//! after each batch, the radial ore/coke ratio, and the particles at the
//! end of the last batch coloured by material, seen from the side (a slab
//! through the axis) and from above.

use super::{Bounds, Curve, FONT, View, clip, ensure_font, err, line_plot, palette};
use crate::analysis::{AnalysisError, Frame, FurnaceMetrics, RunDir};
use crate::walls::WallSet;
use glam::DVec3;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Draws the figures into `dir`; returns their paths.
pub fn figures(
    run: &RunDir,
    m: &FurnaceMetrics,
    dir: &Path,
) -> Result<Vec<PathBuf>, AnalysisError> {
    let mut out = Vec::new();
    let profile = dir.join("furnace-profile.png");
    let edge = m.bin_radius_m.len() as f64 * m.bin_width_m;
    let stock = Curve {
        name: "stock level",
        points: vec![(0.0, 0.0), (edge, 0.0)],
        color: 7,
    };
    let curves: Vec<Curve> = (m.batches.iter().enumerate())
        .map(|(k, b)| Curve {
            name: &b.name,
            points: points(&m.bin_radius_m, &b.profile.height_m),
            color: k,
        })
        .chain([stock])
        .collect();
    line_plot(
        &profile,
        "Burden surface after each batch",
        "radius (m)",
        "height above the stock level (m)",
        &curves,
    )?;
    out.push(profile);
    let oc = dir.join("furnace-oc.png");
    let curves = [
        Curve {
            name: "by mass (kg/kg)",
            points: points(&m.bin_radius_m, &m.ore_coke.oc_mass_ratio),
            color: 0,
        },
        Curve {
            name: "by layer thickness (m/m)",
            points: points(&m.bin_radius_m, &m.ore_coke.oc_thickness_ratio),
            color: 1,
        },
    ];
    line_plot(
        &oc,
        "Ore/coke ratio against radius",
        "radius (m)",
        "O/C",
        &curves,
    )?;
    out.push(oc);
    // the frame at the end of the last batch
    let t_end = m.batches.iter().rev().find_map(|b| b.end_time_s);
    let Some(k) = t_end.and_then(|t| run.frame_near(t)) else {
        return Ok(out);
    };
    let f = run.frame(k)?;
    let mut walls = WallSet::new(run.loaded.setup.walls.clone());
    walls.update(f.time);
    let names: Vec<String> = run
        .loaded
        .setup
        .materials
        .iter()
        .map(|m| m.name.clone())
        .collect();
    let half = 2.0 * m.bin_width_m;
    let big = m.throat_radius_m;
    let side = dir.join("furnace-side.png");
    material_picture(
        &side,
        &f,
        &walls,
        (
            View::front(),
            [-big, big],
            [m.stock_level_m, m.stock_level_m + 0.5 * big],
            None,
        ),
        |x| x.y.abs() < half,
        &names,
        &format!("Side view at {:.2} s, slab |y| < {half:.3} m", f.time),
    )?;
    out.push(side);
    let top = dir.join("furnace-top.png");
    let above = View {
        right: DVec3::X,
        up: DVec3::Y,
    };
    material_picture(
        &top,
        &f,
        &walls,
        (above, [-big, big], [-big, big], Some(big)),
        |_| true,
        &names,
        &format!("Top view at {:.2} s, throat circle r = {big:.3} m", f.time),
    )?;
    out.push(top);
    Ok(out)
}

/// `(r, y)` of the bins that have a value.
fn points(r: &[f64], y: &[Option<f64>]) -> Vec<(f64, f64)> {
    r.iter()
        .zip(y)
        .filter_map(|(r, y)| Some((*r, (*y)?)))
        .collect()
}

/// How a picture looks at the scene: the view, the horizontal and
/// vertical view ranges (m) it shows at least, and the radius (m) of a
/// circle about the origin to outline (the throat, seen from above).
type Scene = (View, [f64; 2], [f64; 2], Option<f64>);

/// The particles of `f` that `keep` takes, coloured by material (legend
/// from `names`), with the walls' outlines, seen as `scene` says.
fn material_picture(
    path: &Path,
    f: &Frame,
    walls: &WallSet,
    (view, sx, sy, circle): Scene,
    keep: impl Fn(DVec3) -> bool,
    names: &[String],
    title: &str,
) -> Result<(), AnalysisError> {
    ensure_font();
    let mut b = Bounds::empty();
    b.add_walls(walls, &view);
    b.add(sx[0], sy[0], 0.0);
    b.add(sx[1], sy[1], 0.0);
    let chosen: Vec<usize> = (0..f.len()).filter(|&i| keep(f.x[i])).collect();
    for &i in &chosen {
        b.add(f.x[i].dot(view.right), f.x[i].dot(view.up), f.radius[i]);
    }
    let b = b.padded(0.03);
    let (bw, bh) = (b.x[1] - b.x[0], b.y[1] - b.y[0]);
    let scene_w = 800u32;
    let scale = scene_w as f64 / bw;
    let scene_h = ((bh * scale).round() as u32).clamp(64, 1600);
    let (top, legend_w) = (34u32, 160u32);
    let root =
        BitMapBackend::new(path, (scene_w + legend_w, scene_h + top + 10)).into_drawing_area();
    let e = err(path);
    root.fill(&WHITE).map_err(&e)?;
    let px = |x: f64, y: f64| -> (i32, i32) {
        (
            ((x - b.x[0]) * scale).round() as i32,
            top as i32 + ((b.y[1] - y) * scale).round() as i32,
        )
    };
    let fwd = view.forward();
    let mut order = chosen;
    order.sort_by(|&i, &j| f.x[j].dot(fwd).total_cmp(&f.x[i].dot(fwd)));
    let mut used = std::collections::BTreeSet::new();
    for i in order {
        let m = f.material.get(i).copied().unwrap_or(0) as usize;
        used.insert(m);
        let c = palette(m);
        let r = (f.radius[i] * scale).max(1.0).round() as i32;
        let at = px(f.x[i].dot(view.right), f.x[i].dot(view.up));
        root.draw(&Circle::new(at, r, c.filled())).map_err(&e)?;
        if r >= 4 {
            let edge = RGBColor(c.0 / 2, c.1 / 2, c.2 / 2);
            root.draw(&Circle::new(at, r, edge.stroke_width(1)))
                .map_err(&e)?;
        }
    }
    for (_, mesh) in walls.drawn(2.0 * bw.max(bh)) {
        for poly in &mesh.polys {
            let pts: Vec<DVec3> = poly.iter().map(|&i| mesh.points[i as usize]).collect();
            for k in 0..pts.len() {
                let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
                let a = (p.dot(view.right), p.dot(view.up));
                let c = (q.dot(view.right), q.dot(view.up));
                if (a.0 - c.0).abs() + (a.1 - c.1).abs() < 1e-12 {
                    continue;
                }
                if let Some((a, c)) = clip(a, c, &b) {
                    root.draw(&PathElement::new(
                        vec![px(a.0, a.1), px(c.0, c.1)],
                        BLACK.mix(0.6).stroke_width(1),
                    ))
                    .map_err(&e)?;
                }
            }
        }
    }
    if let Some(r) = circle {
        let ring: Vec<(i32, i32)> = (0..=180)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 180.0;
                px(r * a.cos(), r * a.sin())
            })
            .collect();
        root.draw(&PathElement::new(ring, BLACK.stroke_width(2)))
            .map_err(&e)?;
    }
    let font = (FONT, 18).into_font().color(&BLACK);
    root.draw(&Text::new(title.to_string(), (8, 8), font))
        .map_err(&e)?;
    let small = (FONT, 14).into_font().color(&BLACK);
    for (row, m) in used.iter().enumerate() {
        let (x, y) = (scene_w as i32 + 14, top as i32 + 14 + 24 * row as i32);
        root.draw(&Rectangle::new(
            [(x, y), (x + 16, y + 16)],
            palette(*m).filled(),
        ))
        .map_err(&e)?;
        let name = names
            .get(*m)
            .cloned()
            .unwrap_or_else(|| format!("material {m}"));
        root.draw(&Text::new(name, (x + 22, y), small.clone()))
            .map_err(&e)?;
    }
    root.present().map_err(&e)?;
    Ok(())
}
