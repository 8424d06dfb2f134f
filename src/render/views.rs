//! The four views and the composite, built from model and roadmap data into a [`Canvas`].
//!
//! World coordinates per view:
//! - **manifold**: (x̂, ŷ, φ̂) = ((x − x_c)/h, (y − y_c)/h, φ/π), with (x_c, y_c) and h the
//!   centre and half extent of the workspace box, so the box is [−1, 1]³ (φ ∈ (−π, π]);
//! - **workspace**: (x, y) of P in the base frame, equal aspect;
//! - **input**: (φ, ψ) ∈ (−π, π]² in radians, the torus cut open;
//! - **mechanism**: the base frame, equal aspect.
//!
//! Curves that cross the cut of an angle (a jump of more than π) are split there.

use glam::Vec3;

use super::camera::{Orbit, Ortho2d, project};
use super::canvas::{Canvas, Layer, Panel, Rect, Rgba, Segment, Splat};
use super::font::{Align, FontAtlas};
use super::palette;
use crate::model::{Config, Design, SingularCurves};

/// Which picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// (x, y, φ) view of C in 3D.
    Manifold,
    /// The workspace (x, y).
    Workspace,
    /// The input space (φ, ψ).
    Input,
    /// The five-bar at one configuration.
    Mechanism,
    /// All four in a 2 × 2 layout with a legend.
    All,
}

impl View {
    /// Every view name the CLI accepts.
    pub const NAMES: [&'static str; 5] = ["manifold", "workspace", "input", "mechanism", "all"];

    /// Parse a view name.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "manifold" => Self::Manifold,
            "workspace" => Self::Workspace,
            "input" => Self::Input,
            "mechanism" => Self::Mechanism,
            "all" => Self::All,
            _ => return None,
        })
    }
}

/// A path to draw.
#[derive(Clone, Debug)]
pub struct ScenePath {
    /// Configurations in order (base frame).
    pub configs: Vec<Config>,
    /// Line colour.
    pub color: Rgba,
    /// Legend text.
    pub label: String,
    /// Draw velocity ellipses along it in the workspace view.
    pub ellipses: bool,
}

/// Everything the views draw.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The design.
    pub design: Design,
    /// Its singular curves.
    pub curves: SingularCurves,
    /// Points of C to draw as splats (base-frame z).
    pub points: Vec<[f64; 6]>,
    /// One colour per point.
    pub point_colors: Vec<Rgba>,
    /// What the point colours mean.
    pub legend: Vec<(String, Rgba)>,
    /// Title line of the composite.
    pub title: String,
    /// Paths, drawn in order.
    pub paths: Vec<ScenePath>,
    /// The configuration shown by the mechanism view and marked on the others.
    pub marker: Option<Config>,
    /// The 3D camera.
    pub orbit: Orbit,
    /// Splat radius in pixels for the point clouds (scaled by panel size).
    pub splat_px: f32,
    /// Draw the linkage in the mechanism view (the app paints its own, live).
    pub draw_linkage: bool,
    /// The workspace box, computed once (reset by [`Scene::set_points`]; set points only
    /// through it).
    bounds: std::sync::OnceLock<([f64; 2], [f64; 2])>,
}

impl Scene {
    /// A scene with the singular curves of `design` and nothing else.
    pub fn new(design: &Design) -> Self {
        Self {
            design: design.clone(),
            curves: design.singular_curves(1440),
            points: Vec::new(),
            point_colors: Vec::new(),
            legend: Vec::new(),
            title: format!("five-bar `{}`", design.name()),
            paths: Vec::new(),
            marker: None,
            orbit: Orbit::default(),
            splat_px: 2.2,
            draw_linkage: true,
            bounds: std::sync::OnceLock::new(),
        }
    }

    /// Set the points and their colours (lengths must match).
    pub fn set_points(
        &mut self,
        points: Vec<[f64; 6]>,
        colors: Vec<Rgba>,
        legend: Vec<(String, Rgba)>,
    ) {
        assert_eq!(points.len(), colors.len(), "one colour per point");
        self.points = points;
        self.point_colors = colors;
        self.legend = legend;
        self.bounds = std::sync::OnceLock::new();
    }

