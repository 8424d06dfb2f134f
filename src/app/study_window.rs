//! The design-study window: a study folder opened (what `fivebar study run` or a Slurm array
//! wrote), the same plot as `fivebar study plot` (two dimensions, coloured by a measure; drawn
//! by [`crate::render::views::draw_study_plot`] on eframe's device), and a click on a design
//! loads it into the views. Reading a folder is quick (one JSON file per design), so it runs on
//! the UI thread when the user asks.

use crate::model::{Design, PARAM_NAMES};
use crate::render::Ortho2d;
use crate::render::views::{StudyPlot, pick_design, study_plot_canvas, study_plot_of};
use crate::study::measures::COLUMNS;
use crate::study::runner::{Collected, collect, load_folder};

use super::canvas_texture::CanvasTexture;
use super::shared::Shared;

/// Size of the plot in the window, pixels.
pub const PLOT_SIZE: [u32; 2] = [640, 460];

/// An opened study folder.
pub struct OpenedStudy {
    /// The study's name.
    pub name: String,
    /// The base design's dimensions (marked in the plot).
    pub base: crate::model::DesignParams,
    /// Its results.
    pub collected: Collected,
    /// Column on the x axis.
    pub x: String,
    /// Column on the y axis.
    pub y: String,
    /// Column that colours the designs.
    pub color: String,
    /// The design loaded by the last click, by index into the collected results.
    pub selected: Option<usize>,
}

impl OpenedStudy {
    /// The plot of the current choice of columns, and for each point its row in
    /// `collected.results` ([`study_plot_of`]; the columns are the window's own choices,
    /// so always columns of the table).
    pub fn plot(&self) -> (StudyPlot, Vec<usize>) {
        study_plot_of(
            &self.collected,
            &self.base,
            [&self.x, &self.y, &self.color],
            self.selected,
        )
        .expect("the window offers only the table's columns")
    }
}

/// The window's state.
pub struct StudyWindow {
    /// Whether it is open.
    pub open: bool,
    /// The folder typed.
    pub dir: String,
    /// The opened study.
    pub opened: Option<OpenedStudy>,
    texture: Option<CanvasTexture>,
    /// What the texture shows (the plot it was drawn from, its points' rows in the results)
    /// and the plot's camera.
    shown: Option<(StudyPlot, Vec<usize>, Ortho2d)>,
    /// Where the plot was on screen in the last frame.
    plot_rect: Option<egui::Rect>,
}

impl Default for StudyWindow {
    fn default() -> Self {
        Self {
            open: false,
            dir: "target/study-case1-links".to_owned(),
            opened: None,
            texture: None,
            shown: None,
            plot_rect: None,
        }
    }
}

impl StudyWindow {
    /// Opens the study folder `dir` (replacing the one shown).
    pub fn open_folder(&mut self, dir: &str, shared: &mut Shared) {
        let path = std::path::Path::new(dir);
        let opened = load_folder(path).and_then(|study| {
            let collected = collect(path)?;
            Ok((study, collected))
        });
        match opened {
            Ok((study, collected)) => {
                let dims = &collected.dimensions;
                let x = dims[0].clone();
                let y = dims
                    .get(1)
                    .cloned()
                    .unwrap_or_else(|| "io_modes".to_owned());
                shared.say(format!(
                    "study: opened {} ({} of {} designs)",
                    study.name, collected.status.done, collected.status.designs
                ));
                self.opened = Some(OpenedStudy {
                    name: study.name.clone(),
                    base: *study.base.params(),
                    collected,
                    x,
                    y,
                    color: "io_modes".to_owned(),
                    selected: None,
                });
                self.dir = dir.to_owned();
                self.open = true;
                self.shown = None;
            }
            Err(e) => shared.say(format!("study: {e}")),
        }
    }

    /// Where design `k` (index into the opened study's results) was drawn on screen in the
    /// last frame (tests, scripted use).
    pub fn screen_pos_of(&self, k: usize) -> Option<egui::Pos2> {
        let (plot, rows, cam) = self.shown.as_ref()?;
        let rect = self.plot_rect?;
        let point = rows.iter().position(|&row| row == k)?;
        let px = cam.to_px(plot.points[point].0);
        let scale = rect.width() / PLOT_SIZE[0] as f32;
        Some(egui::pos2(
            rect.min.x + px[0] * scale,
            rect.min.y + px[1] * scale,
        ))
    }

