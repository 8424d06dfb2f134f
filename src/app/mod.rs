//! The interactive app (eframe + egui): the four views side by side, start/goal picking by
//! clicking, planning on worker threads, animation, design editing, exports.
//!
//! How drawing is split: the heavy picture (points, curves, paths) is rendered offscreen by
//! the render thread with [`crate::render`] and shown as a texture; everything that follows
//! the pointer or the animation (hover highlights, IK ghosts, the marker, the linkage) is
//! painted by egui on top, through the same cameras ([`Layout`]), so it is instant even on a
//! software adapter. Numerics (roadmap builds, plans, GIF export) run on named worker threads
//! with progress and cancel; the UI thread only polls bounded channels.

pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use egui::{Color32, Pos2, Stroke, Vec2};

use crate::model::{Config, Design, DesignParams};
use crate::render::camera::project;
use crate::render::coloring::{Coloring, scene_points};
use crate::render::export::resample_by_arc_length;
use crate::render::views::Layout;
use crate::render::{Scene, ScenePath, View, palette};
use crate::roadmap::build::{BuildError, BuildOptions, NodeModes, node_modes};
use crate::roadmap::cache::{CachedRoadmap, Provenance, load_or_build};
use crate::roadmap::graph::Control;
use crate::roadmap::plan::{PlanResult, Planner};
use crate::roadmap::shorten::{ShortenOptions, Shortener};
use worker::{Job, RenderJob, RenderRequest, RenderWorker};

type BuildOutcome = Result<(CachedRoadmap, Provenance), BuildError>;
type ThresholdOutcome = Result<(CachedRoadmap, usize), String>;
type PlanOutcome = (Result<PlanResult, String>, Result<PlanResult, String>);

/// Where a pointer is, in data terms.
#[derive(Clone, Debug)]
enum Probe {
    /// Over the workspace at P = (x, y): its IK solutions or why none.
    Workspace([f64; 2], Result<Vec<Config>, String>),
    /// Over the input square at (φ, ψ): its FK solutions or why none.
    Input([f64; 2], Result<Vec<Config>, String>),
    /// Over the manifold view: the nearest drawn point.
    Manifold(Config),
}

impl Probe {
    fn configs(&self) -> Vec<Config> {
        match self {
            Probe::Workspace(_, Ok(c)) | Probe::Input(_, Ok(c)) => c.clone(),
            Probe::Manifold(c) => vec![*c],
            _ => Vec::new(),
        }
    }
}

/// Animation state along the current path.
#[derive(Clone, Debug)]
struct Animation {
    frames: Vec<Config>,
    t: f64,
    playing: bool,
    speed: f64,
}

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
    render: RenderWorker,
    texture: Option<egui::TextureHandle>,
    picture: Option<image::RgbaImage>,
    layout: Layout,
    picture_size: [u32; 2],
    scene: Arc<Scene>,
    scene_version: u64,
    shown_version: u64,
    requested: Option<(u64, [u32; 2])>,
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
    export_path: String,
    picture_rect: Option<egui::Rect>,
}