    /// Closed-form points of C on an `n × n` grid of (φ, ψ), both FK branches: a dense
    /// picture of C without any sampling or roadmap.
    pub fn fk_grid_points(design: &Design, n: usize) -> Vec<[f64; 6]> {
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let phi =
                    -std::f64::consts::PI + std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                let psi =
                    -std::f64::consts::PI + std::f64::consts::TAU * (j as f64 + 0.5) / n as f64;
                if let Ok(sols) = design.forward_kinematics(phi, psi) {
                    out.extend(sols.iter().map(|s| s.config.z));
                }
            }
        }
        out
    }

    fn workspace_box(&self) -> ([f64; 2], [f64; 2]) {
        *self.bounds.get_or_init(|| self.compute_workspace_box())
    }

    fn compute_workspace_box(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut add = |x: f64, y: f64| {
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        };
        for c in self
            .curves
            .output_acp
            .iter()
            .chain(&self.curves.output_bdf)
            .flatten()
        {
            add(c.z[0], c.z[1]);
        }
        for z in &self.points {
            add(z[0], z[1]);
        }
        if !lo[0].is_finite() {
            let p = self.design.params();
            let r = p.l1 + self.design.coupler_radius();
            return ([p.a_x - r, p.a_x + r], [p.a_y - r, p.a_y + r]);
        }
        ([lo[0], hi[0]], [lo[1], hi[1]])
    }

    /// The manifold view's world point of a configuration.
    pub fn manifold_world(&self, z: &[f64; 6]) -> Vec3 {
        let (xr, yr) = self.workspace_box();
        let cx = 0.5 * (xr[0] + xr[1]);
        let cy = 0.5 * (yr[0] + yr[1]);
        let h = 0.5 * (xr[1] - xr[0]).max(yr[1] - yr[0]).max(1e-12);
        Vec3::new(
            ((z[0] - cx) / h) as f32,
            ((z[1] - cy) / h) as f32,
            (z[3].atan2(z[2]) / std::f64::consts::PI) as f32,
        )
    }
}

fn phi_psi(z: &[f64; 6]) -> [f64; 2] {
    [z[3].atan2(z[2]), z[5].atan2(z[4])]
}

/// Consecutive points split where the angle coordinates jump by more than π.
fn split_at_wraps<T: Copy>(items: &[T], angles: impl Fn(&T) -> Vec<f64>) -> Vec<Vec<T>> {
    let mut out: Vec<Vec<T>> = Vec::new();
    let mut cur: Vec<T> = Vec::new();
    for it in items {
        if let Some(prev) = cur.last() {
            let jump = angles(prev)
                .iter()
                .zip(angles(it))
                .any(|(a, b)| (a - b).abs() > std::f64::consts::PI);
            if jump {
                out.push(std::mem::take(&mut cur));
            }
        }
        cur.push(*it);
    }
    out.push(cur);
    out.into_iter().filter(|v| v.len() >= 2).collect()
}

