//! A design study's plot: two dimensions as axes, each design a dot (or, when the designs
//! fill a grid of those two dimensions, a cell: a heat map) coloured by one measure through
//! viridis with its colour bar; designs without a value of the measure (a failed stage, an
//! empty cell) hollow grey; the base design marked with a ring. World coordinates: the two
//! dimensions' values. [`study_plot_of`] makes it from a collected study, for
//! `fivebar study plot` and the app's study window alike.

use super::super::camera::Ortho2d;
use super::super::canvas::{Canvas, Layer, Rect};
use super::super::font::{Align, FontAtlas};
use super::super::palette;
use super::axes::{axes_2d, chrome, fmt_tick, ticks};
use crate::model::{DesignParams, PARAM_NAMES};
use crate::study::StudyError;
use crate::study::runner::Collected;

/// The plot of `collected` with `x`, `y` and `color` columns of its table (dimensions or
/// measures, [`crate::study::is_column`]): the designs that have both coordinates, in study
/// order, and for each point its row in `collected.results` (a design whose measure on an axis
/// is missing, a failed stage, is left out; its colour may be missing: hollow grey). `base`
/// marks the base design; `selected` is a row of `collected.results`.
pub fn study_plot_of(
    collected: &Collected,
    base: &DesignParams,
    [x, y, color]: [&str; 3],
    selected: Option<usize>,
) -> Result<(StudyPlot, Vec<usize>), StudyError> {
    for (axis, name) in [("x", x), ("y", y), ("colour", color)] {
        if !crate::study::is_column(name) {
            return Err(StudyError::UnknownColumn {
                axis,
                name: name.to_owned(),
            });
        }
    }
    let base_value = |n: &str| {
        PARAM_NAMES
            .iter()
            .position(|p| *p == n)
            .map_or(0.0, |k| base.to_array()[k])
    };
    let (mut points, mut rows) = (Vec::new(), Vec::new());
    for (row, (_, r)) in collected.results.iter().enumerate() {
        if let (Some(vx), Some(vy)) = (r.column(x), r.column(y)) {
            points.push(([vx, vy], r.column(color)));
            rows.push(row);
        }
    }
    let status = &collected.status;
    let plot = StudyPlot {
        title: format!(
            "{}: {} of {} designs, colour {color}",
            status.study, status.done, status.designs
        ),
        x_name: x.to_owned(),
        y_name: y.to_owned(),
        color_name: color.to_owned(),
        selected: selected.and_then(|row| rows.iter().position(|&r| r == row)),
        points,
        base: [base_value(x), base_value(y)],
    };
    Ok((plot, rows))
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyPlot {
    /// Title (the study's name and the counts).
    pub title: String,
    /// Axis names.
    pub x_name: String,
    /// See `x_name`.
    pub y_name: String,
    /// The colour's name.
    pub color_name: String,
    /// (x, y, colour value) of every design, in study order.
    pub points: Vec<([f64; 2], Option<f64>)>,
    /// The base design's (x, y).
    pub base: [f64; 2],
    /// Index into `points` of a selected design (drawn with a black ring).
    pub selected: Option<usize>,
}

impl StudyPlot {
    /// The distinct x and y values when every pair of them is a design (a full grid), sorted.
    fn grid(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let distinct = |k: usize| {
            let mut v: Vec<f64> = self.points.iter().map(|p| p.0[k]).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (xs, ys) = (distinct(0), distinct(1));
        let full = xs.len() >= 2 && ys.len() >= 2 && xs.len() * ys.len() == self.points.len();
        full.then_some((xs, ys))
    }

    /// Least and largest finite colour value.
    fn color_range(&self) -> Option<[f64; 2]> {
        let vals = self
            .points
            .iter()
            .filter_map(|p| p.1)
            .filter(|v| v.is_finite());
        let lo = vals.clone().fold(f64::INFINITY, f64::min);
        let hi = vals.fold(f64::NEG_INFINITY, f64::max);
        (lo <= hi).then_some([lo, hi])
    }
}

/// The extent of grid cell `k` of the sorted values `v` (at least two): halfway to each
/// neighbour, as far beyond the outermost values as to their neighbours.
fn cell_edges(v: &[f64], k: usize) -> [f64; 2] {
    let n = v.len();
    let lo = if k == 0 {
        v[0] - 0.5 * (v[1] - v[0])
    } else {
        0.5 * (v[k - 1] + v[k])
    };
    let hi = if k + 1 == n {
        v[n - 1] + 0.5 * (v[n - 1] - v[n - 2])
    } else {
        0.5 * (v[k] + v[k + 1])
    };
    [lo, hi]
}

/// Draws the plot into `rect`; returns its camera (for picking: the nearest design to a click).
pub fn draw_study_plot(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    plot: &StudyPlot,
    rect: Rect,
) -> Ortho2d {
    let c = chrome(canvas, atlas, rect, &plot.title, true);
    let t = c.text_px;
    let bar_w = t * 5.5;
    let area = c.plot.inset(0.0, 0.0, bar_w, 0.0);
    let grid = plot.grid();
    // A heat map spans its cells exactly (each reaches halfway to its neighbours); a scatter
    // plot gets a margin around its outermost designs and the base design.
    let cam = match &grid {
        Some((xs, ys)) => Ortho2d::fit(
            [cell_edges(xs, 0)[0], cell_edges(xs, xs.len() - 1)[1]],
            [cell_edges(ys, 0)[0], cell_edges(ys, ys.len() - 1)[1]],
            area,
            false,
        ),
        None => {
            let range = |k: usize| {
                let v = plot.points.iter().map(|p| p.0[k]).chain([plot.base[k]]);
                let (lo, hi) = (
                    v.clone().fold(f64::INFINITY, f64::min),
                    v.fold(f64::NEG_INFINITY, f64::max),
                );
                let span = (hi - lo).abs().max(1e-9);
                [lo - 0.06 * span, hi + 0.06 * span]
            };
            Ortho2d::fit(range(0), range(1), area, false)
        }
    };
    let colors = plot.color_range();
    let color_of = |v: Option<f64>| match (v.filter(|v| v.is_finite()), colors) {
        (Some(v), Some([lo, hi])) => Some(palette::viridis(if hi > lo {
            (v - lo) / (hi - lo)
        } else {
            0.5
        })),
        _ => None,
    };
    let dot = (t * 0.45).max(4.0);
    match &grid {
        Some((xs, ys)) => {
            for (p, value) in &plot.points {
                let i = xs.partition_point(|x| *x < p[0]);
                let j = ys.partition_point(|y| *y < p[1]);
                let ([x0, x1], [y0, y1]) = (cell_edges(xs, i), cell_edges(ys, j));
                let (a, b) = (cam.to_px([x0, y1]), cam.to_px([x1, y0]));
                let r = Rect::new(a[0], a[1], b[0] - a[0], b[1] - a[1]);
                match color_of(*value) {
                    Some(col) => canvas.rect(Layer::Over, r, col),
                    None => {
                        canvas.rect(Layer::Over, r, palette::BACKDROP);
                        canvas.rect_outline(Layer::Over, r, 1.0, palette::FRAGMENT);
                    }
                }
            }
        }
        None => {
            for (p, value) in &plot.points {
                let q = cam.to_px(*p);
                let r = Rect::new(q[0] - dot, q[1] - dot, 2.0 * dot, 2.0 * dot);
                match color_of(*value) {
                    Some(col) => canvas.rect(Layer::Over, r, col),
                    None => canvas.rect_outline(Layer::Over, r, 1.5, palette::MUTED),
                }
            }
        }
    }
    let ring = |canvas: &mut Canvas, p: [f64; 2], size: f32, color| {
        let q = cam.to_px(p);
        canvas.rect_outline(
            Layer::Over,
            Rect::new(q[0] - size, q[1] - size, 2.0 * size, 2.0 * size),
            2.0,
            color,
        );
    };
    ring(canvas, plot.base, dot * 1.9, palette::INPUT_SINGULAR);
    if let Some(p) = plot.selected.and_then(|k| plot.points.get(k)) {
        ring(canvas, p.0, dot * 2.4, palette::INK);
    }
    axes_2d(canvas, atlas, &cam, t, (&plot.x_name, &plot.y_name), false);
    // Colour bar.
    let bar = Rect::new(
        area.x + area.w + t * 1.2,
        area.y + t * 1.4,
        t * 1.1,
        area.h - t * 2.8,
    );
    canvas.text(
        atlas,
        Layer::Over,
        &plot.color_name,
        bar.x + bar.w,
        area.y - 2.0,
        t * 0.85,
        Align::Center,
        palette::INK,
    );
    match colors {
        Some([lo, hi]) => {
            let steps = 48;
            for k in 0..steps {
                let f = k as f32 / steps as f32;
                let y = bar.y + bar.h * (1.0 - f - 1.0 / steps as f32);
                canvas.rect(
                    Layer::Over,
                    Rect::new(bar.x, y, bar.w, bar.h / steps as f32 + 0.5),
                    palette::viridis(f64::from(f) + 0.5 / f64::from(steps)),
                );
            }
            canvas.rect_outline(Layer::Over, bar, 1.0, palette::MUTED);
            let (tk, d) = if hi > lo {
                ticks([lo, hi], 5)
            } else {
                (vec![lo], 3)
            };
            let lh = atlas.line_height(t * 0.8);
            for v in tk {
                let f = if hi > lo {
                    ((v - lo) / (hi - lo)) as f32
                } else {
                    0.5
                };
                let y = bar.y + bar.h * (1.0 - f);
                canvas.line(
                    Layer::Over,
                    [bar.x + bar.w, y],
                    [bar.x + bar.w + 4.0, y],
                    1.0,
                    palette::MUTED,
                );
                canvas.text(
                    atlas,
                    Layer::Over,
                    &fmt_tick(v, d.min(4)),
                    bar.x + bar.w + 6.0,
                    y - 0.5 * lh,
                    t * 0.8,
                    Align::Left,
                    palette::INK,
                );
            }
        }
        None => canvas.text(
            atlas,
            Layer::Over,
            "no values",
            bar.x,
            bar.y,
            t * 0.8,
            Align::Left,
            palette::MUTED,
        ),
    }
    cam
}

/// The plot alone as a `width × height` canvas.
pub fn study_plot_canvas(
    plot: &StudyPlot,
    width: u32,
    height: u32,
    atlas: &FontAtlas,
) -> (Canvas, Ortho2d) {
    let mut canvas = Canvas::new(width, height, palette::BACKDROP, atlas);
    let cam = draw_study_plot(
        &mut canvas,
        atlas,
        plot,
        Rect::new(0.0, 0.0, width as f32, height as f32),
    );
    (canvas, cam)
}

/// The design nearest to pixel `px` within `radius_px`, by index into `plot.points`.
pub fn pick_design(plot: &StudyPlot, cam: &Ortho2d, px: [f32; 2], radius_px: f32) -> Option<usize> {
    plot.points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let q = cam.to_px(p.0);
            (k, (q[0] - px[0]).hypot(q[1] - px[1]))
        })
        .filter(|(_, d)| *d <= radius_px)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}