fn c32(c: crate::render::Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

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
            render: RenderWorker::spawn(),
            texture: None,
            picture: None,
            layout: Layout::default(),
            picture_size: [0, 0],
            scene: Arc::new(Scene::new(&design)),
            scene_version: 0,
            shown_version: 0,
            requested: None,
            picks: Vec::new(),
            probe: None,
            start: None,
            goal: None,
            plans: None,
            anim: None,
            status: vec![format!("design `{}` loaded", design.name())],
            export_path: "fivebar-export".into(),
            picture_rect: None,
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

    fn set_design(&mut self, design: Design) {
        self.params_edit = *design.params();
        self.design = design;
        self.roadmap = None;
        self.modes = None;
        self.start = None;
        self.goal = None;
        self.plans = None;
        self.anim = None;
        self.picks.clear();
        if self.coloring.needs_roadmap() {
            self.coloring = Coloring::WorkingMode;
        }
        self.rebuild_scene();
        let name = self.design.name().to_string();
        self.say(format!("design `{name}` loaded"));
    }

    fn rebuild_scene(&mut self) {
        let mut s = Scene::new(&self.design);
        s.draw_linkage = false;
        match scene_points(
            &self.design,
            self.roadmap.as_deref(),
            self.coloring,
            BuildOptions::default().min_mode_fraction,
            120,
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

    fn start_build(&mut self) {
        let eps = match parse_opt(&self.eps_text, "ε") {
            Ok(v) => v,
            Err(e) => return self.say(e),
        };
        let threshold = match parse_opt(&self.threshold_text, "T") {
            Ok(v) => v,
            Err(e) => return self.say(e),
        };
        let opts = BuildOptions {
            epsilon: eps,
            threshold,
            ..BuildOptions::default()
        };
        let control = Arc::new(Control::default());
        let c = control.clone();
        let design = self.design.clone();
        let cache = self.cache_dir.clone();
        let job = Job::spawn("build", "building the roadmap", move || {
            load_or_build(&design, &opts, &cache, &mut |_| {}, &c)
        });
        self.build = Some((job, control));
        self.say("roadmap: loading from the cache or building…");
    }

    fn start_plan(&mut self) {
        let (Some(s), Some(g), Some(r)) = (self.start, self.goal, self.roadmap.clone()) else {
            return self.say("plan: pick a start, a goal and build the roadmap first");
        };
        let design = self.design.clone();
        let control = Arc::new(Control::default());
        let c = control.clone();
        let job = Job::spawn("plan", "planning and shortening", move || {
            let planner = Planner::new(&design, &r.graph, &r.node_clearance, &r.keep);
            let run = |avoid: bool| -> Result<PlanResult, String> {
                let seed = crate::roadmap::build::BuildOptions::default().seed;
                let options = ShortenOptions::for_plan(avoid, r.threshold, seed);
                let shortener = Shortener::new(&design, options).map_err(|e| e.to_string())?;
                planner
                    .plan_shortened(&s, &g, avoid, r.threshold, &shortener, &c)
                    .map_err(|e| e.to_string())
            };
            (run(true), run(false))
        });
        self.plan_job = Some((job, control));
    }

    /// Block until the running build or plan is done (for tests and scripted use).
    pub fn wait_for_jobs(&mut self, timeout: Duration) {
        if let Some((job, _)) = &self.build
            && let Some(r) = job.wait(timeout)
        {
            self.finish_build(r);
        }
        if let Some((job, _)) = &self.plan_job
            && let Some(r) = job.wait(timeout)
        {
            self.finish_plan(r);
        }
        if let Some((job, _)) = &self.threshold_job
            && let Some(r) = job.wait(timeout)
        {
            self.finish_threshold(r);
        }
    }

    /// Block until the picture requested by the last frame has arrived and is taken (tests:
    /// run one frame first so the request is made, then one after to show it).
    pub fn wait_for_picture(&mut self, ctx: &egui::Context, timeout: Duration) -> bool {
        let deadline = std::time::Instant::now() + timeout;
        loop {
            let Some((v, size)) = self.requested else {
                return false;
            };
            if self.shown_version == v && self.picture_size == size {
                return true;
            }
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                return false;
            }
            if let Some(r) = self
                .render
                .recv_timeout(left.min(Duration::from_millis(200)))
            {
                self.take_picture(ctx, r);
            }
        }
    }

    /// Screen rectangle of the picture in the last frame, and its pixel size.
    pub fn picture_rect(&self) -> Option<egui::Rect> {
        self.picture_rect
    }

    fn finish_build(&mut self, r: BuildOutcome) {
        self.build = None;
        match r {
            Ok((roadmap, prov)) => {
                let how = match prov {
                    Provenance::Loaded(p) => format!("loaded {}", p.display()),
                    Provenance::Built { path, reason } => {
                        format!("built ({reason}); saved {}", path.display())
                    }
                };
                self.modes = Some(node_modes(
                    &roadmap.graph,
                    &roadmap.keep,
                    &roadmap.crosses_output,
                ));
                let m = self.modes.as_ref().expect("just set");
                let n = roadmap.graph.nodes.len();
                let min = crate::roadmap::build::min_mode_size(
                    BuildOptions::default().min_mode_fraction,
                    n,
                );
                let line = format!(
                    "roadmap {how}: {n} nodes, ε = {:.4}, T = {:.4}; {} input, {} output, {} io modes",
                    roadmap.epsilon,
                    roadmap.threshold,
                    m.input.count_at_least(min),
                    m.output.count_at_least(min),
                    m.io.count_at_least(min)
                );
                self.threshold_value = roadmap.threshold;
                self.roadmap = Some(Arc::new(roadmap));
                self.coloring = Coloring::IoMode;
                self.rebuild_scene();
                self.say(line);
            }
            Err(e) => self.say(format!("roadmap: {e}")),
        }
    }

    fn finish_plan(&mut self, r: PlanOutcome) {
        self.plan_job = None;
        for (res, name) in [(&r.0, "with avoidance"), (&r.1, "without avoidance")] {
            let line = match res {
                Ok(p) => format!(
                    "plan {name}: length {:.4} shortened from {:.4} (ambient {:.4}), {} output \
                     singularities crossed, A* {:.2} ms{}",
                    p.path_length,
                    p.path_length_graph,
                    p.ambient_distance,
                    p.output_crossings.total,
                    p.query_ms,
                    match p.shortening.as_ref().and_then(|s| s.min_clearance) {
                        Some(c) => format!(", clearance ≥ {c:.4} (exact, every segment)"),
                        None => String::new(),
                    }
                ),
                Err(e) => format!("plan {name}: {e}"),
            };
            self.say(line);
        }
        let path = r.0.as_ref().or(r.1.as_ref()).ok().map(|p| p.path.clone());
        self.anim = path.map(|p| Animation {
            frames: resample_by_arc_length(
                &p.iter().map(|z| Config { z: *z }).collect::<Vec<_>>(),
                600,
            ),
            t: 0.0,
            playing: false,
            speed: 0.2,
        });
        self.plans = Some(r);
        self.rebuild_scene();
    }

    fn request_picture(&mut self, size: [u32; 2]) {
        let job = RenderJob::Frame(RenderRequest {
            version: self.scene_version,
            scene: self.scene.clone(),
            view: View::All,
            size,
        });
        if self.render.try_send(job) {
            self.requested = Some((self.scene_version, size));
        }
    }

    fn take_picture(&mut self, ctx: &egui::Context, r: worker::RenderResult) {
        match r.frame {
            Ok((img, layout)) => {
                let size = [img.width() as usize, img.height() as usize];
                let color = egui::ColorImage::from_rgba_unmultiplied(size, img.as_raw());
                match &mut self.texture {
                    Some(t) => t.set(color, egui::TextureOptions::LINEAR),
                    None => {
                        self.texture =
                            Some(ctx.load_texture("views", color, egui::TextureOptions::LINEAR))
                    }
                }
                self.picture_size = [img.width(), img.height()];
                self.picture = Some(img);
                self.layout = layout;
                self.shown_version = r.version;
            }
            Err(e) => {
                self.shown_version = r.version;
                self.say(format!("render: {e}"));
            }
        }
    }

    fn poll(&mut self, ctx: &egui::Context) {
        while let Some(r) = self.render.try_recv() {
            self.take_picture(ctx, r);
        }
        if let Some(msg) = self.render.try_recv_gif() {
            self.say(match msg {
                Ok(m) => format!("GIF: {m}"),
                Err(e) => format!("GIF: {e}"),
            });
        }
        if let Some(r) = self.build.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_build(r);
        }
        if let Some(r) = self.plan_job.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_plan(r);
        }
        if let Some(r) = self.threshold_job.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_threshold(r);
        }
    }

    /// Re-prune at the slider's T from the stored clearance brackets (solving only the edges
    /// whose bracket contains T, on a worker).
    pub fn apply_threshold(&mut self) {
        let Some(r) = self.roadmap.clone() else {
            return;
        };
        let t = self.threshold_value;
        let (_, undecided) = crate::roadmap::graph::rethreshold(&r.edge_clearance, t);
        let control = Arc::new(Control::default());
        let c = control.clone();
        let design = self.design.clone();
        let job = Job::spawn(
            "threshold",
            format!("T = {t:.4}: solving {} edges", undecided.len()),
            move || {
                r.with_threshold(&design, t, &BuildOptions::default(), &c)
                    .map_err(|e| e.to_string())
            },
        );
        self.threshold_job = Some((job, control));
    }

    fn finish_threshold(&mut self, r: ThresholdOutcome) {
        self.threshold_job = None;
        match r {
            Ok((roadmap, solved)) => {
                self.modes = Some(node_modes(
                    &roadmap.graph,
                    &roadmap.keep,
                    &roadmap.crosses_output,
                ));
                let m = self.modes.as_ref().expect("just set");
                let n = roadmap.graph.nodes.len();
                let min = crate::roadmap::build::min_mode_size(
                    BuildOptions::default().min_mode_fraction,
                    n,
                );
                let pruned = roadmap.keep.iter().filter(|k| !**k).count();
                let line = format!(
                    "T = {:.4}: {pruned} of {} edges pruned ({solved} solved anew, the rest from stored brackets); {} input, {} output, {} io modes",
                    roadmap.threshold,
                    roadmap.keep.len(),
                    m.input.count_at_least(min),
                    m.output.count_at_least(min),
                    m.io.count_at_least(min)
                );
                self.roadmap = Some(Arc::new(roadmap));
                self.plans = None;
                self.anim = None;
                self.rebuild_scene();
                self.say(line);
            }
            Err(e) => self.say(format!("threshold: {e}")),
        }
    }

    /// The current animation configuration.
    fn current(&self) -> Option<Config> {
        let a = self.anim.as_ref()?;
        let k = ((a.frames.len() - 1) as f64 * a.t).round() as usize;
        a.frames.get(k).copied()
    }

    /// One frame of the UI (used by eframe and by the tests' harness).
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll(&ctx);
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
        let busy = self.build.is_some()
            || self.plan_job.is_some()
            || self.threshold_job.is_some()
            || self.shown_version != self.scene_version;
        if self.anim.as_ref().is_some_and(|a| a.playing) {
            let dt = ctx.input(|i| i.stable_dt).min(0.1) as f64;
            if let Some(a) = &mut self.anim {
                a.t = (a.t + dt * a.speed).min(1.0);
                if a.t >= 1.0 {
                    a.playing = false;
                }
            }
            ctx.request_repaint();
        } else if busy {
            ctx.request_repaint_after(Duration::from_millis(100));
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Fivebar");
        ui.label(format!(
            "adapter: {}",
            self.render
                .adapter
                .lock()
                .map(|s| s.clone())
                .unwrap_or_default()
        ));
        ui.separator();
        let design_label = ui.label("Design (built-in name or TOML file)");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.design_source).desired_width(200.0))
                .labelled_by(design_label.id);
            if ui.button("Load").clicked() {
                let src = self.design_source.clone();
                let loaded = if std::path::Path::new(&src).exists() || src.ends_with(".toml") {
                    Design::load(std::path::Path::new(&src))
                } else {
                    Design::builtin(&src)
                };
                match loaded {
                    Ok(d) => self.set_design(d),
                    Err(e) => self.say(format!("design: {e}")),
                }
            }
        });
        egui::CollapsingHeader::new("Dimensions").show(ui, |ui| {
            let p = &mut self.params_edit;
            for (name, v) in [
                ("a_x", &mut p.a_x),
                ("a_y", &mut p.a_y),
                ("b_x", &mut p.b_x),
                ("b_y", &mut p.b_y),
                ("l1", &mut p.l1),
                ("l2", &mut p.l2),
                ("l3", &mut p.l3),
                ("l4", &mut p.l4),
                ("p", &mut p.p),
                ("q", &mut p.q),
            ] {
                ui.horizontal(|ui| {
                    ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.01));
                });
            }
            ui.horizontal(|ui| {
                if ui.button("Apply").clicked() {
                    let name = format!(
                        "{} (edited)",
                        self.design.name().trim_end_matches(" (edited)")
                    );
                    match Design::new(name, self.params_edit) {
                        Ok(d) => self.set_design(d),
                        Err(e) => self.say(format!("dimensions: {e}")),
                    }
                }
                if ui.button("Save as TOML").clicked() {
                    let path = format!("{}.toml", self.export_path);
                    match std::fs::write(&path, self.design.to_toml_string()) {
                        Ok(()) => self.say(format!("design: wrote {path}")),
                        Err(e) => self.say(format!("design: cannot write {path}: {e}")),
                    }
                }
            });
        });
        ui.separator();
        ui.label("Roadmap");
        ui.horizontal(|ui| {
            let l = ui.label("ε");
            ui.add(
                egui::TextEdit::singleline(&mut self.eps_text)
                    .desired_width(70.0)
                    .hint_text("from W"),
            )
            .labelled_by(l.id);
            let l = ui.label("T");
            ui.add(
                egui::TextEdit::singleline(&mut self.threshold_text)
                    .desired_width(70.0)
                    .hint_text("r(ε)"),
            )
            .labelled_by(l.id);
        });
        if let Some(r) = self.roadmap.clone() {
            let max = 1.5 * r.graph.radius;
            let resp = ui.add(
                egui::Slider::new(&mut self.threshold_value, 0.0..=max)
                    .text("T")
                    .max_decimals(4),
            );
            if (resp.drag_stopped() || (resp.changed() && !resp.dragged()))
                && self.threshold_job.is_none()
                && (self.threshold_value - r.threshold).abs() > 1e-12
            {
                self.apply_threshold();
            }
            if let Some((job, control)) = &self.threshold_job {
                progress_with_cancel(ui, job.label.clone(), control, "Cancel");
            }
        }
        if let Some((job, control)) = &self.build {
            let (done, total) = (
                control.done.load(std::sync::atomic::Ordering::Relaxed),
                control.total.load(std::sync::atomic::Ordering::Relaxed),
            );
            let label = format!("{}: {done}/{}", job.label, total.max(1));
            progress_with_cancel(ui, label, control, "Cancel build");
        } else if ui.button("Build roadmap").clicked() {
            self.start_build();
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Colour by");
            for (c, name) in [
                (Coloring::WorkingMode, "working mode"),
                (Coloring::Branch, "branch"),
                (Coloring::InputMode, "input mode"),
                (Coloring::OutputMode, "output mode"),
                (Coloring::IoMode, "io mode"),
                (Coloring::Clearance, "clearance"),
            ] {
                let enabled = !c.needs_roadmap() || self.roadmap.is_some();
                if ui
                    .add_enabled(enabled, egui::RadioButton::new(self.coloring == c, name))
                    .clicked()
                {
                    self.coloring = c;
                    self.rebuild_scene();
                }
            }
        });
        ui.separator();
        ui.add(
            egui::Label::new("Pick: click the workspace, the input square or the manifold.").wrap(),
        );
        let picks = self.picks.clone();
        for (k, c) in picks.iter().enumerate() {
            let s = self.design.singularities(c);
            ui.horizontal(|ui| {
                ui.label(format!(
                    "#{} ACP {:+.2} BDF {:+.2}",
                    k + 1,
                    s.output_acp,
                    s.output_bdf
                ));
                if ui.button(format!("start {}", k + 1)).clicked() {
                    self.start = Some(*c);
                }
                if ui.button(format!("goal {}", k + 1)).clicked() {
                    self.goal = Some(*c);
                }
            });
        }
        for (name, c) in [("start", self.start), ("goal", self.goal)] {
            ui.label(match c {
                Some(c) => format!(
                    "{name}: P ({:.3}, {:.3}), φ {:.3}, ψ {:.3}",
                    c.z[0],
                    c.z[1],
                    c.phi_rad(),
                    c.psi_rad()
                ),
                None => format!("{name}: —"),
            });
        }
        let ready = self.start.is_some() && self.goal.is_some() && self.roadmap.is_some();
        if let Some((job, control)) = &self.plan_job {
            progress_with_cancel(ui, job.label.clone(), control, "Cancel plan");
        } else if ui.add_enabled(ready, egui::Button::new("Plan")).clicked() {
            self.start_plan();
        }
        if let Some(a) = &mut self.anim {
            ui.separator();
            ui.label("Animation");
            ui.horizontal(|ui| {
                if ui
                    .button(if a.playing { "Pause" } else { "Play" })
                    .clicked()
                {
                    if a.t >= 1.0 {
                        a.t = 0.0;
                    }
                    a.playing = !a.playing;
                }
                ui.add(egui::Slider::new(&mut a.t, 0.0..=1.0).text("t"));
            });
            ui.add(
                egui::Slider::new(&mut a.speed, 0.02..=1.0)
                    .logarithmic(true)
                    .text("speed"),
            );
            // Output-mode changes along the path.
            let design = &self.design;
            let sign = |c: &Config| {
                let s = design.singularities(c);
                (s.output_acp > 0.0, s.output_bdf > 0.0)
            };
            let changes: Vec<f64> = a
                .frames
                .windows(2)
                .enumerate()
                .filter(|(_, w)| sign(&w[0]) != sign(&w[1]))
                .map(|(i, _)| (i + 1) as f64 / (a.frames.len() - 1) as f64)
                .collect();
            ui.horizontal(|ui| {
                ui.label(format!("{} output-mode changes", changes.len()));
                if ui.button("◀").clicked()
                    && let Some(t) = changes.iter().rev().find(|&&t| t < a.t - 1e-9)
                {
                    a.t = *t;
                }
                if ui.button("▶").clicked()
                    && let Some(t) = changes.iter().find(|&&t| t > a.t + 1e-9)
                {
                    a.t = *t;
                }
            });
        }
        ui.separator();
        let export_label = ui.label("Export (file stem)");
        ui.text_edit_singleline(&mut self.export_path)
            .labelled_by(export_label.id);
        ui.horizontal_wrapped(|ui| {
            if ui.button("PNG").clicked() {
                self.export_png();
            }
            if ui
                .add_enabled(self.plans.is_some(), egui::Button::new("GIF"))
                .clicked()
            {
                let mut s = (*self.scene).clone();
                s.draw_linkage = true;
                s.paths.reverse();
                let path = PathBuf::from(format!("{}.gif", self.export_path));
                if self.render.try_send(RenderJob::Gif {
                    scene: Arc::new(s),
                    path,
                    frames: 120,
                }) {
                    self.say("GIF: rendering 120 frames on the render thread…");
                }
            }
            if ui
                .add_enabled(self.plans.is_some(), egui::Button::new("path CSV/JSON"))
                .clicked()
            {
                self.export_path_files();
            }
        });
        ui.separator();
        self.probe_info(ui);
    }

    fn export_png(&mut self) {
        let path = format!("{}.png", self.export_path);
        let Some(img) = &self.picture else {
            return self.say("PNG: nothing rendered yet");
        };
        match crate::render::export::save_png(img, std::path::Path::new(&path)) {
            Ok(()) => self.say(format!("PNG: wrote {path}")),
            Err(e) => self.say(format!("PNG: {e}")),
        }
    }

    fn export_path_files(&mut self) {
        let Some((a, b)) = &self.plans else { return };
        let Some(p) = a.as_ref().or(b.as_ref()).ok() else {
            return self.say("path: no successful plan to export");
        };
        // t: normalised time along the path (by arc length, as the animation plays it);
        // s: arc length in R⁶.
        let mut arc = vec![0.0];
        for w in p.path.windows(2) {
            arc.push(
                arc.last().copied().unwrap_or(0.0) + crate::model::config::distance(&w[0], &w[1]),
            );
        }
        let total = arc.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
        let mut csv = String::from("t,s,phi_rad,psi_rad,x,y\n");
        let mut rows = Vec::new();
        for (z, &s) in p.path.iter().zip(&arc) {
            let c = Config { z: *z };
            let t = s / total;
            csv += &format!(
                "{t},{s},{},{},{},{}\n",
                c.phi_rad(),
                c.psi_rad(),
                z[0],
                z[1]
            );
            rows.push(serde_json::json!({"t": t, "s": s, "phi_rad": c.phi_rad(), "psi_rad": c.psi_rad(), "x": z[0], "y": z[1]}));
        }
        let stem = self.export_path.clone();
        let r1 = std::fs::write(format!("{stem}.csv"), csv);
        let r2 = std::fs::write(
            format!("{stem}.json"),
            serde_json::to_string_pretty(&rows).unwrap_or_default(),
        );
        match (r1, r2) {
            (Ok(()), Ok(())) => self.say(format!(
                "path: wrote {stem}.csv and {stem}.json (t = normalised time, s = arc length in R⁶)"
            )),
            (Err(e), _) | (_, Err(e)) => self.say(format!("path: cannot write: {e}")),
        }
    }

    fn probe_info(&self, ui: &mut egui::Ui) {
        let Some(probe) = &self.probe else {
            ui.label("Hover a view to read a configuration.");
            return;
        };
        match probe {
            Probe::Workspace(p, Err(e)) => {
                ui.label(format!(
                    "P = ({:.3}, {:.3}): outside the workspace: {e}",
                    p[0], p[1]
                ));
            }
            Probe::Input(a, Err(e)) => {
                ui.label(format!(
                    "(φ, ψ) = ({:.3}, {:.3}): cannot assemble: {e}",
                    a[0], a[1]
                ));
            }
            _ => {}
        }
        let system = self.design.system();
        for c in probe.configs().iter().take(4) {
            let s = self.design.singularities(c);
            let g = self.design.g(&system, c);
            let e = self.design.velocity_ellipse(&system, c);
            let mut text = format!(
                "x {:.4}  y {:.4}  φ {:.4}  ψ {:.4}\ng {:.3e}  ACP {:+.4}  BDF {:+.4}",
                c.z[0],
                c.z[1],
                c.phi_rad(),
                c.psi_rad(),
                g,
                s.output_acp,
                s.output_bdf
            );
            if let Ok(e) = e {
                text += &format!(
                    "\nellipse σ1 {:.3} σ2 {:.3} axis {:.1}°",
                    e.semi_major,
                    e.semi_minor,
                    e.major_axis_angle_rad.to_degrees()
                );
            }
            if let (Some(r), Some(m)) = (&self.roadmap, &self.modes) {
                let (k, d) = r
                    .graph
                    .nodes
                    .iter()
                    .enumerate()
                    .map(|(i, z)| (i, crate::model::config::distance(z, &c.z)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("nodes");
                let lab = |x: Option<u32>| x.map_or("—".to_string(), |v| (v + 1).to_string());
                text += &format!(
                    "\nnearest node at {d:.3}: clearance {:.4}, modes in {} / out {} / io {}",
                    r.node_clearance[k],
                    lab(m.input.labels[k]),
                    lab(m.output.labels[k]),
                    lab(m.io.labels[k])
                );
            }
            ui.label(egui::RichText::new(text).monospace().size(11.0));
        }
    }

    fn views(&mut self, ui: &mut egui::Ui) {
        let avail = ui.available_size();
        let size = [(avail.x.max(200.0)) as u32, (avail.y.max(150.0)) as u32];
        let stale = self.shown_version != self.scene_version || self.picture_size != size;
        if stale
            && self
                .requested
                .is_none_or(|(v, s)| v != self.scene_version || s != size)
        {
            self.request_picture(size);
        }
        let Some(tex) = &self.texture else {
            ui.centered_and_justified(|ui| ui.label("rendering…"));
            return;
        };
        let img_size = Vec2::new(self.picture_size[0] as f32, self.picture_size[1] as f32);
        let response = ui.add(egui::Image::new((tex.id(), img_size)).sense(egui::Sense::click()));
        let origin = response.rect.min;
        self.picture_rect = Some(response.rect);
        let to_screen = |px: [f32; 2]| Pos2::new(origin.x + px[0], origin.y + px[1]);
        let painter = ui.painter_at(response.rect);
        // Hover and click.
        self.probe = response
            .hover_pos()
            .and_then(|pos| self.probe_at([pos.x - origin.x, pos.y - origin.y]));
        if response.clicked()
            && let Some(probe) = self.probe.clone()
        {
            match &probe {
                Probe::Workspace(_, Err(e)) => {
                    self.say(format!("pick: outside the workspace: {e}"))
                }
                Probe::Input(_, Err(e)) => {
                    self.say(format!("pick: these inputs cannot be assembled: {e}"))
                }
                _ => {
                    self.picks = probe.configs();
                    let n = self.picks.len();
                    self.say(format!(
                        "pick: {n} configuration(s); choose start/goal in the panel"
                    ));
                }
            }
        }
        // Overlays.
        let highlight: Vec<Config> = self.probe.as_ref().map(|p| p.configs()).unwrap_or_default();
        for c in &highlight {
            self.paint_marker(
                &painter,
                &to_screen,
                c,
                Color32::from_rgb(230, 60, 160),
                5.0,
            );
        }
        for c in self.picks.clone() {
            self.paint_linkage(
                &painter,
                &to_screen,
                &c,
                Color32::from_rgba_unmultiplied(90, 90, 90, 90),
            );
            self.paint_marker(&painter, &to_screen, &c, Color32::from_rgb(90, 90, 90), 4.0);
        }
        for (c, col) in [
            (self.start, Color32::from_rgb(0, 160, 80)),
            (self.goal, Color32::from_rgb(200, 40, 40)),
        ] {
            if let Some(c) = c {
                self.paint_marker(&painter, &to_screen, &c, col, 6.0);
            }
        }
        let shown = self.current().or(self.start);
        if let Some(c) = shown {
            self.paint_linkage(&painter, &to_screen, &c, Color32::from_rgb(60, 70, 90));
            self.paint_marker(&painter, &to_screen, &c, c32(palette::MARKER), 6.0);
        }
    }

    fn probe_at(&self, px: [f32; 2]) -> Option<Probe> {
        let l = &self.layout;
        if let Some(cam) = l.workspace.filter(|c| c.rect.contains(px)) {
            let p = cam.from_px(px);
            let r = self
                .design
                .inverse_kinematics(p[0], p[1])
                .map(|v| v.into_iter().map(|s| s.config).collect())
                .map_err(|e| e.to_string());
            return Some(Probe::Workspace(p, r));
        }
        if let Some(cam) = l.input.filter(|c| c.rect.contains(px)) {
            let a = cam.from_px(px);
            if a[0].abs() > std::f64::consts::PI || a[1].abs() > std::f64::consts::PI {
                return None;
            }
            let r = self
                .design
                .forward_kinematics(a[0], a[1])
                .map(|v| v.into_iter().map(|s| s.config).collect())
                .map_err(|e| e.to_string());
            return Some(Probe::Input(a, r));
        }
        if let Some(rect) = l.manifold.filter(|r| r.contains(px)) {
            let clip = self.scene.orbit.clip_from_world(rect.w / rect.h);
            let best = self
                .scene
                .points
                .iter()
                .filter_map(|z| {
                    let q = project(clip, rect, self.scene.manifold_world(z))?;
                    Some((z, (q[0] - px[0]).hypot(q[1] - px[1])))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            return (best.1 < 8.0).then_some(Probe::Manifold(Config { z: *best.0 }));
        }
        None
    }

    fn paint_marker(
        &self,
        painter: &egui::Painter,
        to_screen: &dyn Fn([f32; 2]) -> Pos2,
        c: &Config,
        color: Color32,
        r: f32,
    ) {
        let l = &self.layout;
        let mut at = Vec::new();
        if let Some(cam) = l.workspace {
            at.push(cam.to_px([c.z[0], c.z[1]]));
        }
        if let Some(cam) = l.input {
            at.push(cam.to_px([c.phi_rad(), c.psi_rad()]));
        }
        if let Some(rect) = l.manifold {
            let clip = self.scene.orbit.clip_from_world(rect.w / rect.h);
            if let Some(q) = project(clip, rect, self.scene.manifold_world(&c.z)) {
                at.push(q);
            }
        }
        if let Some(cam) = l.mechanism {
            at.push(cam.to_px(self.design.joints(c).p));
        }
        for q in at {
            painter.circle(to_screen(q), r, color, Stroke::new(1.5, Color32::BLACK));
        }
    }

    fn paint_linkage(
        &self,
        painter: &egui::Painter,
        to_screen: &dyn Fn([f32; 2]) -> Pos2,
        c: &Config,
        color: Color32,
    ) {
        let Some(cam) = self.layout.mechanism else {
            return;
        };
        let j = self.design.joints(c);
        let p = |q: [f64; 2]| to_screen(cam.to_px(q));
        let w = 4.0;
        for (a, b) in [
            (j.a, j.c),
            (j.b, j.d),
            (j.c, j.f),
            (j.d, j.f),
            (j.c, j.p),
            (j.f, j.p),
        ] {
            painter.line_segment([p(a), p(b)], Stroke::new(w, color));
        }
        painter.line_segment([p(j.a), p(j.b)], Stroke::new(2.0, Color32::GRAY));
        for q in [j.a, j.b, j.c, j.d, j.f] {
            painter.circle(p(q), 4.0, Color32::WHITE, Stroke::new(1.5, color));
        }
        if let Ok(e) = self.design.velocity_ellipse(&self.design.system(), c) {
            let s = 0.08 * (cam.x_range[1] - cam.x_range[0]) / e.semi_major.max(1e-12);
            let pts: Vec<Pos2> = (0..=48)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / 48.0;
                    let (u, v) = (e.semi_major * s * t.cos(), e.semi_minor * s * t.sin());
                    let (ca, sa) = (e.major_axis_angle_rad.cos(), e.major_axis_angle_rad.sin());
                    p([j.p[0] + ca * u - sa * v, j.p[1] + sa * u + ca * v])
                })
                .collect();
            painter.add(egui::Shape::line(
                pts,
                Stroke::new(2.0, Color32::from_rgb(200, 120, 0)),
            ));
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

fn parse_opt(text: &str, name: &str) -> Result<Option<f64>, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
        Ok(v) => Err(format!("{name} must be a finite number ≥ 0, got {v}")),
        Err(_) => Err(format!("{name}: `{t}` is not a number")),
    }
}

impl eframe::App for FivebarApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        FivebarApp::ui(self, ui);
    }
}

/// A progress bar for a worker's `control` and a button that asks it to cancel.
fn progress_with_cancel(ui: &mut egui::Ui, label: String, control: &Control, cancel: &str) {
    use std::sync::atomic::Ordering;
    let done = control.done.load(Ordering::Relaxed);
    let total = control.total.load(Ordering::Relaxed).max(1);
    ui.add(egui::ProgressBar::new(done as f32 / total as f32).text(label));
    if ui.button(cancel).clicked() {
        control.cancel.store(true, Ordering::Relaxed);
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