/// A "nice" tick step and the ticks within `range`.
fn ticks(range: [f64; 2], target: usize) -> (Vec<f64>, usize) {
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

fn fmt_tick(v: f64, decimals: usize) -> String {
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
fn text_px(rect: Rect) -> f32 {
    (rect.h.min(rect.w) / 30.0).clamp(11.0, 18.0)
}

struct Chrome {
    plot: Rect,
    text_px: f32,
}

/// Background, frame and title of a panel; returns the plot area.
fn chrome(canvas: &mut Canvas, atlas: &FontAtlas, rect: Rect, title: &str, axes: bool) -> Chrome {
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
fn axes_2d(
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

fn seg(a: Vec3, b: Vec3, width_px: f32, color: Rgba) -> Segment {
    Segment {
        a: a.to_array(),
        width_px,
        b: b.to_array(),
        color,
    }
}

fn polyline_segments(points: &[Vec3], width_px: f32, color: Rgba) -> Vec<Segment> {
    points
        .windows(2)
        .map(|w| seg(w[0], w[1], width_px, color))
        .collect()
}

/// The singular-curve families with their colours and legend names.
fn curve_families(scene: &Scene) -> [(&Vec<Vec<Config>>, Rgba, &'static str); 3] {
    [
        (
            &scene.curves.output_acp,
            palette::OUTPUT_ACP,
            "output singular (A,C,P)",
        ),
        (
            &scene.curves.output_bdf,
            palette::OUTPUT_BDF,
            "output singular (B,D,F)",
        ),
        (
            &scene.curves.input,
            palette::INPUT_SINGULAR,
            "input singular (g = 0)",
        ),
    ]
}

fn marker_splats(center: Vec3, scale: f32) -> Vec<Splat> {
    vec![
        Splat {
            center: center.to_array(),
            radius_px: 7.5 * scale,
            color: palette::INK,
        },
        Splat {
            center: center.to_array(),
            radius_px: 5.5 * scale,
            color: palette::MARKER,
        },
    ]
}

/// The scene's points as splats, placed by `world` and sized by the panel scale `s`.
fn point_splats(scene: &Scene, s: f32, world: impl Fn(&[f64; 6]) -> Vec3) -> Vec<Splat> {
    scene
        .points
        .iter()
        .zip(&scene.point_colors)
        .map(|(z, &color)| Splat {
            center: world(z).to_array(),
            radius_px: scene.splat_px * s,
            color,
        })
        .collect()
}

/// Pixel scale of splats and lines for a panel (1 at 600 px).
fn px_scale(rect: Rect) -> f32 {
    (rect.w.min(rect.h) / 600.0).clamp(0.6, 2.0)
}

/// The (x, y, φ) view.
pub fn draw_manifold(canvas: &mut Canvas, atlas: &FontAtlas, scene: &Scene, rect: Rect) -> Rect {
    let ch = chrome(
        canvas,
        atlas,
        rect,
        "configuration space C in (x, y, φ)",
        false,
    );
    let plot = ch.plot;
    let s = px_scale(plot);
    let cam = scene.orbit;
    let clip = cam.clip_from_world(plot.w / plot.h);
    let mut panel = Panel::new(plot, clip, true);
    // Box edges.
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            )
        })
        .collect();
    let mut box_edges = Vec::new();
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            let j = i | bit;
            if j != i {
                box_edges.push(seg(corners[i], corners[j], 1.0, [170, 170, 175, 255]));
            }
        }
    }
    panel.lines(box_edges);
    panel.splats(point_splats(scene, s, |z| scene.manifold_world(z)));
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            for piece in split_at_wraps(line, |c| vec![phi_psi(&c.z)[0]]) {
                let pts: Vec<Vec3> = piece.iter().map(|c| scene.manifold_world(&c.z)).collect();
                segs.extend(polyline_segments(&pts, 2.0 * s, color));
            }
        }
        panel.lines(segs);
    }
    for path in &scene.paths {
        let mut segs = Vec::new();
        for piece in split_at_wraps(&path.configs, |c| vec![phi_psi(&c.z)[0]]) {
            let pts: Vec<Vec3> = piece.iter().map(|c| scene.manifold_world(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 4.0 * s, path.color));
        }
        panel.lines(segs);
    }
    if let Some(m) = &scene.marker {
        panel.splats(marker_splats(scene.manifold_world(&m.z), s));
    }
    canvas.push_panel(panel);
    // Axis labels at the ends of three box edges.
    let (xr, yr) = scene.workspace_box();
    let label = |canvas: &mut Canvas, p: Vec3, text: &str| {
        if let Some(px) = project(clip, plot, p).filter(|px| plot.contains(*px)) {
            canvas.text(
                atlas,
                Layer::Over,
                text,
                px[0],
                px[1] - 0.5 * ch.text_px,
                ch.text_px * 0.85,
                Align::Center,
                palette::INK,
            );
        }
    };
    // Labels on the box edges nearest the eye.
    let eye = cam.eye() - cam.target;
    let x_edge_y = if eye.y < 0.0 { -1.0 } else { 1.0 };
    let y_edge_x = if eye.x > 0.0 { 1.0 } else { -1.0 };
    label(
        canvas,
        Vec3::new(0.0, 1.3 * x_edge_y, -1.0),
        &format!("x ∈ [{}, {}]", fmt_tick(xr[0], 2), fmt_tick(xr[1], 2)),
    );
    label(
        canvas,
        Vec3::new(1.3 * y_edge_x, 0.0, -1.0),
        &format!("y ∈ [{}, {}]", fmt_tick(yr[0], 2), fmt_tick(yr[1], 2)),
    );
    // φ on the leftmost vertical edge, above its top.
    let top_left = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .map(|(x, y)| Vec3::new(x, y, 1.0))
        .min_by(|p, q| {
            let px = project(clip, plot, *p).map_or(f32::INFINITY, |v| v[0]);
            let qx = project(clip, plot, *q).map_or(f32::INFINITY, |v| v[0]);
            px.total_cmp(&qx)
        })
        .expect("four corners");
    label(canvas, top_left + Vec3::new(0.0, 0.0, 0.12), "φ ∈ [−π, π]");
    plot
}

