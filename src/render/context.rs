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
    pub fn parse(text: &str) -> Result<Self, crate::sim::ParamError> {
        match text {
            "auto" => Ok(Self::Auto),
            "vulkan" => Ok(Self::Vulkan),
            "gl" => Ok(Self::Gl),
            other => Err(crate::sim::ParamError::new(
                "--backend",
                other,
                "expected auto, vulkan or gl",
            )),
        }
    }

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
    pub fn headless(choice: BackendChoice) -> Result<Self, ContextError> {
        Self::new(choice, |backends| wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        })
    }

    /// Creates a context from instances built by `descriptor` for each candidate backend set.
    ///
    /// # Errors
    /// [`ContextError`] naming the backends tried and what to install.
    pub fn new(
        choice: BackendChoice,
        descriptor: impl Fn(wgpu::Backends) -> wgpu::InstanceDescriptor,
    ) -> Result<Self, ContextError> {
        let mut tried = Vec::new();
        for backends in choice.candidates() {
            tried.push(format!("{backends:?}"));
            let instance = wgpu::Instance::new(descriptor(backends));
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            };
            let Ok(adapter) = pollster::block_on(instance.request_adapter(&options)) else {
                continue;
            };
            let name = adapter.get_info().name;
            let limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
            let desc = wgpu::DeviceDescriptor {
                label: Some("mecanum-mrac"),
                required_features: wgpu::Features::empty(),
                required_limits: limits,
                ..Default::default()
            };
            let (device, queue) =
                pollster::block_on(adapter.request_device(&desc)).map_err(|source| {
                    ContextError::Device {
                        adapter: name,
                        source,
                    }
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
            return Ok(Self {
                instance,
                adapter,
                device,
                queue,
                errors,
            });
        }
        Err(ContextError::NoAdapter {
            tried: tried.join(", "),
        })
    }
}

/// A private runtime directory made for this process because `XDG_RUNTIME_DIR` was unset or empty; removed
/// when dropped. Without one, the Wayland client library that Mesa's Vulkan drivers load prints
/// "error: XDG_RUNTIME_DIR is invalid or not set" even though nothing is wrong.
#[derive(Debug)]
pub struct RuntimeDir(Option<tempfile::TempDir>);

impl RuntimeDir {
    /// The directory made, if one was.
    pub fn made(&self) -> Option<&std::path::Path> {
        self.0.as_ref().map(tempfile::TempDir::path)
    }
}

/// Points `XDG_RUNTIME_DIR` at a new private (0700) directory when it is unset or empty.
///
/// # Safety
/// Sets an environment variable: call it before any other thread is started (first thing in `main`).
///
/// # Errors
/// The directory cannot be created.
pub unsafe fn ensure_runtime_dir() -> std::io::Result<RuntimeDir> {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|v| !v.is_empty()) {
        return Ok(RuntimeDir(None));
    }
    let dir = tempfile::Builder::new()
        .prefix("mecanum-mrac-runtime-")
        .tempdir()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o700))?;
    }
    // SAFETY: the caller guarantees no other thread runs yet, so nothing reads the environment concurrently.
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir.path()) };
    Ok(RuntimeDir(Some(dir)))
}
