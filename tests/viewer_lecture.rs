//! Lecture mode through egui_kittest by accessible label: at 1920×1080 its text is at least 20 px high,
//! the 3D scene takes at least 60 % of the window, the panel is a strip that opens again, the legend is on.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use mecanum_mrac::viewer::state::ViewerState;

fn window() -> Harness<'static, ViewerState> {
    let state = ViewerState::new(common::scenario("paper-slope", &[]), false).expect("state");
    Harness::builder()
        .with_size(egui::vec2(1920.0, 1080.0))
        .build_ui_state(
            |ui, state: &mut ViewerState| {
                mecanum_mrac::viewer::style::apply_style(ui.ctx());
                let _ = state.frame_scene();
                for action in state.ui(ui) {
                    state.apply(action);
                }
            },
            state,
        )
}

#[test]
fn lecture_mode_is_large_and_leaves_the_room_to_the_scene() {
    let mut h = window();
    h.run();
    h.get_by_label("lecture mode (L)").click();
    h.run();
    h.run();
    let ctx = h.ctx.clone();
    let body_pt = ctx.global_style().text_styles[&egui::TextStyle::Body].size;
    let body_px = body_pt * ctx.pixels_per_point();
    assert!(body_px >= 20.0, "body text {body_px} px");
    let screen = ctx.content_rect();
    let scene = h.state().scene_view.rect.expect("scene drawn");
    let share = scene.area() / screen.area();
    assert!(
        share >= 0.6,
        "the scene takes {:.0} % of the window",
        100.0 * share
    );
    assert!(h.state().panes.legend && h.state().panes.panel_collapsed);
    // The strip opens the panel again, with lecture mode still on.
    h.get_by_label("▶").click();
    h.run();
    h.get_by_label("◀ hide panel");
    assert!(h.state().features.lecture.on);
}

#[test]
fn hovering_a_part_of_the_scene_names_it_with_its_value() {
    let mut h = window();
    h.state_mut().run_to(2.0).expect("runs");
    h.run();
    let state = h.state();
    let snapshot = state.session.sim.snapshot();
    let targets = mecanum_mrac::render::picking::targets(
        &snapshot,
        state.session.sim.model().params(),
        state.session.world.options,
        state.session.world.events(),
    );
    let wheel = targets
        .iter()
        .find(|t| t.name.starts_with("wheel 1 "))
        .expect("wheel 1");
    let at = state.project(wheel.world_m).expect("wheel 1 on screen");
    let named = state
        .scene_part_at(at)
        .expect("a part under the pointer")
        .clone();
    assert!(named.name.starts_with("wheel"), "{}", named.name);
    h.hover_at(at);
    h.run();
    h.get_by_label(&named.name);
    h.get_by_label(&named.detail);
    assert!(
        named.detail.contains(" N") && named.detail.contains("μN"),
        "{}",
        named.detail
    );
}
