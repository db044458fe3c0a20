//! What differs between the desktop and the browser, as one trait the viewer's core calls and each host
//! implements (`crate::native` and `crate::web`): the window's attributes, asking for an adapter, the actions
//! only a host can carry out (files, downloads, links, screenshots, recording), what it publishes, and when it
//! wants the viewer to stop. The core never names the platform.

use super::error::ViewerError;
use super::features::{Action, HostAction};
use super::gpu::{Gpu, SceneFormat};
use super::state::ViewerState;
use mecanum_render::context::GpuContext;
use std::sync::Arc;
use std::time::Duration;
use winit::window::{Window, WindowAttributes};

/// An adapter and a surface for the window, or why there is none.
pub type GpuAnswer = Result<(GpuContext, wgpu::Surface<'static>), ViewerError>;

/// A frame just presented, for what the host does with it (screenshots, recording, status).
pub struct Presented<'a> {
    /// The GPU side: the window image is read back from its compositor.
    pub gpu: &'a mut Gpu,
    /// The viewer's state (its status line takes the host's messages).
    pub state: &'a mut ViewerState,
    /// The intervals between presents so far.
    pub frame_times: &'a [Duration],
    /// Whether this is the run's last frame (`exit_after_frames`).
    pub last: bool,
}

/// The platform under the viewer.
pub trait Host {
    /// The window's attributes, from the core's (title): a size on the desktop, the page's canvas in a
    /// browser.
    fn window_attributes(&self, attributes: WindowAttributes) -> WindowAttributes;

    /// Asks for an adapter and a surface for `window`: the answer now (desktop), or `None` and later from
    /// [`Host::poll_gpu`] (a browser answers asynchronously).
    fn request_gpu(&mut self, window: &Arc<Window>) -> Option<GpuAnswer>;

    /// The answer to an earlier [`Host::request_gpu`], once it came.
    fn poll_gpu(&mut self) -> Option<GpuAnswer> {
        None
    }

    /// The format the scene is drawn in on `ctx`.
    fn scene_format(&self, _ctx: &GpuContext) -> SceneFormat {
        SceneFormat::SrgbTwin
    }

    /// The viewer runs on `ctx`.
    fn started(&mut self, _ctx: &GpuContext) {}

    /// The viewer cannot run: the host says why, where its user looks.
    fn fatal(&mut self, _error: &ViewerError) {}

    /// Before a frame's UI runs.
    fn before_ui(&mut self, _ctx: &egui::Context) {}

    /// The surface's physical pixels per CSS / logical pixel, when the platform's reported scale factor
    /// cannot be trusted (a page whose canvas backing store does not follow `devicePixelRatio`); `None` keeps
    /// the window's scale factor.
    fn pixels_per_point(&self, _size_px: [u32; 2]) -> Option<f32> {
        None
    }

    /// After it ran, with what egui asks of the platform.
    fn after_ui(&mut self, _output: &egui::PlatformOutput) {}

    /// Carries out what only the host can (files, downloads, links, screenshots, recording); the status line
    /// of `state` takes what the user should read.
    fn carry_out(&mut self, action: HostAction, state: &mut ViewerState);

    /// What the host's callbacks produced since the last frame (a file picked), as actions.
    fn take_actions(&mut self, _state: &mut ViewerState) -> Vec<Action> {
        Vec::new()
    }

    /// The frame's state, for whatever the host shows of it outside the window.
    fn publish(&mut self, _state: &ViewerState) {}

    /// A frame was presented.
    ///
    /// # Errors
    /// A failure that must end the viewer (the last frame's screenshot could not be written).
    fn presented(&mut self, frame: Presented<'_>) -> Result<(), ViewerError>;

    /// A reason to stop now (a signal), checked between frames and while idle.
    fn stop_reason(&mut self) -> Option<ViewerError> {
        None
    }

    /// Whether the platform paces the frames it is asked for (a browser's animation frames): the viewer then
    /// waits between them instead of polling its event loop, which in a page schedules a task per turn.
    fn paces_frames(&self) -> bool {
        false
    }

    /// The viewer is closing: finish what is open (a recording).
    fn closing(&mut self, _state: &mut ViewerState) {}
}
