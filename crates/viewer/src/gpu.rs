//! The window's GPU side: the surface configured for the window, the compositor that fills the window image,
//! and how that image reaches the surface (a copy where the surface takes one, else wgpu's blitter).

use super::compositor::Compositor;
use super::error::ViewerError;
use mecanum_render::context::GpuContext;
use mecanum_render::limits::automatic_msaa;
use winit::window::Window;

/// How the window image reaches the surface.
enum Present {
    /// Copied (the surface allows copies: Vulkan here). No fragment work.
    Copy,
    /// Drawn by wgpu's texture blitter, nearest sampling of a same-sized image (GL surfaces take no copies).
    Draw(wgpu::util::TextureBlitter),
}

/// What the scene is drawn in, when the host knows better than the default (the sRGB twin of the surface's
/// format, so the rasteriser encodes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SceneFormat {
    /// The sRGB twin of the surface's format.
    #[default]
    SrgbTwin,
    /// The surface's own format, the shader encoding (WebGL2 copies only between textures of one encoding).
    SurfaceFormat,
}

/// How the GPU side is set up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GpuSetup {
    /// MSAA samples of the 3D scene; `None` picks 4 on a GPU and 1 on a software rasteriser.
    pub msaa: Option<u32>,
    /// Present without waiting for the display (timed runs measure the work per frame, not the refresh).
    pub no_vsync: bool,
    /// The scene's format.
    pub scene_format: SceneFormat,
    /// The colour under the UI where nothing is painted.
    pub backdrop: egui::Color32,
}

/// The adapter, the configured surface and the compositor of a window.
pub struct Gpu {
    /// The device.
    pub ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// What fills the window image.
    pub compositor: Compositor,
    present: Present,
}

impl Gpu {
    /// Configures `surface` for `window` on `ctx` and makes the compositor.
    ///
    /// # Errors
    /// [`ViewerError::NoFormat`] when the surface offers no format.
    pub fn new(
        window: &Window,
        ctx: GpuContext,
        surface: wgpu::Surface<'static>,
        setup: GpuSetup,
    ) -> Result<Self, ViewerError> {
        let size = window.inner_size();
        log::debug!(
            "window {}x{} px at scale {}",
            size.width,
            size.height,
            window.scale_factor()
        );
        let caps = surface.get_capabilities(&ctx.adapter);
        // A plain 8-bit format where offered: egui blends in gamma space, as its colours are designed for, and
        // the scene texture arrives already encoded.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| ViewerError::NoFormat {
                adapter: ctx.adapter_description(),
            })?;
        // The window image and the surface share a format for the copy; only 8-bit formats' copies are certain.
        let copy = caps.usages.contains(wgpu::TextureUsages::COPY_DST)
            && !format.is_srgb()
            && std::env::var_os("MECANUM_PRESENT_BY_DRAW").is_none();
        let config = wgpu::SurfaceConfiguration {
            usage: if copy {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            },
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: if setup.no_vsync {
                wgpu::PresentMode::AutoNoVsync
            } else {
                wgpu::PresentMode::AutoVsync
            },
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&ctx.device, &config);
        let msaa = setup
            .msaa
            .unwrap_or_else(|| automatic_msaa(ctx.adapter.get_info().device_type));
        let scene_format = match setup.scene_format {
            SceneFormat::SrgbTwin => format.add_srgb_suffix(),
            SceneFormat::SurfaceFormat => format,
        };
        let mut compositor = Compositor::with_scene_format(
            &ctx.device,
            &ctx.queue,
            format,
            scene_format,
            msaa,
            setup.backdrop,
        );
        compositor.set_damage_tracking(std::env::var_os("MECANUM_FULL_REPAINT").is_none());
        let present = if copy {
            Present::Copy
        } else {
            Present::Draw(wgpu::util::TextureBlitter::new(&ctx.device, format))
        };
        Ok(Self {
            ctx,
            surface,
            config,
            compositor,
            present,
        })
    }

    /// The surface's size, physical pixels (0 when the window is minimised).
    pub fn size_px(&self) -> [u32; 2] {
        [self.config.width, self.config.height]
    }

    /// Follows the window's new size (a zero side leaves the surface as it is until it grows again).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.config.width = width;
        self.config.height = height;
        if width > 0 && height > 0 {
            self.surface.configure(&self.ctx.device, &self.config);
        }
    }

    /// The next surface texture; `None` when there is none to draw this frame (the surface is then
    /// configured again when it was lost or outdated).
    pub fn acquire(&mut self) -> Option<wgpu::SurfaceTexture> {
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => None,
            _ => {
                self.surface.configure(&self.ctx.device, &self.config);
                None
            }
        }
    }

    /// Records the window image into the surface texture `target`.
    pub fn record_present(&mut self, encoder: &mut wgpu::CommandEncoder, target: &wgpu::Texture) {
        let Some(window) = self.compositor.window_image() else {
            return;
        };
        match &self.present {
            Present::Copy => {
                let (w, h) = window.size();
                encoder.copy_texture_to_texture(
                    window.texture().as_image_copy(),
                    target.as_image_copy(),
                    wgpu::Extent3d {
                        width: w.min(target.width()),
                        height: h.min(target.height()),
                        depth_or_array_layers: 1,
                    },
                );
            }
            Present::Draw(blitter) => {
                let view = target.create_view(&wgpu::TextureViewDescriptor::default());
                blitter.copy(&self.ctx.device, encoder, window.view(), &view);
            }
        }
    }
}
