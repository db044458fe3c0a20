//! GPU context: instance, adapter choice (Vulkan, GL, or either), device and queue.

use std::fmt;

/// Which graphics backend to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// `WGPU_BACKEND` if set, else Vulkan, then GL.
    #[default]
    Auto,
    /// Vulkan only (lavapipe on a machine without a GPU).
    Vulkan,
    /// OpenGL/GLES only (llvmpipe on a machine without a GPU).
    Gl,
}

impl BackendChoice {
    /// Parses `auto`, `vulkan` or `gl`.
    ///
    /// # Errors
    /// A [`ParamError`] naming `--backend`, the value and the valid ones.
    pub fn parse(text: &str) -> Result<Self, mecanum_core::sim::ParamError> {
        match text {
            "auto" => Ok(Self::Auto),
            "vulkan" => Ok(Self::Vulkan),
            "gl" => Ok(Self::Gl),
            other => Err(mecanum_core::sim::ParamError::new(
                "--backend",
                other,
                "expected auto, vulkan or gl",
            )),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn candidates(self) -> Vec<wgpu::Backends> {
        match self {
            Self::Vulkan => vec![wgpu::Backends::VULKAN],
            Self::Gl => vec![wgpu::Backends::GL],
            Self::Auto => match wgpu::Backends::from_env() {
                Some(from_env) => vec![from_env],
                None => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
            },
        }
    }
}

impl fmt::Display for BackendChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Auto => "auto",
            Self::Vulkan => "vulkan",
            Self::Gl => "gl",
        })
    }
}

/// Why no GPU context could be created.
#[derive(Debug, thiserror::Error)]
pub enum ContextError {
    /// No adapter on any backend tried.
    #[error(
        "no graphics adapter found (tried: {tried}). On a machine without a GPU install Mesa's software \
         drivers: `apt-get install mesa-vulkan-drivers` for Vulkan (lavapipe), or `libgl1-mesa-dri libegl1` for \
         OpenGL (llvmpipe); WGPU_BACKEND=vulkan|gl forces one"
    )]
    NoAdapter {
        /// The backends tried, in order.
        tried: String,
    },
    /// The adapter refused to create a device.
    #[error("the {adapter} adapter could not create a device: {source}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// wgpu's error.
        #[source]
        source: wgpu::RequestDeviceError,
    },
}

/// The first error wgpu reported outside an error scope (a validation error, a lost device), kept for the
/// caller to turn into a clear message instead of wgpu's default panic.
type ErrorSlot = std::sync::Arc<std::sync::Mutex<Option<wgpu::Error>>>;

/// Device, queue and a description of the adapter.
#[derive(Debug, Clone)]
pub struct GpuContext {
    /// The instance (kept for surfaces).
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    errors: ErrorSlot,
}

impl GpuContext {
    /// Adapter name and backend, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }

    /// The first error the device reported since the last call (wgpu reports validation errors and device
    /// loss asynchronously, outside any call's result).
    pub fn take_error(&self) -> Option<wgpu::Error> {
        self.errors
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
    }

    /// The backend in use, lower case (`vulkan`, `gl`).
    pub fn backend_name(&self) -> String {
        format!("{:?}", self.adapter.get_info().backend).to_lowercase()
    }

    /// Creates a context without a window.
    ///
    /// # Errors
    /// [`ContextError`] naming the backends tried and what to install.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn headless(choice: BackendChoice) -> Result<Self, ContextError> {
        Self::new(choice, |backends| wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        })
    }

    /// Creates a context from instances built by `descriptor` for each candidate backend set, blocking on
    /// wgpu's futures (a browser cannot block: it awaits [`GpuContext::request`] instead).
    ///
    /// # Errors
    /// [`ContextError`] naming the backends tried and what to install.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(
        choice: BackendChoice,
        descriptor: impl Fn(wgpu::Backends) -> wgpu::InstanceDescriptor,
    ) -> Result<Self, ContextError> {
        let mut tried = Vec::new();
        for backends in choice.candidates() {
            tried.push(format!("{backends:?}"));
            let instance = wgpu::Instance::new(descriptor(backends));
            if let Some(ctx) = pollster::block_on(Self::request(instance, None))? {
                return Ok(ctx);
            }
        }
        Err(ContextError::NoAdapter {
            tried: tried.join(", "),
        })
    }

    /// An adapter of `instance` (one that can present to `compatible_surface` when given), its device and
    /// queue; `None` when the instance has no adapter.
    ///
    /// # Errors
    /// [`ContextError::Device`] when the adapter refuses a device.
    pub async fn request(
        instance: wgpu::Instance,
        compatible_surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Option<Self>, ContextError> {
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface,
            ..Default::default()
        };
        let Ok(adapter) = instance.request_adapter(&options).await else {
            return Ok(None);
        };
        let info = adapter.get_info();
        // WebGL2 has fewer of everything than the downlevel defaults assume.
        let base = if info.backend == wgpu::Backend::Gl && cfg!(target_arch = "wasm32") {
            wgpu::Limits::downlevel_webgl2_defaults()
        } else {
            wgpu::Limits::downlevel_defaults()
        };
        let desc = wgpu::DeviceDescriptor {
            label: Some("mecanum-mrac"),
            required_features: wgpu::Features::empty(),
            required_limits: base.using_resolution(adapter.limits()),
            ..Default::default()
        };
        let (device, queue) =
            adapter
                .request_device(&desc)
                .await
                .map_err(|source| ContextError::Device {
                    adapter: info.name,
                    source,
                })?;
        let errors = ErrorSlot::default();
        let slot = errors.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |error: wgpu::Error| {
            log::error!("graphics device: {error}");
            let mut first = slot
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            first.get_or_insert(error);
        }));
        Ok(Some(Self {
            instance,
            adapter,
            device,
            queue,
            errors,
        }))
    }
}
