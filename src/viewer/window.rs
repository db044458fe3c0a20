//! The window: winit event loop, wgpu surface, the frame composed by [`Compositor`] and copied (or drawn) into
//! the surface, screenshots.

use super::action::Action;
use super::compositor::{Compositor, UiFrame, scene_pixels};
use super::state::ViewerState;
use crate::render::context::{BackendChoice, GpuContext};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;
use web_time::Instant;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
#[cfg(not(target_arch = "wasm32"))]
use winit::event_loop::OwnedDisplayHandle;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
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

/// What winit says went wrong, without the source location it prefixes (`os error at FILE:LINE: `), which
/// names a file on the machine that built this program.
fn winit_reason(error: &dyn std::fmt::Display) -> String {
    let text = error.to_string();
    match text.split_once("os error at ") {
        Some((before, after)) => {
            let reason = after
                .split_once(": ")
                .map_or(after, |(_location, reason)| reason);
            format!("{before}{reason}")
        }
        None => text,
    }
    .trim_end_matches('.')
    .to_string()
}

/// Why the viewer could not run.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No display or window system.
    #[error(
        "cannot open a window ({0}). Is there a display (DISPLAY or WAYLAND_DISPLAY)? Without one, use \
         `mecanum-mrac render` for headless frames"
    )]
    NoDisplay(String),
    /// The window system refused a window.
    #[error(
        "cannot open a window ({0}); without one, use `mecanum-mrac render` for headless frames"
    )]
    Window(String),
    /// No adapter that can present to the window.
    #[error("no graphics adapter for this window; without one, use `mecanum-mrac render`")]
    NoAdapter(#[source] crate::render::context::ContextError),
    /// The browser gave the page no adapter on any API tried.
    #[cfg(target_arch = "wasm32")]
    #[error("this browser gave the page no graphics adapter (tried {tried})")]
    NoBrowserAdapter {
        /// Each API tried and what it answered.
        tried: String,
    },
    /// The adapter cannot present to this window.
    #[error(
        "no graphics adapter can present to this window; without one, use `mecanum-mrac render`"
    )]
    NoSurface(#[source] wgpu::CreateSurfaceError),
    /// The surface offers no format at all.
    #[error("the {adapter} adapter offers no format to present this window in")]
    NoFormat {
        /// The adapter.
        adapter: String,
    },
    /// The window image could not be made at the window's size.
    #[error(transparent)]
    Frame(#[from] crate::render::offscreen::OffscreenError),
    /// The graphics device reported an error while drawing.
    #[error("the graphics device refused a frame")]
    Device(#[source] wgpu::Error),
    /// A screenshot was asked for before any frame was drawn.
    #[error("no frame has been drawn yet to screenshot")]
    NothingDrawn,
    /// The screenshot could not be encoded.
    #[error(transparent)]
    Png(#[from] crate::output::png::PngError),
    /// The screenshot file could not be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// A signal ended the viewer.
    #[cfg(not(target_arch = "wasm32"))]
    #[error(transparent)]
    Interrupted(#[from] crate::interrupt::Interrupted),
}

impl ViewerError {
    /// The exit status this error deserves (see `mecanum-mrac --help`).
    pub fn exit_code(&self) -> i32 {
        match self {
            Self::Output(e) if e.is_usage() => 2,
            #[cfg(not(target_arch = "wasm32"))]
            Self::Interrupted(i) => i.exit_code(),
            _ => 1,
        }
    }
}

/// How the window image reaches the surface.
enum Present {
    /// Copied (the surface allows copies: Vulkan here). No fragment work.
    Copy,
    /// Drawn by wgpu's texture blitter, nearest sampling of a same-sized image (GL surfaces take no copies).
    Draw(wgpu::util::TextureBlitter),
}

pub(crate) struct Gpu {
    pub(crate) ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    pub(crate) compositor: Compositor,
    present: Present,
}

impl Gpu {
    /// Records the window image into the surface texture `target`.
    fn record_present(&mut self, encoder: &mut wgpu::CommandEncoder, target: &wgpu::Texture) {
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

pub(crate) struct Running {
    window: Arc<Window>,
    gpu: Gpu,
    egui_state: egui_winit::State,
}

/// A frame's CPU side (see [`App::prepare`]).
struct PreparedFrame {
    output: egui::FullOutput,
    scene: crate::render::scene::FrameScene,
    /// The central area the UI left for the scene, egui points.
    scene_rect: Option<egui::Rect>,
    /// Time it took.
    cpu: Duration,
}

pub(crate) struct App {
    state: ViewerState,
    options: ViewerOptions,
    running: Option<Running>,
    error: Option<ViewerError>,
    frames: u64,
    frame_times: Vec<Duration>,
    /// `MECANUM_FRAME_TIMING` was set: finish and time each GPU phase, print a line per frame.
    frame_timing: bool,
    /// When the last frame's CPU side was prepared (the simulation advances by the wall time between).
    last_prepare: Option<Instant>,
    /// When the last frame was presented (frame times are the intervals between presents).
    last_present: Option<Instant>,
    /// The next frame's CPU side, prepared while the GPU drew the last one.
    pending: Option<PreparedFrame>,
    /// The scene last drawn and where: an unchanged scene is not rendered again.
    last_scene: Option<(
        Option<super::damage::PixelRect>,
        crate::render::scene::FrameScene,
    )>,
    /// When egui asked to be run again (an animation, a tooltip's delay); `None`: only on input.
    repaint_at: Option<Instant>,
    /// The UI asked for a screenshot of the next frame drawn.
    screenshot_requested: bool,
    /// The UI asked to start (`Some(path)`) or stop (`None`) recording.
    record_to: Option<Option<PathBuf>>,
    /// The recording in progress: the video, when it started, and how many frames it has.
    #[cfg(not(target_arch = "wasm32"))]
    recording: Option<(crate::output::video::VideoWriter, Instant, u64)>,
    /// The page's side: the adapter being requested, files picked, the status it publishes.
    #[cfg(target_arch = "wasm32")]
    page: crate::web::page::Page,
    /// egui took an input event since the last [`App::prepare`] (the pending frame has not seen it).
    input_since_prepare: bool,
    egui_ctx: egui::Context,
    #[cfg(not(target_arch = "wasm32"))]
    display: OwnedDisplayHandle,
}

/// How a viewer run went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewerSummary {
    /// Frames presented.
    pub frames: u64,
    /// The median interval between successive presents (with two frames or more).
    pub median_frame: Option<Duration>,
    /// Its 90th percentile.
    pub p90_frame: Option<Duration>,
}

impl App {
    fn new(
        state: ViewerState,
        options: ViewerOptions,
        #[cfg(not(target_arch = "wasm32"))] display: OwnedDisplayHandle,
        #[cfg(target_arch = "wasm32")] page: crate::web::page::Page,
    ) -> Self {
        let egui_ctx = egui::Context::default();
        super::style::apply_style(&egui_ctx);
        Self {
            state,
            options,
            running: None,
            error: None,
            frames: 0,
            frame_times: Vec::new(),
            frame_timing: std::env::var_os("MECANUM_FRAME_TIMING").is_some(),
            last_prepare: None,
            last_present: None,
            pending: None,
            last_scene: None,
            repaint_at: None,
            screenshot_requested: false,
            record_to: None,
            #[cfg(not(target_arch = "wasm32"))]
            recording: None,
            #[cfg(target_arch = "wasm32")]
            page,
            input_since_prepare: false,
            egui_ctx,
            #[cfg(not(target_arch = "wasm32"))]
            display,
        }
    }
}

/// Runs the viewer in the page's canvas: returns at once, the browser's event loop runs it.
///
/// # Errors
/// [`ViewerError::NoDisplay`] when winit cannot start in this page.
#[cfg(target_arch = "wasm32")]
pub(crate) fn spawn(
    state: ViewerState,
    options: ViewerOptions,
    page: crate::web::page::Page,
) -> Result<(), ViewerError> {
    use winit::platform::web::EventLoopExtWebSys;
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    event_loop.spawn_app(App::new(state, options, page));
    Ok(())
}

/// Runs the viewer until the window closes (or `exit_after_frames`).
///
/// # Errors
/// [`ViewerError`] when there is no display or no adapter that can present, or a screenshot fails.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(state: ViewerState, options: ViewerOptions) -> Result<ViewerSummary, ViewerError> {
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    let display = event_loop.owned_display_handle();
    let mut app = App::new(state, options, display);
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    let mut sorted = app.frame_times.clone();
    sorted.sort();
    let at = |q: f64| {
        sorted.get(((sorted.len() as f64 * q) as usize).min(sorted.len().saturating_sub(1)))
    };
    Ok(ViewerSummary {
        frames: app.frames,
        median_frame: at(0.5).copied(),
        p90_frame: at(0.9).copied(),
    })
}

/// How often a sleeping viewer wakes to look for a Ctrl-C.
const IDLE_POLL: Duration = Duration::from_millis(250);

impl App {
    /// Frames follow one another: the simulation runs, or a timed run counts frames.
    fn continuous(&self) -> bool {
        self.options.exit_after_frames.is_some() || self.state.running()
    }

    fn create_window(&self, event_loop: &ActiveEventLoop) -> Result<Arc<Window>, ViewerError> {
        let attributes = Window::default_attributes().with_title("mecanum-mrac — MRAC on a slope");
        #[cfg(not(target_arch = "wasm32"))]
        let attributes = {
            let (w, h) = self.options.size;
            attributes.with_inner_size(winit::dpi::LogicalSize::new(w, h))
        };
        #[cfg(target_arch = "wasm32")]
        let attributes = crate::web::page::window_attributes(attributes);
        Ok(Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::Window(winit_reason(&e)))?,
        ))
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<Running, ViewerError> {
        let window = self.create_window(event_loop)?;
        let display = self.display.clone();
        let ctx = GpuContext::new(self.options.backend, |backends| wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_with_display_handle(Box::new(display.clone()))
        })
        .map_err(ViewerError::NoAdapter)?;
        let surface = ctx
            .instance
            .create_surface(window.clone())
            .map_err(ViewerError::NoSurface)?;
        self.running_on(window, ctx, surface)
    }

    /// The window made and its adapter asked for; the page finishes [`App::running_on`] when it answers.
    #[cfg(target_arch = "wasm32")]
    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let window = self.create_window(event_loop)?;
        self.page.request_gpu(window);
        Ok(())
    }

    /// Takes the adapter the page was given, once it answers (an error is shown in the page).
    #[cfg(target_arch = "wasm32")]
    fn poll_gpu(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() || self.error.is_some() {
            return;
        }
        let Some((window, answer)) = self.page.take_gpu() else {
            return;
        };
        match answer.and_then(|(ctx, surface)| self.running_on(window, ctx, surface)) {
            Ok(running) => {
                self.page.started(&running.gpu.ctx);
                running.window.request_redraw();
                self.running = Some(running);
            }
            Err(e) => {
                self.page.fatal(&e);
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    /// The surface configured and the compositor made for `window`, drawing with `ctx`.
    fn running_on(
        &self,
        window: Arc<Window>,
        ctx: GpuContext,
        surface: wgpu::Surface<'static>,
    ) -> Result<Running, ViewerError> {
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
        // WebGL2 copies only between textures of the same encoding.
        let webgl =
            cfg!(target_arch = "wasm32") && ctx.adapter.get_info().backend == wgpu::Backend::Gl;
        let scene_format = if webgl {
            format
        } else {
            format.add_srgb_suffix()
        };
        let mut compositor = Compositor::with_scene_format(
            &ctx.device,
            &ctx.queue,
            format,
            scene_format,
            msaa,
            self.egui_ctx.global_style().visuals.panel_fill,
        );
        compositor.set_damage_tracking(std::env::var_os("MECANUM_FULL_REPAINT").is_none());
        let present = if copy {
            Present::Copy
        } else {
            Present::Draw(wgpu::util::TextureBlitter::new(&ctx.device, format))
        };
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
                compositor,
                present,
            },
            egui_state,
        })
    }

    /// The CPU side of a frame: the simulation advanced by the wall time since the last one, egui's UI run on
    /// the input gathered since, the 3D scene built.
    fn prepare(&mut self) -> Option<PreparedFrame> {
        let started = Instant::now();
        let wall_dt = self.last_prepare.map_or(0.0, |t| t.elapsed().as_secs_f64());
        self.last_prepare = Some(started);
        let running = self.running.as_mut()?;
        self.input_since_prepare = false;
        // Simulate up to 8 ms per frame so drawing never waits on the simulation.
        self.state.advance(wall_dt, Duration::from_millis(8));
        let input = running.egui_state.take_egui_input(&running.window);
        let state = &mut self.state;
        let mut actions = Vec::new();
        #[cfg(target_arch = "wasm32")]
        self.page.before_ui(&self.egui_ctx);
        let mut output = self.egui_ctx.run_ui(input, |ui| actions = state.ui(ui));
        #[cfg(target_arch = "wasm32")]
        self.page.after_ui(&output.platform_output);
        // What the page answered since (a scenario file picked), after the UI's own.
        #[cfg(target_arch = "wasm32")]
        {
            actions.extend(self.page.take_actions());
            if let Some(note) = self.page.take_note() {
                self.state.session.status = note;
            }
        }
        for action in actions {
            match action {
                Action::Screenshot => self.screenshot_requested = true,
                Action::Record(path) => self.record_to = Some(path),
                #[cfg(target_arch = "wasm32")]
                Action::PickScenarioFile => self.page.pick_scenario_file(),
                #[cfg(target_arch = "wasm32")]
                Action::CopyLink => self.page.copy_link(&mut self.state.session),
                #[cfg(target_arch = "wasm32")]
                Action::Save(path) => self.page.download_scenario(&mut self.state.session, &path),
                other => self.state.apply(other),
            }
        }
        #[cfg(target_arch = "wasm32")]
        self.page.publish(&self.state);
        running
            .egui_state
            .handle_platform_output(&running.window, std::mem::take(&mut output.platform_output));
        // egui's "run me again in …" (Duration::MAX when it needs nothing until the next input).
        self.repaint_at = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .and_then(|v| Instant::now().checked_add(v.repaint_delay));
        let scene = self.state.frame_scene();
        Some(PreparedFrame {
            output,
            scene,
            scene_rect: self.state.scene_view.rect,
            cpu: started.elapsed(),
        })
    }

    /// The frame prepared ahead, unless input arrived since (then it is dropped, its texture updates applied,
    /// and the frame is prepared again, so that input shows in the next frame drawn, not the one after).
    fn take_pending(&mut self) -> Option<PreparedFrame> {
        let mut pending = self.pending.take()?;
        if !self.input_since_prepare {
            return Some(pending);
        }
        if let Some(running) = self.running.as_mut() {
            running
                .gpu
                .compositor
                .update_textures(&mut pending.output.textures_delta);
        } else {
            pending.output.textures_delta.clear();
        }
        None
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        if self
            .running
            .as_ref()
            .is_none_or(|r| r.gpu.config.width == 0 || r.gpu.config.height == 0)
        {
            return;
        }
        // Prepared while the GPU drew the previous frame (or now, for the first).
        let Some(PreparedFrame {
            mut output,
            scene,
            scene_rect,
            cpu,
        }) = self.take_pending().or_else(|| self.prepare())
        else {
            return;
        };
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let gpu = &mut running.gpu;
        let size_px = [gpu.config.width, gpu.config.height];
        let ppp = output.pixels_per_point;
        let scene_px = scene_rect.and_then(|rect| scene_pixels(rect, ppp, size_px));
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                gpu.compositor.update_textures(&mut output.textures_delta);
                return;
            }
            _ => {
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                gpu.compositor.update_textures(&mut output.textures_delta);
                return;
            }
        };
        let mut encoder = gpu
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer"),
            });
        let ui = UiFrame {
            shapes: std::mem::take(&mut output.shapes),
            textures_delta: std::mem::take(&mut output.textures_delta),
            pixels_per_point: ppp,
        };
        // The scene is rendered again only when it changed (or moved); otherwise its pixels stay.
        let changed = self
            .last_scene
            .as_ref()
            .is_none_or(|(px, last)| *px != scene_px || *last != scene);
        let new_scene = changed.then(|| scene.clone());
        self.last_scene = Some((scene_px, scene));
        let stats = match gpu.compositor.record(
            &mut encoder,
            &self.egui_ctx,
            size_px,
            scene_px,
            new_scene,
            ui,
        ) {
            Ok(stats) => stats,
            Err(e) => {
                self.error = Some(e.into());
                event_loop.exit();
                return;
            }
        };
        let t_record = started.elapsed();
        // MECANUM_FRAME_TIMING: finish the window image on the GPU before presenting, to time each separately
        // (and prepare no frame ahead, so each line is one whole frame).
        let timing = self.frame_timing;
        let (device, queue) = (&gpu.ctx.device, &gpu.ctx.queue);
        let mut t_gpu = t_record;
        if timing {
            queue.submit([std::mem::replace(
                &mut encoder,
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("viewer present"),
                }),
            )
            .finish()]);
            // A diagnostic wait; an error here would show again at present.
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
            t_gpu = started.elapsed();
        }
        gpu.record_present(&mut encoder, &frame.texture);
        let (device, queue) = (&gpu.ctx.device, &gpu.ctx.queue);
        queue.submit([encoder.finish()]);
        if timing {
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
        }
        let t_submit = started.elapsed();
        self.frames += 1;
        let last = self
            .options
            .exit_after_frames
            .is_some_and(|n| self.frames >= n);
        // The next frame's CPU side while the GPU draws this one: submitting returns at once, presenting waits
        // for the GPU (and, under X11 on a software adapter, for the copy to the X server). Only when frames
        // follow one another: an idle viewer prepares nothing.
        if !last && !timing && self.continuous() {
            self.pending = self.prepare();
        }
        let t_next = started.elapsed();
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let gpu = &mut running.gpu;
        gpu.ctx.queue.present(frame);
        if let Some(error) = gpu.ctx.take_error() {
            self.error = Some(ViewerError::Device(error));
            event_loop.exit();
            return;
        }
        let presented = Instant::now();
        if let Some(previous) = self.last_present.replace(presented) {
            self.frame_times.push(presented - previous);
        }
        #[cfg(target_arch = "wasm32")]
        self.page.presented(&self.frame_times);
        if timing {
            let ms = |d: Duration| d.as_secs_f64() * 1e3;
            log::info!(
                "frame timing (ms): sim+ui+scene build {:.2} acquire+record {:.2} | GPU scene+ui {:.2} | to surface \
                 {:.2} | present {:.2} | total {:.2} | repainted {:.0}% in {} regions, {} ui triangles{}",
                ms(cpu),
                ms(t_record.saturating_sub(cpu)),
                ms(t_gpu - t_record),
                ms(t_submit - t_gpu),
                ms(presented - started - t_next),
                ms(presented - started),
                100.0 * stats.repainted_px as f64 / stats.window_px.max(1) as f64,
                stats.regions,
                stats.ui_triangles,
                if stats.full { " (full)" } else { "" },
            );
        }
        #[cfg(not(target_arch = "wasm32"))]
        self.save_outputs(last);
        #[cfg(target_arch = "wasm32")]
        if std::mem::take(&mut self.screenshot_requested) {
            let name = format!("mecanum-mrac-t{:.3}s.png", self.state.session.sim.time_s());
            let gpu = &mut running.gpu;
            self.page.download_window(gpu, name);
        }
        #[cfg(target_arch = "wasm32")]
        if self.record_to.take().is_some() {
            self.state.session.status =
                "recording a video needs the desktop viewer (it pipes frames to ffmpeg); Screenshot works here"
                    .to_string();
        }
        if last {
            #[cfg(not(target_arch = "wasm32"))]
            if let Some((writer, _, _)) = self.recording.take()
                && let Err(e) = writer.finish()
            {
                self.state.session.status = e.to_string();
            }
            event_loop.exit();
        }
    }

    /// The screenshot asked for (or `--screenshot` on the last frame) written, the recording started,
    /// stopped or given this frame.
    #[cfg(not(target_arch = "wasm32"))]
    fn save_outputs(&mut self, last: bool) {
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let gpu = &mut running.gpu;
        let shot_path = if last {
            self.options.screenshot.clone()
        } else if std::mem::take(&mut self.screenshot_requested) {
            let unix = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            Some(PathBuf::from(format!(
                "mecanum-mrac-{unix}-t{:.3}s.png",
                self.state.session.sim.time_s()
            )))
        } else {
            None
        };
        if let Some(path) = shot_path {
            match screenshot(gpu, &path) {
                Ok(()) => self.state.session.status = format!("saved {}", path.display()),
                Err(e) if last => self.error = Some(e),
                Err(e) => self.state.session.status = e.to_string(),
            }
        }
        if let Some(request) = self.record_to.take() {
            let status = match (request, self.recording.take()) {
                (None, Some((writer, _, frames))) => match writer.finish() {
                    Ok(()) => format!("recorded {frames} frames"),
                    Err(e) => e.to_string(),
                },
                (Some(path), previous) => {
                    drop(previous);
                    let size = (gpu.config.width, gpu.config.height);
                    match crate::output::video::VideoWriter::start(
                        "record", &path, size, RECORD_FPS,
                    ) {
                        Ok(writer) => {
                            self.recording = Some((writer, Instant::now(), 0));
                            format!("recording to {}", path.display())
                        }
                        Err(e) => e.to_string(),
                    }
                }
                (None, None) => String::new(),
            };
            self.state.session.status = status;
        }
        if let Some((writer, started, frames)) = &mut self.recording {
            // Frames by the wall clock: a slow frame repeats, a fast one is skipped.
            let due = (started.elapsed().as_secs_f64() * RECORD_FPS).floor() as u64 + 1;
            let pushed = read_window(gpu)
                .map_err(|e| e.to_string())
                .and_then(|(rgb, size)| {
                    if size != writer.frame_size() {
                        return Err("the window changed size; recording stopped".to_string());
                    }
                    while *frames < due {
                        writer.push(&rgb).map_err(|e| e.to_string())?;
                        *frames += 1;
                    }
                    Ok(())
                });
            if let Err(e) = pushed {
                self.recording = None;
                self.state.session.status = e;
            }
        }
        self.state.recording = self.recording.is_some();
    }
}

