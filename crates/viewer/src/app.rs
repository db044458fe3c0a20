//! The viewer's event loop on any host: the window made, the GPU set up when the host's adapter arrives, each
//! frame's CPU side prepared (simulation, egui, scene) while the GPU draws the previous one, recorded by the
//! compositor and presented; the host carries out what only it can.

use super::compositor::{UiFrame, scene_pixels};
use super::error::{ViewerError, winit_reason};
use super::gpu::{Gpu, GpuSetup};
use super::host::{GpuAnswer, Host, Presented};
use super::pacing::{Pacing, ViewerSummary, Wait};
use super::state::ViewerState;
use std::sync::Arc;
use std::time::Duration;
use web_time::Instant;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::window::{Window, WindowId};

/// How the viewer runs, on any host.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ViewerOptions {
    /// Exit after this many frames (with a screenshot, for CI under Xvfb), presenting without vsync and
    /// without egui's animations, so that the last frame does not depend on how fast the frames before it came.
    pub exit_after_frames: Option<u64>,
    /// MSAA samples for the 3D scene (1 or 4); `None` picks 4 on a GPU and 1 on a software rasteriser.
    pub msaa: Option<u32>,
}

struct Running {
    window: Arc<Window>,
    gpu: Gpu,
    egui_state: egui_winit::State,
}

/// A frame's CPU side (see [`App::prepare`]).
struct PreparedFrame {
    output: egui::FullOutput,
    scene: mecanum_scene::scene::FrameScene,
    /// The central area the UI left for the scene, egui points.
    scene_rect: Option<egui::Rect>,
    /// Time it took.
    cpu: Duration,
}

/// The viewer on host `H`.
pub struct App<H: Host> {
    /// The viewer's state.
    pub state: ViewerState,
    /// The platform.
    pub host: H,
    options: ViewerOptions,
    running: Option<Running>,
    /// The window made, while its adapter is being asked for.
    window: Option<Arc<Window>>,
    error: Option<ViewerError>,
    pacing: Pacing,
    /// `MECANUM_FRAME_TIMING` was set: finish and time each GPU phase, print a line per frame.
    frame_timing: bool,
    /// The next frame's CPU side, prepared while the GPU drew the last one.
    pending: Option<PreparedFrame>,
    /// egui took an input event since the last [`App::prepare`] (the pending frame has not seen it).
    input_since_prepare: bool,
    egui_ctx: egui::Context,
}

impl<H: Host> App<H> {
    /// The viewer of `state` on `host`.
    pub fn new(state: ViewerState, host: H, options: ViewerOptions) -> Self {
        let egui_ctx = egui::Context::default();
        super::style::apply_style(&egui_ctx);
        if options.exit_after_frames.is_some() {
            // An animation (the panel's scroll bar sliding in over its first frames, say) advances with the
            // clock, so a counted frame would catch it further along on a slower machine.
            egui_ctx.all_styles_mut(|style| style.animation_time = 0.0);
        }
        Self {
            state,
            host,
            options,
            running: None,
            window: None,
            error: None,
            pacing: Pacing::default(),
            frame_timing: std::env::var_os("MECANUM_FRAME_TIMING").is_some(),
            pending: None,
            input_since_prepare: false,
            egui_ctx,
        }
    }

