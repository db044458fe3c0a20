//! The browser's [`Host`]: the canvas the viewer draws in, the adapter it asks for (WebGPU, then WebGL2), the
//! messages it shows in the page, downloads, the file picker, links and the status it publishes.

use super::dom;
use super::status;
use crate::error::ViewerError;
use crate::features::files::FilesAction;
use crate::features::{Action, HostAction};
use crate::gpu::{Gpu, SceneFormat};
use crate::host::{GpuAnswer, Host, Presented};
use crate::notices::Kind;
use crate::session::Session;
use crate::state::ViewerState;
use mecanum_render::context::GpuContext;
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use winit::window::{Window, WindowAttributes};

/// A `backend=` value that is none of the three.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("link: backend={0}: expected webgpu, webgl2 or auto")]
pub struct BackendError(pub String);

/// Which graphics API the page asks the browser for (`backend=` in the link).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendPreference {
    /// WebGPU where the browser has it, WebGL2 otherwise.
    #[default]
    Auto,
    /// WebGPU only.
    WebGpu,
    /// WebGL2 only.
    WebGl2,
}

impl BackendPreference {
    /// Reads `backend=`'s value.
    ///
    /// # Errors
    /// [`BackendError`], naming the value and the valid ones.
    pub fn parse(text: &str) -> Result<Self, BackendError> {
        match text {
            "auto" => Ok(Self::Auto),
            "webgpu" => Ok(Self::WebGpu),
            "webgl2" => Ok(Self::WebGl2),
            other => Err(BackendError(other.to_string())),
        }
    }

    /// The APIs to try, in order. The build without the `webgl` feature (the one `index.html` loads where
    /// the browser offers WebGPU) has no WebGL2 to try.
    fn candidates(self) -> &'static [wgpu::Backends] {
        match self {
            Self::Auto if cfg!(feature = "webgl") => {
                &[wgpu::Backends::BROWSER_WEBGPU, wgpu::Backends::GL]
            }
            Self::Auto | Self::WebGpu => &[wgpu::Backends::BROWSER_WEBGPU],
            Self::WebGl2 if cfg!(feature = "webgl") => &[wgpu::Backends::GL],
            Self::WebGl2 => &[],
        }
    }
}

/// What the viewer shares with the page's callbacks (the adapter request, the file picker, readbacks).
#[derive(Default)]
pub struct WebHost {
    backend: BackendPreference,
    requested: bool,
    gpu: Rc<RefCell<Option<GpuAnswer>>>,
    /// The UI asked for a screenshot of the next frame drawn.
    screenshot_requested: bool,
    inbox: Rc<RefCell<Vec<Action>>>,
    // Shared with wgpu's map callback, which must be Send.
    note: Arc<Mutex<Note>>,
    screenshot_in_flight: Arc<AtomicBool>,
    presented: u64,
    /// The link's `run=`, fetched once the viewer runs.
    run_url: Option<String>,
    /// The canvas's window, woken when a callback leaves an action (a paused page draws only on input).
    window: Option<Arc<Window>>,
    /// The recording opened from a URL: that URL and the link query of its settings, so that "Copy link"
    /// gives `run=URL` while those settings are shown.
    run_link: Rc<RefCell<Option<(String, Option<String>)>>>,
}

/// Most bytes of a recording the page fetches: what every reader accepts (`recording::limits`).
const RUN_LIMIT_BYTES: u32 = mecanum_core::recording::limits::FILE_LIMIT_BYTES as u32;

/// The link query of a scenario's settings as they are (`None` where a link cannot name them).
fn settings_query(
    scenario: &mecanum_core::scenario::Scenario,
    plant: &mecanum_core::sim::PlantParams,
    controller: &mecanum_core::sim::ControllerConfig,
) -> Option<String> {
    crate::link::link_query(&scenario.slug, &scenario.edited_file(plant, controller)).ok()
}

