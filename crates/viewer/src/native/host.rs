//! The desktop's [`Host`]: the window's size, the adapter asked for at once (with the display's handle, so
//! Vulkan and GL present to it), settings saved as files, screenshots as PNG files, recording through ffmpeg,
//! and signals as a reason to stop.

use super::NativeOptions;
use super::recording::Recording;
use crate::error::ViewerError;
use crate::features::HostAction;
use crate::features::files::FilesAction;
use crate::host::{GpuAnswer, Host, Presented};
use crate::notices::Kind;
use crate::state::ViewerState;
use mecanum_render::context::{BackendChoice, GpuContext};
use std::path::PathBuf;
use std::sync::Arc;
use winit::event_loop::OwnedDisplayHandle;
use winit::window::{Window, WindowAttributes};

/// The desktop under the viewer.
pub struct NativeHost {
    display: OwnedDisplayHandle,
    backend: BackendChoice,
    size: (u32, u32),
    /// `--screenshot`: written from the last frame.
    last_screenshot: Option<PathBuf>,
    /// The UI asked for a screenshot of the next frame drawn.
    screenshot_requested: bool,
    /// The UI asked to start (`Some(path)`) or stop (`None`) recording.
    record_to: Option<Option<PathBuf>>,
    recording: Option<Recording>,
}

impl NativeHost {
    /// The host of a window on `display`.
    pub fn new(display: OwnedDisplayHandle, options: &NativeOptions) -> Self {
        Self {
            display,
            backend: options.backend,
            size: options.size,
            last_screenshot: options.screenshot.clone(),
            screenshot_requested: false,
            record_to: None,
            recording: None,
        }
    }

    /// Writes the window image as a PNG at `path`.
    fn screenshot(gpu: &crate::gpu::Gpu, path: &std::path::Path) -> Result<(), ViewerError> {
        let Some(image) = gpu.compositor.window_image() else {
            return Err(ViewerError::NothingDrawn);
        };
        let rgb = image.read_rgb(&gpu.ctx)?;
        let (w, h) = image.size();
        let png = mecanum_io::output::png::encode_rgb(&rgb, w, h)?;
        Ok(mecanum_io::output::atomic::write_bytes_held(
            "--screenshot",
            path,
            &png,
        )?)
    }

    /// Starts, stops or feeds the recording as the UI asked, and says what happened.
    fn record(&mut self, gpu: &crate::gpu::Gpu, state: &mut ViewerState) {
        if let Some(request) = self.record_to.take() {
            let said = match (request, self.recording.take()) {
                (None, Some(recording)) => {
                    let path = recording.path().to_path_buf();
                    match recording.finish() {
                        Ok(frames) => Some(Ok((
                            format!("recorded {frames} frames to {}", full_path(&path)),
                            path,
                        ))),
                        Err(e) => Some(Err(e.to_string())),
                    }
                }
                (Some(path), previous) => {
                    drop(previous);
                    let [w, h] = gpu.size_px();
                    match Recording::start(&path, (w, h)) {
                        Ok(recording) => {
                            self.recording = Some(recording);
                            Some(Ok((format!("recording to {}", full_path(&path)), path)))
                        }
                        Err(e) => Some(Err(e.to_string())),
                    }
                }
                (None, None) => None,
            };
            match said {
                Some(Ok((text, path))) => say_about(state, Kind::Done, text, path),
                Some(Err(text)) => state.session.refused(text),
                None => {}
            }
        }
        if let Some(recording) = &mut self.recording
            && let Err(e) = recording.add(gpu)
        {
            self.recording = None;
            state.session.refused(e.to_string());
        }
        state.features.capture.recording = self.recording.is_some();
    }
}

/// Says `text` of `kind` about the file at `path`.
fn say_about(state: &mut ViewerState, kind: Kind, text: String, path: PathBuf) {
    let t_s = state.session.sim.time_s();
    state.session.notices.say_about(kind, text, Some(path), t_s);
}

