//! Pipelines (created once) and frame rendering: 4× MSAA colour + depth, resolved into an
//! Rgba8Unorm texture that is either read back (PNG/GIF export) or shown by the app. A frame
//! is [`Renderer::upload`] (a canvas into a kept [`GpuCanvas`]), [`Renderer::draw`]
//! (recorded into the caller's encoder) and a submit; [`Renderer::render`] does all three for
//! one-shot pictures. Splats are read from a storage buffer by vertex index (three vertices,
//! one triangle per splat) rather than instanced: software rasterisers pay a fixed cost per
//! instance, which dominated 100k-point frames on lavapipe.
//!
//! Why one file, past the ~600 lines a file may have: the three pipelines share the frame's device resources (the
//! MSAA colour and depth targets, the resolve texture, the camera uniforms and the
//! bind-group layouts) and are recorded into one render pass in a fixed order; splitting
//! them would spread that order over files.

use wgpu::util::DeviceExt;

use super::RenderError;
use super::canvas::{Canvas, OverlayVertex, Segment};
use super::font::FontAtlas;
use super::gpu::Gpu;
use super::gpu_canvas::{Draw, GpuCanvas};

/// The colour format of every frame (sRGB bytes stored as they are).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Multisampling of the frame.
pub const SAMPLE_COUNT: u32 = 4;
/// Panel uniforms live in one buffer at this stride (the minimum dynamic-offset alignment).
const PANEL_STRIDE: u64 = 256;
/// Largest frame edge accepted.
pub const MAX_FRAME_EDGE: u32 = 8192;

/// WGSL sources, one file per pipeline (validated by naga in `tests/shaders.rs`).
pub const SHADERS: [(&str, &str); 3] = [
    ("splat.wgsl", include_str!("../../shaders/splat.wgsl")),
    ("line.wgsl", include_str!("../../shaders/line.wgsl")),
    ("overlay.wgsl", include_str!("../../shaders/overlay.wgsl")),
];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct PanelUniform {
    clip_from_world: [[f32; 4]; 4],
    viewport: [f32; 4],
}

/// Size-dependent targets, reused while the size stays the same.
struct Targets {
    width: u32,
    height: u32,
    msaa: wgpu::TextureView,
    depth: wgpu::TextureView,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
}

/// The renderer: pipelines, the font atlas on the GPU, and cached targets.
pub struct Renderer {
    gpu: Gpu,
    atlas: FontAtlas,
    splat_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    panel_layout: wgpu::BindGroupLayout,
    overlay_bind: wgpu::BindGroup,
    frame_uniform: wgpu::Buffer,
    targets: Option<Targets>,
    /// Layout of the splats' storage buffer (group 1 of the splat pipeline).
    splat_layout: wgpu::BindGroupLayout,
    /// The canvas buffers of [`Self::render`] (one-shot pictures), kept for the next one.
    scratch: Option<GpuCanvas>,
}

fn shader(device: &wgpu::Device, name: &str) -> wgpu::ShaderModule {
    let (_, src) = SHADERS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("shader listed");
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl((*src).into()),
    })
}

fn blend_target() -> [Option<wgpu::ColorTargetState>; 1] {
    [Some(wgpu::ColorTargetState {
        format: COLOR_FORMAT,
        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
        write_mask: wgpu::ColorWrites::ALL,
    })]
}