    /// How the run went: the error that ended it, or its frame count and frame times.
    ///
    /// # Errors
    /// The error that ended the viewer.
    pub fn finish(self) -> Result<ViewerSummary, ViewerError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.pacing.summary()),
        }
    }

    /// Frames follow one another: the simulation runs, or a timed run counts frames.
    fn continuous(&self) -> bool {
        self.options.exit_after_frames.is_some() || self.state.running()
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewerError) {
        self.host.fatal(&error);
        self.error = Some(error);
        event_loop.exit();
    }

    fn create_window(&self, event_loop: &ActiveEventLoop) -> Result<Arc<Window>, ViewerError> {
        let attributes = self.host.window_attributes(
            Window::default_attributes().with_title("mecanum-mrac — MRAC on a slope"),
        );
        Ok(Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::Window(winit_reason(&e)))?,
        ))
    }

    /// Takes the host's adapter once it answered.
    fn adopt(&mut self, window: Arc<Window>, answer: GpuAnswer) -> Result<(), ViewerError> {
        let (ctx, surface) = answer?;
        let setup = GpuSetup {
            msaa: self.options.msaa,
            no_vsync: self.options.exit_after_frames.is_some(),
            scene_format: self.host.scene_format(&ctx),
            backdrop: super::style::backdrop(&self.egui_ctx),
        };
        let gpu = Gpu::new(&window, ctx, surface, setup)?;
        self.host.started(&gpu.ctx);
        let egui_state = egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.ctx.device.limits().max_texture_dimension_2d as usize),
        );
        window.request_redraw();
        self.running = Some(Running {
            window,
            gpu,
            egui_state,
        });
        Ok(())
    }

    /// The host's answer for the window waiting for its adapter, once it came.
    fn poll_gpu(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() || self.error.is_some() || self.window.is_none() {
            return;
        }
        let Some(answer) = self.host.poll_gpu() else {
            return;
        };
        let Some(window) = self.window.take() else {
            return;
        };
        if let Err(e) = self.adopt(window, answer) {
            self.fail(event_loop, e);
        }
    }

    /// The CPU side of a frame: the simulation advanced by the wall time since the last one, egui's UI run on
    /// the input gathered since, the actions carried out (by the host where only it can), the 3D scene built.
    fn prepare(&mut self) -> Option<PreparedFrame> {
        let started = Instant::now();
        let wall_dt = self.pacing.wall_dt_s();
        let running = self.running.as_mut()?;
        self.input_since_prepare = false;
        // Simulate up to 8 ms per frame so drawing never waits on the simulation.
        self.state.advance(wall_dt, Duration::from_millis(8));
        let mut input = running.egui_state.take_egui_input(&running.window);
        let size_px = running.gpu.size_px();
        if let Some(native) = self.host.pixels_per_point(size_px)
            && native > 0.0
        {
            let ppp = native * self.egui_ctx.zoom_factor();
            input.screen_rect = Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size_px[0] as f32, size_px[1] as f32) / ppp,
            ));
            input
                .viewports
                .entry(egui::ViewportId::ROOT)
                .or_default()
                .native_pixels_per_point = Some(native);
        }
        let state = &mut self.state;
        let mut actions = Vec::new();
        self.host.before_ui(&self.egui_ctx);
        let mut output = self.egui_ctx.run_ui(input, |ui| actions = state.ui(ui));
        self.host.after_ui(&output.platform_output);
        // What the host answered since (a scenario file picked), after the UI's own.
        actions.extend(self.host.take_actions(&mut self.state));
        for action in actions {
            if let Some(request) = self.state.apply(action) {
                self.host.carry_out(request, &mut self.state);
            }
        }
        self.host.publish(&self.state);
        running
            .egui_state
            .handle_platform_output(&running.window, std::mem::take(&mut output.platform_output));
        self.pacing.repaint_after(
            output
                .viewport_output
                .get(&egui::ViewportId::ROOT)
                .map(|v| v.repaint_delay),
        );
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
            .is_none_or(|r| r.gpu.size_px().contains(&0))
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
        let size_px = gpu.size_px();
        let ppp = output.pixels_per_point;
        let scene_px = scene_rect.and_then(|rect| scene_pixels(rect, ppp, size_px));
        let Some(frame) = gpu.acquire() else {
            gpu.compositor.update_textures(&mut output.textures_delta);
            return;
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
        let stats =
            match gpu
                .compositor
                .record(&mut encoder, &self.egui_ctx, size_px, scene_px, scene, ui)
            {
                Ok(stats) => stats,
                Err(e) => {
                    self.fail(event_loop, e.into());
                    return;
                }
            };
        let t_record = started.elapsed();
        // MECANUM_FRAME_TIMING: finish the window image on the GPU before presenting, to time each separately
        // (and prepare no frame ahead, so each line is one whole frame).
        let timing = self.frame_timing;
        let mut t_gpu = t_record;
        if timing {
            let device = &gpu.ctx.device;
            gpu.ctx.queue.submit([std::mem::replace(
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
        gpu.ctx.queue.submit([encoder.finish()]);
        if timing {
            let _ = gpu.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        }
        let t_submit = started.elapsed();
        let last = self
            .options
            .exit_after_frames
            .is_some_and(|n| self.pacing.frames + 1 >= n);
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
            self.fail(event_loop, ViewerError::Device(error));
            return;
        }
        self.pacing.presented();
        if timing {
            let ms = |d: Duration| d.as_secs_f64() * 1e3;
            let total = started.elapsed();
            log::info!(
                "frame timing (ms): sim+ui+scene build {:.2} acquire+record {:.2} | GPU scene+ui {:.2} | to surface \
                 {:.2} | present {:.2} | total {:.2} | repainted {:.0}% in {} regions, {} ui triangles{}",
                ms(cpu),
                ms(t_record.saturating_sub(cpu)),
                ms(t_gpu - t_record),
                ms(t_submit - t_gpu),
                ms(total - t_next),
                ms(total),
                100.0 * stats.repainted_px as f64 / stats.window_px.max(1) as f64,
                stats.regions,
                stats.ui_triangles,
                if stats.full { " (full)" } else { "" },
            );
        }
        let presented = Presented {
            gpu,
            state: &mut self.state,
            frame_times: &self.pacing.frame_times,
            last,
        };
        if let Err(e) = self.host.presented(presented) {
            self.fail(event_loop, e);
            return;
        }
        if last {
            self.host.closing(&mut self.state);
            event_loop.exit();
        }
    }
}

impl<H: Host> ApplicationHandler for App<H> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() || self.window.is_some() || self.error.is_some() {
            return;
        }
        let window = match self.create_window(event_loop) {
            Ok(window) => window,
            Err(e) => return self.fail(event_loop, e),
        };
        match self.host.request_gpu(&window) {
            Some(answer) => {
                if let Err(e) = self.adopt(window, answer) {
                    self.fail(event_loop, e);
                }
            }
            None => self.window = Some(window),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        self.poll_gpu(event_loop);
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let response = running.egui_state.on_window_event(&running.window, &event);
        match event {
            WindowEvent::CloseRequested => {
                self.host.closing(&mut self.state);
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                log::debug!("resized to {}x{} px", size.width, size.height);
                // The pending frame was laid out for the old size.
                self.input_since_prepare = true;
                running.gpu.resize(size.width, size.height);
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
    /// Sleeping wakes every [`super::pacing::IDLE_POLL`] to ask the host for a reason to stop.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(e) = self.host.stop_reason() {
            self.host.closing(&mut self.state);
            self.error = Some(e);
            event_loop.exit();
            return;
        }
        self.poll_gpu(event_loop);
        let continuous = self.continuous();
        let Some(running) = &self.running else {
            return;
        };
        match self.pacing.wait(continuous) {
            Wait::Now => {
                running.window.request_redraw();
                event_loop.set_control_flow(if self.host.paces_frames() {
                    ControlFlow::Wait
                } else {
                    ControlFlow::Poll
                });
            }
            Wait::Until(at) => event_loop.set_control_flow(ControlFlow::WaitUntil(at)),
        }
    }
}
