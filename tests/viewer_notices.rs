//! What the viewer says without being asked, through egui_kittest by accessible labels: playing pauses at the
//! scenario's end with a notice (continuing is one click; a setting keeps running), and a lost robot gets a
//! notice with Reset and Re-frame, after which the robot is back in view.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use mecanum_mrac::sim::Event;
use mecanum_mrac::viewer::state::ViewerState;

/// The whole window's UI, playing as fast as the frame budget allows, `scenario` with `overrides`.
fn playing(
    scenario: &str,
    overrides: &[&str],
    pause_at_end: bool,
) -> Harness<'static, ViewerState> {
    let mut state = ViewerState::new(common::scenario(scenario, overrides), true).expect("state");
    state.playback.as_fast_as_possible = true;
    state.playback.pause_at_end = pause_at_end;
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, state: &mut ViewerState| {
                mecanum_mrac::viewer::style::apply_style(ui.ctx());
                state.advance(1.0 / 60.0, std::time::Duration::from_millis(200));
                let _ = state.frame_scene();
                for action in state.ui(ui) {
                    state.apply(action);
                }
            },
            state,
        )
}

const ENDED: &str =
    "The scenario ends at 2.00 s: paused there. The world runs on past it if you continue.";

#[test]
fn playing_pauses_at_the_scenarios_end_and_says_so() {
    let mut h = playing("paper-slope", &["sim.duration=2"], true);
    for _ in 0..200 {
        h.step();
        if !h.state().playback.playing {
            break;
        }
    }
    assert!(
        !h.state().playback.playing,
        "still playing at {} s",
        h.state().session.sim.time_s()
    );
    assert!(
        (h.state().session.sim.time_s() - 2.0).abs() < 1e-9,
        "paused at {} s, not at the end",
        h.state().session.sim.time_s()
    );
    h.run();
    h.get_by_label(ENDED);
    h.get_by_label("Continue past the end").click();
    for _ in 0..3 {
        h.step();
    }
    assert!(h.state().session.sim.time_s() > 2.0, "one click continues");
    assert!(
        h.query_by_label(ENDED).is_none(),
        "the notice goes when the run goes on"
    );
}

#[test]
fn the_setting_keeps_running_past_the_end() {
    let mut h = playing("paper-slope", &["sim.duration=1"], false);
    for _ in 0..100 {
        h.step();
        if h.state().session.sim.time_s() > 1.5 {
            break;
        }
    }
    let (playing, t) = (h.state().playback.playing, h.state().session.sim.time_s());
    assert!(playing && t > 1.5, "playing {playing} at {t} s");
    assert!(h.query_by_label(ENDED).is_none());
}

#[test]
fn a_lost_robot_is_said_and_re_frame_brings_it_back_into_view() {
    let mut h = playing("paper-slope", &[], true);
    h.state_mut().playback.playing = false;
    h.run();
    // A push of 2000 N·s along body x: the 20 kg robot leaves at 100 m/s.
    let push = Event {
        impulse_body: Some(nalgebra::Vector3::new(2000.0, 0.0, 0.0)),
        label: "shove".into(),
        ..Event::default()
    };
    h.state_mut().session.fire(&push);
    for _ in 0..400 {
        h.state_mut().session.step().expect("step");
    }
    h.run();
    let notice = h
        .query_all(egui_kittest::kittest::by().label_contains("from where it should be"))
        .count();
    assert_eq!(notice, 1, "the lost robot is said");
    h.get_by_label("Re-frame (F)").click();
    h.run();
    h.run();
    assert!(
        h.state().robot_point().is_some(),
        "after re-framing the robot is in the scene's area"
    );
    h.get_by_label("Reset the run (R)").click();
    h.run();
    assert_eq!(h.state().session.sim.time_s(), 0.0);
    assert!(
        h.query_all(egui_kittest::kittest::by().label_contains("from where it should be"))
            .next()
            .is_none()
    );
}

/// A scenario of `n` pushes, one every 0.1 s, in `dir`.
fn pushes(dir: &std::path::Path, n: usize) -> String {
    let mut text = format!(
        "name = \"{n} pushes\"\n[sim]\nduration = {}.0\n",
        n / 10 + 1
    );
    for i in 0..n {
        text.push_str(&format!(
            "[[events]]\nat = {:.1}\nlabel = \"push {i}\"\nimpulse = [0.1, 0.0, 0.0]\n",
            (i + 1) as f64 * 0.1
        ));
    }
    let path = dir.join("pushes.toml");
    std::fs::write(&path, text).expect("write");
    path.to_str().expect("utf-8").to_string()
}

#[test]
fn a_thousand_events_show_as_their_latest_few_in_the_bar_the_corner_and_the_scene() {
    let d = tempfile::tempdir().expect("dir");
    let scenario = pushes(d.path(), mecanum_mrac::scenario::MAX_EVENTS);
    let mut state = ViewerState::new(common::scenario(&scenario, &[]), false).expect("state");
    state.run_to(50.0).expect("runs");
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, state: &mut ViewerState| {
                mecanum_mrac::viewer::style::apply_style(ui.ctx());
                state.advance(1.0 / 60.0, std::time::Duration::from_millis(200));
                for action in state.ui(ui) {
                    state.apply(action);
                }
            },
            state,
        );
    h.run();
    // The timeline bar: the last three fired, and how many came before.
    let buttons: Vec<String> = h
        .query_all(
            egui_kittest::kittest::by()
                .label_contains(" @ ")
                .predicate(|node| node.role() == egui::accesskit::Role::Button),
        )
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    assert_eq!(
        buttons,
        [
            "push 497 @ 49.80 s",
            "push 498 @ 49.90 s",
            "push 499 @ 50.00 s"
        ]
    );
    assert!(h.query_by_label("497 earlier,").is_some());
    // The corner: the newest three of the 500 that fired while opening.
    let said: Vec<String> = h
        .query_all(egui_kittest::kittest::by().label_contains("event: push"))
        .filter_map(|n| {
            n.accesskit_node()
                .label()
                .or_else(|| n.accesskit_node().value())
        })
        .collect();
    assert_eq!(
        said,
        ["event: push 497", "event: push 498", "event: push 499"],
        "{said:?}"
    );
    // The scene: four named pins (and the push's own arrow label), the pins of the last 50 fired.
    let scene = h.state_mut().frame_scene();
    let named = scene
        .labels
        .iter()
        .filter(|l| l.text.contains(" @ "))
        .count();
    assert!(named <= 4, "{named} named pins");
}