fn workspace_camera(scene: &Scene, plot: Rect) -> Ortho2d {
    let (xr, yr) = scene.workspace_box();
    let mx = 0.06 * (xr[1] - xr[0]).max(yr[1] - yr[0]);
    Ortho2d::fit(
        [xr[0] - mx, xr[1] + mx],
        [yr[0] - mx, yr[1] + mx],
        plot,
        true,
    )
}

fn ellipse_points(center: [f64; 2], a: f64, b: f64, angle: f64, n: usize) -> Vec<Vec3> {
    (0..=n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let (u, v) = (a * t.cos(), b * t.sin());
            let (c, s) = (angle.cos(), angle.sin());
            Vec3::new(
                (center[0] + c * u - s * v) as f32,
                (center[1] + s * u + c * v) as f32,
                0.0,
            )
        })
        .collect()
}

/// Velocity ellipses of `configs` as segments, scaled so the median major semi-axis is
/// `size` world units (each capped at 3 × size); returns the segments and the scale.
fn ellipses(
    design: &Design,
    configs: &[Config],
    size: f64,
    width_px: f32,
    color: Rgba,
) -> (Vec<Segment>, f64) {
    let system = design.system();
    let es: Vec<(Config, crate::model::VelocityEllipse)> = configs
        .iter()
        .filter_map(|c| design.velocity_ellipse(&system, c).ok().map(|e| (*c, e)))
        .filter(|(_, e)| e.semi_major.is_finite())
        .collect();
    if es.is_empty() {
        return (Vec::new(), 0.0);
    }
    let mut majors: Vec<f64> = es.iter().map(|(_, e)| e.semi_major).collect();
    majors.sort_by(f64::total_cmp);
    let median = majors[majors.len() / 2].max(1e-12);
    let scale = size / median;
    let mut segs = Vec::new();
    for (c, e) in es {
        let shrink = (3.0 * size / (e.semi_major * scale)).min(1.0);
        let pts = ellipse_points(
            [c.z[0], c.z[1]],
            e.semi_major * scale * shrink,
            e.semi_minor * scale * shrink,
            e.major_axis_angle_rad,
            48,
        );
        segs.extend(polyline_segments(&pts, width_px, color));
    }
    (segs, scale)
}

/// The workspace (x, y) view.
pub fn draw_workspace(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    scene: &Scene,
    rect: Rect,
) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "workspace: end effector P", true);
    let cam = workspace_camera(scene, ch.plot);
    let s = px_scale(ch.plot);
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let xy = |z: &[f64; 6]| Vec3::new(z[0] as f32, z[1] as f32, 0.0);
    panel.splats(point_splats(scene, s, xy));
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            let pts: Vec<Vec3> = line.iter().map(|c| xy(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 2.0 * s, color));
        }
        panel.lines(segs);
    }
    let extent = cam.x_range[1] - cam.x_range[0];
    for path in &scene.paths {
        let pts: Vec<Vec3> = path.configs.iter().map(|c| xy(&c.z)).collect();
        panel.lines(polyline_segments(&pts, 4.0 * s, path.color));
        if path.ellipses && path.configs.len() >= 2 {
            let every = (path.configs.len() / 8).max(1);
            let picked: Vec<Config> = path.configs.iter().step_by(every).copied().collect();
            let (segs, _) = ellipses(
                &scene.design,
                &picked,
                0.035 * extent,
                1.5 * s,
                [120, 60, 160, 255],
            );
            panel.lines(segs);
        }
    }
    if let Some(m) = &scene.marker {
        let (segs, _) = ellipses(
            &scene.design,
            &[*m],
            0.06 * extent,
            2.0 * s,
            [200, 120, 0, 255],
        );
        panel.lines(segs);
        panel.splats(marker_splats(xy(&m.z), s));
    }
    canvas.push_panel(panel);
    axes_2d(canvas, atlas, &cam, ch.text_px, ("x", "y"), false);
    cam
}

