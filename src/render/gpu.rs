//! Device setup: a real GPU when there is one, else a software adapter (Mesa lavapipe on
//! Vulkan, or llvmpipe on GL), else a clear error saying what was tried.

use super::RenderError;

/// Which adapter to ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdapterChoice {
    /// The best adapter there is: a hardware GPU first, a software one as a fallback.
    Auto,
    /// Only a software (CPU) adapter: deterministic pictures for snapshot tests.
    Software,
}

impl AdapterChoice {
    /// `FIVEBAR_ADAPTER=software` forces the software adapter; anything else is `Auto`.
    pub fn from_env() -> Self {
        match std::env::var("FIVEBAR_ADAPTER").as_deref() {
            Ok("software") | Ok("cpu") => Self::Software,
            _ => Self::Auto,
        }
    }
}

/// A device and queue with what we know about the adapter behind them.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name, backend, type and driver.
    pub adapter_info: wgpu::AdapterInfo,
}

impl Gpu {
    /// A device for offscreen rendering (no window, no surface).
    pub fn headless(choice: AdapterChoice) -> Result<Self, RenderError> {
        // Backends from WGPU_BACKEND when set (e.g. `gl`), else all of them.
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        let tried: Vec<String> = adapters
            .iter()
            .map(|a| {
                let i = a.get_info();
                format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type)
            })
            .collect();
        let is_software = |a: &wgpu::Adapter| a.get_info().device_type == wgpu::DeviceType::Cpu;
        let rank = |a: &wgpu::Adapter| {
            let i = a.get_info();
            let ty = match i.device_type {
                wgpu::DeviceType::DiscreteGpu => 0,
                wgpu::DeviceType::IntegratedGpu => 1,
                wgpu::DeviceType::VirtualGpu => 2,
                wgpu::DeviceType::Other => 3,
                wgpu::DeviceType::Cpu => 4,
            };
            // Vulkan before GL: MSAA on GL software drivers has shown blank frames.
            let backend = if i.backend == wgpu::Backend::Vulkan {
                0
            } else {
                1
            };
            (ty, backend)
        };
        let mut candidates: Vec<wgpu::Adapter> = adapters
            .into_iter()
            .filter(|a| choice == AdapterChoice::Auto || is_software(a))
            .collect();
        candidates.sort_by_key(rank);
        let Some(adapter) = candidates.into_iter().next() else {
            return Err(RenderError::NoAdapter {
                wanted: match choice {
                    AdapterChoice::Auto => "any adapter",
                    AdapterChoice::Software => "a software adapter",
                },
                found: tried,
            });
        };
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fivebar offscreen device"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            experimental_features: Default::default(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: Default::default(),
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            adapter_info,
        })
    }

    /// Wrap a device made elsewhere (the app's eframe device).
    pub fn from_parts(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter_info: wgpu::AdapterInfo,
    ) -> Self {
        Self {
            device,
            queue,
            adapter_info,
        }
    }

    /// One line about the adapter, for logs and reports.
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        format!(
            "{} ({:?}, {:?}, {})",
            i.name, i.backend, i.device_type, i.driver_info
        )
    }
}