impl Renderer {
    /// Build the pipelines and upload the font atlas.
    pub fn new(gpu: Gpu) -> Self {
        let device = &gpu.device;
        let atlas = FontAtlas::new();
        let panel_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("panel uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<PanelUniform>() as u64
                    ),
                },
                count: None,
            }],
        });
        let overlay_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("overlay"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let atlas_texture = device.create_texture_with_data(
            &gpu.queue,
            &wgpu::TextureDescriptor {
                label: Some("font atlas"),
                size: wgpu::Extent3d {
                    width: atlas.width,
                    height: atlas.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::R8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &atlas.pixels,
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("font sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let frame_uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let overlay_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("overlay"),
            layout: &overlay_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(
                        &atlas_texture.create_view(&Default::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });

        let panel_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("panel"),
            bind_group_layouts: &[Some(&panel_layout)],
            immediate_size: 0,
        });
        let splat_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("splat storage"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let splat_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("splats"),
            bind_group_layouts: &[Some(&panel_layout), Some(&splat_layout)],
            immediate_size: 0,
        });
        let overlay_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("overlay"),
            bind_group_layouts: &[Some(&overlay_layout)],
            immediate_size: 0,
        });
        let depth = |write: bool, compare: wgpu::CompareFunction| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            })
        };
        let multisample = wgpu::MultisampleState {
            count: SAMPLE_COUNT,
            ..Default::default()
        };
        let instanced = |module: &wgpu::ShaderModule,
                         label: &str,
                         attrs: &[wgpu::VertexAttribute],
                         stride: u64| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&panel_pl),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: stride,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: attrs,
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: depth(true, wgpu::CompareFunction::LessEqual),
                multisample,
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &blend_target(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let splat_module = shader(device, "splat.wgsl");
        let splat_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("splats"),
            layout: Some(&splat_pl),
            vertex: wgpu::VertexState {
                module: &splat_module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth(true, wgpu::CompareFunction::LessEqual),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &splat_module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &blend_target(),
            }),
            multiview_mask: None,
            cache: None,
        });
        let line_module = shader(device, "line.wgsl");
        let line_pipeline = instanced(
            &line_module,
            "lines",
            &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Unorm8x4],
            std::mem::size_of::<Segment>() as u64,
        );
        let overlay_module = shader(device, "overlay.wgsl");
        let overlay_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("overlay"),
            layout: Some(&overlay_pl),
            vertex: wgpu::VertexState {
                module: &overlay_module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<OverlayVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4],
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth(false, wgpu::CompareFunction::Always),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &overlay_module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &blend_target(),
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            gpu,
            atlas,
            splat_pipeline,
            line_pipeline,
            overlay_pipeline,
            panel_layout,
            overlay_bind,
            frame_uniform,
            targets: None,
            splat_layout,
            scratch: None,
        }
    }

    /// The font the canvases must be laid out with.
    pub fn atlas(&self) -> &FontAtlas {
        &self.atlas
    }

    /// The device behind this renderer.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    fn targets(&mut self, width: u32, height: u32) -> &Targets {
        let stale = self
            .targets
            .as_ref()
            .is_none_or(|t| t.width != width || t.height != height);
        if stale {
            let device = &self.gpu.device;
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let tex = |label, format, samples, usage| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let msaa = tex(
                "msaa colour",
                COLOR_FORMAT,
                SAMPLE_COUNT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            let depth = tex(
                "depth",
                DEPTH_FORMAT,
                SAMPLE_COUNT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            let resolve = tex(
                "frame",
                COLOR_FORMAT,
                1,
                wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::COPY_SRC
                    | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            self.targets = Some(Targets {
                width,
                height,
                msaa: msaa.create_view(&Default::default()),
                depth: depth.create_view(&Default::default()),
                resolve_view: resolve.create_view(&Default::default()),
                resolve,
            });
        }
        self.targets.as_ref().expect("just made")
    }

    /// Write `canvas` into `gpu_canvas` on the device: everything, or only its chrome and
    /// cameras when `data_key` equals the key of the data already there (see
    /// [`GpuCanvas`]). The caller picks the key so that it changes whenever the splats or
    /// segments do (the app: scene version and frame size).
    pub fn upload(
        &self,
        canvas: &Canvas,
        gpu_canvas: &mut GpuCanvas,
        data_key: Option<u64>,
    ) -> Result<(), RenderError> {
        let (w, h) = (canvas.width, canvas.height);
        if w == 0 || h == 0 || w > MAX_FRAME_EDGE || h > MAX_FRAME_EDGE {
            return Err(RenderError::FrameSize {
                width: w,
                height: h,
                max: MAX_FRAME_EDGE,
            });
        }
        // All panel uniforms in one buffer, one stride apart (dynamic offsets).
        let mut uniforms = vec![0u8; PANEL_STRIDE as usize * canvas.panels.len().max(1)];
        for (i, panel) in canvas.panels.iter().enumerate() {
            let u = PanelUniform {
                clip_from_world: panel.clip_from_world.to_cols_array_2d(),
                viewport: [
                    panel.rect.w,
                    panel.rect.h,
                    if panel.lit { 1.0 } else { 0.0 },
                    0.0,
                ],
            };
            let off = i * PANEL_STRIDE as usize;
            uniforms[off..off + std::mem::size_of::<PanelUniform>()]
                .copy_from_slice(bytemuck::bytes_of(&u));
        }
        let device = &self.gpu.device;
        let regrown = gpu_canvas.write(device, &self.gpu.queue, canvas, data_key, &uniforms);
        if regrown.panels || gpu_canvas.panel_bind.is_none() {
            gpu_canvas.panel_bind = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("panels"),
                layout: &self.panel_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &gpu_canvas.panel_uniforms.buffer,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<PanelUniform>() as u64),
                    }),
                }],
            }));
        }
        if regrown.splats || gpu_canvas.splat_bind.is_none() {
            gpu_canvas.splat_bind = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("splats"),
                layout: &self.splat_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: gpu_canvas.splats.buffer.as_entire_binding(),
                }],
            }));
        }
        Ok(())
    }

    /// Record the drawing of an uploaded canvas into `encoder`, onto the renderer's frame
    /// texture (made or remade at the canvas's size), which is returned; nothing is
    /// submitted.
    pub fn draw(
        &mut self,
        gpu_canvas: &GpuCanvas,
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<&wgpu::Texture, RenderError> {
        let [w, h] = gpu_canvas.size();
        let (Some(panel_bind), Some(splat_bind)) = (
            gpu_canvas.panel_bind.as_ref(),
            gpu_canvas.splat_bind.as_ref(),
        ) else {
            return Err(RenderError::Scene("nothing uploaded to draw".into()));
        };
        self.targets(w, h);
        self.gpu.queue.write_buffer(
            &self.frame_uniform,
            0,
            bytemuck::cast_slice(&[w as f32, h as f32, 0.0, 0.0]),
        );
        let t = self.targets.as_ref().expect("made above");
        {
            let bg = gpu_canvas.background;
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &t.msaa,
                    depth_slice: None,
                    resolve_target: Some(&t.resolve_view),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: bg[0] as f64 / 255.0,
                            g: bg[1] as f64 / 255.0,
                            b: bg[2] as f64 / 255.0,
                            a: bg[3] as f64 / 255.0,
                        }),
                        store: wgpu::StoreOp::Discard,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let overlay = |pass: &mut wgpu::RenderPass, buf: &wgpu::Buffer, n: u32| {
                if n > 0 {
                    pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
                    pass.set_scissor_rect(0, 0, w, h);
                    pass.set_pipeline(&self.overlay_pipeline);
                    pass.set_bind_group(0, &self.overlay_bind, &[]);
                    pass.set_vertex_buffer(0, buf.slice(..));
                    pass.draw(0..n, 0..1);
                }
            };
            overlay(&mut pass, &gpu_canvas.under.buffer, gpu_canvas.under_len);
            for (i, (r, list)) in gpu_canvas.draws.iter().enumerate() {
                let (x0, y0) = (r.x.max(0.0), r.y.max(0.0));
                let (x1, y1) = ((r.x + r.w).min(w as f32), (r.y + r.h).min(h as f32));
                if x1 <= x0 || y1 <= y0 {
                    continue;
                }
                pass.set_viewport(r.x, r.y, r.w, r.h, 0.0, 1.0);
                pass.set_scissor_rect(x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32);
                pass.set_bind_group(0, panel_bind, &[(i as u64 * PANEL_STRIDE) as u32]);
                for d in list {
                    match d {
                        Draw::Splats(range) => {
                            // Not instanced: vertex k draws corner k % 3 of splat k / 3, read
                            // from the storage buffer (software rasterisers pay per instance).
                            pass.set_pipeline(&self.splat_pipeline);
                            pass.set_bind_group(1, splat_bind, &[]);
                            pass.draw(3 * range.start..3 * range.end, 0..1);
                        }
                        Draw::Lines(range) => {
                            pass.set_pipeline(&self.line_pipeline);
                            pass.set_vertex_buffer(0, gpu_canvas.segments.buffer.slice(..));
                            pass.draw(0..6, range.clone());
                        }
                    }
                }
            }
            overlay(&mut pass, &gpu_canvas.over.buffer, gpu_canvas.over_len);
        }
        Ok(&self.targets.as_ref().expect("made above").resolve)
    }

    /// Upload `canvas` (all of it, into the renderer's own [`GpuCanvas`]), draw it and submit:
    /// one picture for export. The frame texture is returned.
    pub fn render(&mut self, canvas: &Canvas) -> Result<&wgpu::Texture, RenderError> {
        let mut gpu_canvas = self
            .scratch
            .take()
            .unwrap_or_else(|| GpuCanvas::new(&self.gpu.device));
        let drawn = self.upload(canvas, &mut gpu_canvas, None).and_then(|()| {
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            self.draw(&gpu_canvas, &mut encoder)?;
            self.gpu.queue.submit([encoder.finish()]);
            Ok(())
        });
        self.scratch = Some(gpu_canvas);
        drawn?;
        Ok(&self.targets.as_ref().expect("drawn").resolve)
    }

    /// Render and read the frame back as an RGBA image.
    pub fn render_image(&mut self, canvas: &Canvas) -> Result<image::RgbaImage, RenderError> {
        self.render(canvas)?;
        self.read_back()
    }

    /// Read the frame texture back as an RGBA image (after [`Self::render`], or after
    /// [`Self::draw`] once its commands are submitted).
    pub fn read_back(&self) -> Result<image::RgbaImage, RenderError> {
        let Some(t) = self.targets.as_ref() else {
            return Err(RenderError::Readback("nothing drawn yet".into()));
        };
        let (w, h) = (t.width, t.height);
        let device = &self.gpu.device;
        let row = 4 * w;
        let padded_row =
            row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * h as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.gpu.queue.submit([encoder.finish()]);
        let slice = readback.slice(..);
        let (tx, rx) = std::sync::mpsc::sync_channel(1);
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * h) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..h as usize {
                let start = y * padded_row as usize;
                pixels.extend_from_slice(&data[start..start + row as usize]);
            }
        }
        readback.unmap();
        image::RgbaImage::from_raw(w, h, pixels)
            .ok_or_else(|| RenderError::Readback("frame size mismatch".into()))
    }

    /// The current frame texture's view (after [`Self::render`]).
    pub fn frame_view(&self) -> Option<&wgpu::TextureView> {
        self.targets.as_ref().map(|t| &t.resolve_view)
    }
}
