//! The picture of the four views drawn on eframe's own wgpu device, with nothing read back.
//!
//! A [`CanvasTexture`] holds a `Renderer` made on the device and queue eframe renders the
//! window with (its pipelines once, at start-up), a `GpuCanvas` that keeps the canvas's buffers
//! across frames, and the renderer's frame texture (Rgba8Unorm, sRGB bytes, as egui-wgpu
//! expects of a native texture) registered with egui-wgpu and shown by the central panel as an
//! image. Per
//! frame the work is:
//! - nothing on the GPU when neither the scene, the frame size nor the camera changed (egui
//!   draws the registered texture);
//! - a turn of the 3D view: the canvas is composed again on the CPU (its text and axis
//!   labels follow the camera) but only the chrome and the panel cameras are written to the
//!   device (the data key is unchanged), then one render pass is recorded and submitted;
//! - a new scene or size: the data are written too.
//!
//! Why an offscreen target and not a paint callback drawing into egui's own render pass: the
//! splats and lines need a depth buffer and 4× multisampling, which egui's pass (one sample,
//! no depth attachment by default) does not have; rendering into our target on the same
//! device and letting egui sample it is the offscreen form of egui's `custom3d_wgpu`
//! pattern, and the render commands are submitted on eframe's queue before egui's own, in
//! the same frame.

use egui_wgpu::RenderState;

use super::canvas_texture::CanvasTexture;
use crate::render::gpu_canvas::UploadCounts;
use crate::render::views::{Layout, compose};
use crate::render::{Gpu, Orbit, RenderError, Scene, View};

/// What the texture shows, to decide what must be redrawn.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Shown {
    scene_version: u64,
    size: [u32; 2],
    orbit: Orbit,
}

/// The renderer on eframe's device and the texture it draws into (see the module doc).
pub struct DeviceViews {
    texture: CanvasTexture,
    shown: Option<Shown>,
}

/// Data key of a scene version at a frame size (splat radii scale with the panel size): one
/// key per pair, as the frame edges are below 2¹⁴ (larger frames are refused by the upload).
fn data_key(scene_version: u64, size: [u32; 2]) -> u64 {
    const _: () = assert!(crate::render::renderer::MAX_FRAME_EDGE < 1 << 14);
    (scene_version << 28) | (u64::from(size[0] & 0x3FFF) << 14) | u64::from(size[1] & 0x3FFF)
}

impl DeviceViews {
    /// Pipelines on eframe's device.
    pub fn new(render_state: &RenderState) -> Self {
        Self {
            texture: CanvasTexture::new(render_state),
            shown: None,
        }
    }

    /// The device, for a second renderer on another thread (GIF and PNG exports).
    pub fn gpu(&self) -> Gpu {
        self.texture.gpu()
    }

    /// The adapter, in one line.
    pub fn describe(&self) -> String {
        self.texture.describe()
    }

    /// Whether the texture shows `scene_version` at `size`.
    pub fn shows(&self, scene_version: u64, size: [u32; 2]) -> bool {
        self.shown
            .is_some_and(|s| s.scene_version == scene_version && s.size == size)
    }

    /// Frames drawn on the GPU so far, and what their uploads wrote.
    pub fn stats(&self) -> (u64, UploadCounts) {
        self.texture.stats()
    }

    /// The texture showing `scene` (version `scene_version`) at `size`, drawing it first if
    /// the scene, the size or the scene's camera changed; the layout comes back when the
    /// canvas was composed again.
    pub fn show(
        &mut self,
        scene: &Scene,
        scene_version: u64,
        size: [u32; 2],
    ) -> Result<(egui::TextureId, Option<Layout>), RenderError> {
        let want = Shown {
            scene_version,
            size,
            orbit: scene.orbit,
        };
        if let (Some(shown), Some(id)) = (self.shown, self.texture.id())
            && shown == want
        {
            return Ok((id, None));
        }
        let (canvas, layout) = compose(scene, View::All, size[0], size[1], self.texture.atlas());
        let id = self
            .texture
            .draw(&canvas, Some(data_key(scene_version, size)), size)?;
        self.shown = Some(want);
        Ok((id, Some(layout)))
    }
}
