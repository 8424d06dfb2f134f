//! GPU rendering of the paper's pictures, offscreen (PNG/GIF export, headless CI) and into
//! the app's panels.
//!
//! - [`gpu`]: device setup (hardware first, then a software adapter, else an error).
//! - [`canvas`], [`camera`], [`font`], [`palette`]: a frame described on the CPU.
//! - [`views`]: the four views (manifold (x, y, φ), workspace, input torus, mechanism) and
//!   the composite, built from model and roadmap data into a canvas.
//! - [`linkage`]: one configuration's bars, joints and velocity ellipse as shapes, drawn
//!   alike by the mechanism view and the app's overlay.
//! - [`stages`]: one scene per stage of the method (sample, radius graph, clearance, pruned
//!   graph, modes, path) with its numbers, for teaching.
//! - [`renderer`]: the three pipelines (splats, thick lines, overlay/text), created once.
//! - [`gpu_canvas`]: a canvas kept on the device across frames (the app's views), its data
//!   written only when they change.
//! - [`export`]: PNG frames and GIF animations.
//!
//! Conventions: colours are sRGB bytes in an Rgba8Unorm target (no gamma conversion
//! anywhere, so a colour in the code is the colour in the PNG); pixels have their origin at
//! the top left; world coordinates per view are stated in [`views`].

pub mod camera;
pub mod canvas;
pub mod coloring;
pub mod export;
pub mod font;
pub mod gpu;
pub mod gpu_canvas;
pub mod linkage;
pub mod palette;
pub mod renderer;
pub mod stages;
pub mod views;

pub use camera::{Orbit, Ortho2d};
pub use canvas::{Canvas, Rect, Rgba};
pub use gpu::{AdapterChoice, Gpu};
pub use gpu_canvas::GpuCanvas;
pub use renderer::Renderer;
pub use views::{Scene, SceneEdges, ScenePath, View};

/// Why a picture could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter of the kind asked for.
    #[error(
        "no GPU adapter: wanted {wanted}, found {found:?}. Install a software adapter \
         (Debian: `apt-get install mesa-vulkan-drivers libvulkan1`) or run on a machine with a GPU"
    )]
    NoAdapter {
        /// What was asked for.
        wanted: &'static str,
        /// Every adapter seen, with backend and type.
        found: Vec<String>,
    },
    /// The adapter refused a device.
    #[error("the GPU adapter refused a device: {0}")]
    Device(String),
    /// Frame size out of range.
    #[error("frame size {width}×{height} is invalid (each edge must be 1..={max} pixels)")]
    FrameSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Largest edge.
        max: u32,
    },
    /// Reading the frame back failed.
    #[error("could not read the frame back from the GPU: {0}")]
    Readback(String),
    /// Writing an image failed.
    #[error("could not write {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// The reason.
        message: String,
    },
    /// The scene cannot be drawn as asked.
    #[error("cannot draw this scene: {0}")]
    Scene(String),
}