    /// Loads design `k` of the opened study (index into its results) into the views.
    pub fn load_design(&mut self, k: usize, shared: &mut Shared) {
        let Some(o) = &mut self.opened else {
            return;
        };
        let Some((index, r)) = o.collected.results.get(k) else {
            return;
        };
        match Design::new(format!("{} #{index}", o.name), r.params) {
            Ok(d) => {
                shared.say(format!(
                    "study: design #{index} loaded ({})",
                    r.errors.first().map_or_else(
                        || "no failed stage".to_owned(),
                        |e| format!("{}: {}", e.stage, e.message)
                    )
                ));
                shared.set_design(d);
                o.selected = Some(k);
            }
            Err(e) => shared.say(format!("study: design #{index} does not assemble: {e}")),
        }
    }

    /// The side-panel entry: the folder and Open.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        let label = ui.label("Design study (output folder)");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.dir).desired_width(170.0))
                .labelled_by(label.id);
            if ui.button("Open study").clicked() {
                let dir = self.dir.clone();
                self.open_folder(&dir, shared);
            }
        });
    }

    /// The window, while open and a study is opened.
    pub(in crate::app) fn window(
        &mut self,
        ctx: &egui::Context,
        shared: &mut Shared,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        if !self.open || self.opened.is_none() {
            return;
        }
        let mut open = self.open;
        let mut clicked = None;
        egui::Window::new("Design study")
            .open(&mut open)
            .default_pos([340.0, 80.0])
            .show(ctx, |ui| {
                let o = self.opened.as_mut().expect("checked above");
                let columns: Vec<&str> =
                    PARAM_NAMES.iter().chain(COLUMNS.iter()).copied().collect();
                ui.horizontal(|ui| {
                    for (label, value) in
                        [("x", &mut o.x), ("y", &mut o.y), ("colour", &mut o.color)]
                    {
                        ui.label(label);
                        egui::ComboBox::from_id_salt(label)
                            .selected_text(value.as_str())
                            .show_ui(ui, |ui| {
                                for c in &columns {
                                    ui.selectable_value(value, (*c).to_owned(), *c);
                                }
                            });
                    }
                });
                let (plot, rows) = o.plot();
                let Some(rs) = render_state else {
                    ui.label("no GPU device: the plot needs eframe's wgpu renderer");
                    return;
                };
                let texture = self.texture.get_or_insert_with(|| CanvasTexture::new(rs));
                let stale = self.shown.as_ref().is_none_or(|(p, _, _)| *p != plot);
                if stale {
                    let (canvas, cam) =
                        study_plot_canvas(&plot, PLOT_SIZE[0], PLOT_SIZE[1], texture.atlas());
                    match texture.draw(&canvas, None, PLOT_SIZE) {
                        Ok(_) => self.shown = Some((plot.clone(), rows.clone(), cam)),
                        Err(e) => {
                            ui.label(format!("plot: {e}"));
                            return;
                        }
                    }
                }
                let (Some(id), Some((_, _, cam))) = (texture.id(), &self.shown) else {
                    return;
                };
                let size = egui::vec2(PLOT_SIZE[0] as f32, PLOT_SIZE[1] as f32);
                let response = ui.add(
                    egui::Image::new(egui::load::SizedTexture::new(id, size))
                        .sense(egui::Sense::click()),
                );
                self.plot_rect = Some(response.rect);
                if response.clicked()
                    && let Some(pos) = response.interact_pointer_pos()
                {
                    // Points to plot pixels (the image is shown at its pixel size in points).
                    let scale = PLOT_SIZE[0] as f32 / response.rect.width();
                    let px = [
                        (pos.x - response.rect.min.x) * scale,
                        (pos.y - response.rect.min.y) * scale,
                    ];
                    // Generous: a heat map's cells are wider than a dot.
                    clicked = pick_design(&plot, cam, px, 120.0).map(|point| rows[point]);
                }
                if let Some(k) = o.selected
                    && let Some((index, r)) = o.collected.results.get(k)
                {
                    let cell = |n: &str| {
                        r.column(n)
                            .map_or_else(|| "—".to_owned(), |v| format!("{v:.4}"))
                    };
                    ui.label(format!(
                        "design #{index}: {} = {}, {} = {}, {} = {}",
                        o.x,
                        cell(&o.x),
                        o.y,
                        cell(&o.y),
                        o.color,
                        cell(&o.color)
                    ));
                } else {
                    ui.label("click a design to load it into the views");
                }
            });
        self.open = open;
        if let Some(k) = clicked {
            self.load_design(k, shared);
        }
    }
}
