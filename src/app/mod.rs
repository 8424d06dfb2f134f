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
//! Files, by responsibility (egui's app struct + panels shape): this one holds the state
//! ([`FivebarApp`]), the frame ([`FivebarApp::ui`]) and the window; [`jobs`] the worker jobs
//! and their typed failures; [`panels`] one file per control panel; [`picture`] the central
//! panel; [`probe`] what lies under the pointer; [`drag`] dragging start and goal; [`overlay`] what egui paints on the picture;
//! [`animation`] playing the path; [`trajectory_plot`] the joint trajectories; [`export`] PNG, GIF and path files; [`device_views`] the
//! views on eframe's device; [`worker`] the export thread and job threads.

mod animation;
mod device_views;
pub mod drag;
mod export;
pub mod jobs;
mod overlay;
mod panels;
mod picture;
mod probe;
mod trajectory_plot;
pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use crate::model::{Config, Design, DesignParams};
use crate::render::coloring::{Coloring, scene_points};
use crate::render::stages::{Stage, stage_scene};
use crate::render::views::Layout;
use crate::render::{Scene, ScenePath, palette};
use crate::roadmap::build::{BuildOptions, NodeModes};
use crate::roadmap::cache::CachedRoadmap;
use crate::roadmap::graph::Control;
use animation::Animation;
use jobs::{BuildOutcome, ThresholdOutcome};
pub use jobs::{JobError, PlanOutcome};
use probe::Probe;
use worker::{Job, RenderWorker};

/// The app state.
pub struct FivebarApp {
    design: Design,
    /// Design file path or built-in name.
    pub design_source: String,
    params_edit: DesignParams,
    /// ε for builds ("" = from W).
    pub eps_text: String,
    /// T for builds ("" = r(ε)).
    pub threshold_text: String,
    /// Cache folder.
    pub cache_dir: PathBuf,
    coloring: Coloring,
    roadmap: Option<Arc<CachedRoadmap>>,
    modes: Option<NodeModes>,
    build: Option<(Job<BuildOutcome>, Arc<Control>)>,
    plan_job: Option<(Job<PlanOutcome>, Arc<Control>)>,
    threshold_job: Option<(Job<ThresholdOutcome>, Arc<Control>)>,
    /// The T slider's value.
    pub threshold_value: f64,
    /// The views on eframe's device (made on the first frame with its render state).
    device_views: Option<device_views::DeviceViews>,
    /// The export thread (made on the first PNG or GIF export).
    exporter: Option<RenderWorker>,
    /// The adapter, in one line ("" until known).
    adapter: String,
    layout: Layout,
    picture_size: [u32; 2],
    scene: Arc<Scene>,
    scene_version: u64,
    picks: Vec<Config>,
    probe: Option<Probe>,
    /// Start configuration.
    pub start: Option<Config>,
    /// Goal configuration.
    pub goal: Option<Config>,
    /// Last plans (avoiding, not avoiding).
    pub plans: Option<PlanOutcome>,
    anim: Option<Animation>,
    /// Status line (errors and results), newest last.
    pub status: Vec<String>,
    /// File stem of exports (PNG, GIF, path CSV/JSON, design TOML).
    pub export_path: String,
    picture_rect: Option<egui::Rect>,
    last_error: Option<Arc<JobError>>,
    drag: Option<drag::Drag>,
    /// The method's stage shown instead of the normal picture (needs a roadmap).
    stage: Option<Stage>,
    trajectory: Option<crate::roadmap::trajectory::Trajectory>,
    /// Whether the joint-trajectory window is open.
    pub show_trajectory: bool,
    /// Input-grid points per axis of the picture's sample of C before a roadmap is built
    /// (each assemblable (φ, ψ) gives its two configurations).
    grid_per_axis: usize,
}

/// Input-grid points per axis by default (about 20k configurations for the built-in designs).
pub const DEFAULT_GRID_PER_AXIS: usize = 120;
/// Largest input grid the app accepts (about 1.5M configurations at most).
pub const MAX_GRID_PER_AXIS: usize = 1000;

impl FivebarApp {
    /// The app on a built-in design.
    pub fn new(design_name: &str) -> Result<Self, crate::model::DesignError> {
        let design = Design::from_file_or_builtin(design_name)?;
        let mut app = Self {
            params_edit: *design.params(),
            design: design.clone(),
            design_source: design_name.to_string(),
            eps_text: String::new(),
            threshold_text: String::new(),
            cache_dir: PathBuf::from(".fivebar-cache"),
            coloring: Coloring::WorkingMode,
            roadmap: None,
            modes: None,
            build: None,
            plan_job: None,
            threshold_job: None,
            threshold_value: 0.0,
            device_views: None,
            exporter: None,
            adapter: String::new(),
            layout: Layout::default(),
            picture_size: [0, 0],
            scene: Arc::new(Scene::new(&design)),
            scene_version: 0,
            picks: Vec::new(),
            probe: None,
            start: None,
            goal: None,
            plans: None,
            anim: None,
            status: vec![format!("design `{}` loaded", design.name())],
            export_path: "fivebar-export".into(),
            picture_rect: None,
            last_error: None,
            drag: None,
            stage: None,
            trajectory: None,
            show_trajectory: false,
            grid_per_axis: DEFAULT_GRID_PER_AXIS,
        };
        app.rebuild_scene();
        Ok(app)
    }

