//! A [`Canvas`] uploaded to the device, kept across frames: the splats in a storage buffer
//! (read by vertex index, not instanced), segments and overlay in vertex buffers, created once and rewritten in place while they are large enough (grown by doubling
//! otherwise), the panel cameras live in one uniform buffer read at dynamic offsets.
//!
//! The canvas has two parts that change at different rates. The **data** (splats and
//! segments, in world coordinates) change only when the scene does; the **chrome** (the
//! overlay's text, frames and legend, in pixels) and the **cameras** (one `clip_from_world`
//! per panel) change when the view turns or the frame is resized. [`Renderer::upload`] takes
//! a data key from the caller: when it equals the key of the data already on the device and
//! the canvas has the same batch shape, only the chrome and the cameras are written, so
//! turning a 100k-point manifold writes a few kilobytes, not megabytes.
//!
//! [`Renderer::upload`]: super::Renderer::upload

use super::canvas::{Batch, Canvas, Rect, Segment, Splat};

/// One draw of a panel: a range of instances of the splat or the line pipeline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Draw {
    /// Splat instances.
    Splats(std::ops::Range<u32>),
    /// Segment instances.
    Lines(std::ops::Range<u32>),
}

/// A device buffer that keeps its allocation while the data fit.
pub(super) struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    pub(super) buffer: wgpu::Buffer,
    capacity: u64,
}

impl GrowBuffer {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            label,
            usage,
            buffer: Self::alloc(device, label, usage, 256),
            capacity: 256,
        }
    }

    fn alloc(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    /// Write `bytes` at offset 0; returns `true` when the buffer had to be reallocated.
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> bool {
        let len = (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let grown = len > self.capacity;
        if grown {
            self.capacity = len.next_power_of_two();
            self.buffer = Self::alloc(device, self.label, self.usage, self.capacity);
        }
        if !bytes.is_empty() {
            if bytes.len() as u64 == len {
                queue.write_buffer(&self.buffer, 0, bytes);
            } else {
                let mut padded = bytes.to_vec();
                padded.resize(len as usize, 0);
                queue.write_buffer(&self.buffer, 0, &padded);
            }
        }
        grown
    }
}

/// Which bound buffers a write reallocated.
pub(super) struct Regrown {
    /// The panel uniforms.
    pub(super) panels: bool,
    /// The splats' storage buffer.
    pub(super) splats: bool,
}

/// Counters of what was written, for tests and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadCounts {
    /// Uploads that wrote the data (splats and segments).
    pub data: u64,
    /// Uploads that wrote only the chrome and the cameras.
    pub chrome_only: u64,
    /// Bytes written to the device in all uploads.
    pub bytes: u64,
}

/// A canvas on the device (see the module doc).
pub struct GpuCanvas {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) background: [u8; 4],
    pub(super) panel_uniforms: GrowBuffer,
    /// Bind group of the panel uniforms; remade when their buffer is reallocated.
    pub(super) panel_bind: Option<wgpu::BindGroup>,
    /// Bind group of the splats' storage buffer; remade likewise.
    pub(super) splat_bind: Option<wgpu::BindGroup>,
    pub(super) splats: GrowBuffer,
    pub(super) segments: GrowBuffer,
    pub(super) under: GrowBuffer,
    pub(super) over: GrowBuffer,
    pub(super) under_len: u32,
    pub(super) over_len: u32,
    /// Per panel: its rectangle and its draws.
    pub(super) draws: Vec<(Rect, Vec<Draw>)>,
    data_key: Option<u64>,
    counts: UploadCounts,
}

