//! The picture of the four views drawn on eframe's own wgpu device, with nothing read back.
//!
//! A [`Renderer`] is made on the device and queue eframe renders the window with (its
//! pipelines once, at start-up); a [`GpuCanvas`] keeps the canvas's buffers across frames; the
//! renderer's frame texture (Rgba8Unorm, sRGB bytes, as egui-wgpu expects of a native
//! texture) is registered with egui-wgpu and shown by the central panel as an image. Per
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

use crate::render::gpu_canvas::UploadCounts;
use crate::render::views::{Layout, compose};
use crate::render::{Gpu, GpuCanvas, Orbit, RenderError, Renderer, Scene, View};

/// What the texture shows, to decide what must be redrawn.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Shown {
    scene_version: u64,
    size: [u32; 2],
    orbit: Orbit,
}

/// The renderer on eframe's device and the texture it draws into (see the module doc).
pub struct DeviceViews {
    render_state: RenderState,
    renderer: Renderer,
    canvas: GpuCanvas,
    texture: Option<(egui::TextureId, [u32; 2])>,
    shown: Option<Shown>,
    frames_drawn: u64,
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
        let gpu = Gpu::from_parts(
            render_state.device.clone(),
            render_state.queue.clone(),
            render_state.adapter.get_info(),
        );
        let canvas = GpuCanvas::new(&gpu.device);
        Self {
            render_state: render_state.clone(),
            renderer: Renderer::new(gpu),
            canvas,
            texture: None,
            shown: None,
            frames_drawn: 0,
        }
    }

    /// The device, for a second renderer on another thread (GIF and PNG exports).
    pub fn gpu(&self) -> Gpu {
        let g = self.renderer.gpu();
        Gpu::from_parts(g.device.clone(), g.queue.clone(), g.adapter_info.clone())
    }

    /// The adapter, in one line.
    pub fn describe(&self) -> String {
        self.renderer.gpu().describe()
    }

    /// Whether the texture shows `scene_version` at `size`.
    pub fn shows(&self, scene_version: u64, size: [u32; 2]) -> bool {
        self.shown
            .is_some_and(|s| s.scene_version == scene_version && s.size == size)
    }

    /// Frames drawn on the GPU so far, and what their uploads wrote.
    pub fn stats(&self) -> (u64, UploadCounts) {
        (self.frames_drawn, self.canvas.counts())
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
        if let (Some(shown), Some((id, _))) = (self.shown, self.texture)
            && shown == want
        {
            return Ok((id, None));
        }
        let (canvas, layout) = compose(scene, View::All, size[0], size[1], self.renderer.atlas());
        self.renderer.upload(
            &canvas,
            &mut self.canvas,
            Some(data_key(scene_version, size)),
        )?;
        let device = &self.render_state.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("fivebar views"),
        });
        self.renderer.draw(&self.canvas, &mut encoder)?;
        self.render_state.queue.submit([encoder.finish()]);
        self.frames_drawn += 1;
        let view = self
            .renderer
            .frame_view()
            .expect("the renderer has a frame after drawing");
        let mut egui_renderer = self.render_state.renderer.write();
        let id = match self.texture {
            Some((id, s)) if s == size => id,
            Some((id, _)) => {
                // The frame texture was remade at the new size: point the id at it.
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    device,
                    view,
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => egui_renderer.register_native_texture(device, view, wgpu::FilterMode::Linear),
        };
        self.texture = Some((id, size));
        self.shown = Some(want);
        Ok((id, Some(layout)))
    }
}

impl Drop for DeviceViews {
    fn drop(&mut self) {
        if let Some((id, _)) = self.texture.take() {
            self.render_state.renderer.write().free_texture(&id);
        }
    }
}