    fn say(&mut self, line: impl Into<String>) {
        self.status.push(line.into());
        if self.status.len() > 200 {
            self.status.remove(0);
        }
    }

    /// Set the input grid of the picture's sample (points per axis, 2 to
    /// [`MAX_GRID_PER_AXIS`]); the scene is rebuilt when no roadmap replaces the grid.
    pub fn set_grid_per_axis(&mut self, n: usize) -> Result<(), String> {
        if !(2..=MAX_GRID_PER_AXIS).contains(&n) {
            return Err(format!(
                "grid points per axis must be 2 to {MAX_GRID_PER_AXIS}, got {n}"
            ));
        }
        if n != self.grid_per_axis {
            self.grid_per_axis = n;
            if self.roadmap.is_none() {
                self.rebuild_scene();
            }
        }
        Ok(())
    }

    /// Configurations in the picture's sample of C.
    pub fn points_shown(&self) -> usize {
        self.scene.points.len()
    }

    /// The design shown.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// Whether a roadmap is loaded.
    pub fn has_roadmap(&self) -> bool {
        self.roadmap.is_some()
    }

    /// Where each view is in the current picture (picture pixels).
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Show one stage of the method (`None`: the normal picture); needs a roadmap.
    pub fn set_stage(&mut self, stage: Option<Stage>) {
        self.stage = stage;
        self.rebuild_scene();
    }

    /// The camera of the 3D view.
    pub fn scene_orbit(&self) -> crate::render::Orbit {
        self.scene.orbit
    }

    /// The title of the scene shown (a stage's numbers when one is shown).
    pub fn scene_title(&self) -> &str {
        &self.scene.title
    }

    /// The last failure of a job, as the library reported it.
    pub fn last_error(&self) -> Option<&JobError> {
        self.last_error.as_deref()
    }

    fn set_design(&mut self, design: Design) {
        self.stage = None;
        self.params_edit = *design.params();
        self.design = design;
        self.roadmap = None;
        self.modes = None;
        self.start = None;
        self.goal = None;
        self.plans = None;
        self.anim = None;
        self.trajectory = None;
        self.picks.clear();
        if self.coloring.needs_roadmap() {
            self.coloring = Coloring::WorkingMode;
        }
        self.rebuild_scene();
        let name = self.design.name().to_string();
        self.say(format!("design `{name}` loaded"));
    }

    fn rebuild_scene(&mut self) {
        // The camera the user turned the 3D view to survives new scenes.
        let orbit = self.scene.orbit;
        if let (Some(stage), Some(r)) = (self.stage, self.roadmap.clone()) {
            let path = self
                .plans
                .as_ref()
                .and_then(|(a, b)| a.as_ref().or(b.as_ref()).ok())
                .map(|p| p.path.clone());
            match stage_scene(
                &self.design,
                &r,
                path.as_deref(),
                stage,
                BuildOptions::default().min_mode_fraction,
            ) {
                Ok(mut s) => {
                    s.draw_linkage = false;
                    s.orbit = orbit;
                    self.scene = Arc::new(s);
                    self.scene_version += 1;
                    return;
                }
                Err(e) => self.say(format!("stage: {e}")),
            }
        }
        let mut s = Scene::new(&self.design);
        s.draw_linkage = false;
        s.orbit = orbit;
        match scene_points(
            &self.design,
            self.roadmap.as_deref(),
            self.coloring,
            BuildOptions::default().min_mode_fraction,
            self.grid_per_axis,
        ) {
            Ok((p, c, l)) => s.set_points(p, c, l),
            Err(e) => self.say(format!("colouring: {e}")),
        }
        s.splat_px = if s.points.len() > 20_000 { 1.5 } else { 2.4 };
        if let Some((a, b)) = &self.plans {
            for (r, color, label) in [
                (b, palette::PATH_NO_AVOID, "without"),
                (a, palette::PATH, "with"),
            ] {
                if let Ok(p) = r {
                    s.paths.push(ScenePath {
                        configs: p.path.iter().map(|z| Config { z: *z }).collect(),
                        color,
                        label: format!("path {label} avoidance ({:.3})", p.path_length),
                        ellipses: label == "with",
                    });
                }
            }
        }
        self.scene = Arc::new(s);
        self.scene_version += 1;
    }

    /// The current animation configuration.
    fn current(&self) -> Option<Config> {
        self.anim.as_ref()?.current()
    }

    /// One frame of the UI, with eframe's wgpu render state (the views are drawn on its
    /// device; without one the picture says so).
    pub fn frame(&mut self, ui: &mut egui::Ui, render_state: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        self.attach_device(render_state);
        self.poll_exports();
        self.poll_jobs();
        egui::Panel::left("controls")
            .resizable(false)
            .exact_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        egui::Panel::bottom("status")
            .exact_size(64.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .stick_to_bottom(true)
                    .show(ui, |ui| {
                        for l in &self.status {
                            ui.label(l);
                        }
                    });
            });
        egui::CentralPanel::default().show(ui, |ui| self.views(ui));
        self.trajectory_window(&ctx);
        let busy = self.busy() || !self.picture_is_current();
        if self.anim.as_ref().is_some_and(|a| a.playing) {
            let dt = ctx.input(|i| i.stable_dt).min(0.1) as f64;
            if let Some(a) = &mut self.anim {
                a.advance(dt);
            }
            ctx.request_repaint();
        } else if busy {
            ctx.request_repaint_after(Duration::from_millis(100));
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
