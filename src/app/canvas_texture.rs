//! A [`Canvas`] drawn on eframe's own wgpu device into a texture egui shows as an image:
//! a [`Renderer`] made once on eframe's device and queue, a [`GpuCanvas`] that keeps the
//! canvas's buffers across frames (only what changed is written), and the renderer's frame
//! texture registered with egui-wgpu as a native texture. The four views
//! ([`super::device_views`]) and the study window's plot ([`super::study_window`]) each hold
//! one.

use egui_wgpu::RenderState;

use crate::render::canvas::Canvas;
use crate::render::font::FontAtlas;
use crate::render::gpu_canvas::UploadCounts;
use crate::render::{Gpu, GpuCanvas, RenderError, Renderer};

/// A renderer on eframe's device, its canvas buffers and the registered texture.
pub struct CanvasTexture {
    render_state: RenderState,
    renderer: Renderer,
    canvas: GpuCanvas,
    texture: Option<(egui::TextureId, [u32; 2])>,
    frames_drawn: u64,
}

impl CanvasTexture {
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
            frames_drawn: 0,
        }
    }

    /// The device, for a second renderer on another thread.
    pub fn gpu(&self) -> Gpu {
        let g = self.renderer.gpu();
        Gpu::from_parts(g.device.clone(), g.queue.clone(), g.adapter_info.clone())
    }

    /// The adapter, in one line.
    pub fn describe(&self) -> String {
        self.renderer.gpu().describe()
    }

    /// The font atlas canvases for this renderer are laid out with.
    pub fn atlas(&self) -> &FontAtlas {
        self.renderer.atlas()
    }

    /// The registered texture, once something was drawn.
    pub fn id(&self) -> Option<egui::TextureId> {
        self.texture.map(|(id, _)| id)
    }

    /// Frames drawn on the GPU so far, and what their uploads wrote.
    pub fn stats(&self) -> (u64, UploadCounts) {
        (self.frames_drawn, self.canvas.counts())
    }

    /// Draws `canvas` (`size` pixels; `data_key` as [`Renderer::upload`] takes it) and returns
    /// the texture showing it.
    pub fn draw(
        &mut self,
        canvas: &Canvas,
        data_key: Option<u64>,
        size: [u32; 2],
    ) -> Result<egui::TextureId, RenderError> {
        self.renderer.upload(canvas, &mut self.canvas, data_key)?;
        let device = &self.render_state.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("fivebar canvas"),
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
        Ok(id)
    }
}

impl Drop for CanvasTexture {
    fn drop(&mut self) {
        if let Some((id, _)) = self.texture.take() {
            self.render_state.renderer.write().free_texture(&id);
        }
    }
}
