//! Recorded runs in the viewer, driven through the control panel as a user would (type the path, click
//! "Open run…" or "Compare with run…"): every scrubbed instant shows the recorded sample, Play replays to the
//! end, a compared recording equals `--compare` of the same two settings, and recordings that cannot be
//! shown say why.

mod common;

use common::{bin, ok, read_csv};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use mecanum_mrac::output::csv;
use mecanum_mrac::viewer::features::Action;
use mecanum_mrac::viewer::state::ViewerState;
use std::path::Path;
use std::time::Duration;

fn harness(scenario: &str) -> Harness<'static, ViewerState> {
    common::viewer_harness(
        scenario,
        egui::vec2(340.0, 1400.0),
        common::ViewerPart::Controls,
    )
}

fn simulate(args: &[&str]) {
    ok(bin().arg("simulate").args(args).output().expect("runs"));
}

/// Records 20 s of payload-shift with its second robot into `path`.
fn record_shift_with_second(path: &Path) {
    simulate(
        &[
            SHIFT_20_S,
            &["--compare", "--out", path.to_str().expect("utf-8")],
        ]
        .concat(),
    );
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    read_csv(&std::fs::read_to_string(path).expect("csv")).1
}

/// Types `path` into the panel's "run" field (replacing what it held) and clicks `button`.
fn open(h: &mut Harness<'static, ViewerState>, path: &Path, button: &str) {
    let field = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "run");
    field.focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.key_press(egui::Key::Delete);
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "run")
        .type_text(path.to_str().expect("utf-8"));
    h.run();
    h.get_by_label(button).click();
    h.run();
    h.run();
}

/// The columns a shown moment must equal: all but `info_min`, whose 10 s window the timeline does not keep
/// (a restored moment's window starts empty; the plots keep the values as they were).
const SHOWN: usize = csv::COLUMNS - 1;

/// Asserts that the shown moment at `t_s` is `row` for the robot (and `second_row` for the second robot).
fn assert_shows(state: &mut ViewerState, t_s: f64, row: &[f64], second_row: Option<&[f64]>) {
    state.apply(Action::ScrubTo(Some(t_s)));
    assert!(
        (state.shown_time_s() - t_s).abs() < 1e-9,
        "shows {}",
        state.shown_time_s()
    );
    let shown = csv::row_values(&state.session.sim.snapshot());
    assert_eq!(shown[..SHOWN], row[..SHOWN], "robot at t = {t_s}");
    if let Some(second_row) = second_row {
        let second = state.session.second.as_ref().expect("a second robot");
        let shown = csv::row_values(&second.sim.snapshot());
        assert_eq!(
            shown[..SHOWN],
            second_row[..SHOWN],
            "second robot at t = {t_s}"
        );
    }
}

const SHIFT_20_S: &[&str] = &["-s", "payload-shift", "--set", "sim.duration=20"];

#[test]
fn an_opened_recording_shows_its_samples_at_every_scrubbed_instant_and_plays() {
    let d = tempfile::tempdir().expect("tmp");
    let mcap = d.path().join("shift.mcap");
    record_shift_with_second(&mcap);
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    simulate(
        &[
            SHIFT_20_S,
            &["--compare", "--out", a.to_str().expect("utf-8")],
            &["--compare-out", b.to_str().expect("utf-8")],
        ]
        .concat(),
    );
    let (a, b) = (rows(&a), rows(&b));

    let mut h = harness("paper-slope");
    open(&mut h, &mcap, "Open run…");
    let state = h.state_mut();
    assert!(
        state
            .session
            .notices
            .text()
            .starts_with("opened shift.mcap: 4002 samples at 100 Hz to t = 20 s"),
        "{}",
        state.session.notices.text()
    );
    assert_eq!(state.session.scenario.slug, "payload-shift");
    assert_eq!(state.shown_time_s(), 0.0, "opens at its first moment");
    assert!(state.scrub.is_some() && !state.running(), "paused");
    for k in 0..a.len() {
        assert_shows(state, a[k][0], &a[k], Some(&b[k]));
    }
    // Play replays it to its end and stops there.
    state.apply(Action::ScrubTo(Some(19.5)));
    state.apply(Action::TogglePlay);
    assert!(state.running());
    for _ in 0..40 {
        state.advance(0.1, Duration::from_millis(200));
    }
    assert!(
        (state.shown_time_s() - 20.0).abs() < 1e-9,
        "{}",
        state.shown_time_s()
    );
    assert!(!state.running());
}

