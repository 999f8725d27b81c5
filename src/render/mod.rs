//! Pictures and plots as PNG, drawn by scree itself (plotters' bitmap
//! backend, text in the bundled DejaVu Sans subset so no system fonts are
//! needed).
//!
//! - [`picture`]: the particles of one frame seen along a view direction,
//!   discs in painter's order (far first), coloured by W = |angular
//!   velocity| with a colour bar, the walls outlined;
//! - [`line_plot`]: curves against time (the kinetic-energy figures);
//! - [`histogram_plot`]: step histograms overlaid;
//! - [`figures`]: the plots and pictures of a reproduced case;
//! - [`furnace`]: the furnace figures of `scree analyze`;
//! - [`write_report`]: a reproduced case's report with its figures.

pub mod figures;
pub mod furnace;
mod furnace_report;
mod plots;
mod report;
pub use plots::{Curve, Hist, histogram_plot, line_plot, line_plot_at, palette};
pub use report::write_report;

use crate::analysis::{AnalysisError, Frame};
use crate::walls::WallSet;
use glam::DVec3;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// The font every text is drawn in.
pub const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");
static REGISTER: Once = Once::new();

/// Registers the bundled font with plotters (once per process).
pub fn ensure_font() {
    REGISTER.call_once(|| {
        // the bundled file is a valid TrueType font: a failure here is a build defect
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .unwrap_or_else(|_| panic!("the bundled font does not parse"));
    });
}

fn err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> AnalysisError + '_ {
    move |e| AnalysisError::Draw {
        path: path.to_path_buf(),
        message: format!("{e:?}"),
    }
}

/// A jet-like colour map: blue (0) - cyan - green - yellow - red (1).
pub fn colormap(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [0.0, 0.0, 0.85]),
        (0.25, [0.0, 0.75, 1.0]),
        (0.5, [0.1, 0.85, 0.2]),
        (0.75, [1.0, 0.85, 0.0]),
        (1.0, [0.85, 0.0, 0.0]),
    ];
    let k = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(3);
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let f = (t - a.0) / (b.0 - a.0);
    let c = |i: usize| ((a.1[i] + f * (b.1[i] - a.1[i])) * 255.0).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// How the scene is projected: screen right and up as world directions; the
/// viewer looks along `up x right`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Screen right as a world unit direction.
    pub right: DVec3,
    /// Screen up as a world unit direction, normal to `right`.
    pub up: DVec3,
}

impl View {
    /// The front view of both paper cases: x to the right, z up, looking along +y.
    pub fn front() -> Self {
        View {
            right: DVec3::X,
            up: DVec3::Z,
        }
    }

    /// Viewing direction (away from the viewer).
    pub fn forward(&self) -> DVec3 {
        self.up.cross(self.right)
    }
}

/// A world rectangle in view coordinates (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest and largest horizontal view coordinate (m).
    pub x: [f64; 2],
    /// Smallest and largest vertical view coordinate (m).
    pub y: [f64; 2],
}

impl Bounds {
    /// Bounds holding nothing, to be grown.
    pub fn empty() -> Self {
        Bounds {
            x: [f64::INFINITY, f64::NEG_INFINITY],
            y: [f64::INFINITY, f64::NEG_INFINITY],
        }
    }

    /// Grows to hold `(x, y)` with a margin `r`.
    pub fn add(&mut self, x: f64, y: f64, r: f64) {
        if x.is_finite() && y.is_finite() {
            self.x = [self.x[0].min(x - r), self.x[1].max(x + r)];
            self.y = [self.y[0].min(y - r), self.y[1].max(y + r)];
        }
    }

    /// Grows by `f` of the larger side on every side; a unit square if empty.
    pub fn padded(self, f: f64) -> Self {
        if !(self.x[0] < self.x[1] && self.y[0] < self.y[1]) {
            return Bounds {
                x: [-0.5, 0.5],
                y: [-0.5, 0.5],
            };
        }
        let m = f * (self.x[1] - self.x[0]).max(self.y[1] - self.y[0]);
        Bounds {
            x: [self.x[0] - m, self.x[1] + m],
            y: [self.y[0] - m, self.y[1] + m],
        }
    }

    /// Adds every particle of a frame.
    pub fn add_frame(&mut self, f: &Frame, view: &View) {
        for (x, r) in f.x.iter().zip(&f.radius) {
            self.add(x.dot(view.right), x.dot(view.up), *r);
        }
    }

