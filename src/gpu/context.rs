//! A device the renderer owns, for tests, the CLI and the editor's status bar.

use std::sync::{Arc, Mutex, PoisonError};

use super::{GpuError, RendererOptions};

/// An adapter with its device and queue, found without any window ("headless").
///
/// The editor does not need this (it renders on eframe's device); tests, benchmarks and the
/// `posespace render` CLI do. On a machine without a GPU the usual find is a software
/// rasteriser such as Mesa's lavapipe (Vulkan) or llvmpipe (GL).
#[derive(Debug)]
pub struct GpuContext {
    /// The adapter the device was opened on.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    errors: Arc<Mutex<Vec<String>>>,
}

impl GpuContext {
    /// Finds an adapter and opens a device with the adapter's own limits (so large images
    /// and meshes work where the hardware allows). `WGPU_BACKEND` (e.g. `vulkan`, `gl`),
    /// `WGPU_ADAPTER_NAME` and `WGPU_POWER_PREF` are honoured, as in wgpu's examples.
    ///
    /// Errors: [`GpuError::NoAdapter`] when none is found, [`GpuError::Unsupported`] when the
    /// adapter cannot run compute shaders.
    pub fn new_headless() -> Result<Self, GpuError> {
        pollster::block_on(Self::new_headless_async())
    }

    async fn new_headless_async() -> Result<Self, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = match wgpu::util::initialize_adapter_from_env(&instance, None).await {
            Ok(adapter) => adapter,
            Err(_) => instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::from_env()
                        .unwrap_or(wgpu::PowerPreference::HighPerformance),
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                })
                .await
                .map_err(|e| GpuError::NoAdapter(e.to_string()))?,
        };
        let downlevel = adapter.get_downlevel_capabilities();
        if !downlevel
            .flags
            .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
        {
            return Err(GpuError::Unsupported(format!(
                "{} has no compute shaders",
                adapter.get_info().name
            )));
        }
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("posespace headless"),
                required_features: wgpu::Features::empty(),
                required_limits: adapter.limits(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await?;
        // wgpu's default handler panics. The renderer catches its own errors with error
        // scopes; anything else is kept here for `take_errors` instead of aborting.
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&errors);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            sink.lock()
                .unwrap_or_else(PoisonError::into_inner)
                .push(error.to_string());
        }));
        Ok(Self {
            adapter,
            device,
            queue,
            errors,
        })
    }

    /// The adapter's name, driver, backend and type.
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }

    /// A one-line description for status bars and reports, e.g.
    /// `llvmpipe (LLVM 15.0.6) (Vulkan, Cpu, Mesa 22.3.6)`.
    pub fn describe(&self) -> String {
        describe_adapter(&self.adapter_info())
    }

    /// The best renderer options this adapter supports (4× MSAA where the formats allow).
    pub fn renderer_options(&self) -> RendererOptions {
        RendererOptions::for_adapter(&self.adapter, &self.device)
    }

    /// Device errors no error scope caught since the last call (normally none).
    pub fn take_errors(&self) -> Vec<String> {
        std::mem::take(&mut *self.errors.lock().unwrap_or_else(PoisonError::into_inner))
    }
}

/// A one-line description of an adapter (see [`GpuContext::describe`]).
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    let mut text = format!("{} ({:?}, {:?}", info.name, info.backend, info.device_type);
    if !info.driver_info.is_empty() {
        text.push_str(", ");
        text.push_str(&info.driver_info);
    }
    text.push(')');
    text
}
