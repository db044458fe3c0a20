//! Why the viewer could not run, on any host: the window, the adapter, the surface, a frame, a screenshot, a
//! signal the host reports, a run that diverged before the first frame.

/// What winit says went wrong, without the source location it prefixes (`os error at FILE:LINE: `), which
/// names a file on the machine that built this program.
pub fn winit_reason(error: &dyn std::fmt::Display) -> String {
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
    NoAdapter(#[source] mecanum_render::context::ContextError),
    /// Every graphics API the host tried gave no adapter (a browser's WebGPU, then WebGL2).
    #[error("this browser gave the page no graphics adapter (tried {tried})")]
    NoAdapterTried {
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
    Frame(#[from] mecanum_render::offscreen::OffscreenError),
    /// The graphics device reported an error while drawing.
    #[error("the graphics device refused a frame")]
    Device(#[source] wgpu::Error),
    /// A screenshot was asked for before any frame was drawn.
    #[error("no frame has been drawn yet to screenshot")]
    NothingDrawn,
    /// The screenshot could not be encoded.
    #[error(transparent)]
    Png(#[from] mecanum_io::output::png::PngError),
    /// The screenshot file could not be written.
    #[error(transparent)]
    Output(#[from] mecanum_io::output::OutputError),
    /// The host stopped the viewer for a signal (Ctrl-C, SIGTERM, SIGHUP).
    #[error("{message}")]
    Interrupted {
        /// The signal number.
        signal: i32,
        /// What the host says of it.
        message: String,
    },
    /// The simulation diverged before the first frame (`--start-at`).
    #[error("{0}")]
    Diverged(String),
}

impl mecanum_core::exit::Classify for ViewerError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        use mecanum_core::exit::ExitClass;
        match self {
            Self::Output(o) => mecanum_core::exit::Classify::exit_class(o),
            Self::Interrupted { signal, .. } => ExitClass::Signal(*signal),
            Self::Diverged(_) => ExitClass::Diverged,
            _ => ExitClass::Failure,
        }
    }
}
