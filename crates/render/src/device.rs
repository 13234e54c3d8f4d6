//! Choosing an adapter and opening a device, headless or for a surface.

use std::fmt;

/// The device and queue every pass records into, with what was chosen.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

/// Why no device could be opened.
#[derive(Debug)]
pub enum GpuError {
    NoAdapter { backends: String, reason: String },
    Device(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter { backends, reason } => write!(
                f,
                "no GPU adapter found for backends {backends} ({reason}); install a Vulkan driver \
                 (on Debian/Ubuntu: apt-get install mesa-vulkan-drivers for the lavapipe CPU driver) \
                 or set WGPU_BACKEND to one that exists here"
            ),
            GpuError::Device(e) => write!(f, "cannot open the GPU device: {e}"),
        }
    }
}

impl std::error::Error for GpuError {}

impl Gpu {
    /// Opens the adapter that `WGPU_BACKEND` / `WGPU_ADAPTER_NAME` select
    /// (all backends when unset), preferring a real GPU. `compatible_surface`
    /// is for the viewer.
    pub fn new(
        instance: wgpu::Instance,
        compatible_surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, GpuError> {
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        let adapter = pollster::block_on(async {
            match wgpu::util::initialize_adapter_from_env(&instance, compatible_surface).await {
                Ok(a) => Ok(a),
                Err(_) => {
                    instance
                        .request_adapter(&wgpu::RequestAdapterOptions {
                            power_preference: wgpu::PowerPreference::from_env()
                                .unwrap_or(wgpu::PowerPreference::HighPerformance),
                            compatible_surface,
                            force_fallback_adapter: false,
                            apply_limit_buckets: false,
                        })
                        .await
                }
            }
        })
        .map_err(|e| GpuError::NoAdapter {
            backends: format!("{backends:?}"),
            reason: e.to_string(),
        })?;
        let adapter_limits = adapter.limits();
        // Large frames and long sample lists: take what the adapter has.
        let required_limits = wgpu::Limits {
            max_texture_dimension_2d: adapter_limits.max_texture_dimension_2d,
            max_buffer_size: adapter_limits.max_buffer_size,
            max_storage_buffer_binding_size: adapter_limits.max_storage_buffer_binding_size,
            ..wgpu::Limits::default()
        };
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let required_features = if timestamps {
            wgpu::Features::TIMESTAMP_QUERY
        } else {
            wgpu::Features::empty()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("ssdo"),
            required_features,
            required_limits,
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// A headless device.
    pub fn headless() -> Result<Gpu, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Gpu::new(instance, None)
    }

    /// "name (backend, device type)", for reports.
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }

    /// Whether this adapter is a CPU rasteriser such as lavapipe, where
    /// timestamp queries are not to be trusted.
    pub fn is_cpu(&self) -> bool {
        self.adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// Blocks until all submitted work is done.
    pub fn wait(&self) {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}
