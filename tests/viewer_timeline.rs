//! The viewer's timeline through egui_kittest, found by accessible labels: scrubbing back shows the earlier
//! moment; "continue from here" and then playing gives, bit for bit, the states a fresh run with the same edit
//! at that time gives; and the recording stays within its bound over a long run.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use mecanum_mrac::sim::Simulation;
use mecanum_mrac::viewer::state::ViewerState;
use mecanum_mrac::viewer::timeline::Timeline;

fn harness() -> Harness<'static, ViewerState> {
    common::viewer_harness(
        "paper-slope",
        egui::vec2(1200.0, 120.0),
        common::ViewerPart::Timeline,
    )
}

fn slider<'a>(h: &'a Harness<'static, ViewerState>) -> egui_kittest::Node<'a> {
    common::slider(h, "timeline (s)")
}

#[test]
fn scrubbing_back_shows_the_earlier_moment() {
    let mut h = harness();
    h.state_mut().run_to(3.0).expect("runs");
    h.run();
    slider(&h).set_value_accesskit(1.0);
    h.run();
    assert!(
        (h.state().shown_time_s() - 1.0).abs() < 1e-9,
        "{}",
        h.state().shown_time_s()
    );
    let scene = h.state_mut().frame_scene();
    assert!(
        (scene.hud.t_s - 1.0).abs() < 1e-9,
        "the scene shows t = {}",
        scene.hud.t_s
    );
    let fresh = {
        let mut sim = Simulation::new(common::scenario("paper-slope", &[]).config).expect("sim");
        for _ in 0..1000 {
            sim.step().expect("step");
        }
        sim.snapshot()
    };
    assert_eq!(
        scene.hud.errors,
        [fresh.pose_error.x, fresh.pose_error.y, fresh.pose_error.z],
        "the moment shown is the run's state at 1 s"
    );
    assert!(
        (h.state().session.sim.time_s() - 3.0).abs() < 1e-9,
        "scrubbing does not change the run"
    );
    h.get_by_label("live (End)").click();
    h.run();
    assert!((h.state().shown_time_s() - 3.0).abs() < 1e-9);
}

#[test]
fn continuing_from_a_moment_with_an_edit_equals_a_fresh_run_with_that_edit() {
    let mut h = harness();
    h.state_mut().run_to(3.0).expect("runs");
    h.run();
    slider(&h).set_value_accesskit(1.5);
    h.run();
    h.get_by_label("continue from here").click();
    h.run();
    assert!((h.state().session.sim.time_s() - 1.5).abs() < 1e-9);
    let mut gains = h.state().session.sim.controller().gains.clone();
    gains.k.y = 150.0;
    h.state_mut().session.set_gains(gains.clone());
    for _ in 0..2000 {
        h.state_mut().session.step().expect("step");
    }
    let mut fresh = Simulation::new(common::scenario("paper-slope", &[]).config).expect("sim");
    for _ in 0..1500 {
        fresh.step().expect("step");
    }
    fresh.set_gains(gains).expect("gains");
    for _ in 0..2000 {
        fresh.step().expect("step");
    }
    // Everything but the information window, which restarts empty after a jump (docs/CONTROL.md).
    let without_window =
        |s: mecanum_mrac::sim::Snapshot| mecanum_mrac::sim::Snapshot { info_min: 0.0, ..s };
    assert_eq!(
        without_window(h.state().session.sim.snapshot()),
        without_window(fresh.snapshot()),
        "bit for bit"
    );
    let (first, last) = h.state().session.timeline.span_s().expect("recorded");
    assert!(
        first == 0.0 && (last - 3.5).abs() < 1e-9,
        "{first}..{last}: the old future is gone"
    );
}

#[test]
fn the_recording_stays_within_its_bound() {
    let mut sim = Simulation::new(common::scenario("paper-slope", &[]).config).expect("sim");
    let mut timeline = Timeline::with_capacity(sim.dt_s(), 5000);
    timeline.record(&sim, None);
    for _ in 0..200_000 {
        sim.step().expect("step");
        timeline.record(&sim, None);
    }
    assert_eq!(timeline.len(), 5000, "capped");
    assert!(
        timeline.allocated() <= 5000,
        "room for {} moments",
        timeline.allocated()
    );
    let (first, last) = timeline.span_s().expect("span");
    assert!(
        (last - 200.0).abs() < 1e-9 && (first - 150.01).abs() < 1e-9,
        "{first}..{last}"
    );
    // At 100 Hz: every 10 steps at dt = 1 ms.
    assert!((timeline.time_s(1).expect("t") - timeline.time_s(0).expect("t") - 0.01).abs() < 1e-12);
}

#[test]
fn a_playing_run_stays_live_while_the_timeline_grows() {
    let state = ViewerState::new(common::scenario("paper-slope", &[]), true).expect("state");
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, state: &mut ViewerState| {
                state.advance(1.0 / 60.0, std::time::Duration::from_secs(5));
                for action in state.ui(ui) {
                    state.apply(action);
                }
            },
            state,
        );
    for _ in 0..30 {
        h.step();
    }
    let sim_t = h.state().session.sim.time_s();
    assert!(sim_t > 0.4, "it played: t = {sim_t}");
    assert_eq!(
        h.state().shown_time_s(),
        sim_t,
        "the present is shown, not a scrubbed moment"
    );
    assert!(
        h.get_by_label("continue from here")
            .accesskit_node()
            .is_disabled(),
        "not scrubbed"
    );
}