/// Why a recording cannot be shown: the page could not get it, or its bytes are not a recording.
#[derive(Debug, thiserror::Error)]
enum RunError {
    /// Fetching or picking failed.
    #[error(transparent)]
    Page(#[from] dom::DomError),
    /// The bytes came, and are not a recording this viewer reads.
    #[error("{name}: {}", mecanum_core::error_text(.reason))]
    Read {
        /// The file's name.
        name: String,
        /// Why.
        reason: mecanum_core::recording::read::McapError,
    },
}

/// A recording's bytes as the action that shows it, or why they cannot be shown.
fn run_action(name: String, bytes: &[u8], compare: bool) -> Result<Action, RunError> {
    match mecanum_core::recording::read::parse(bytes) {
        Ok(run) => Ok(FilesAction::ShowRun {
            run: Box::new(run),
            name,
            compare,
        }
        .into()),
        Err(reason) => Err(RunError::Read { name, reason }),
    }
}

impl WebHost {
    /// A page asking for `backend`, opening the recording at `run_url` (the link's `run=`) once it runs.
    pub fn new(backend: BackendPreference, run_url: Option<String>) -> Self {
        Self {
            backend,
            run_url,
            ..Self::default()
        }
    }

    /// Fetches the link's recording and shows it; the page says why where it cannot.
    fn fetch_run(&mut self) {
        let Some(url) = self.run_url.take() else {
            return;
        };
        let (inbox, note, run_link) =
            (self.inbox.clone(), self.note.clone(), self.run_link.clone());
        let window = self.window.clone();
        *note_slot(&note) = Some((Kind::Done, format!("fetching {url}…")));
        wasm_bindgen_futures::spawn_local(async move {
            let name = url.rsplit('/').next().unwrap_or(&url).to_string();
            let opened = dom::fetch_bytes(&url, RUN_LIMIT_BYTES)
                .await
                .map_err(RunError::from)
                .and_then(|bytes| run_action(name, &bytes, false));
            match opened {
                Ok(action) => {
                    if let Action::Feature(crate::features::FeatureAction::Files(
                        FilesAction::ShowRun { run, .. },
                    )) = &action
                    {
                        let query = settings_query(
                            &run.scenario,
                            &run.scenario.config.plant,
                            &run.scenario.config.controller,
                        );
                        *run_link.borrow_mut() = Some((url, query));
                    }
                    inbox.borrow_mut().push(action);
                }
                Err(e) => {
                    let text = e.to_string();
                    super::show_error(&text, false);
                    *note_slot(&note) = Some((Kind::Refused, text));
                }
            }
            wake(window.as_ref());
        });
    }

    /// Opens the browser's file picker for a recording; it comes back as [`FilesAction::ShowRun`].
    fn pick_run_file(&mut self, compare: bool) {
        let (inbox, note, run_link) =
            (self.inbox.clone(), self.note.clone(), self.run_link.clone());
        let window = self.window.clone();
        if let Err(e) = dom::pick_file(".mcap", move |picked| {
            match picked
                .map_err(RunError::from)
                .and_then(|(name, bytes)| run_action(name, &bytes, compare))
            {
                Ok(action) => {
                    // A file from this computer has no URL to link to.
                    *run_link.borrow_mut() = None;
                    inbox.borrow_mut().push(action);
                }
                Err(e) => *note_slot(&note) = Some((Kind::Refused, e.to_string())),
            }
            wake(window.as_ref());
        }) {
            *note_slot(&self.note) = Some((Kind::Refused, e.to_string()));
        }
    }

    /// The viewer runs on `ctx`: the page's loading message goes and the status names the backend.
    fn show_started(&mut self, ctx: &GpuContext) {
        let backend = match ctx.adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu",
            _ => "webgl2",
        };
        let info = ctx.adapter.get_info();
        log::info!(
            "drawing with {} ({backend}; {:?}, vendor {:#x}, driver {:?})",
            ctx.adapter_description(),
            info.device_type,
            info.vendor,
            info.driver
        );
        status::update(|s| s.backend = backend.to_string());
        dom::set_loading(None);
    }

    /// The viewer cannot run: the page says why, and what would work.
    fn show_fatal(&mut self, error: &ViewerError) {
        let mut text = mecanum_core::error_text(error);
        if matches!(
            error,
            ViewerError::NoAdapterTried { .. }
                | ViewerError::NoAdapter(_)
                | ViewerError::NoSurface(_)
        ) {
            text.push_str(NO_ADAPTER_HELP);
            if self.backend != BackendPreference::Auto {
                text.push_str(" This link asks for one API only (backend=); without it the page tries WebGPU, then WebGL2.");
            }
        }
        dom::set_loading(None);
        super::show_error(&text, true);
    }

