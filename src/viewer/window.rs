//! The window: winit event loop, wgpu surface, the 3D scene rendered into a texture that egui shows in the
//! central area, everything painted by [`EguiPainter`], screenshots.

use super::state::{SCENE_TEXTURE, ViewerState};
use crate::output::atomic;
use crate::render::context::{BackendChoice, GpuContext};
use crate::render::egui_painter::{EguiPainter, ScreenSize};
use crate::render::offscreen::OffscreenTarget;
use crate::render::renderer::Renderer;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop, OwnedDisplayHandle};
use winit::window::{Window, WindowId};

/// How the viewer is started.
#[derive(Debug, Clone, Default)]
pub struct ViewerOptions {
    /// Write a screenshot of the last frame here and exit after `exit_after_frames` (headless checks).
    pub screenshot: Option<PathBuf>,
    /// Exit after this many frames (with `screenshot`, for CI under Xvfb).
    pub exit_after_frames: Option<u64>,
    /// Graphics backend.
    pub backend: BackendChoice,
    /// Window size in logical pixels.
    pub size: (u32, u32),
    /// MSAA samples for the 3D scene (1 or 4); `None` picks 4 on a GPU and 1 on a software rasteriser.
    pub msaa: Option<u32>,
}

/// Why the viewer could not run.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No display or window system.
    #[error(
        "cannot open a window: {0}. Is there a display (DISPLAY or WAYLAND_DISPLAY)? Without one, use \
         `mecanum-mrac render` for headless frames"
    )]
    NoDisplay(String),
    /// No adapter that can present to the window.
    #[error(
        "no graphics adapter can present to this window: {0}. Without one, use `mecanum-mrac render`"
    )]
    NoPresent(String),
    /// A screenshot could not be written.
    #[error("screenshot failed: {0}")]
    Screenshot(String),
}

/// How the 3D scene texture reaches the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SceneComposite {
    /// Copied into the surface before egui paints over it (the surface allows copies: Vulkan here). The scene
    /// texture has the surface's format. Cheapest: no fragment work.
    Copy,
    /// Drawn by egui as an image (GL surfaces take no copies). The scene texture is Rgba8Unorm, gamma-encoded.
    Image,
}

struct Gpu {
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    scene: Renderer,
    composite: SceneComposite,
    /// The 3D scene's texture, sized to the central area in physical pixels.
    scene_target: Option<(wgpu::Texture, wgpu::TextureView)>,
    painter: EguiPainter,
}

