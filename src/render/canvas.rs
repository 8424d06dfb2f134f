//! A frame described on the CPU: overlay triangles in pixels (under and over the panels) and
//! panels with their own camera, each an ordered list of splat and line batches.
//!
//! Conventions: pixels with the origin at the top left, y down; colours are sRGB bytes
//! `[r, g, b, a]`; world coordinates are whatever the panel's camera maps to clip space.

use glam::{Mat4, Vec3};

use super::font::{Align, FontAtlas};

/// An sRGB colour with alpha.
pub type Rgba = [u8; 4];

/// A pixel rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left, pixels.
    pub x: f32,
    /// Top, pixels.
    pub y: f32,
    /// Width, pixels.
    pub w: f32,
    /// Height, pixels.
    pub h: f32,
}

impl Rect {
    /// A rectangle from its top-left corner and size.
    pub fn new(x: f32, y: f32, w: f32, h: f32) -> Self {
        Self { x, y, w, h }
    }

    /// Shrunk by `l, t, r, b` pixels on each side.
    pub fn inset(&self, l: f32, t: f32, r: f32, b: f32) -> Self {
        Self::new(
            self.x + l,
            self.y + t,
            (self.w - l - r).max(1.0),
            (self.h - t - b).max(1.0),
        )
    }

    /// Whether a pixel lies inside.
    pub fn contains(&self, p: [f32; 2]) -> bool {
        p[0] >= self.x && p[0] < self.x + self.w && p[1] >= self.y && p[1] < self.y + self.h
    }
}

/// One overlay vertex (pixel position, atlas uv, colour).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct OverlayVertex {
    /// Pixels.
    pub pos_px: [f32; 2],
    /// Atlas uv.
    pub uv: [f32; 2],
    /// sRGB colour.
    pub color: Rgba,
}

/// A disc of fixed pixel radius at a world point.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Splat {
    /// World position.
    pub center: [f32; 3],
    /// Radius, pixels.
    pub radius_px: f32,
    /// sRGB colour.
    pub color: Rgba,
}

/// A world-space segment drawn `width_px` wide.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Segment {
    /// Start, world.
    pub a: [f32; 3],
    /// Width, pixels.
    pub width_px: f32,
    /// End, world.
    pub b: [f32; 3],
    /// sRGB colour.
    pub color: Rgba,
}

/// What a panel draws, in order.
#[derive(Clone, Debug)]
pub enum Batch {
    /// Discs.
    Splats(Vec<Splat>),
    /// Segments.
    Lines(Vec<Segment>),
}

/// A viewport with a camera and its batches.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Where it goes in the frame.
    pub rect: Rect,
    /// World → clip.
    pub clip_from_world: Mat4,
    /// Shade splats as spheres.
    pub lit: bool,
    /// Batches in drawing order (later on top where depths tie).
    pub batches: Vec<Batch>,
}

impl Panel {
    /// An empty panel.
    pub fn new(rect: Rect, clip_from_world: Mat4, lit: bool) -> Self {
        Self {
            rect,
            clip_from_world,
            lit,
            batches: Vec::new(),
        }
    }

    /// Append discs.
    pub fn splats(&mut self, splats: Vec<Splat>) {
        if !splats.is_empty() {
            self.batches.push(Batch::Splats(splats));
        }
    }

    /// Append segments.
    pub fn lines(&mut self, lines: Vec<Segment>) {
        if !lines.is_empty() {
            self.batches.push(Batch::Lines(lines));
        }
    }

    /// Append a polyline (consecutive points joined).
    pub fn polyline(&mut self, points: &[Vec3], width_px: f32, color: Rgba) {
        let segs = points
            .windows(2)
            .map(|w| Segment {
                a: w[0].to_array(),
                width_px,
                b: w[1].to_array(),
                color,
            })
            .collect();
        self.lines(segs);
    }
}

/// A whole frame.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Clear colour.
    pub background: Rgba,
    /// Overlay drawn before the panels.
    pub under: Vec<OverlayVertex>,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Overlay drawn after the panels (text, legends, frames).
    pub over: Vec<OverlayVertex>,
    white_uv: [f32; 2],
}

