//! The window: winit event loop, wgpu surface, the scene renderer and egui-wgpu on top, screenshots.

use super::state::ViewerState;
use crate::output::atomic;
use crate::render::context::{BackendChoice, GpuContext};
use crate::render::hud::draw_egui;
use crate::render::offscreen::{OFFSCREEN_FORMAT, OffscreenTarget};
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
    /// MSAA samples for the 3D scene (1 or 4).
    pub msaa: u32,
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

struct Gpu {
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    scene: Renderer,
    egui_renderer: egui_wgpu::Renderer,
    shot_scene: Renderer,
    shot_egui: egui_wgpu::Renderer,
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
    egui_ctx.set_visuals(egui::Visuals::light());
    let mut app = App {
        state,
        options,
        running: None,
        error: None,
        frames: 0,
        frame_times: Vec::new(),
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
        println!(
            "{} frames, median frame time {:.2} ms (scene, UI and plots, measured from the start of each redraw to \
             after present)",
            app.frames,
            median.as_secs_f64() * 1e3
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
        let format = caps
            .formats
            .iter()
            .copied()
            .find(wgpu::TextureFormat::is_srgb)
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| {
                ViewerError::NoPresent(format!(
                    "the {} adapter cannot present here",
                    ctx.adapter_description()
                ))
            })?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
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
        let scene = Renderer::new(&ctx.device, &ctx.queue, format, self.options.msaa);
        let egui_renderer =
            egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::default());
        let shot_scene =
            Renderer::new(&ctx.device, &ctx.queue, OFFSCREEN_FORMAT, self.options.msaa);
        let shot_egui = egui_wgpu::Renderer::new(
            &ctx.device,
            OFFSCREEN_FORMAT,
            egui_wgpu::RendererOptions::default(),
        );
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
                egui_renderer,
                shot_scene,
                shot_egui,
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
        let device = &gpu.ctx.device;
        let queue = &gpu.ctx.queue;
        // Drain the deltas: epaint asserts (in debug builds) that every delta is applied.
        let set: Vec<_> = output.textures_delta.set.drain().collect();
        let free: Vec<_> = output.textures_delta.free.drain().collect();
        for (id, deltas) in &set {
            for delta in deltas {
                gpu.egui_renderer.update_texture(device, queue, *id, delta);
                gpu.shot_egui.update_texture(device, queue, *id, delta);
            }
        }
        let size = (gpu.config.width, gpu.config.height);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: output.pixels_per_point,
        };
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return,
            _ => {
                gpu.surface.configure(device, &gpu.config);
                return;
            }
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewer"),
        });
        gpu.scene.render(&mut encoder, &view, size, &scene);
        draw_egui(
            &mut gpu.egui_renderer,
            device,
            queue,
            &mut encoder,
            &view,
            &primitives,
            &screen,
        );
        queue.submit([encoder.finish()]);
        let t_submit = started.elapsed();
        // On Mesa's software drivers under Xvfb most of the frame is spent here (about 93 ms at 1280×800, even
        // with the 3D and UI passes off), although a minimal clear-and-present takes 7–9 ms: see README.
        queue.present(frame);
        if std::env::var_os("MECANUM_FRAME_TIMING").is_some() {
            eprintln!(
                "ui {t_ui:?} tess {t_tess:?} scene {t_scene:?} submit {t_submit:?} present {:?}",
                started.elapsed()
            );
        }
        for id in &free {
            gpu.egui_renderer.free_texture(id);
            gpu.shot_egui.free_texture(id);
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
            match screenshot(gpu, &scene, &primitives, &screen, &path) {
                Ok(()) => self.state.status = format!("saved {}", path.display()),
                Err(e) if last => self.error = Some(e),
                Err(e) => self.state.status = e.to_string(),
            }
        }
        if last {
            event_loop.exit();
        }
    }
}

/// Draws the same frame (scene and UI) offscreen and writes it as a PNG.
fn screenshot(
    gpu: &mut Gpu,
    scene: &crate::render::scene::FrameScene,
    primitives: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
    path: &std::path::Path,
) -> Result<(), ViewerError> {
    let device = &gpu.ctx.device;
    let queue = &gpu.ctx.queue;
    let (w, h) = (gpu.config.width, gpu.config.height);
    let target =
        OffscreenTarget::new(device, w, h).map_err(|e| ViewerError::Screenshot(e.to_string()))?;
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("screenshot"),
    });
    gpu.shot_scene
        .render(&mut encoder, target.view(), (w, h), scene);
    draw_egui(
        &mut gpu.shot_egui,
        device,
        queue,
        &mut encoder,
        target.view(),
        primitives,
        screen,
    );
    target.record_copy(&mut encoder);
    queue.submit([encoder.finish()]);
    let rgb = target
        .read_rgb(device)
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