impl Gpu {
    /// The scene texture for `size_px`, re-created (and, when egui draws it, re-registered) when the size changes.
    fn scene_target(&mut self, size_px: (u32, u32)) -> (wgpu::Texture, wgpu::TextureView) {
        if let Some((texture, view)) = &self.scene_target
            && (texture.width(), texture.height()) == size_px
        {
            return (texture.clone(), view.clone());
        }
        let device = &self.ctx.device;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer scene"),
            size: wgpu::Extent3d {
                width: size_px.0,
                height: size_px.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.scene.color_format(),
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        if self.composite == SceneComposite::Image {
            self.painter.set_native_texture(SCENE_TEXTURE, &view);
        }
        self.scene_target = Some((texture.clone(), view.clone()));
        (texture, view)
    }

    /// Records the frame into `target` (the surface texture or a screenshot's): clear, the scene copied in at
    /// `scene_origin_px` (in [`SceneComposite::Copy`] mode), then egui.
    fn record_frame(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::Texture,
        clear: wgpu::Color,
        scene: Option<(&wgpu::Texture, [u32; 2])>,
        primitives: &[egui::ClippedPrimitive],
        screen: ScreenSize,
    ) {
        let view = target.create_view(&wgpu::TextureViewDescriptor::default());
        let mut load = wgpu::LoadOp::Clear(clear);
        if self.composite == SceneComposite::Copy
            && let Some((scene_texture, [x, y])) = scene
        {
            // An empty paint is a clear.
            self.painter.paint(encoder, &view, load, &[], screen);
            let width = scene_texture.width().min(target.width().saturating_sub(x));
            let height = scene_texture
                .height()
                .min(target.height().saturating_sub(y));
            if width > 0 && height > 0 {
                encoder.copy_texture_to_texture(
                    scene_texture.as_image_copy(),
                    wgpu::TexelCopyTextureInfo {
                        texture: target,
                        mip_level: 0,
                        origin: wgpu::Origin3d { x, y, z: 0 },
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                );
            }
            load = wgpu::LoadOp::Load;
        }
        self.painter.paint(encoder, &view, load, primitives, screen);
    }
}

struct Running {
    window: Arc<Window>,
    gpu: Gpu,
    egui_state: egui_winit::State,
}

struct App {
    state: ViewerState,
    options: ViewerOptions,
    running: Option<Running>,
    error: Option<ViewerError>,
    frames: u64,
    frame_times: Vec<Duration>,
    /// `MECANUM_FRAME_TIMING` was set: finish and time each GPU phase, print a line per frame.
    frame_timing: bool,
    last_frame: Option<Instant>,
    egui_ctx: egui::Context,
    display: OwnedDisplayHandle,
}

/// Runs the viewer until the window closes (or `exit_after_frames`).
///
/// # Errors
/// [`ViewerError`] when there is no display or no adapter that can present, or a screenshot fails.
pub fn run(state: ViewerState, options: ViewerOptions) -> Result<(), ViewerError> {
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    let display = event_loop.owned_display_handle();
    let egui_ctx = egui::Context::default();
    super::state::apply_style(&egui_ctx);
    let mut app = App {
        state,
        options,
        running: None,
        error: None,
        frames: 0,
        frame_times: Vec::new(),
        frame_timing: std::env::var_os("MECANUM_FRAME_TIMING").is_some(),
        last_frame: None,
        egui_ctx,
        display,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if !app.frame_times.is_empty() {
        let mut sorted = app.frame_times.clone();
        sorted.sort();
        let median = sorted[sorted.len() / 2];
        let p90 = sorted[(sorted.len() * 9 / 10).min(sorted.len() - 1)];
        println!(
            "{} frames, median frame time {:.2} ms, 90th percentile {:.2} ms (scene, UI and plots, measured from \
             the start of each redraw to after present)",
            app.frames,
            median.as_secs_f64() * 1e3,
            p90.as_secs_f64() * 1e3
        );
    }
    Ok(())
}

impl App {
    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<Running, ViewerError> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title("mecanum-mrac — MRAC on a slope")
            .with_inner_size(winit::dpi::LogicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::NoDisplay(e.to_string()))?,
        );
        let display = self.display.clone();
        let ctx = GpuContext::new(self.options.backend, |backends| wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_with_display_handle(Box::new(display.clone()))
        })
        .map_err(|e| ViewerError::NoPresent(e.to_string()))?;
        let surface = ctx
            .instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::NoPresent(e.to_string()))?;
        let size = window.inner_size();
        let caps = surface.get_capabilities(&ctx.adapter);
        // A plain 8-bit format where offered: egui blends in gamma space, as its colours are designed for, and
        // the scene texture arrives already encoded.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| {
                ViewerError::NoPresent(format!(
                    "the {} adapter cannot present here",
                    ctx.adapter_description()
                ))
            })?;
        // Scene and surface must share a format for the copy; only 8-bit formats' copies are certain.
        let composite = if caps.usages.contains(wgpu::TextureUsages::COPY_DST)
            && !format.is_srgb()
            && std::env::var_os("MECANUM_SCENE_AS_IMAGE").is_none()
        {
            SceneComposite::Copy
        } else {
            SceneComposite::Image
        };
        let config = wgpu::SurfaceConfiguration {
            usage: if composite == SceneComposite::Copy {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            },
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            // Vsync for people; none for the timed `--exit-after-frames` runs, so the median is the work per
            // frame rather than the display's refresh interval.
            present_mode: if self.options.exit_after_frames.is_some() {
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
        let msaa = self.options.msaa.unwrap_or(
            if ctx.adapter.get_info().device_type == wgpu::DeviceType::Cpu {
                1
            } else {
                4
            },
        );
        let scene_format = match composite {
            SceneComposite::Copy => format,
            // Plain 8-bit and gamma-encoded by the scene shader, as egui expects of an image.
            SceneComposite::Image => wgpu::TextureFormat::Rgba8Unorm,
        };
        let scene = Renderer::new(&ctx.device, &ctx.queue, scene_format, msaa);
        let painter = EguiPainter::new(&ctx.device, &ctx.queue, format);
        let egui_state = egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(ctx.device.limits().max_texture_dimension_2d as usize),
        );
        Ok(Running {
            window,
            gpu: Gpu {
                ctx,
                surface,
                config,
                scene,
                composite,
                scene_target: None,
                painter,
            },
            egui_state,
        })
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        let wall_dt = self.last_frame.map_or(0.0, |t| t.elapsed().as_secs_f64());
        self.last_frame = Some(started);
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let gpu = &mut running.gpu;
        if gpu.config.width == 0 || gpu.config.height == 0 {
            return;
        }
        // Simulate up to 8 ms per frame so drawing never waits on the simulation.
        self.state.advance(wall_dt, Duration::from_millis(8));
        let input = running.egui_state.take_egui_input(&running.window);
        let state = &mut self.state;
        let mut output = self.egui_ctx.run_ui(input, |ui| state.ui(ui));
        running
            .egui_state
            .handle_platform_output(&running.window, std::mem::take(&mut output.platform_output));
        let t_ui = started.elapsed();
        let primitives = self
            .egui_ctx
            .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
        let t_tess = started.elapsed();
        let scene = self.state.frame_scene();
        let t_scene = started.elapsed();
        let screen = ScreenSize {
            size_px: [gpu.config.width, gpu.config.height],
            pixels_per_point: output.pixels_per_point,
        };
        // The central area in physical pixels: origin and size.
        let scene_px = self.state.scene_rect.map(|rect| {
            let ppp = output.pixels_per_point;
            let x = ((rect.min.x * ppp).round().max(0.0) as u32).min(gpu.config.width - 1);
            let y = ((rect.min.y * ppp).round().max(0.0) as u32).min(gpu.config.height - 1);
            let w = ((rect.width() * ppp).round() as u32).clamp(1, gpu.config.width - x);
            let h = ((rect.height() * ppp).round() as u32).clamp(1, gpu.config.height - y);
            ([x, y], (w, h))
        });
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                output.textures_delta.clear();
                return;
            }
            _ => {
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                output.textures_delta.clear();
                return;
            }
        };
        let mut encoder = gpu
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer"),
            });
        let scene_texture = scene_px.map(|(origin, size)| {
            let (texture, view) = gpu.scene_target(size);
            gpu.scene.render(&mut encoder, &view, size, &scene);
            (texture, origin)
        });
        // MECANUM_FRAME_TIMING: finish the scene on the GPU before painting the UI, to time each separately.
        let timing = self.frame_timing;
        let mut t_gpu_scene = Duration::ZERO;
        if timing {
            let device = &gpu.ctx.device;
            gpu.ctx.queue.submit([std::mem::replace(
                &mut encoder,
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("viewer ui"),
                }),
            )
            .finish()]);
            // A diagnostic wait; an error here would show again at present.
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
            t_gpu_scene = started.elapsed();
        }
        gpu.painter.update_textures(&output.textures_delta);
        let clear = clear_color(&self.egui_ctx, gpu.config.format);
        let scene_ref = scene_texture.as_ref().map(|(t, o)| (t, *o));
        gpu.record_frame(
            &mut encoder,
            &frame.texture,
            clear,
            scene_ref,
            &primitives,
            screen,
        );
        let (device, queue) = (&gpu.ctx.device, &gpu.ctx.queue);
        queue.submit([encoder.finish()]);
        if timing {
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
        }
        let t_submit = started.elapsed();
        queue.present(frame);
        if timing {
            let ms = |d: Duration| d.as_secs_f64() * 1e3;
            eprintln!(
                "frame timing (ms): ui {:.2} tessellate {:.2} scene build {:.2} | GPU scene {:.2} GPU ui {:.2} | \
                 present {:.2} | total {:.2}",
                ms(t_ui),
                ms(t_tess - t_ui),
                ms(t_scene - t_tess),
                ms(t_gpu_scene.saturating_sub(t_scene)),
                ms(t_submit - t_gpu_scene.max(t_scene)),
                ms(started.elapsed() - t_submit),
                ms(started.elapsed()),
            );
        }
        self.frames += 1;
        self.frame_times.push(started.elapsed());
        let last = self
            .options
            .exit_after_frames
            .is_some_and(|n| self.frames >= n);
        let shot_path = if last {
            self.options.screenshot.clone()
        } else if std::mem::take(&mut self.state.screenshot_requested) {
            let unix = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            Some(PathBuf::from(format!(
                "mecanum-mrac-{unix}-t{:.3}s.png",
                self.state.sim.time_s()
            )))
        } else {
            None
        };
        if let Some(path) = shot_path {
            match screenshot(gpu, clear, scene_ref, &primitives, screen, &path) {
                Ok(()) => self.state.status = format!("saved {}", path.display()),
                Err(e) if last => self.error = Some(e),
                Err(e) => self.state.status = e.to_string(),
            }
        }
        gpu.painter.free_textures(&output.textures_delta);
        output.textures_delta.clear();
        if last {
            event_loop.exit();
        }
    }
}

