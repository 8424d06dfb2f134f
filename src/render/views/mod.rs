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
//!
//! Files: [`scene`] (what is drawn), [`axes`] and [`strokes`] (chrome and primitives), one
//! file per view ([`manifold`], [`workspace`], [`input`], [`mechanism`]), [`legend`], the
//! composition here ([`compose`]), and a design study's plot ([`study_plot`]: two dimensions
//! coloured by a measure), which is not a view of one design.

mod axes;
mod input;
mod legend;
mod manifold;
mod mechanism;
mod scene;
mod strokes;
mod study_plot;
mod workspace;

pub use input::draw_input;
pub use legend::{draw_legend, legend_entries, legend_rows_needed};
pub use manifold::draw_manifold;
pub use mechanism::draw_mechanism;
pub use scene::{Scene, SceneEdges, ScenePath};
pub use study_plot::{StudyPlot, draw_study_plot, pick_design, study_plot_canvas, study_plot_of};
pub use workspace::draw_workspace;

use super::camera::Ortho2d;
use super::canvas::{Canvas, Layer, Rect};
use super::font::{Align, FontAtlas};
use super::palette;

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
    use crate::model::Design;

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