/// The batch shape of a canvas: per panel, its draws.
pub(super) fn draws_of(canvas: &Canvas) -> Vec<(Rect, Vec<Draw>)> {
    let (mut n_splats, mut n_segments) = (0u32, 0u32);
    canvas
        .panels
        .iter()
        .map(|panel| {
            let list = panel
                .batches
                .iter()
                .map(|b| match b {
                    Batch::Splats(s) => {
                        let start = n_splats;
                        n_splats += s.len() as u32;
                        Draw::Splats(start..n_splats)
                    }
                    Batch::Lines(s) => {
                        let start = n_segments;
                        n_segments += s.len() as u32;
                        Draw::Lines(start..n_segments)
                    }
                })
                .collect();
            (panel.rect, list)
        })
        .collect()
}

impl GpuCanvas {
    /// Empty buffers on `device` (nothing drawn until the first upload).
    pub fn new(device: &wgpu::Device) -> Self {
        use wgpu::BufferUsages as U;
        Self {
            width: 0,
            height: 0,
            background: [0; 4],
            panel_uniforms: GrowBuffer::new(device, "panel uniforms", U::UNIFORM),
            panel_bind: None,
            splat_bind: None,
            splats: GrowBuffer::new(device, "splats", U::STORAGE),
            segments: GrowBuffer::new(device, "segments", U::VERTEX),
            under: GrowBuffer::new(device, "overlay under", U::VERTEX),
            over: GrowBuffer::new(device, "overlay over", U::VERTEX),
            under_len: 0,
            over_len: 0,
            draws: Vec::new(),
            data_key: None,
            counts: UploadCounts::default(),
        }
    }

    /// Frame size of the last upload.
    pub fn size(&self) -> [u32; 2] {
        [self.width, self.height]
    }

    /// What the uploads so far wrote.
    pub fn counts(&self) -> UploadCounts {
        self.counts
    }

    /// Write `canvas` (its data only when `data_key` is new or its batches changed shape);
    /// `panel_uniform_bytes` are the panel uniforms at their stride. Returns which bound
    /// buffers were reallocated (their bind groups must be remade).
    pub(super) fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        canvas: &Canvas,
        data_key: Option<u64>,
        panel_uniform_bytes: &[u8],
    ) -> Regrown {
        let draws = draws_of(canvas);
        let same_shape = draws.len() == self.draws.len()
            && draws.iter().zip(&self.draws).all(|((_, a), (_, b))| a == b);
        let keep_data = data_key.is_some() && data_key == self.data_key && same_shape;
        let mut bytes = panel_uniform_bytes.len() as u64;
        let mut splats_regrown = false;
        if !keep_data {
            let mut splats: Vec<Splat> = Vec::new();
            let mut segments: Vec<Segment> = Vec::new();
            for panel in &canvas.panels {
                for b in &panel.batches {
                    match b {
                        Batch::Splats(s) => splats.extend_from_slice(s),
                        Batch::Lines(s) => segments.extend_from_slice(s),
                    }
                }
            }
            let (sb, gb): (&[u8], &[u8]) = (
                bytemuck::cast_slice(&splats),
                bytemuck::cast_slice(&segments),
            );
            splats_regrown = self.splats.write(device, queue, sb);
            self.segments.write(device, queue, gb);
            bytes += (sb.len() + gb.len()) as u64;
            self.counts.data += 1;
        } else {
            self.counts.chrome_only += 1;
        }
        let (ub, ob): (&[u8], &[u8]) = (
            bytemuck::cast_slice(&canvas.under),
            bytemuck::cast_slice(&canvas.over),
        );
        self.under.write(device, queue, ub);
        self.over.write(device, queue, ob);
        bytes += (ub.len() + ob.len()) as u64;
        let panels_regrown = self
            .panel_uniforms
            .write(device, queue, panel_uniform_bytes);
        self.counts.bytes += bytes;
        self.under_len = canvas.under.len() as u32;
        self.over_len = canvas.over.len() as u32;
        self.width = canvas.width;
        self.height = canvas.height;
        self.background = canvas.background;
        self.draws = draws;
        self.data_key = data_key;
        Regrown {
            panels: panels_regrown,
            splats: splats_regrown,
        }
    }
}
