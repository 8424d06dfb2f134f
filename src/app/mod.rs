//! The interactive app (eframe + egui): the four views side by side, start/goal picking by
//! clicking, planning on worker threads, animation, design editing, exports.
//!
//! How drawing is split: the heavy picture (points, curves, paths) is drawn with
//! [`crate::render`] on eframe's own wgpu device into a texture egui shows, redrawn only when
//! the scene, the size or the 3D camera changes ([`device_views`]); everything that follows
//! the pointer or the animation (hover highlights, IK ghosts, the marker, the linkage) is
//! painted by egui on top, through the same cameras ([`Layout`]), so it is instant even on a
//! software adapter. Numerics (roadmap builds, plans) and exports (PNG, GIF) run on named
//! worker threads with progress and cancel; the UI thread only polls bounded channels.
//!
//! State, the way egui's demo app keeps it: [`FivebarApp`] holds the [`Shared`] state (design,
//! roadmap and its held planner, start/goal, plans, scene, jobs; [`shared`]), one struct per
//! control panel ([`panels`]: each owns its fields and draws from them with the shared state
//! handed down), and the central [`picture::Picture`] (device views, layout, pointer, drag).
//! No panel reads another panel's fields. Files: [`jobs`] the worker jobs and their typed
//! failures; [`probe`] what lies under the pointer; [`drag`] dragging start and goal;
//! [`overlay`] what egui paints on the picture; [`animation`] playing the path;
//! [`trajectory_plot`] the joint trajectories; [`export`] PNG, GIF and path files;
//! [`device_views`] the views on eframe's device, through [`canvas_texture`] (a canvas drawn
//! into a texture egui shows), which the design-study window ([`study_window`]: a study
//! folder's plot, a click loads a design) uses too; [`worker`] the export thread and job
//! threads.

mod animation;
mod canvas_texture;
mod device_views;
pub mod drag;
mod export;
pub mod jobs;
mod live;
mod overlay;
pub mod panels;
pub mod picture;
mod probe;
pub mod shared;
pub mod study_window;
mod time_plot;
pub mod timing;
mod trajectory_plot;
pub mod worker;

use std::sync::Arc;
use std::time::Duration;

use crate::render::stages::Stage;
use crate::render::views::Layout;
pub use jobs::{JobError, PlanOutcome};
use panels::Panels;
use picture::Picture;
pub use shared::{DEFAULT_GRID_PER_AXIS, MAX_GRID_PER_AXIS, Shared};

/// The app: the shared state, the control panels, the picture (module doc).
pub struct FivebarApp {
    /// What every panel reads and changes.
    pub shared: Shared,
    /// The control panels, each with its own state.
    pub panels: Panels,
    /// The central panel.
    pub picture: Picture,
}

impl FivebarApp {
    /// The app on a design file or built-in name.
    pub fn new(design_name: &str) -> Result<Self, crate::model::DesignError> {
        let design = crate::model::Design::from_file_or_builtin(design_name)?;
        let shared = Shared::new(design);
        Ok(Self {
            panels: Panels::new(design_name, &shared),
            shared,
            picture: Picture::default(),
        })
    }

    /// Set the input grid of the picture's sample (points per axis, 2 to
    /// [`MAX_GRID_PER_AXIS`]); the scene is rebuilt when no roadmap replaces the grid.
    pub fn set_grid_per_axis(&mut self, n: usize) -> Result<(), String> {
        self.shared.set_grid_per_axis(n)
    }

    /// Configurations in the picture's sample of C.
    pub fn points_shown(&self) -> usize {
        self.shared.scene.points.len()
    }

    /// The design shown.
    pub fn design(&self) -> &crate::model::Design {
        self.shared.design()
    }

    /// Whether a roadmap is loaded.
    pub fn has_roadmap(&self) -> bool {
        self.shared.roadmap.is_some()
    }

    /// Whether a planner is held for the current roadmap (made by the first plan on it).
    pub fn has_planner(&self) -> bool {
        match (&self.shared.planning, &self.shared.roadmap) {
            (Some(k), Some(r)) => k.serves(r),
            _ => false,
        }
    }

    /// Where each view is in the current picture (picture pixels).
    pub fn layout(&self) -> Layout {
        self.picture.layout
    }

    /// Show one stage of the method (`None`: the normal picture); needs a roadmap.
    pub fn set_stage(&mut self, stage: Option<Stage>) {
        let mut view = self.shared.view;
        view.stage = stage;
        self.shared.set_view(view);
    }

    /// The camera of the 3D view.
    pub fn scene_orbit(&self) -> crate::render::Orbit {
        self.shared.scene.orbit
    }

    /// Turn the 3D view (see [`Shared::turn_view`]).
    pub fn turn_view(&mut self, d_yaw_rad: f32, d_pitch_rad: f32) {
        self.shared.turn_view(d_yaw_rad, d_pitch_rad);
    }

    /// The title of the scene shown (a stage's numbers when one is shown).
    pub fn scene_title(&self) -> &str {
        &self.shared.scene.title
    }

    /// The last failure of a job, as the library reported it.
    pub fn last_error(&self) -> Option<&JobError> {
        self.shared.last_error.as_deref()
    }

    /// The trajectory of the current plan, if any.
    pub fn trajectory(&self) -> Option<&crate::roadmap::trajectory::Trajectory> {
        self.shared.trajectory.as_ref()
    }

    /// Whether the picture on screen shows the current scene at the current size.
    pub fn picture_is_current(&self) -> bool {
        self.picture.is_current(&self.shared)
    }