/// Which overlay layer a shape goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Below the panels.
    Under,
    /// Above the panels.
    Over,
}

impl Canvas {
    /// An empty frame.
    pub fn new(width: u32, height: u32, background: Rgba, atlas: &FontAtlas) -> Self {
        Self {
            width,
            height,
            background,
            under: Vec::new(),
            panels: Vec::new(),
            over: Vec::new(),
            white_uv: atlas.white_uv(),
        }
    }

    fn layer(&mut self, layer: Layer) -> &mut Vec<OverlayVertex> {
        match layer {
            Layer::Under => &mut self.under,
            Layer::Over => &mut self.over,
        }
    }

    /// A solid triangle.
    pub fn triangle(&mut self, layer: Layer, p: [[f32; 2]; 3], color: Rgba) {
        let uv = self.white_uv;
        self.layer(layer)
            .extend(p.iter().map(|&pos_px| OverlayVertex { pos_px, uv, color }));
    }

    /// A solid rectangle.
    pub fn rect(&mut self, layer: Layer, r: Rect, color: Rgba) {
        let (x0, y0, x1, y1) = (r.x, r.y, r.x + r.w, r.y + r.h);
        self.triangle(layer, [[x0, y0], [x1, y0], [x1, y1]], color);
        self.triangle(layer, [[x0, y0], [x1, y1], [x0, y1]], color);
    }

    /// A rectangle outline `width` pixels wide, inside `r`.
    pub fn rect_outline(&mut self, layer: Layer, r: Rect, width: f32, color: Rgba) {
        self.rect(layer, Rect::new(r.x, r.y, r.w, width), color);
        self.rect(layer, Rect::new(r.x, r.y + r.h - width, r.w, width), color);
        self.rect(layer, Rect::new(r.x, r.y, width, r.h), color);
        self.rect(layer, Rect::new(r.x + r.w - width, r.y, width, r.h), color);
    }

    /// A thick pixel-space segment.
    pub fn line(&mut self, layer: Layer, a: [f32; 2], b: [f32; 2], width: f32, color: Rgba) {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        if len == 0.0 {
            return;
        }
        let n = [-d[1] / len * 0.5 * width, d[0] / len * 0.5 * width];
        let p0 = [a[0] + n[0], a[1] + n[1]];
        let p1 = [b[0] + n[0], b[1] + n[1]];
        let p2 = [b[0] - n[0], b[1] - n[1]];
        let p3 = [a[0] - n[0], a[1] - n[1]];
        self.triangle(layer, [p0, p1, p2], color);
        self.triangle(layer, [p0, p2, p3], color);
    }

    /// Text with its line box's top at `y`.
    #[allow(clippy::too_many_arguments)]
    pub fn text(
        &mut self,
        atlas: &FontAtlas,
        layer: Layer,
        text: &str,
        x: f32,
        y: f32,
        size_px: f32,
        align: Align,
        color: Rgba,
    ) {
        let quads = atlas.layout(text, x, y, size_px, align);
        let out = self.layer(layer);
        for q in quads {
            let v = |px: [f32; 2], uv: [f32; 2]| OverlayVertex {
                pos_px: px,
                uv,
                color,
            };
            let (a, b) = (q.min_px, q.max_px);
            let (ua, ub) = (q.min_uv, q.max_uv);
            out.extend([
                v([a[0], a[1]], [ua[0], ua[1]]),
                v([b[0], a[1]], [ub[0], ua[1]]),
                v([b[0], b[1]], [ub[0], ub[1]]),
                v([a[0], a[1]], [ua[0], ua[1]]),
                v([b[0], b[1]], [ub[0], ub[1]]),
                v([a[0], b[1]], [ua[0], ub[1]]),
            ]);
        }
    }

    /// Append a panel; returns its index.
    pub fn push_panel(&mut self, panel: Panel) -> usize {
        self.panels.push(panel);
        self.panels.len() - 1
    }

    /// Number of splats over all panels.
    pub fn splat_count(&self) -> usize {
        self.panels
            .iter()
            .flat_map(|p| &p.batches)
            .map(|b| match b {
                Batch::Splats(s) => s.len(),
                Batch::Lines(_) => 0,
            })
            .sum()
    }
}
