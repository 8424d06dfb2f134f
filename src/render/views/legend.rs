//! The legend: entries of a scene and their layout in rows.

use super::super::canvas::{Canvas, Layer, Rect, Rgba};
use super::super::font::{Align, FontAtlas};
use super::super::palette;
use super::scene::*;
use super::strokes::*;

/// The legend entries of a scene: point colours, curves, paths, marker.
pub fn legend_entries(scene: &Scene) -> Vec<(String, Rgba)> {
    let mut out = scene.legend.clone();
    for e in scene.edges.iter().filter(|e| !e.label.is_empty()) {
        out.push((e.label.clone(), e.color));
    }
    for (lines, color, name) in curve_families(scene) {
        if !lines.is_empty() {
            out.push((name.to_string(), color));
        }
    }
    for p in &scene.paths {
        out.push((p.label.clone(), p.color));
    }
    if scene.marker.is_some() {
        out.push(("current configuration".into(), palette::MARKER));
    }
    out
}

/// Width of one legend entry at text size `t`.
pub(super) fn legend_entry_width(atlas: &FontAtlas, name: &str, t: f32) -> f32 {
    t * 1.6 + 6.0 + atlas.text_width(name, t) + 18.0
}

/// Rows the legend's entries take in a strip `width` wide (the wrapping of [`draw_legend`]).
pub fn legend_rows_needed(
    atlas: &FontAtlas,
    entries: &[(String, Rgba)],
    width: f32,
    t: f32,
) -> usize {
    let mut rows = usize::from(!entries.is_empty());
    let mut x = 10.0;
    for (name, _) in entries {
        let w = legend_entry_width(atlas, name, t);
        if x + w > width && x > 10.0 {
            x = 10.0;
            rows += 1;
        }
        x += w;
    }
    rows
}

/// A legend laid out in rows inside `rect`.
pub fn draw_legend(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    entries: &[(String, Rgba)],
    rect: Rect,
    t: f32,
) {
    canvas.rect(Layer::Under, rect, palette::PAPER);
    canvas.rect_outline(Layer::Over, rect, 1.0, [200, 200, 205, 255]);
    let (mut x, mut y) = (rect.x + 10.0, rect.y + 6.0);
    let lh = atlas.line_height(t) + 4.0;
    for (name, color) in entries {
        let w = legend_entry_width(atlas, name, t);
        if x + w > rect.x + rect.w && x > rect.x + 10.0 {
            x = rect.x + 10.0;
            y += lh;
        }
        if y + lh > rect.y + rect.h + 2.0 {
            break;
        }
        canvas.rect(
            Layer::Over,
            Rect::new(x, y + 0.25 * t, t * 1.6, t * 0.8),
            *color,
        );
        canvas.text(
            atlas,
            Layer::Over,
            name,
            x + t * 1.6 + 6.0,
            y,
            t,
            Align::Left,
            palette::INK,
        );
        x += w;
    }
}