    /// Opens the browser's file picker for a scenario; the file's text comes back as [`Action::LoadText`].
    fn pick_scenario_file(&mut self) {
        let inbox = self.inbox.clone();
        let note = self.note.clone();
        let window = self.window.clone();
        if let Err(e) = dom::pick_text_file(".toml,text/plain", move |picked| {
            match picked {
                Ok((name, text)) => inbox
                    .borrow_mut()
                    .push(FilesAction::LoadText { name, text }.into()),
                Err(e) => *note_slot(&note) = Some((Kind::Refused, e.to_string())),
            }
            wake(window.as_ref());
        }) {
            *note_slot(&self.note) = Some((Kind::Refused, e.to_string()));
        }
    }

    /// The current settings as a scenario file, downloaded under `path`'s file name.
    fn download_scenario(&mut self, session: &mut Session, path: &std::path::Path) {
        let name = path.file_name().map_or_else(
            || "scenario.toml".to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        match session.current_toml() {
            Ok(text) => match dom::download(&name, "application/toml", text.as_bytes()) {
                Ok(()) => session.done(format!("downloaded {name}")),
                Err(e) => session.refused(e.to_string()),
            },
            Err(e) => session.refused(format!("cannot write the settings as TOML: {e}")),
        }
    }

    /// A link to the current settings (to the recording opened from a URL, while its settings are shown):
    /// put on the clipboard and into the address bar, and said.
    fn copy_link(&mut self, session: &mut Session) {
        let edited = session
            .scenario
            .edited_file(session.sim.model().params(), session.sim.controller());
        let query = crate::link::link_query(&session.scenario.slug, &edited);
        let run = self
            .run_link
            .borrow()
            .clone()
            .filter(|(_, shown)| *shown == query.clone().ok());
        let query = match run {
            Some((url, _)) => Ok(crate::link::run_query(&url)),
            None => query,
        };
        match query {
            Ok(query) => match dom::share_link(&query) {
                Ok(url) => session.done(format!("link copied: {url}")),
                Err(e) => session.refused(e.to_string()),
            },
            Err(e) => session.refused(e.to_string()),
        }
    }

    /// Reads the window image back and downloads it as a PNG named `name` (one at a time: the readback
    /// buffer is the window image's).
    fn download_window(&mut self, gpu: &Gpu, name: String) {
        if self.screenshot_in_flight.load(Ordering::Relaxed) {
            return;
        }
        let Some(image) = gpu.compositor.window_image() else {
            *note_slot(&self.note) = Some((Kind::Refused, ViewerError::NothingDrawn.to_string()));
            return;
        };
        let (w, h) = image.size();
        self.screenshot_in_flight.store(true, Ordering::Relaxed);
        let (busy, note) = (self.screenshot_in_flight.clone(), self.note.clone());
        image.read_rgb_then(&gpu.ctx, move |rgb| {
            busy.store(false, Ordering::Relaxed);
            let saved = rgb
                .map_err(|e| mecanum_core::error_text(&e))
                .and_then(|rgb: Vec<u8>| {
                    mecanum_io::output::png::encode_rgb(&rgb, w, h)
                        .map_err(|e| mecanum_core::error_text(&e))
                })
                .and_then(|png: Vec<u8>| {
                    dom::download(&name, "image/png", &png).map_err(|e| e.to_string())
                });
            *note_slot(&note) = Some(match saved {
                Ok(()) => (Kind::Done, format!("downloaded {name}")),
                Err(e) => (Kind::Refused, e),
            });
        });
    }

    /// The status `window.mecanumStatus()` returns, from this frame's state.
    fn publish_status(&mut self, state: &ViewerState) {
        let sim = &state.session.sim;
        let snapshot = sim.snapshot();
        status::update(|s| {
            s.t_s = sim.time_s();
            s.slope_rad = sim.model().params().slope_rad;
            s.theta_hat = snapshot.theta_hat.iter().copied().collect();
            s.scenario = state.session.scenario.slug.clone();
            s.status_line = state.session.notices.text().to_string();
            s.playing = state.running();
            s.robot_px = state.robot_point().map(|p| [p.x, p.y]);
            s.scene_px = state
                .scene_view
                .rect
                .map(|r| [r.min.x, r.min.y, r.max.x, r.max.y]);
            s.camera_azimuth_rad = state.camera.azimuth_rad();
            s.drawer_open = state.panes.drawer_open;
        });
    }

    /// A frame was presented; `frame_times` are the intervals between presents so far.
    fn count_presented(&mut self, frame_times: &[std::time::Duration]) {
        self.presented += 1;
        let frames = self.presented;
        let first = (frames == 1).then(dom::now_ms);
        // The median of the last 120 intervals.
        let recent = &frame_times[frame_times.len().saturating_sub(120)..];
        let mut ms: Vec<f64> = recent.iter().map(|d| d.as_secs_f64() * 1e3).collect();
        ms.sort_by(f64::total_cmp);
        let median = ms.get(ms.len() / 2).copied();
        status::update(|s| {
            s.frames = frames;
            if let Some(t) = first {
                s.first_frame_ms = Some(t);
            }
            s.frame_ms_median = median;
        });
    }
}

/// Asks for a frame, so that the viewer takes what a callback left.
fn wake(window: Option<&Arc<Window>>) {
    if let Some(window) = window {
        window.request_redraw();
    }
}

/// What a callback left to say: its kind and text.
type Note = Option<(Kind, String)>;

fn note_slot(note: &Mutex<Note>) -> std::sync::MutexGuard<'_, Note> {
    note.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// What the page adds under "no adapter".
const NO_ADAPTER_HELP: &str = "\n\nThis viewer needs WebGPU or WebGL2 with hardware acceleration on. It \
    works in current Chrome, Edge, Firefox and Safari (WebGPU in Chrome and Edge 113 or newer, WebGL2 \
    everywhere else). If graphics acceleration is switched off (chrome://settings/system, about:support), \
    switch it on; headless Chromium needs --use-angle=swiftshader --enable-unsafe-swiftshader for WebGL2, and \
    --enable-unsafe-webgpu --enable-features=Vulkan --use-vulkan=swiftshader as well for WebGPU. Without a browser, `mecanum-mrac render` \
    draws the same frames on the command line.";

/// The first of `backend`'s candidates that gives an adapter able to draw into `window`'s canvas. A canvas
/// takes one kind of context for good, so WebGPU's adapter is asked for before the canvas is touched.
async fn adapter_for(
    window: &Arc<Window>,
    backend: BackendPreference,
) -> Result<(GpuContext, wgpu::Surface<'static>), ViewerError> {
    let mut tried = Vec::new();
    if backend.candidates().is_empty() {
        tried.push(
            "WebGL2: not in this build (index.html loads the one with WebGL2 for backend=webgl2)"
                .to_string(),
        );
    }
    for &backends in backend.candidates() {
        let name = if backends == wgpu::Backends::BROWSER_WEBGPU {
            "WebGPU"
        } else {
            "WebGL2"
        };
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        // wgpu's check asks the browser for an adapter, without the canvas.
        if backends == wgpu::Backends::BROWSER_WEBGPU
            && !wgpu::util::is_browser_webgpu_supported().await
        {
            tried.push(format!("{name}: the browser offers no adapter"));
            continue;
        }
        let surface = match instance.create_surface(window.clone()) {
            Ok(surface) => surface,
            Err(e) => {
                tried.push(format!("{name}: {e}"));
                continue;
            }
        };
        match GpuContext::request(instance, Some(&surface)).await {
            Ok(Some(ctx)) => return Ok((ctx, surface)),
            Ok(None) => tried.push(format!("{name}: no adapter")),
            Err(e) => tried.push(format!("{name}: {}", mecanum_core::error_text(&e))),
        }
    }
    Err(ViewerError::NoAdapterTried {
        tried: tried.join("; "),
    })
}

impl Host for WebHost {
    /// The page's canvas, leaving the browser its shortcuts.
    fn window_attributes(&self, attributes: WindowAttributes) -> WindowAttributes {
        use winit::platform::web::WindowAttributesExtWebSys;
        attributes
            .with_canvas(dom::canvas())
            // The page keeps Ctrl+R, Ctrl+L, F5, F12 and the rest: index.html takes only the viewer's own
            // unmodified keys from the browser, and the context menu over the canvas.
            .with_prevent_default(false)
            .with_focusable(true)
    }

