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
    assert!(h.state().legend && h.state().panel_collapsed);
    // The strip opens the panel again, with lecture mode still on.
    h.get_by_label("▶").click();
    h.run();
    h.get_by_label("◀ hide panel");
    assert!(h.state().lecture);
}