    /// Adds the outline of every active surface; of an infinite plane, only its reference point.
    pub fn add_walls(&mut self, walls: &WallSet, view: &View) {
        use crate::walls::{Analytic, Placed};
        let analytic = (walls.analytic.iter().filter(|s| s.active)).map(|s| match s.shape {
            Analytic::Plane(p) => vec![p.point],
            shape => shape.polygons(0.0).points,
        });
        let meshes =
            (walls.meshes.iter().filter(|s| s.active)).map(|s| s.shape.polygons(0.0).points);
        for p in analytic.chain(meshes).flatten() {
            self.add(p.dot(view.right), p.dot(view.up), 0.0);
        }
    }
}

/// Clips the segment `a-b` to the rectangle (Liang-Barsky).
fn clip(a: (f64, f64), b: (f64, f64), r: &Bounds) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x[0]),
        (dx, r.x[1] - a.0),
        (-dy, a.1 - r.y[0]),
        (dy, r.y[1] - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Options of a [`picture`].
#[derive(Clone, Debug)]
pub struct PictureOptions {
    /// The projection.
    pub view: View,
    /// The part of the scene drawn (m).
    pub bounds: Bounds,
    /// W (rad/s) at the top of the colour scale.
    pub w_max: f64,
    /// Width of the scene in pixels (the colour bar is added to the right).
    pub width: u32,
    /// Title drawn above the scene.
    pub title: String,
}

/// Draws the particles of `frame` and the outlines of `walls` (as they are
/// at the frame's time) into a PNG at `path`.
pub fn picture(
    path: &Path,
    frame: &Frame,
    walls: &WallSet,
    o: &PictureOptions,
) -> Result<(), AnalysisError> {
    ensure_font();
    let b = o.bounds;
    let (bw, bh) = (b.x[1] - b.x[0], b.y[1] - b.y[0]);
    let scene_w = o.width.max(64);
    let scale = scene_w as f64 / bw;
    let scene_h = (bh * scale).round().max(64.0) as u32;
    let (top, bar_w) = (34u32, 110u32);
    let (w, h) = (scene_w + bar_w, scene_h + top + 10);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    let e = err(path);
    root.fill(&WHITE).map_err(&e)?;
    let px = |x: f64, y: f64| -> (i32, i32) {
        (
            ((x - b.x[0]) * scale).round() as i32,
            top as i32 + ((b.y[1] - y) * scale).round() as i32,
        )
    };
    // particles, far first
    let fwd = o.view.forward();
    let mut order: Vec<usize> = (0..frame.len()).collect();
    order.sort_by(|&i, &j| frame.x[j].dot(fwd).total_cmp(&frame.x[i].dot(fwd)));
    let w_max = if o.w_max > 0.0 { o.w_max } else { 1.0 };
    for k in order {
        let x = frame.x[k];
        let (sx, sy) = (x.dot(o.view.right), x.dot(o.view.up));
        if sx < b.x[0] || sx > b.x[1] || sy < b.y[0] || sy > b.y[1] {
            continue;
        }
        let c = colormap(frame.w[k].length() / w_max);
        let r = (frame.radius[k] * scale).max(1.0);
        let center = px(sx, sy);
        root.draw(&Circle::new(center, r.round() as i32, c.filled()))
            .map_err(&e)?;
        if r >= 4.0 {
            let edge = RGBColor(c.0 / 2, c.1 / 2, c.2 / 2);
            root.draw(&Circle::new(center, r.round() as i32, edge.stroke_width(1)))
                .map_err(&e)?;
        }
    }
    // walls: polygon edges, except faces seen face-on (drum caps, front and back walls)
    let clip_rect = Bounds {
        x: [b.x[0], b.x[1]],
        y: [b.y[0], b.y[1]],
    };
    for (_, mesh) in walls.drawn(2.0 * bw.max(bh)) {
        for poly in &mesh.polys {
            let pts: Vec<DVec3> = poly.iter().map(|&i| mesh.points[i as usize]).collect();
            if pts.len() >= 3 {
                let n = (pts[1] - pts[0]).cross(pts[2] - pts[0]).normalize_or_zero();
                if n.dot(fwd).abs() > 0.99 {
                    continue;
                }
            }
            for k in 0..pts.len() {
                let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
                let a = (p.dot(o.view.right), p.dot(o.view.up));
                let c = (q.dot(o.view.right), q.dot(o.view.up));
                if (a.0 - c.0).abs() + (a.1 - c.1).abs() < 1e-12 {
                    continue;
                }
                if let Some((a, c)) = clip(a, c, &clip_rect) {
                    root.draw(&PathElement::new(
                        vec![px(a.0, a.1), px(c.0, c.1)],
                        BLACK.stroke_width(2),
                    ))
                    .map_err(&e)?;
                }
            }
        }
    }
    // title and colour bar
    let font = (FONT, 18).into_font().color(&BLACK);
    root.draw(&Text::new(o.title.clone(), (8, 8), font))
        .map_err(&e)?;
    let (x0, y0, bar_h) = (
        scene_w as i32 + 20,
        top as i32 + 10,
        scene_h.min(360) as i32 - 20,
    );
    let steps = 100;
    for s in 0..steps {
        let t = 1.0 - s as f64 / steps as f64;
        let ya = y0 + bar_h * s / steps;
        let yb = y0 + bar_h * (s + 1) / steps;
        root.draw(&Rectangle::new(
            [(x0, ya), (x0 + 22, yb)],
            colormap(t).filled(),
        ))
        .map_err(&e)?;
    }
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + 22, y0 + bar_h)],
        BLACK.stroke_width(1),
    ))
    .map_err(&e)?;
    let small = (FONT, 14).into_font().color(&BLACK);
    for k in 0..=4 {
        let v = w_max * (4 - k) as f64 / 4.0;
        let y = y0 + bar_h * k / 4;
        root.draw(&Text::new(tick(v), (x0 + 27, y - 7), small.clone()))
            .map_err(&e)?;
    }
    root.draw(&Text::new("W (rad/s)", (x0 - 6, y0 + bar_h + 8), small))
        .map_err(&e)?;
    root.present().map_err(&e)?;
    Ok(())
}

