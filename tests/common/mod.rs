//! Helpers shared by the integration tests.
#![allow(dead_code)]

use mecanum_mrac::render::context::BackendChoice;
use mecanum_mrac::run::{self, RunSummary, Sampling};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::{ParamError, Snapshot};
use std::process::{Command, Output};

/// The program under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

/// `output`, after asserting that the command succeeded (its stderr in the message otherwise).
pub fn ok(output: Output) -> Output {
    assert!(
        output.status.success(),
        "exit {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// The backends GPU tests run on: `MECANUM_RENDER_BACKENDS` (default `vulkan,gl`). A missing adapter then
/// fails the test rather than skipping it.
pub fn backends() -> Vec<BackendChoice> {
    let list = std::env::var("MECANUM_RENDER_BACKENDS").unwrap_or_else(|_| "vulkan,gl".to_string());
    list.split(',')
        .map(|b| {
            BackendChoice::parse(b.trim())
                .unwrap_or_else(|e| panic!("MECANUM_RENDER_BACKENDS: {e}"))
        })
        .collect()
}

/// Runs `work` on the one thread of this test process that talks to the graphics drivers, and returns what it
/// returned; a panic there fails the calling test with its message. libtest runs tests on threads of one
/// process, and Mesa's software drivers crash now and then (SIGSEGV) when several threads create, use and drop
/// devices at once or exit after using EGL. The viewer drives the GPU from one thread; a test binary whose
/// tests share the GPU does so through this (docs/TESTING.md).
pub fn on_gpu_thread<T: Send + 'static>(work: impl FnOnce() -> T + Send + 'static) -> T {
    use std::sync::OnceLock;
    use std::sync::mpsc;
    type Job = Box<dyn FnOnce() + Send>;
    static GPU_THREAD: OnceLock<mpsc::Sender<Job>> = OnceLock::new();
    let jobs = GPU_THREAD.get_or_init(|| {
        let (sender, receiver) = mpsc::channel::<Job>();
        // Never joined: it lives until the process exits, so no thread that used EGL ever ends.
        std::thread::Builder::new()
            .name("gpu".to_string())
            .spawn(move || receiver.into_iter().for_each(|job| job()))
            .expect("spawn the GPU thread");
        sender
    });
    let (answer, answered) = mpsc::channel();
    jobs.send(Box::new(move || {
        let outcome =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).map_err(|payload| {
                payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic without a message".to_string())
            });
        // The test waits for this answer; it can only be gone if that thread has already failed.
        let _ = answer.send(outcome);
    }))
    .expect("the GPU thread takes work");
    match answered.recv().expect("the GPU thread answers") {
        Ok(value) => value,
        Err(message) => panic!("on the GPU thread: {message}"),
    }
}

/// Loads a built-in scenario with overrides.
pub fn scenario(name: &str, overrides: &[&str]) -> Scenario {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::load(name, &overrides).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Runs a scenario, keeping every sample at `sample_hz`.
pub fn run_collect(scenario: &Scenario, sample_hz: f64) -> (Vec<Snapshot>, RunSummary) {
    let sampling = Sampling::from_hz(sample_hz, scenario.config.dt_s).expect("sampling");
    let mut samples = Vec::new();
    let summary = run::run(scenario, sampling, |s| -> Result<(), ParamError> {
        samples.push(*s);
        Ok(())
    })
    .expect("run");
    (samples, summary)
}

/// A CSV with a header, as (header, rows).
pub fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| {
                    v.parse::<f64>()
                        .unwrap_or_else(|_| panic!("bad number {v}"))
                })
                .collect()
        })
        .collect();
    (header, rows)
}

/// Path of a file under tests/data.
pub fn data_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Which part of the viewer's UI a harness draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewerPart {
    /// The control panel.
    Controls,
    /// The timeline bar.
    Timeline,
    /// The whole window's UI (panels, plots, timeline, the scene's area), as `ViewerState::ui` lays it out.
    Whole,
}

/// An egui_kittest harness on the viewer of `scenario` (paused), `size` points, drawing `part` as the window
/// does: the viewer's style, and the UI's actions carried out after it is drawn; of the desktop host's, saving
/// the settings and opening a recorded run (the others need a window).
pub fn viewer_harness(
    scenario: &str,
    size: egui::Vec2,
    part: ViewerPart,
) -> egui_kittest::Harness<'static, mecanum_mrac::viewer::state::ViewerState> {
    use mecanum_mrac::viewer::state::ViewerState;
    let state = ViewerState::new(self::scenario(scenario, &[]), false).expect("state");
    egui_kittest::Harness::builder()
        .with_size(size)
        .build_ui_state(
            move |ui, state: &mut ViewerState| {
                mecanum_mrac::viewer::style::apply_style(ui.ctx());
                let actions = match part {
                    ViewerPart::Controls => state.controls_ui(ui),
                    ViewerPart::Timeline => state.timeline_ui(ui),
                    ViewerPart::Whole => state.ui(ui),
                };
                for action in actions {
                    use mecanum_mrac::viewer::features::HostAction;
                    match state.apply(action) {
                        Some(HostAction::Save(path)) => {
                            mecanum_mrac::native::host::save_settings(state, &path);
                        }
                        Some(HostAction::OpenRun { path, compare }) => {
                            mecanum_mrac::native::host::open_run(state, &path, compare);
                        }
                        _ => {}
                    }
                }
            },
            state,
        )
}

/// The slider labelled `label` (its value box carries the same label).
pub fn slider<'a>(
    h: &'a egui_kittest::Harness<'static, mecanum_mrac::viewer::state::ViewerState>,
    label: &'a str,
) -> egui_kittest::Node<'a> {
    use egui_kittest::kittest::Queryable;
    h.get_by_role_and_label(egui::accesskit::Role::Slider, label)
}

/// The rectangles of the text labels (`egui::Label`s and other text widgets read as labels, which kittest
/// leaves out unless asked) whose text is `text`.
pub fn label_rects<S>(h: &egui_kittest::Harness<'_, S>, text: &str) -> Vec<egui::Rect> {
    use egui_kittest::kittest::Queryable;
    h.query_all(
        egui_kittest::kittest::by()
            .label(text)
            .role(egui::accesskit::Role::Label)
            .include_labels(),
    )
    .map(|node| node.rect())
    .collect()
}

/// The rectangle of the one text label whose text is `text`; panics naming it when there is not exactly one.
pub fn label_rect<S>(h: &egui_kittest::Harness<'_, S>, text: &str) -> egui::Rect {
    match label_rects(h, text)[..] {
        [rect] => rect,
        ref rects => panic!("not one label \"{text}\" but {}: {rects:?}", rects.len()),
    }
}

/// Starts `cmd` with no input, its output dropped and its stderr kept (for a run the test interrupts).
pub fn spawn(mut cmd: std::process::Command) -> std::process::Child {
    cmd.stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn")
}

/// Sends `signal` (`STOP`, `CONT`, `INT`, `KILL`, …) to `child`.
pub fn signal(child: &std::process::Child, signal: &str) {
    let sent = std::process::Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(sent.success());
}

/// Waits until `path` exists (the run is under way), at most 120 s, failing if `child` ends first.
pub fn wait_for(path: &std::path::Path, child: &mut std::process::Child) {
    let started = std::time::Instant::now();
    while !path.exists() {
        assert!(
            child.try_wait().expect("poll").is_none(),
            "the run ended before {} appeared",
            path.display()
        );
        assert!(
            started.elapsed() < std::time::Duration::from_secs(120),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}