/// Writes the current settings as a scenario file at `path` (atomically), and says what happened.
pub fn save_settings(state: &mut ViewerState, path: &std::path::Path) {
    match state.session.current_toml() {
        Ok(text) => {
            match mecanum_io::output::atomic::write_bytes_held("save", path, text.as_bytes()) {
                Ok(()) => say_about(
                    state,
                    Kind::Done,
                    format!("saved {}", full_path(path)),
                    path.to_path_buf(),
                ),
                Err(e) => state.session.refused(e.to_string()),
            }
        }
        Err(e) => state
            .session
            .refused(format!("cannot write the settings as TOML: {e}")),
    }
}

/// Reads the recording (or CSV + JSON) at `path` and shows it (`compare`: as the second robot), or says
/// why it cannot be.
pub fn open_run(state: &mut ViewerState, path: &std::path::Path, compare: bool) {
    if path.as_os_str().is_empty() {
        state.session.refused(
            "run: type the path of a recording (run.mcap), or of a CSV with its JSON beside it, first",
        );
        return;
    }
    match mecanum_core::recording::file::open(path) {
        Ok(run) => {
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            state.apply(
                FilesAction::ShowRun {
                    run: Box::new(run),
                    name,
                    compare,
                }
                .into(),
            );
        }
        Err(e) => state.session.refused(mecanum_core::error_text(&e)),
    }
}

impl Host for NativeHost {
    fn window_attributes(&self, attributes: WindowAttributes) -> WindowAttributes {
        let (w, h) = self.size;
        attributes.with_inner_size(winit::dpi::LogicalSize::new(w, h))
    }

    fn request_gpu(&mut self, window: &Arc<Window>) -> Option<GpuAnswer> {
        let display = self.display.clone();
        let answer = GpuContext::new(self.backend, |backends| wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_with_display_handle(Box::new(display.clone()))
        })
        .map_err(ViewerError::NoAdapter)
        .and_then(|ctx| {
            let surface = ctx
                .instance
                .create_surface(window.clone())
                .map_err(ViewerError::NoSurface)?;
            Ok((ctx, surface))
        });
        Some(answer)
    }

    fn carry_out(&mut self, action: HostAction, state: &mut ViewerState) {
        match action {
            HostAction::Screenshot => self.screenshot_requested = true,
            HostAction::Record(path) => self.record_to = Some(path),
            HostAction::Save(path) => save_settings(state, &path),
            HostAction::OpenRun { path, compare } => open_run(state, &path, compare),
            // The desktop has paths to type and no address bar: the panel offers neither.
            HostAction::PickScenarioFile
            | HostAction::CopyLink
            | HostAction::PickRunFile { .. } => {}
        }
    }

    fn presented(&mut self, frame: Presented<'_>) -> Result<(), ViewerError> {
        let Presented {
            gpu, state, last, ..
        } = frame;
        let shot_path = if last {
            self.last_screenshot.clone()
        } else if std::mem::take(&mut self.screenshot_requested) {
            let unix = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            Some(PathBuf::from(format!(
                "mecanum-mrac-{unix}-t{:.3}s.png",
                state.session.sim.time_s()
            )))
        } else {
            None
        };
        if let Some(path) = shot_path {
            match Self::screenshot(gpu, &path) {
                Ok(()) => {
                    let text = format!("saved {}", full_path(&path));
                    say_about(state, Kind::Done, text, path);
                }
                Err(e) if last => return Err(e),
                Err(e) => state.session.refused(e.to_string()),
            }
        }
        self.record(gpu, state);
        Ok(())
    }

    fn stop_reason(&mut self) -> Option<ViewerError> {
        mecanum_io::interrupt::check()
            .err()
            .map(|i| ViewerError::Interrupted {
                signal: i.signal,
                message: i.to_string(),
            })
    }

    fn closing(&mut self, state: &mut ViewerState) {
        if let Some(recording) = self.recording.take()
            && let Err(e) = recording.finish()
        {
            state.session.refused(e.to_string());
        }
        state.features.capture.recording = false;
    }
}

/// A written file's path as a message gives it: absolute, so that it can be found.
fn full_path(path: &std::path::Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}
