//! The browser build: the same viewer in a page's canvas (`web/build.sh` builds it, `web/index.html` hosts
//! it). This module is the page's edge: reading the link, the adapter request, the DOM, downloads and the
//! status scripts read; the simulation, renderer and panels are the desktop's.
//!
//! - [`host`]: the browser's `Host`: what the viewer asks of the page (adapter, files, links, messages,
//!   status).
//! - [`dom`]: the web-sys calls behind it.
//! - [`status`]: `window.mecanumStatus()`.

pub mod dom;
pub mod host;
pub mod status;

use crate::app::{App, ViewerOptions};
use crate::error::{ViewerError, winit_reason};
use crate::link;
use crate::platform::Platform;
use crate::state::ViewerState;
use wasm_bindgen::prelude::wasm_bindgen;

/// Shows `text` in the page and lists it in the status's `errors`.
pub fn show_error(text: &str, fatal: bool) {
    log::error!("{text}");
    status::update(|s| s.errors.push(text.to_string()));
    dom::add_message(text, fatal);
}

/// The page's status as a JSON string (see [`status`]); `index.html` puts it at `window.mecanumStatus`.
#[wasm_bindgen(js_name = mecanumStatus)]
pub fn mecanum_status() -> String {
    status::json()
}

/// The panel's widgets as a JSON string (see [`status`]); `index.html` puts it at `window.mecanumWidgets`.
#[wasm_bindgen(js_name = mecanumWidgets)]
pub fn mecanum_widgets() -> String {
    status::widgets_json()
}

/// Starts the viewer from the page's link when the module loads.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!("the viewer stopped: {info}"), true);
    }));
    // A second start (a module loaded twice) keeps the first logger.
    let _ = log::set_logger(&ConsoleLogger).map(|()| log::set_max_level(log::LevelFilter::Info));
    let query = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let request = link::parse_query(&query);
    let (scenario, errors) = link::scenario_from_link(&request);
    let mut errors = errors;
    let backend = match request
        .backend
        .as_deref()
        .map(host::BackendPreference::parse)
    {
        None => host::BackendPreference::Auto,
        Some(Ok(b)) => b,
        Some(Err(e)) => {
            errors.push(e.to_string());
            host::BackendPreference::Auto
        }
    };
    for e in &errors {
        show_error(e, false);
    }
    if request.run.is_some()
        && (request.scenario.is_some() || !request.overrides.is_empty() || request.compare)
    {
        errors.push(
            "link: run= opens the recording with its own scenario; scenario=, set= and compare are left out"
                .to_string(),
        );
    }
    // A recording opens paused at t = 0; until it comes, the page waits paused too.
    let playing = !request.paused && request.run.is_none();
    let mut state = match ViewerState::new(scenario, playing) {
        Ok(state) => state,
        Err(e) => {
            show_error(&mecanum_core::error_text(&e), true);
            return;
        }
    };
    if request.compare || !request.compare_overrides.is_empty() {
        let (settings, refused) = crate::link::compare_settings(&request);
        errors.extend(refused);
        state.apply(crate::features::second_robot::SecondAction::Overrides(settings).into());
    }
    if let Some(first) = errors.first() {
        state.session.refused(first.clone());
    }
    state.platform = Platform::Browser;
    status::update(|s| s.scenario = state.session.scenario.slug.clone());
    if let Err(e) = spawn(state, host::WebHost::new(backend, request.run.clone())) {
        show_error(&mecanum_core::error_text(&e), true);
    }
}

/// Runs the viewer in the page's canvas: returns at once, the browser's event loop runs it.
fn spawn(state: ViewerState, host: host::WebHost) -> Result<(), ViewerError> {
    use winit::platform::web::EventLoopExtWebSys;
    let event_loop = winit::event_loop::EventLoop::new()
        .map_err(|e| ViewerError::NoDisplay(winit_reason(&e)))?;
    event_loop.spawn_app(App::new(state, host, ViewerOptions::default()));
    Ok(())
}

/// `log` into the browser's console.
struct ConsoleLogger;

impl log::Log for ConsoleLogger {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        metadata.level() <= log::Level::Info
    }

    fn log(&self, record: &log::Record<'_>) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let text =
            wasm_bindgen::JsValue::from_str(&format!("{}: {}", record.target(), record.args()));
        match record.level() {
            log::Level::Error => web_sys::console::error_1(&text),
            log::Level::Warn => web_sys::console::warn_1(&text),
            _ => web_sys::console::log_1(&text),
        }
    }

    fn flush(&self) {}
}