/// A colour-bar tick label with about three significant digits.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 || a == 0.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::test_dir;
    use crate::walls::{Cylinder, Shape, Wall};

    fn is_png(path: &Path) -> bool {
        let b = std::fs::read(path).unwrap();
        b.len() > 1000 && b.starts_with(b"\x89PNG\r\n\x1a\n")
    }

    #[test]
    fn colormap_ends_and_clip() {
        assert_eq!(colormap(0.0), RGBColor(0, 0, 217));
        assert_eq!(colormap(1.0), RGBColor(217, 0, 0));
        assert_eq!(colormap(f64::NAN), colormap(0.0));
        let r = Bounds {
            x: [0.0, 1.0],
            y: [0.0, 1.0],
        };
        assert_eq!(
            clip((-1.0, 0.5), (2.0, 0.5), &r),
            Some(((0.0, 0.5), (1.0, 0.5)))
        );
        assert_eq!(clip((-1.0, 2.0), (2.0, 2.0), &r), None);
    }

    #[test]
    fn draws_a_picture_and_plots() {
        let dir = test_dir("render");
        let mut f = Frame::default();
        for k in 0..50 {
            let a = k as f64 * 0.3;
            f.x.push(DVec3::new(0.1 * a.cos(), 0.01 * k as f64, 0.1 * a.sin()));
            f.radius.push(0.007);
            f.v.push(DVec3::ZERO);
            f.w.push(DVec3::new(0.0, k as f64, 0.0));
            f.id.push(k);
        }
        let drum = Wall {
            name: "drum".into(),
            shapes: vec![Shape::Cylinder(Cylinder {
                center: DVec3::ZERO,
                axis: DVec3::Y,
                radius: 0.1485,
                half_length: 0.1,
            })],
            motion: Vec::new(),
            mesh: None,
            remove_at: None,
        };
        let walls = WallSet::new(vec![drum]);
        let view = View::front();
        let mut b = Bounds::empty();
        b.add_frame(&f, &view);
        b.add_walls(&walls, &view);
        let o = PictureOptions {
            view,
            bounds: b.padded(0.03),
            w_max: 49.0,
            width: 300,
            title: "test".into(),
        };
        let p = dir.join("pic.png");
        picture(&p, &f, &walls, &o).unwrap();
        assert!(is_png(&p));
        let l = dir.join("line.png");
        let c = Curve {
            name: "a",
            points: (0..10).map(|k| (k as f64, (k * k) as f64)).collect(),
            color: 0,
        };
        line_plot(&l, "t", "x", "y", &[c]).unwrap();
        assert!(is_png(&l));
        let h = dir.join("hist.png");
        let hist = Hist {
            name: "h",
            counts: vec![1, 3, 2],
            lo: 0.0,
            hi: 3.0,
            color: 1,
        };
        histogram_plot(&h, "h", "x", &[hist]).unwrap();
        assert!(is_png(&h));
    }
}