/// The colour the window is cleared to: egui's panel fill, in the target's encoding.
fn clear_color(ctx: &egui::Context, format: wgpu::TextureFormat) -> wgpu::Color {
    let fill = ctx.global_style().visuals.panel_fill;
    let [r, g, b, a] = if format.is_srgb() {
        egui::Rgba::from(fill).to_array()
    } else {
        fill.to_normalized_gamma_f32()
    };
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: f64::from(a),
    }
}

/// Records the same frame again (the scene texture as rendered, egui's output) into an offscreen target of the
/// surface's format and writes it as a PNG: the pixels the window showed.
fn screenshot(
    gpu: &mut Gpu,
    clear: wgpu::Color,
    scene: Option<(&wgpu::Texture, [u32; 2])>,
    primitives: &[egui::ClippedPrimitive],
    screen: ScreenSize,
    path: &std::path::Path,
) -> Result<(), ViewerError> {
    let [w, h] = screen.size_px;
    let target = OffscreenTarget::with_format(&gpu.ctx.device, w, h, gpu.config.format)
        .map_err(|e| ViewerError::Screenshot(e.to_string()))?;
    let mut encoder = gpu
        .ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("screenshot"),
        });
    gpu.record_frame(
        &mut encoder,
        target.texture(),
        clear,
        scene,
        primitives,
        screen,
    );
    target.record_copy(&mut encoder);
    gpu.ctx.queue.submit([encoder.finish()]);
    let rgb = target
        .read_rgb(&gpu.ctx.device)
        .map_err(|e| ViewerError::Screenshot(e.to_string()))?;
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut png);
    image::ImageEncoder::write_image(encoder, &rgb, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| ViewerError::Screenshot(e.to_string()))?;
    atomic::write_bytes(path, &png).map_err(|e| ViewerError::Screenshot(e.to_string()))
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.init(event_loop) {
            Ok(running) => {
                running.window.request_redraw();
                self.running = Some(running);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let response = running.egui_state.on_window_event(&running.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                running.gpu.config.width = size.width;
                running.gpu.config.height = size.height;
                if size.width > 0 && size.height > 0 {
                    running
                        .gpu
                        .surface
                        .configure(&running.gpu.ctx.device, &running.gpu.config);
                }
                running.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {
                if response.repaint {
                    running.window.request_redraw();
                }
            }
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(running) = &self.running {
            running.window.request_redraw();
        }
    }
}
