//! Panel chrome and axes: background, frame, title, "nice" ticks and their labels.

use super::super::camera::Ortho2d;
use super::super::canvas::{Canvas, Layer, Rect};
use super::super::font::{Align, FontAtlas};
use super::super::palette;

/// A "nice" tick step and the ticks within `range`.
pub(super) fn ticks(range: [f64; 2], target: usize) -> (Vec<f64>, usize) {
    let span = (range[1] - range[0]).abs().max(1e-12);
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let first = (range[0] / step).ceil() as i64;
    let last = (range[1] / step).floor() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), decimals)
}

pub(super) fn fmt_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // A typographic minus.
    if let Some(rest) = s.strip_prefix('-') {
        if rest.chars().all(|c| c == '0' || c == '.') {
            rest.to_string()
        } else {
            format!("−{rest}")
        }
    } else {
        s
    }
}

/// Font sizes for a panel.
pub(super) fn text_px(rect: Rect) -> f32 {
    (rect.h.min(rect.w) / 30.0).clamp(11.0, 18.0)
}

pub(super) struct Chrome {
    pub(super) plot: Rect,
    pub(super) text_px: f32,
}

/// Background, frame and title of a panel; returns the plot area.
pub(super) fn chrome(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    rect: Rect,
    title: &str,
    axes: bool,
) -> Chrome {
    let t = text_px(rect);
    canvas.rect(Layer::Under, rect, palette::PAPER);
    canvas.rect_outline(Layer::Over, rect, 1.0, [200, 200, 205, 255]);
    canvas.text(
        atlas,
        Layer::Over,
        title,
        rect.x + 8.0,
        rect.y + 5.0,
        t * 1.1,
        Align::Left,
        palette::INK,
    );
    let top = 12.0 + t * 1.4;
    let plot = if axes {
        rect.inset(t * 4.2, top, 12.0, t * 3.0)
    } else {
        rect.inset(8.0, top, 8.0, 8.0)
    };
    Chrome { plot, text_px: t }
}

/// Axes with ticks for a 2D panel.
pub(super) fn axes_2d(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    cam: &Ortho2d,
    t: f32,
    labels: (&str, &str),
    angle_ticks: bool,
) {
    let r = cam.rect;
    canvas.rect_outline(Layer::Over, r, 1.0, palette::MUTED);
    let (xt, xd, yt, yd): (Vec<f64>, usize, Vec<f64>, usize) = if angle_ticks {
        let pi = std::f64::consts::PI;
        let v = vec![-pi, -0.5 * pi, 0.0, 0.5 * pi, pi];
        (v.clone(), 0, v, 0)
    } else {
        let (xt, xd) = ticks(cam.x_range, (r.w / 90.0) as usize);
        let (yt, yd) = ticks(cam.y_range, (r.h / 70.0) as usize);
        (xt, xd, yt, yd)
    };
    let angle_label = |v: f64| {
        let k = (v / (0.5 * std::f64::consts::PI)).round() as i64;
        match k {
            -2 => "−π".to_string(),
            -1 => "−π/2".to_string(),
            0 => "0".to_string(),
            1 => "π/2".to_string(),
            2 => "π".to_string(),
            _ => fmt_tick(v, 2),
        }
    };
    for &x in &xt {
        let p = cam.to_px([x, cam.y_range[0]]);
        if p[0] < r.x - 0.5 || p[0] > r.x + r.w + 0.5 {
            continue;
        }
        canvas.line(
            Layer::Over,
            [p[0], r.y + r.h],
            [p[0], r.y + r.h + 5.0],
            1.0,
            palette::MUTED,
        );
        let s = if angle_ticks {
            angle_label(x)
        } else {
            fmt_tick(x, xd)
        };
        canvas.text(
            atlas,
            Layer::Over,
            &s,
            p[0],
            r.y + r.h + 6.0,
            t * 0.85,
            Align::Center,
            palette::INK,
        );
    }
    for &y in &yt {
        let p = cam.to_px([cam.x_range[0], y]);
        if p[1] < r.y - 0.5 || p[1] > r.y + r.h + 0.5 {
            continue;
        }
        canvas.line(
            Layer::Over,
            [r.x - 5.0, p[1]],
            [r.x, p[1]],
            1.0,
            palette::MUTED,
        );
        let s = if angle_ticks {
            angle_label(y)
        } else {
            fmt_tick(y, yd)
        };
        let lh = atlas.line_height(t * 0.85);
        canvas.text(
            atlas,
            Layer::Over,
            &s,
            r.x - 7.0,
            p[1] - 0.5 * lh,
            t * 0.85,
            Align::Right,
            palette::INK,
        );
    }
    canvas.text(
        atlas,
        Layer::Over,
        labels.0,
        r.x + 0.5 * r.w,
        r.y + r.h + 8.0 + t,
        t,
        Align::Center,
        palette::INK,
    );
    canvas.text(
        atlas,
        Layer::Over,
        labels.1,
        r.x - t * 3.6,
        r.y + 0.5 * r.h - t,
        t,
        Align::Left,
        palette::INK,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_inside() {
        let (t, d) = ticks([-1.37, 2.2], 5);
        assert_eq!(d, 0);
        assert_eq!(t, vec![-1.0, 0.0, 1.0, 2.0]);
        let (t, d) = ticks([0.0, 0.35], 4);
        assert_eq!(d, 1);
        assert!(t.iter().all(|v| (0.0..=0.35).contains(v)));
        assert_eq!(fmt_tick(-0.0, 1), "0.0");
        assert_eq!(fmt_tick(-1.5, 1), "−1.5");
    }
}