#[test]
fn compare_with_run_equals_compare_of_the_same_two_settings() {
    let d = tempfile::tempdir().expect("tmp");
    let (on, off) = (d.path().join("on.mcap"), d.path().join("off.mcap"));
    simulate(&[SHIFT_20_S, &["--out", on.to_str().expect("utf-8")]].concat());
    simulate(
        &[
            SHIFT_20_S,
            &["--set", "controller.adapt=false"],
            &["--out", off.to_str().expect("utf-8")],
        ]
        .concat(),
    );
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    simulate(
        &[
            SHIFT_20_S,
            &["--compare-set", "controller.adapt=false"],
            &["--out", a.to_str().expect("utf-8")],
            &["--compare-out", b.to_str().expect("utf-8")],
        ]
        .concat(),
    );
    let (a, b) = (rows(&a), rows(&b));

    // Two recordings on one timeline: the first opened, the second compared with it.
    let mut h = harness("paper-slope");
    open(&mut h, &on, "Open run…");
    open(&mut h, &off, "Compare with run…");
    let state = h.state_mut();
    assert!(
        state
            .session
            .notices
            .text()
            .starts_with("comparing with off.mcap: 2001 samples to t = 20 s"),
        "{}",
        state.session.notices.text()
    );
    assert_eq!(
        state.session.second.as_ref().expect("second").label,
        "off.mcap"
    );
    for k in 0..a.len() {
        assert_shows(state, a[k][0], &a[k], Some(&b[k]));
    }

    // The live run, past the payload shift at 15 s: the comparison starts from the settings before it.
    let mut h = harness("payload-shift");
    h.state_mut().run_to(16.0).expect("runs");
    open(&mut h, &off, "Compare with run…");
    let state = h.state_mut();
    for k in [0, 10, 999, 1501, 2000] {
        assert_shows(state, a[k][0], &a[k], Some(&b[k]));
    }
}

#[test]
fn runs_that_cannot_be_shown_say_why_and_change_nothing() {
    let d = tempfile::tempdir().expect("tmp");
    // A run of the same scenario's name on another reference path (only the name was compared, and the
    // viewer drew x_d = 0.5 t beside 2 + 0.01 t²): refused, naming the field and both values.
    let refx = d.path().join("refx.mcap");
    simulate(&[
        "-s",
        "payload-shift",
        "--set",
        "sim.duration=16",
        "--set",
        "reference.x={poly=[0.0,0.5]}",
        "--out",
        refx.to_str().expect("utf-8"),
    ]);
    let mut h = harness("payload-shift");
    open(&mut h, &refx, "Compare with run…");
    let status = h.state().session.notices.text().to_string();
    assert!(
        status.contains(
            "refx.mcap is a run of `payload-shift` whose reference.x is { poly = [0.0, 0.5] }"
        ) && status
            .contains("it compares only with a run on the same reference path from the same start"),
        "{status}"
    );
    assert!(
        h.state().session.second.is_none() && h.state().session.scenario.slug == "payload-shift"
    );
    let flat = d.path().join("flat.mcap");
    simulate(&[
        "-s",
        "paper-flat",
        "--set",
        "sim.duration=2",
        "--out",
        flat.to_str().expect("utf-8"),
    ]);

    // A CSV whose numbers were edited: refused at the first sample that differs.
    let (csv_path, json) = (d.path().join("run.csv"), d.path().join("run.json"));
    simulate(&[
        "-s",
        "paper-slope",
        "--set",
        "sim.duration=2",
        "--sample-hz",
        "10",
        "--out",
        csv_path.to_str().expect("utf-8"),
        "--metrics",
        json.to_str().expect("utf-8"),
    ]);
    let text = std::fs::read_to_string(&csv_path).expect("csv");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut fields: Vec<String> = lines[8].split(',').map(str::to_string).collect();
    fields[2] = "0.5".into();
    lines[8] = fields.join(",");
    std::fs::write(&csv_path, lines.join("\n") + "\n").expect("write");
    open(&mut h, &csv_path, "Open run…");
    let status = h.state().session.notices.text().to_string();
    assert!(
        status.contains("run.csv does not replay here: at t = 0.7 s its robot's `y` was recorded as 0.5 and simulates to"),
        "{status}"
    );
    assert_eq!(h.state().session.scenario.slug, "payload-shift");

    // Cut short.
    let bytes = std::fs::read(&flat).expect("flat");
    let cut = d.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    open(&mut h, &cut, "Open run…");
    let status = h.state().session.notices.text().to_string();
    assert!(
        status.contains("cut.mcap is damaged or cut short"),
        "{status}"
    );
}

#[test]
fn a_shown_moment_of_a_recording_is_what_render_draws_then() {
    use mecanum_mrac::headless::SceneRunner;
    use mecanum_mrac::render::camera::CameraPreset;
    use mecanum_mrac::render::scene::SceneOptions;
    let d = tempfile::tempdir().expect("tmp");
    let mcap = d.path().join("shift.mcap");
    record_shift_with_second(&mcap);
    let run = mecanum_mrac::recording::open(&mcap).expect("reads");
    let mut state = ViewerState::new(common::scenario("paper-flat", &[]), false).expect("state");
    state.show_run(&run, "shift.mcap", false).expect("replays");
    let scenario = common::scenario("payload-shift", &["sim.duration=20"]);
    let comparison = scenario.comparison(&[]).expect("second robot");
    let mut runner = SceneRunner::new(
        &scenario,
        CameraPreset::Default,
        SceneOptions::default(),
        Some(&comparison),
    )
    .expect("runner");
    for t_s in [2.5, 15.3, 19.99] {
        state.apply(Action::ScrubTo(Some(t_s)));
        let shown = state.frame_scene();
        let snapshot = runner.advance_to(t_s).expect("runs");
        let rendered = runner.scene(&snapshot, None);
        assert_eq!(shown.hud, rendered.hud, "the HUD's numbers at t = {t_s}");
        let texts = |s: &mecanum_mrac::render::scene::FrameScene| {
            let mut t: Vec<String> = s.labels.iter().map(|l| l.text.clone()).collect();
            t.sort();
            t
        };
        assert_eq!(
            texts(&shown),
            texts(&rendered),
            "the scene's labels at t = {t_s}"
        );
    }
}
