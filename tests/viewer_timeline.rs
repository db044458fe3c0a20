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
        (h.state().live_time_s() - 3.0).abs() < 1e-9,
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
                mecanum_mrac::viewer::style::apply_style(ui.ctx());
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

fn whole() -> Harness<'static, ViewerState> {
    common::viewer_harness(
        "paper-slope",
        egui::vec2(1280.0, 800.0),
        common::ViewerPart::Whole,
    )
}

#[test]
fn the_clock_shows_the_moment_and_the_live_time_while_scrubbed() {
    let mut h = whole();
    h.state_mut().run_to(4.0).expect("runs");
    h.run();
    h.get_by_label("t = 4.00 s");
    slider(&h).set_value_accesskit(1.5);
    h.run();
    h.get_by_label("t = 1.50 s (live 4.00 s)");
    h.get_by_label("live (End)").click();
    h.run();
    h.get_by_label("t = 4.00 s");
}

#[test]
fn while_scrubbed_the_panel_shows_and_edits_that_moment() {
    let mut h = whole();
    h.state_mut().run_to(2.0).expect("runs");
    // A live edit at 2 s: the slope steepens to 15°.
    let mut plant = h.state().session.sim.model().params().clone();
    plant.slope_rad = 15_f64.to_radians();
    h.state_mut().session.set_plant(plant);
    h.state_mut().run_to(3.0).expect("runs");
    h.run();
    let live = common::slider(&h, "slope α (°)")
        .accesskit_node()
        .numeric_value();
    assert!(live.is_some_and(|v| (v - 15.0).abs() < 1e-9), "{live:?}");
    slider(&h).set_value_accesskit(1.0);
    h.run();
    let shown = common::slider(&h, "slope α (°)")
        .accesskit_node()
        .numeric_value();
    assert!(
        shown.is_some_and(|v| (v - 10.0).abs() < 1e-9),
        "at 1 s the slope was 10°, the panel shows {shown:?}"
    );
    // An edit made there is what "continue from here" continues with.
    common::slider(&h, "K_y").set_value_accesskit(150.0);
    h.run();
    let live_k = h.state().live_sim().controller().gains.k.y;
    assert_ne!(live_k, 150.0, "the live run is not edited");
    h.get_by_label("continue from here").click();
    h.run();
    let sim = &h.state().session.sim;
    assert!((sim.time_s() - 1.0).abs() < 1e-9);
    assert_eq!(
        sim.controller().gains.k.y,
        150.0,
        "the edit made while scrubbed was kept"
    );
    assert!((sim.model().params().slope_rad - 10_f64.to_radians()).abs() < 1e-12);
}

#[test]
fn the_abandoned_future_stays_as_a_faint_branch_until_dismissed() {
    let mut h = whole();
    h.state_mut().run_to(3.0).expect("runs");
    h.run();
    slider(&h).set_value_accesskit(1.0);
    h.run();
    h.get_by_label("continue from here").click();
    h.run();
    let branch = h.state().session.branch.clone().expect("a branch");
    assert!((branch.from_s - 1.0).abs() < 1e-9);
    let samples = branch.plots.samples();
    let (first, last) = (
        samples.front().expect("samples"),
        samples.back().expect("samples"),
    );
    assert!(
        (first.t_s - 1.0).abs() < 1e-9 && (last.t_s - 3.0).abs() < 0.06,
        "the branch covers the old future: {}..{}",
        first.t_s,
        last.t_s
    );
    // The 3D trail of the old future is drawn too, as its own part of the scene.
    let scene = h.state_mut().frame_scene();
    let with_branch = scene.overlay.vertices.len();
    h.get_by_label("dismiss old branch (from 1.00 s)").click();
    h.run();
    assert!(h.state().session.branch.is_none());
    assert!(
        h.query_by_label("dismiss old branch (from 1.00 s)")
            .is_none()
    );
    let without = h.state_mut().frame_scene().overlay.vertices.len();
    assert!(
        with_branch > without,
        "the faint trail is gone: {with_branch} vs {without} vertices"
    );
}
