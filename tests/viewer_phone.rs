//! The viewer at a phone's size (390×844 points, as a phone's CSS pixels), through egui_kittest by accessible
//! label: the scene takes the full width, the control panel is a drawer that opens and closes, the plots show
//! one at a time under tabs, and one finger dragged over the scene orbits the camera. (The page itself, in
//! Chromium with touch emulation, is tests/web.rs's `phone_*`.)

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use mecanum_mrac::viewer::state::ViewerState;

thread_local! {
    /// The width the harness gives the viewer's UI (the window less the harness's own margins), points.
    static UI_WIDTH: std::cell::Cell<f32> = const { std::cell::Cell::new(0.0) };
}

fn phone() -> Harness<'static, ViewerState> {
    phone_of(egui::vec2(390.0, 844.0))
}

/// The viewer in a harness of `size` points.
fn phone_of(size: egui::Vec2) -> Harness<'static, ViewerState> {
    let state = ViewerState::new(common::scenario("paper-slope", &[]), false).expect("state");
    Harness::builder().with_size(size).build_ui_state(
        |ui, state: &mut ViewerState| {
            mecanum_mrac::viewer::style::apply_style(ui.ctx());
            UI_WIDTH.with(|w| w.set(ui.available_width()));
            let _ = state.frame_scene();
            for action in state.ui(ui) {
                state.apply(action);
            }
        },
        state,
    )
}

#[test]
fn the_scene_takes_the_full_width_and_the_panel_is_a_drawer() {
    let mut h = phone();
    h.run();
    let scene = h.state().scene_view.rect.expect("scene");
    let width = UI_WIDTH.with(|w| w.get());
    assert!(
        width > 350.0 && scene.width() >= width - 1.0,
        "the scene is {} wide of {width}",
        scene.width()
    );
    assert!(
        h.query_by_label("slope α (°)").is_none(),
        "the panel starts closed"
    );
    h.get_by_label("≡ controls").click();
    h.run();
    common::slider(&h, "slope α (°)");
    assert!(
        h.state().scene_view.rect.expect("scene").width() >= width - 1.0,
        "the drawer lies over the scene, it does not narrow it"
    );
    h.get_by_label("× close").click();
    h.run();
    assert!(h.query_by_label("slope α (°)").is_none());
}

#[test]
fn the_open_drawer_covers_the_timeline_down_to_the_bottom_edge() {
    // A small phone (360 CSS px wide): the drawer is narrower than the panel's widest rows.
    let mut h = phone_of(egui::vec2(360.0, 740.0));
    h.run();
    let live = h.get_by_label("live (End)").rect();
    h.get_by_label("≡ controls").click();
    h.run();
    let screen = h.ctx.content_rect();
    let drawer = h
        .ctx
        .memory(|m| {
            m.area_rect(egui::Id::unique(
                mecanum_mrac::viewer::ui::layout::DRAWER_ID,
            ))
        })
        .expect("the drawer's area");
    assert!(
        drawer.bottom() >= screen.bottom() - 0.5,
        "the drawer ends at y = {} of the window's {}: the timeline peeks out below it",
        drawer.bottom(),
        screen.bottom()
    );
    // It fits the window: a row wider than the drawer used to widen it past the window's right edge (and, on
    // a 420 px window, the wrapped rows below it then ran under its scroll bar).
    assert!(
        drawer.right() <= screen.right(),
        "the drawer reaches x = {} of the window's {}",
        drawer.right(),
        screen.right()
    );
    let drawer_inner_right = drawer.right() - 8.0;
    for label in [
        "Reset (R)",
        "re-frame (F)",
        "wheel forces",
        "feasibility ρ",
        "information λ_min",
    ] {
        let right = h.get_by_label(label).rect().right();
        assert!(
            right <= drawer_inner_right,
            "\"{label}\" ends at x = {right}, past the drawer's inner edge (its right edge is at {})",
            drawer.right()
        );
    }
    // Where the timeline's "live (End)" button is, a tap reaches the drawer, not the button.
    for point in [live.center(), live.left_bottom() + egui::vec2(2.0, -1.0)] {
        let top = h.ctx.layer_id_at(point).expect("a layer");
        assert_eq!(
            top.id,
            egui::Id::unique(mecanum_mrac::viewer::ui::layout::DRAWER_ID),
            "at {point:?} the top layer is {top:?}, not the drawer"
        );
    }
}

#[test]
fn one_plot_shows_at_a_time_under_tabs() {
    let mut h = phone();
    h.run();
    let tab = h.get_by_label("heading φ");
    tab.click();
    h.run();
    assert_eq!(
        h.state().features.view.first_plot,
        1,
        "the heading tab shows the heading plot"
    );
}