/// The input space (φ, ψ) view.
pub fn draw_input(canvas: &mut Canvas, atlas: &FontAtlas, scene: &Scene, rect: Rect) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "input space (φ, ψ)", true);
    let pi = std::f64::consts::PI;
    let cam = Ortho2d::fit([-pi, pi], [-pi, pi], ch.plot, true);
    let s = px_scale(ch.plot);
    // Regions: where the dyad C-F-D cannot close, shaded (run-length merged cells).
    let n = 180usize;
    let p = *scene.design.params();
    let (dmin, dmax) = ((p.l2 - p.l4).abs(), p.l2 + p.l4);
    let cell = std::f64::consts::TAU / n as f64;
    for j in 0..n {
        let psi = -pi + (j as f64 + 0.5) * cell;
        let mut run_start: Option<usize> = None;
        for i in 0..=n {
            let infeasible = i < n && {
                let phi = -pi + (i as f64 + 0.5) * cell;
                // Canonical: C = l1 e(φ_c), D = B + l3 e(ψ_c); |CD| decides assembly.
                let fr = scene.design.frame();
                let (phc, psc) = (fr.angle_to_canonical(phi), fr.angle_to_canonical(psi));
                let cx = p.l1 * phc.cos();
                let cy = p.l1 * phc.sin();
                let dx = scene.design.ground_length() + p.l3 * psc.cos();
                let dy = p.l3 * psc.sin();
                let d = (dx - cx).hypot(dy - cy);
                d > dmax || d < dmin
            };
            match (infeasible, run_start) {
                (true, None) => run_start = Some(i),
                (false, Some(st)) => {
                    let a = cam.to_px([-pi + st as f64 * cell, psi + 0.5 * cell]);
                    let b = cam.to_px([-pi + i as f64 * cell, psi - 0.5 * cell]);
                    canvas.rect(
                        Layer::Under,
                        Rect::new(a[0], a[1], b[0] - a[0] + 0.5, b[1] - a[1] + 0.5),
                        [225, 226, 232, 255],
                    );
                    run_start = None;
                }
                _ => {}
            }
        }
    }
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let pp = |z: &[f64; 6]| {
        let a = phi_psi(z);
        Vec3::new(a[0] as f32, a[1] as f32, 0.0)
    };
    panel.splats(point_splats(scene, s, pp));
    let angles = |c: &Config| phi_psi(&c.z).to_vec();
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            for piece in split_at_wraps(line, angles) {
                let pts: Vec<Vec3> = piece.iter().map(|c| pp(&c.z)).collect();
                segs.extend(polyline_segments(&pts, 2.0 * s, color));
            }
        }
        panel.lines(segs);
    }
    for path in &scene.paths {
        let mut segs = Vec::new();
        for piece in split_at_wraps(&path.configs, angles) {
            let pts: Vec<Vec3> = piece.iter().map(|c| pp(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 4.0 * s, path.color));
        }
        panel.lines(segs);
    }
    if let Some(m) = &scene.marker {
        panel.splats(marker_splats(pp(&m.z), s));
    }
    canvas.push_panel(panel);
    axes_2d(canvas, atlas, &cam, ch.text_px, ("φ", "ψ"), true);
    cam
}

