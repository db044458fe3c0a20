//! The viewer on the desktop: a winit window of a given size, an adapter asked for at once, files by path,
//! screenshots written as PNG, the window recorded through ffmpeg, and Ctrl-C, SIGTERM and SIGHUP ending it
//! cleanly. The viewer's core (`crate`) is the browser's too; this is the desktop's side of it.
//!
//! - [`host`]: [`host::NativeHost`], the desktop's [`crate::host::Host`].
//! - [`recording`]: the window as a video.

pub mod host;
pub mod recording;

use crate::app::{App, ViewerOptions};
use crate::error::{ViewerError, winit_reason};
use crate::pacing::ViewerSummary;
use crate::state::ViewerState;
use mecanum_render::context::BackendChoice;
use std::path::PathBuf;
use winit::event_loop::EventLoop;

/// How the desktop viewer is started.
#[derive(Debug, Clone, Default)]
pub struct NativeOptions {
    /// The core's options (frames to run, MSAA).
    pub viewer: ViewerOptions,
    /// Write a screenshot of the last frame here (with `exit_after_frames`, for headless checks).
    pub screenshot: Option<PathBuf>,
    /// Graphics backend.
    pub backend: BackendChoice,
    /// Window size in logical pixels.
    pub size: (u32, u32),
}

/// Runs the viewer in a window until it closes (or `exit_after_frames`).
///
/// # Errors
/// [`ViewerError`] when there is no display or no adapter that can present, a signal ends it, or the last
/// frame's screenshot fails.
pub fn run(state: ViewerState, options: NativeOptions) -> Result<ViewerSummary, ViewerError> {
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    let host = host::NativeHost::new(event_loop.owned_display_handle(), &options);
    let mut app = App::new(state, host, options.viewer);
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    app.finish()
}