    /// Frames drawn on the GPU so far and what their uploads wrote (tests, benchmarks).
    pub fn gpu_stats(&self) -> Option<(u64, crate::render::gpu_canvas::UploadCounts)> {
        self.picture.gpu_stats()
    }

    /// Screen rectangle of the picture in the last frame.
    pub fn picture_rect(&self) -> Option<egui::Rect> {
        self.picture.rect()
    }

    /// Re-prune at `threshold` from the stored clearance brackets, as the T slider does when
    /// it is set to that value.
    pub fn apply_threshold(&mut self, threshold: f64) {
        self.panels.roadmap.threshold_value = threshold;
        self.shared.apply_threshold(threshold);
    }

    /// Whether a build, plan or re-pruning runs on the workers.
    pub fn is_busy(&self) -> bool {
        self.shared.is_busy()
    }

    /// Block until the running build or plan is done (for tests and scripted use).
    pub fn wait_for_jobs(&mut self, timeout: Duration) {
        self.shared.wait_for_jobs(timeout);
    }

    /// Block until the live planner has planned the current end points and show its plans
    /// (tests and scripted use); `false` without a live planner or after `timeout`.
    pub fn wait_for_live_plan(&mut self, timeout: Duration) -> bool {
        self.shared.wait_for_live_plan(timeout)
    }

    /// The shown plans smoothed and timed under the motors panel's motors.
    pub fn timed(&self) -> &timing::TimedOutcome {
        self.shared.timed()
    }

    /// The animation's path fraction and, along a timed switch, its clock in seconds (tests).
    pub fn animation_state(&self) -> Option<(f64, Option<f64>)> {
        let a = self.shared.anim.as_ref()?;
        Some((a.t, a.timing.as_ref().map(|_| a.clock_s)))
    }

    /// Whether the shown plans passed the exact clearance check for their end points.
    pub fn plans_certified(&self) -> bool {
        self.shared.plans_certified()
    }

    /// Whether the exact check of live plans is due or running.
    pub fn check_pending(&self) -> bool {
        self.shared.check_due.is_some() || self.shared.jobs.plan.is_some()
    }

    /// Block until an export finishes (tests).
    pub fn wait_for_export(&mut self, timeout: Duration) -> Option<Result<String, String>> {
        self.shared.wait_for_export(timeout)
    }

    /// One frame of the UI, with eframe's wgpu render state (the views are drawn on its
    /// device; without one the picture says so).
    pub fn frame(&mut self, ui: &mut egui::Ui, render_state: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        let Self {
            shared,
            panels,
            picture,
        } = self;
        if shared.repaint.is_none() {
            shared.repaint = Some(ctx.clone());
        }
        picture.attach_device(render_state, shared);
        shared.poll_exports();
        shared.poll_jobs();
        egui::Panel::left("controls")
            .resizable(false)
            .exact_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Fivebar");
                    ui.label(format!("adapter: {}", picture.adapter()));
                    ui.separator();
                    panels.ui(ui, shared);
                    picture.readout_ui(ui, shared);
                });
            });
        egui::Panel::bottom("status")
            .exact_size(64.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .stick_to_bottom(true)
                    .show(ui, |ui| {
                        for l in &shared.status {
                            ui.label(l);
                        }
                    });
            });
        egui::CentralPanel::default().show(ui, |ui| picture.ui(ui, shared));
        panels.animation.window(&ctx, shared);
        panels.study.window(&ctx, shared, render_state);
        let busy = shared.is_busy() || !picture.is_current(shared);
        if shared.anim.as_ref().is_some_and(|a| a.playing) {
            let dt = ctx.input(|i| i.stable_dt).min(0.1) as f64;
            if let Some(a) = &mut shared.anim {
                a.advance(dt);
            }
            ctx.request_repaint();
        } else if busy {
            ctx.request_repaint_after(Duration::from_millis(100));
        } else if let Some(due) = shared.check_due {
            ctx.request_repaint_after(due.saturating_duration_since(std::time::Instant::now()));
        }
    }
}

/// egui is built without its bundled fonts here: install the shipped DejaVu faces.
pub fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "dejavu-sans".into(),
        Arc::new(egui::FontData::from_static(crate::render::font::FONT_TTF)),
    );
    fonts.font_data.insert(
        "dejavu-mono".into(),
        Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/DejaVuSansMono.ttf"
        ))),
    );
    fonts.families.insert(
        egui::FontFamily::Proportional,
        vec!["dejavu-sans".into(), "dejavu-mono".into()],
    );
    fonts.families.insert(
        egui::FontFamily::Monospace,
        vec!["dejavu-mono".into(), "dejavu-sans".into()],
    );
    ctx.set_fonts(fonts);
}

impl eframe::App for FivebarApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame(ui, frame.wgpu_render_state());
    }
}

/// Open the app window (eframe, wgpu). Fails plainly without a display.
pub fn run(design_name: &str) -> Result<(), String> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !has_display {
        return Err(
            "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. The app needs a desktop; \
                    without one use the headless commands: `fivebar render`, `fivebar animate`, \
                    `fivebar plan`, `fivebar demo` (see `fivebar --help`), or run under Xvfb"
                .into(),
        );
    }
    let app = FivebarApp::new(design_name).map_err(|e| e.to_string())?;
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1500.0, 950.0])
            .with_title("Fivebar"),
        ..Default::default()
    };
    eframe::run_native(
        "Fivebar",
        options,
        Box::new(|cc| {
            install_fonts(&cc.egui_ctx);
            cc.egui_ctx.set_theme(egui::Theme::Light);
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| e.to_string())
}