/// The mechanism view: the five-bar at the marker (or the first path point).
pub fn draw_mechanism(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    scene: &Scene,
    rect: Rect,
) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "mechanism", true);
    let design = &scene.design;
    let config = scene
        .marker
        .or_else(|| scene.paths.first().and_then(|p| p.configs.first().copied()))
        .filter(|_| scene.draw_linkage);
    // The view holds the workspace and the pivots with room for the links.
    let (xr, yr) = scene.workspace_box();
    let p = design.params();
    let reach = p.l1.max(p.l3);
    let x0 = xr[0].min(p.a_x - reach).min(p.b_x - reach);
    let x1 = xr[1].max(p.a_x + reach).max(p.b_x + reach);
    let y0 = yr[0].min(p.a_y - reach).min(p.b_y - reach);
    let y1 = yr[1].max(p.a_y + reach).max(p.b_y + reach);
    let m = 0.05 * (x1 - x0).max(y1 - y0);
    let cam = Ortho2d::fit([x0 - m, x1 + m], [y0 - m, y1 + m], ch.plot, true);
    let s = px_scale(ch.plot);
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let v = |q: [f64; 2]| Vec3::new(q[0] as f32, q[1] as f32, 0.0);
    // Faint workspace bounds.
    let mut bounds = Vec::new();
    for (lines, color, _) in curve_families(scene).into_iter().take(2) {
        let faint = [color[0], color[1], color[2], 70];
        for line in lines {
            let pts: Vec<Vec3> = line.iter().map(|c| v([c.z[0], c.z[1]])).collect();
            bounds.extend(polyline_segments(&pts, 1.5 * s, faint));
        }
    }
    panel.lines(bounds);
    // The path traced by P.
    for path in &scene.paths {
        let pts: Vec<Vec3> = path.configs.iter().map(|c| v([c.z[0], c.z[1]])).collect();
        panel.lines(polyline_segments(
            &pts,
            2.0 * s,
            [path.color[0], path.color[1], path.color[2], 140],
        ));
    }
    let mut labels = Vec::new();
    if let Some(c) = config {
        let j = design.joints(&c);
        let link = [60, 70, 90, 255];
        let w = 6.0 * s;
        panel.lines(vec![
            seg(v(j.a), v(j.b), 3.0 * s, [150, 150, 150, 255]),
            seg(v(j.a), v(j.c), w, link),
            seg(v(j.b), v(j.d), w, link),
            seg(v(j.c), v(j.f), w, [90, 100, 130, 255]),
            seg(v(j.d), v(j.f), w, link),
            seg(v(j.c), v(j.p), 0.8 * w, [90, 100, 130, 255]),
            seg(v(j.f), v(j.p), 0.8 * w, [90, 100, 130, 255]),
        ]);
        let extent = cam.x_range[1] - cam.x_range[0];
        let (segs, _) = ellipses(design, &[c], 0.08 * extent, 2.0 * s, [200, 120, 0, 255]);
        panel.lines(segs);
        let joint = |q: [f64; 2], ground: bool| {
            let mut out = vec![Splat {
                center: v(q).to_array(),
                radius_px: 6.0 * s,
                color: palette::INK,
            }];
            out.push(Splat {
                center: v(q).to_array(),
                radius_px: 4.0 * s,
                color: if ground {
                    [150, 150, 150, 255]
                } else {
                    palette::PAPER
                },
            });
            out
        };
        let mut js = Vec::new();
        for (q, g) in [
            (j.a, true),
            (j.b, true),
            (j.c, false),
            (j.d, false),
            (j.f, false),
        ] {
            js.extend(joint(q, g));
        }
        js.extend(marker_splats(v(j.p), s));
        panel.splats(js);
        labels = vec![
            ("A", j.a),
            ("B", j.b),
            ("C", j.c),
            ("D", j.d),
            ("F", j.f),
            ("P", j.p),
        ];
        let sg = design.singularities(&c);
        let info = format!(
            "φ = {:.3}  ψ = {:.3}  ACP {:+.3}  BDF {:+.3}  CDF {:+.3}",
            c.phi_rad(),
            c.psi_rad(),
            sg.output_acp,
            sg.output_bdf,
            sg.input_cdf
        );
        canvas.text(
            atlas,
            Layer::Over,
            &info,
            ch.plot.x + 6.0,
            ch.plot.y + 4.0,
            ch.text_px * 0.8,
            Align::Left,
            palette::MUTED,
        );
    } else if scene.draw_linkage {
        canvas.text(
            atlas,
            Layer::Over,
            "no configuration selected",
            ch.plot.x + 0.5 * ch.plot.w,
            ch.plot.y + 0.5 * ch.plot.h,
            ch.text_px,
            Align::Center,
            palette::MUTED,
        );
    }
    canvas.push_panel(panel);
    for (name, q) in labels {
        let px = cam.to_px(q);
        canvas.text(
            atlas,
            Layer::Over,
            name,
            px[0] + 8.0,
            px[1] - ch.text_px * 1.3,
            ch.text_px * 0.9,
            Align::Left,
            palette::INK,
        );
    }
    axes_2d(canvas, atlas, &cam, ch.text_px, ("x", "y"), false);
    cam
}