    /// Asks the browser for an adapter that can draw into `window`'s canvas; the answer comes later.
    fn request_gpu(&mut self, window: &Arc<Window>) -> Option<GpuAnswer> {
        if std::mem::replace(&mut self.requested, true) {
            return None;
        }
        let slot = self.gpu.clone();
        let backend = self.backend;
        self.window = Some(window.clone());
        let window = window.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let answer = adapter_for(&window, backend).await;
            window.request_redraw();
            *slot.borrow_mut() = Some(answer);
        });
        None
    }

    fn poll_gpu(&mut self) -> Option<GpuAnswer> {
        self.gpu.borrow_mut().take()
    }

    /// The browser's animation frames pace the page: polling winit's loop here schedules and aborts a task
    /// per turn, which took half of the page's main thread (docs/PERFORMANCE.md).
    fn paces_frames(&self) -> bool {
        true
    }

    /// WebGL2 copies only between textures of the same encoding: the scene is drawn in the surface's format.
    fn scene_format(&self, ctx: &GpuContext) -> SceneFormat {
        if ctx.adapter.get_info().backend == wgpu::Backend::Gl {
            SceneFormat::SurfaceFormat
        } else {
            SceneFormat::SrgbTwin
        }
    }

    fn started(&mut self, ctx: &GpuContext) {
        self.show_started(ctx);
        self.fetch_run();
    }

    fn fatal(&mut self, error: &ViewerError) {
        self.show_fatal(error);
    }

    /// The canvas's backing store per CSS pixel. `devicePixelRatio` is not enough: headless Chromium's phone
    /// emulation reports 3 while the backing store (from `devicePixelContentBoxSize`) stays at CSS size, and
    /// egui would then lay out a third of the page's width.
    fn pixels_per_point(&self, size_px: [u32; 2]) -> Option<f32> {
        let canvas = dom::canvas()?;
        let css_width = canvas.client_width() as f32;
        (css_width > 0.0 && size_px[0] > 0).then(|| size_px[0] as f32 / css_width)
    }

    /// egui describes its widgets once a script asked for them.
    fn before_ui(&mut self, ctx: &egui::Context) {
        if status::widgets_wanted() {
            ctx.enable_accesskit();
        }
    }

    /// The widgets egui described.
    fn after_ui(&mut self, output: &egui::PlatformOutput) {
        if let Some(update) = &output.accesskit_update {
            status::set_widgets(update);
        }
    }

    fn carry_out(&mut self, action: HostAction, state: &mut ViewerState) {
        match action {
            HostAction::PickScenarioFile => self.pick_scenario_file(),
            HostAction::CopyLink => self.copy_link(&mut state.session),
            HostAction::Save(path) => self.download_scenario(&mut state.session, &path),
            HostAction::Screenshot => self.screenshot_requested = true,
            HostAction::Record(_) => {
                state.session.refused(
                    "recording a video needs the desktop viewer (it pipes frames to ffmpeg); \
                     Screenshot works here",
                );
            }
            HostAction::PickRunFile { compare } => self.pick_run_file(compare),
            // A page opens files through its picker, not by path.
            HostAction::OpenRun { .. } => {
                state
                    .session
                    .refused("a page opens a recording with Open run… or a run= link, not by path");
            }
        }
    }

    /// A picked scenario file, and what a callback left to say.
    fn take_actions(&mut self, state: &mut ViewerState) -> Vec<Action> {
        if let Some((kind, text)) = note_slot(&self.note).take() {
            state.session.say(kind, text);
        }
        std::mem::take(&mut *self.inbox.borrow_mut())
    }

    fn publish(&mut self, state: &ViewerState) {
        self.publish_status(state);
    }

    fn presented(&mut self, frame: Presented<'_>) -> Result<(), ViewerError> {
        self.count_presented(frame.frame_times);
        if std::mem::take(&mut self.screenshot_requested) {
            let name = format!("mecanum-mrac-t{:.3}s.png", frame.state.session.sim.time_s());
            self.download_window(frame.gpu, name);
        }
        Ok(())
    }
}