#[test]
fn a_finger_dragged_over_the_scene_orbits() {
    let mut h = phone();
    h.run();
    let before = h.state().camera.azimuth_rad();
    let centre = h.state().scene_view.rect.expect("scene").center();
    h.drag_at(centre);
    h.run();
    h.hover_at(centre + egui::vec2(80.0, 0.0));
    h.run();
    h.drop_at(centre + egui::vec2(80.0, 0.0));
    h.run();
    let after = h.state().camera.azimuth_rad();
    assert!((after - before).abs() > 0.1, "azimuth {before} → {after}");
}

fn touch(h: &Harness<'static, ViewerState>, id: u64, phase: egui::TouchPhase, pos: egui::Pos2) {
    h.event(egui::Event::Touch {
        device_id: egui::TouchDeviceId(1),
        id: egui::TouchId(id),
        phase,
        pos,
        force: None,
    });
}

#[test]
fn two_fingers_pinch_to_zoom() {
    let mut h = phone();
    h.run();
    let before = h.state().camera.distance_m();
    let c = h.state().scene_view.rect.expect("scene").center();
    let (a, b) = (egui::vec2(-40.0, 0.0), egui::vec2(40.0, 0.0));
    h.hover_at(c);
    touch(&h, 1, egui::TouchPhase::Start, c + a);
    touch(&h, 2, egui::TouchPhase::Start, c + b);
    h.run();
    for k in 1..=5 {
        let spread = 1.0 + 0.2 * k as f32;
        touch(&h, 1, egui::TouchPhase::Move, c + a * spread);
        touch(&h, 2, egui::TouchPhase::Move, c + b * spread);
        h.step();
    }
    touch(&h, 1, egui::TouchPhase::End, c + a * 2.0);
    touch(&h, 2, egui::TouchPhase::End, c + b * 2.0);
    h.run();
    let after = h.state().camera.distance_m();
    assert!(
        after < 0.8 * before,
        "spreading two fingers brings the camera closer: {before} → {after} m"
    );
}

/// In the drawer of a 390 and a 360 point wide phone, play, step and reset share one line and help sits beside
/// the title: "?" used to wrap onto a line of its own under them.
#[test]
fn the_drawer_keeps_play_step_and_reset_on_one_line_and_help_beside_the_title() {
    for size in [egui::vec2(390.0, 844.0), egui::vec2(360.0, 740.0)] {
        let mut h = phone_of(size);
        h.run();
        h.get_by_label("≡ controls").click();
        h.run();
        let title = h
            .get(
                egui_kittest::kittest::by()
                    .label("mecanum-mrac")
                    .include_labels(),
            )
            .rect();
        let help = h.get_by_label_contains("? (").rect();
        let row: Vec<egui::Rect> = ["Play (Space)", "Step (Right)", "Reset (R)"]
            .iter()
            .map(|label| h.get_by_label(label).rect())
            .collect();
        assert!(
            (help.center().y - title.center().y).abs() < 4.0 && help.left() > title.right(),
            "at {size:?} help ({help:?}) is not beside the title ({title:?})"
        );
        for rect in &row[1..] {
            assert!(
                (rect.center().y - row[0].center().y).abs() < 1.0,
                "at {size:?} play, step and reset are not on one line: {row:?}"
            );
        }
        assert!(
            help.bottom() <= row[0].top(),
            "at {size:?} help ({help:?}) is not above the play row ({row:?})"
        );
    }
}

/// Every part of the timeline bar is on the screen of a 390-pt and a 360-pt phone, and the rail keeps a
/// finger's length: with the one-row layout of a window the slider's label and the step-forward button ran
/// past the right edge, where a finger cannot reach them.
#[test]
fn every_part_of_the_timeline_is_on_a_phone_screen() {
    // The slider's value takes more digits early in a run ("1.090" on the page at 1.09 s cut the label).
    let cases = [
        (390.0, 844.0, 1.09),
        (390.0, 844.0, 2.0),
        (360.0, 740.0, 0.37),
        (360.0, 740.0, 12.0),
    ];
    for (width, height, t_s) in cases {
        let size = egui::vec2(width, height);
        let mut h = phone_of(size);
        h.state_mut().run_to(t_s).expect("runs");
        h.run();
        let width = UI_WIDTH.with(|w| w.get());
        let slider = common::slider(&h, "timeline (s)").rect();
        let label = common::label_rect(&h, "timeline (s)");
        let mut parts = vec![("the slider", slider), ("its label", label)];
        for label in [
            "|< (Home)",
            "< ([)",
            "(]) >",
            "live (End)",
            "continue from here",
        ] {
            parts.push((label, h.get_by_label(label).rect()));
        }
        for (name, rect) in &parts {
            assert!(
                rect.left() >= 0.0 && rect.right() <= width + 0.5,
                "at {size:?} and {t_s} s {name} ({rect:?}) is not within the {width} pt the UI has"
            );
        }
        assert!(
            slider.width() >= 0.45 * width,
            "at {size:?} the slider is {} pt wide of {width} pt",
            slider.width()
        );
    }
}