/// The legend entries of a scene: point colours, curves, paths, marker.
pub fn legend_entries(scene: &Scene) -> Vec<(String, Rgba)> {
    let mut out = scene.legend.clone();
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
fn legend_entry_width(atlas: &FontAtlas, name: &str, t: f32) -> f32 {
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

/// Where each view of a composite went (for picking in the app).
#[derive(Clone, Copy, Debug, Default)]
pub struct Layout {
    /// The 3D plot area.
    pub manifold: Option<Rect>,
    /// Workspace camera.
    pub workspace: Option<Ortho2d>,
    /// Input-space camera.
    pub input: Option<Ortho2d>,
    /// Mechanism camera.
    pub mechanism: Option<Ortho2d>,
}

/// One view (or the composite) of `scene` as a `width × height` canvas.
pub fn compose(
    scene: &Scene,
    view: View,
    width: u32,
    height: u32,
    atlas: &FontAtlas,
) -> (Canvas, Layout) {
    let mut canvas = Canvas::new(width, height, palette::BACKDROP, atlas);
    let (w, h) = (width as f32, height as f32);
    let mut layout = Layout::default();
    let legend = legend_entries(scene);
    let t = (h / 60.0).clamp(11.0, 16.0);
    // At least 2 rows (composite) or 3 (single view), more when the entries need them, so that
    // no entry is dropped (up to 5 rows).
    let strip_w = if view == View::All { w - 12.0 } else { w };
    let base_rows = if view == View::All { 2 } else { 3 };
    let legend_rows = legend_rows_needed(atlas, &legend, strip_w, t).clamp(base_rows, 5) as f32;
    let legend_h = legend_rows * (atlas.line_height(t) + 4.0) + 12.0;
    match view {
        View::All => {
            let title_h = t * 2.2;
            canvas.text(
                atlas,
                Layer::Over,
                &scene.title,
                12.0,
                0.35 * t,
                t * 1.3,
                Align::Left,
                palette::INK,
            );
            let gap = 6.0;
            let body = Rect::new(
                gap,
                title_h,
                w - 2.0 * gap,
                h - title_h - legend_h - 2.0 * gap,
            );
            let cw = 0.5 * (body.w - gap);
            let chh = 0.5 * (body.h - gap);
            let cell = |i: f32, j: f32| {
                Rect::new(body.x + i * (cw + gap), body.y + j * (chh + gap), cw, chh)
            };
            layout.manifold = Some(draw_manifold(&mut canvas, atlas, scene, cell(0.0, 0.0)));
            layout.workspace = Some(draw_workspace(&mut canvas, atlas, scene, cell(1.0, 0.0)));
            layout.input = Some(draw_input(&mut canvas, atlas, scene, cell(0.0, 1.0)));
            layout.mechanism = Some(draw_mechanism(&mut canvas, atlas, scene, cell(1.0, 1.0)));
            draw_legend(
                &mut canvas,
                atlas,
                &legend,
                Rect::new(gap, h - legend_h - gap, w - 2.0 * gap, legend_h),
                t,
            );
        }
        single => {
            let main = Rect::new(0.0, 0.0, w, h - legend_h);
            match single {
                View::Manifold => {
                    layout.manifold = Some(draw_manifold(&mut canvas, atlas, scene, main))
                }
                View::Workspace => {
                    layout.workspace = Some(draw_workspace(&mut canvas, atlas, scene, main))
                }
                View::Input => layout.input = Some(draw_input(&mut canvas, atlas, scene, main)),
                View::Mechanism => {
                    layout.mechanism = Some(draw_mechanism(&mut canvas, atlas, scene, main))
                }
                View::All => unreachable!("handled above"),
            }
            draw_legend(
                &mut canvas,
                atlas,
                &legend,
                Rect::new(0.0, h - legend_h, w, legend_h),
                t,
            );
        }
    }
    (canvas, layout)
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

    #[test]
    fn wraps_split_curves() {
        let pts = [0.0, 3.0, -3.0, -2.5];
        let parts = split_at_wraps(&pts, |v| vec![*v]);
        assert_eq!(parts, vec![vec![0.0, 3.0], vec![-3.0, -2.5]]);
    }

    #[test]
    fn composite_has_four_panels_and_a_legend() {
        let design = Design::builtin("case2").unwrap();
        let mut scene = Scene::new(&design);
        let pts = Scene::fk_grid_points(&design, 40);
        let n = pts.len();
        scene.set_points(
            pts,
            vec![palette::mode_color(0); n],
            vec![("C".into(), palette::mode_color(0))],
        );
        let atlas = FontAtlas::new();
        let (canvas, layout) = compose(&scene, View::All, 1200, 800, &atlas);
        assert_eq!(canvas.panels.len(), 4);
        assert!(layout.workspace.is_some() && layout.input.is_some());
        // Three views draw the points.
        assert!(canvas.splat_count() >= 3 * n);
        assert!(!canvas.over.is_empty());
    }
}
