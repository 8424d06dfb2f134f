//! The scene: everything the views draw (design, points with colours and legend, singular
//! curves, paths, marker, cameras), and the world coordinates of the manifold view.

use glam::Vec3;

use super::super::camera::Orbit;
use super::super::canvas::Rgba;
use crate::model::{Config, Design, SingularCurves};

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
    /// A colour per configuration (segment k takes point k's), drawn in the workspace view
    /// instead of `color`: the app's path coloured by the timed switch's end-effector speed.
    /// Empty: `color` throughout.
    pub point_colors: Vec<Rgba>,
}

/// A set of graph edges to draw (chords between configurations), one colour.
#[derive(Clone, Debug)]
pub struct SceneEdges {
    /// End points of each edge (base-frame z).
    pub segments: Vec<([f64; 6], [f64; 6])>,
    /// Line colour.
    pub color: Rgba,
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// Line width in pixels at a 600-pixel panel.
    pub width_px: f32,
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
    /// Graph edges, drawn under the points' curves and paths (the method's stages).
    pub edges: Vec<SceneEdges>,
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
            edges: Vec::new(),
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

    pub(super) fn workspace_box(&self) -> ([f64; 2], [f64; 2]) {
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