/// Frames per second of a recording of the window.
#[cfg(not(target_arch = "wasm32"))]
const RECORD_FPS: f64 = 30.0;

/// The window image as RGB8 (the pixels the window showed), with its size.
#[cfg(not(target_arch = "wasm32"))]
fn read_window(gpu: &mut Gpu) -> Result<(Vec<u8>, (u32, u32)), ViewerError> {
    let Some(window) = gpu.compositor.window_image() else {
        return Err(ViewerError::NothingDrawn);
    };
    let mut encoder = gpu
        .ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("window readback"),
        });
    window.record_copy(&mut encoder);
    gpu.ctx.queue.submit([encoder.finish()]);
    Ok((window.read_rgb(&gpu.ctx.device)?, window.size()))
}

/// Reads the window image back (the pixels the window showed) and writes it as a PNG.
#[cfg(not(target_arch = "wasm32"))]
fn screenshot(gpu: &mut Gpu, path: &std::path::Path) -> Result<(), ViewerError> {
    let (rgb, (w, h)) = read_window(gpu)?;
    let png = crate::output::png::encode_rgb(&rgb, w, h)?;
    Ok(crate::output::atomic::write_bytes(
        "--screenshot",
        path,
        &png,
    )?)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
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
        #[cfg(target_arch = "wasm32")]
        if let Err(e) = self.init(event_loop) {
            self.page.fatal(&e);
            self.error = Some(e);
            event_loop.exit();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        #[cfg(target_arch = "wasm32")]
        self.poll_gpu(event_loop);
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let response = running.egui_state.on_window_event(&running.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                log::debug!("resized to {}x{} px", size.width, size.height);
                // The pending frame was laid out for the old size.
                self.input_since_prepare = true;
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
                    self.input_since_prepare = true;
                    running.window.request_redraw();
                }
            }
        }
    }

    /// Draws a frame when something changed, and otherwise sleeps: continuously while the simulation runs
    /// (or for a timed `--exit-after-frames` run), when egui asked for it, or on input (see `window_event`).
    /// Sleeping wakes every [`IDLE_POLL`] to notice a Ctrl-C.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Err(e) = crate::interrupt::check() {
            self.error = Some(e.into());
            event_loop.exit();
            return;
        }
        #[cfg(target_arch = "wasm32")]
        self.poll_gpu(event_loop);
        let Some(running) = &self.running else {
            return;
        };
        let now = Instant::now();
        let due = self.repaint_at.is_some_and(|at| at <= now);
        if self.continuous() || due {
            self.repaint_at = None;
            running.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Poll);
            return;
        }
        let wake = self
            .repaint_at
            .map_or(now + IDLE_POLL, |at| at.min(now + IDLE_POLL));
        event_loop.set_control_flow(ControlFlow::WaitUntil(wake));
    }
}
