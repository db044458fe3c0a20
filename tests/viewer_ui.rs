//! The viewer's control panel driven through egui_kittest: widgets found by their labels, as a user (or a
//! screen reader) would. The plant changes; the controller is not told.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use mecanum_mrac::viewer::state::ViewerState;

use common::slider;

fn harness() -> Harness<'static, ViewerState> {
    common::viewer_harness(
        "paper-slope",
        egui::vec2(340.0, 1100.0),
        common::ViewerPart::Controls,
    )
}

#[test]
fn slope_slider_changes_the_plant_and_not_the_controller() {
    let mut h = harness();
    h.run();
    let controller_before = h.state().session.sim.controller().clone();
    slider(&h, "slope α (°)").set_value_accesskit(15.0);
    h.run();
    let slope = h.state().session.sim.model().params().slope_rad;
    assert!(
        (slope - 15_f64.to_radians()).abs() < 1e-9,
        "plant slope {slope}"
    );
    assert_eq!(
        h.state().session.sim.controller(),
        &controller_before,
        "the controller is not told"
    );
    assert!(
        (h.state().session.sim.snapshot().theta[4] - 20.0 * 15_f64.to_radians().sin()).abs() < 1e-9
    );
}

#[test]
fn changing_k_changes_the_next_control_force() {
    let mut h = harness();
    for _ in 0..1500 {
        h.state_mut().session.sim.step().expect("step");
    }
    h.run();
    let before = h.state().session.sim.snapshot().command_n;
    slider(&h, "K_y").set_value_accesskit(200.0);
    h.run();
    assert_eq!(h.state().session.sim.controller().gains.k.y, 200.0);
    let after = h.state().session.sim.snapshot().command_n;
    assert!((after - before).norm() > 1e-3, "{before:?} → {after:?}");
}

#[test]
fn reset_returns_to_t0_and_theta0() {
    let mut h = harness();
    h.get_by_label("Step (Right)").click();
    h.run();
    for _ in 0..2000 {
        h.state_mut().session.sim.step().expect("step");
    }
    assert!(h.state().session.sim.time_s() > 1.0);
    h.get_by_label("Reset (R)").click();
    h.run();
    let s = h.state().session.sim.snapshot();
    assert_eq!(s.t_s, 0.0);
    assert_eq!(s.theta_hat, h.state().session.sim.controller().theta0);
}

#[test]
fn cog_slider_cannot_lift_a_wheel_and_restore_undoes_edits() {
    let mut h = harness();
    slider(&h, "CoG x_g (m)").set_value_accesskit(0.39);
    h.run();
    let [x, y] = h.state().session.sim.model().params().cog_m;
    assert!(
        x.abs() / 0.4 + y.abs() / 0.6 < 1.0,
        "slider bounds keep every wheel loaded: {x}, {y}"
    );
    assert!(
        h.state()
            .session
            .sim
            .model()
            .normal_forces_n()
            .iter()
            .all(|&n| n > 0.0)
    );
    h.get_by_label("Restore scenario values").click();
    h.run();
    assert_eq!(h.state().session.sim.model().params().cog_m, [0.1, 0.1]);
}

#[test]
fn saved_settings_reproduce_the_edited_run() {
    let mut h = harness();
    slider(&h, "slope α (°)").set_value_accesskit(12.0);
    slider(&h, "K_x").set_value_accesskit(120.0);
    h.run();
    let text = h.state().session.current_toml().expect("toml");
    let reloaded = mecanum_mrac::scenario::Scenario::from_toml("saved", "saved.toml", &text, &[])
        .expect("loads");
    assert_eq!(
        reloaded.config.plant,
        h.state().session.sim.model().params().clone()
    );
    assert_eq!(
        reloaded.config.controller.gains,
        h.state().session.sim.controller().gains
    );
}

#[test]
fn control_panel_snapshot() {
    // The only test here that draws through the GPU, beside others that do not: on the GPU thread all the
    // same, so that no test thread that used the drivers exits while others run.
    common::on_gpu_thread(|| {
        let mut h = harness();
        h.run();
        h.snapshot("control_panel");
    });
}

/// The video's path: "to" and its field on one line under "Record video", the field as wide as the panel
/// (it was 110 pt, and "to" could wrap apart from it), at the panel's starting width and at a narrow one.
#[test]
fn the_video_path_field_sits_beside_its_label_across_the_panel() {
    for width in [372.0, 340.0] {
        let mut h = common::viewer_harness(
            "paper-slope",
            egui::vec2(width, 1800.0),
            common::ViewerPart::Controls,
        );
        h.run();
        let record = h.get_by_label("Record video").rect();
        let label = common::label_rect(&h, "to");
        let field = h
            .get_by_role_and_label(egui::accesskit::Role::TextInput, "to")
            .rect();
        assert!(
            field.top() >= record.bottom(),
            "at {width} pt the field (top {}) is not under \"Record video\" (bottom {})",
            field.top(),
            record.bottom()
        );
        assert!(
            (label.center().y - field.center().y).abs() < 2.0 && label.right() <= field.left(),
            "at {width} pt \"to\" ({label:?}) is not just left of its field ({field:?})"
        );
        assert!(
            field.right() <= width && field.width() >= 0.75 * width,
            "at {width} pt the field spans x = {} to {}, not most of the panel",
            field.left(),
            field.right()
        );
    }
}

/// Nothing in the desktop control panel lies under its scroll bar, at a projector's 1024×700 and at 1920×1080:
/// the rows wrap left of the bar ("wheel forces" and "feasibility ρ" ended beneath egui's floating bar).
#[test]
fn the_control_panel_content_ends_left_of_its_scroll_bar() {
    use egui::accesskit::Role;
    for size in [egui::vec2(1024.0, 700.0), egui::vec2(1920.0, 1080.0)] {
        let mut h = common::viewer_harness("paper-slope", size, common::ViewerPart::Whole);
        h.run();
        // The panel is on the window's left; the plots and scene have no vertical bar.
        let bars: Vec<egui::Rect> = h
            .query_all(egui_kittest::kittest::by().predicate(|node| node.role() == Role::ScrollBar))
            .map(|node| node.rect())
            .filter(|rect| rect.left() < size.x / 2.0)
            .collect();
        let [bar] = bars[..] else {
            panic!("at {size:?} the panel has not one scroll bar but {bars:?}");
        };
        let mut checked = 0;
        for node in h.query_all(
            egui_kittest::kittest::by()
                .include_labels()
                .predicate(|node| {
                    matches!(
                        node.role(),
                        Role::CheckBox
                            | Role::Button
                            | Role::Label
                            | Role::TextInput
                            | Role::Slider
                            | Role::SpinButton
                            | Role::ComboBox
                    )
                }),
        ) {
            let rect = node.rect();
            if rect.left() >= bar.left() || rect.top() < bar.top() {
                continue;
            }
            checked += 1;
            assert!(
                rect.right() <= bar.left(),
                "at {size:?} {node:?} ends at x = {}, under the panel's scroll bar from x = {}",
                rect.right(),
                bar.left()
            );
        }
        assert!(
            checked > 30,
            "at {size:?} only {checked} widgets were beside the bar"
        );
    }
}

/// At a projector's 1024×700 the plots that do not fit side by side are chosen by tabs, and every tab is in
/// sight: they wrap (in one row that only scrolled, "estimates θ̂…" was cut at the window's edge and
/// "Lyapunov function V" lay past it); a click on the last one shows its plot.
#[test]
fn every_plot_tab_is_in_sight_at_1024_by_700() {
    use egui::accesskit::Role;
    let size = egui::vec2(1024.0, 700.0);
    let mut h = common::viewer_harness("paper-slope", size, common::ViewerPart::Whole);
    h.run();
    let titles = [
        "position x, y",
        "heading φ",
        "position error (±5 cm dashed)",
        "applied wheel forces u_s",
        "estimates θ̂ (solid) and true θ (dotted)",
        "Lyapunov function V",
    ];
    let plot_title =
        |h: &Harness<'static, ViewerState>, title: &str| common::label_rects(h, title).len();
    let tabs: Vec<egui::Rect> = titles
        .iter()
        .map(|t| h.get_by_role_and_label(Role::Button, t).rect())
        .collect();
    for (title, tab) in titles.iter().zip(&tabs) {
        assert!(
            tab.left() >= 0.0 && tab.right() <= size.x && tab.bottom() <= size.y,
            "the tab \"{title}\" at {tab:?} is not inside the {size:?} window"
        );
    }
    for (i, a) in tabs.iter().enumerate() {
        for b in &tabs[i + 1..] {
            assert!(!a.intersects(*b), "tabs overlap: {a:?} and {b:?}");
        }
    }
    let last = titles[titles.len() - 1];
    assert_eq!(
        plot_title(&h, last),
        0,
        "\"{last}\" is not drawn before its tab is clicked"
    );
    h.get_by_role_and_label(Role::Button, last).click();
    h.run();
    assert_eq!(
        plot_title(&h, last),
        1,
        "a click on its tab draws \"{last}\""
    );
}

/// The plane rectangle drawn (plane coordinates, from the grid's uv) as (min, max).
fn drawn_plane(scene: &mecanum_mrac::render::scene::FrameScene) -> ([f32; 2], [f32; 2]) {
    let mut lo = [f32::INFINITY; 2];
    let mut hi = [f32::NEG_INFINITY; 2];
    for v in scene
        .plane
        .vertices
        .iter()
        .chain(&scene.plane_unshadowed.vertices)
    {
        for k in 0..2 {
            lo[k] = lo[k].min(v.uv[k]);
            hi[k] = hi[k].max(v.uv[k]);
        }
    }
    (lo, hi)
}

#[test]
fn past_the_scenario_duration_the_plane_and_path_stay_with_the_robot() {
    let scenario = common::scenario("paper-slope", &[]);
    let duration_s = scenario.duration_s;
    let plane_from_world =
        mecanum_mrac::render::scene::world_from_plane(scenario.config.plant.slope_rad).inverse();
    let reference = scenario.config.reference.clone();
    let mut state = ViewerState::new(scenario, false).expect("state");
    for t_s in [duration_s + 20.0, duration_s + 90.0] {
        state.run_to(t_s).expect("runs");
        let scene = state.frame_scene();
        let pose = state.session.sim.snapshot().pose;
        let (lo, hi) = drawn_plane(&scene);
        for (k, p) in [pose.x as f32, pose.y as f32].into_iter().enumerate() {
            assert!(
                p > lo[k] + 1.0 && p < hi[k] - 1.0,
                "t = {t_s} s: robot at {p} m (axis {k}) not inside the drawn plane {lo:?}..{hi:?} by 1 m"
            );
        }
        // The dashed reference is drawn ahead: the desired position 3 s from now lies on it (the ribbon is
        // 3 cm wide; dashes are 15 cm with 10 cm gaps).
        let ahead = reference.sample(t_s + 3.0).pose;
        let ahead = glam::Vec2::new(ahead.x as f32, ahead.y as f32);
        let nearest = scene
            .overlay
            .vertices
            .iter()
            .map(|v| {
                plane_from_world
                    .transform_point3(glam::Vec3::from(v.position))
                    .truncate()
                    .distance(ahead)
            })
            .fold(f32::INFINITY, f32::min);
        assert!(
            nearest < 0.15,
            "t = {t_s} s: the path drawn passes {nearest} m from the reference 3 s ahead"
        );
    }
    // Reset brings back the scenario's own plane.
    let first = drawn_plane(&state.frame_scene());
    state.apply(mecanum_mrac::viewer::features::Action::Reset);
    let reset = drawn_plane(&state.frame_scene());
    assert_ne!(first, reset);
    let mut fresh = ViewerState::new(common::scenario("paper-slope", &[]), false).expect("state");
    assert_eq!(reset, drawn_plane(&fresh.frame_scene()));
}

/// Types `text` into the value box of the slider labelled `label` (focused, as by Tab, it opens for typing
/// with its text selected), without pressing Enter.
fn type_into(h: &mut Harness<'static, ViewerState>, label: &str, text: &str) {
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, label)
        .focus();
    h.run();
    // Focused, the value box is a text edit (it keeps the spin button's role).
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, label)
        .type_text(text);
    h.run();
}

#[test]
fn typed_values_apply_on_enter_never_per_keystroke() {
    let mut h = harness();
    h.run();
    let before = h.state().session.sim.model().params().slope_rad;
    type_into(&mut h, "slope α (°)", "12");
    assert_eq!(
        h.state().session.sim.model().params().slope_rad,
        before,
        "the plant changed while typing"
    );
    h.key_press(egui::Key::Enter);
    h.run();
    let slope = h.state().session.sim.model().params().slope_rad;
    assert!((slope - 12_f64.to_radians()).abs() < 1e-12, "slope {slope}");
}

#[test]
fn an_out_of_range_typed_value_is_refused_with_the_range_shown() {
    let mut h = harness();
    h.run();
    let before = h.state().session.sim.model().params().slope_rad;
    type_into(&mut h, "slope α (°)", "89");
    h.key_press(egui::Key::Enter);
    h.run();
    h.run();
    assert_eq!(
        h.state().session.sim.model().params().slope_rad,
        before,
        "89° was applied (clamped) instead of refused"
    );
    h.get_by_label("89 is outside −25 … 25°: not applied");
    // An accepted value clears the refusal.
    type_into(&mut h, "slope α (°)", "5");
    h.key_press(egui::Key::Enter);
    h.run();
    h.run();
    assert!(
        h.query_by_label("89 is outside −25 … 25°: not applied")
            .is_none()
    );
    let slope = h.state().session.sim.model().params().slope_rad;
    assert!((slope - 5_f64.to_radians()).abs() < 1e-12, "slope {slope}");
}

/// Every plot's title and key are whole at 1024×700 and 1280×800: the title wraps instead of being cut to
/// "position error (±5 cm d…", and the key takes the rows it needs above the timeline (a fixed three rows
/// hid θ̂₅ to θ̂₇ and "θ true" under the estimates).
#[test]
fn every_plot_title_and_key_entry_is_whole() {
    let specs = mecanum_mrac::viewer::ui::plots::shown_specs(&Default::default());
    for size in [egui::vec2(1024.0, 700.0), egui::vec2(1280.0, 800.0)] {
        let mut h = common::viewer_harness("paper-slope", size, common::ViewerPart::Whole);
        h.state_mut().run_to(3.0).expect("runs");
        h.run();
        let timeline_top = h.get_by_label("|< (Home)").rect().top();
        let title_font = egui::TextStyle::Body.resolve(&h.ctx.global_style());
        let mut shown = 0;
        let mut key_tops = Vec::new();
        for spec in &specs {
            let titles = common::label_rects(&h, spec.title);
            let Some(title) = titles.first() else {
                continue;
            };
            shown += 1;
            let row_height = title_font.size * 1.1;
            let full_width = h.ctx.fonts_mut(|f| {
                f.layout_no_wrap(
                    spec.title.to_string(),
                    title_font.clone(),
                    egui::Color32::BLACK,
                )
                .size()
                .x
            });
            let rows = (title.height() / row_height).round().max(1.0);
            assert!(
                title.width() * rows >= full_width - 6.0,
                "at {size:?} the title \"{}\" is cut: {rows} row(s) of {} pt for {full_width} pt of text",
                spec.title,
                title.width()
            );
            for entry in &spec.key {
                let entries = common::label_rects(&h, &entry.text);
                assert!(
                    !entries.is_empty(),
                    "at {size:?} \"{}\" is not in the key of \"{}\"",
                    entry.text,
                    spec.title
                );
                // Where the key starts, from its first entry when no other label has that name.
                if std::ptr::eq(entry, &spec.key[0]) && entries.len() == 1 {
                    key_tops.push((spec.title, entries[0].top()));
                }
                for rect in entries {
                    assert!(
                        rect.bottom() <= timeline_top && rect.right() <= size.x,
                        "at {size:?} the key entry \"{}\" of \"{}\" ({rect:?}) is cut (the timeline \
                         starts at {timeline_top})",
                        entry.text,
                        spec.title
                    );
                }
            }
        }
        assert!(shown >= 3, "at {size:?} only {shown} plots are shown");
        assert!(key_tops.len() >= 3, "at {size:?} keys found: {key_tops:?}");
        for (title, top) in &key_tops {
            assert!(
                (top - key_tops[0].1).abs() < 1.0,
                "at {size:?} the plots do not line up: the key of \"{title}\" starts at {top}, \
                 that of \"{}\" at {}",
                key_tops[0].0,
                key_tops[0].1
            );
        }
    }
}

/// Every text shape in `shapes`, with the rectangle it is clipped to.
fn text_shapes(
    shapes: &[egui::epaint::ClippedShape],
) -> Vec<(egui::Rect, egui::epaint::TextShape)> {
    fn walk(
        clip: egui::Rect,
        shape: &egui::Shape,
        out: &mut Vec<(egui::Rect, egui::epaint::TextShape)>,
    ) {
        match shape {
            egui::Shape::Text(text) => out.push((clip, text.clone())),
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| walk(clip, s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in shapes {
        walk(clipped.clip_rect, &clipped.shape, &mut out);
    }
    out
}

/// The plots' text keeps its ink: every key entry's glyphs lie inside what they are clipped to (θ̂'s hat
/// over a key's first row was clipped away, and "θ̂₁" read as the true θ₁), and each value axis's label lies
/// between the titles and the keys ("θ̂, θ (kg, kg·m², kg·m)" ran up past its plot into the title's row and
/// down into the key), at 1280×800 and 1920×1080, in lecture mode at 1920×1080 and on a phone both ways up.
#[test]
fn every_plot_text_keeps_its_ink_and_each_axis_label_its_plot() {
    use egui::accesskit::Role;
    let specs = mecanum_mrac::viewer::ui::plots::shown_specs(&Default::default());
    let estimates = mecanum_mrac::plot_spec::estimates().title;
    for (size, lecture) in [
        (egui::vec2(1280.0, 800.0), false),
        (egui::vec2(1920.0, 1080.0), false),
        (egui::vec2(1920.0, 1080.0), true),
        // A phone, upright and on its side: one plot at a time, the estimates' chosen by its tab.
        (egui::vec2(390.0, 844.0), false),
        (egui::vec2(844.0, 390.0), false),
    ] {
        let what = format!(
            "at {size:?}{}",
            if lecture { " in lecture mode" } else { "" }
        );
        let mut h = common::viewer_harness("paper-slope", size, common::ViewerPart::Whole);
        h.state_mut().run_to(3.0).expect("runs");
        h.run();
        if lecture {
            h.get_by_label("lecture mode (L)").click();
            h.run();
            h.run();
        }
        if common::label_rects(&h, estimates).is_empty() {
            // Swiped into sight along the phone's row of tabs, then tapped.
            h.get_by_role_and_label(Role::Button, estimates)
                .scroll_to_me();
            h.run();
            h.get_by_role_and_label(Role::Button, estimates).click();
            h.run();
            h.run();
        }
        let titles: Vec<egui::Rect> = specs
            .iter()
            .flat_map(|s| common::label_rects(&h, s.title))
            .collect();
        let key_tops: Vec<f32> = specs
            .iter()
            .flat_map(|s| common::label_rects(&h, &s.key[0].text))
            .map(|r| r.top())
            .collect();
        assert!(!titles.is_empty(), "{what}: no plot titles");
        let titles_bottom = titles.iter().map(|r| r.bottom()).fold(f32::MIN, f32::max);
        let keys_top = key_tops.iter().copied().fold(f32::MAX, f32::min);
        let scene = h.state().scene_view.rect.expect("the scene is drawn");
        let names: Vec<&str> = specs
            .iter()
            .flat_map(|s| s.key.iter().map(|e| e.text.as_str()))
            .collect();
        let in_plots = |pos: egui::Pos2| pos.x >= scene.left() && pos.y >= scene.bottom();
        let (mut hats, mut axis_labels) = (0, 0);
        for (clip, text) in text_shapes(&h.output().shapes) {
            let ink = text.visual_bounding_rect();
            if !in_plots(ink.center()) {
                continue;
            }
            let content = text.galley.text();
            if text.angle == 0.0 && names.contains(&content) {
                hats += usize::from(content.contains('\u{302}'));
                assert!(
                    clip.expand(0.5).contains_rect(ink),
                    "{what}: the key entry \"{content}\" is drawn at {ink:?}, clipped to {clip:?}"
                );
            } else if text.angle != 0.0 {
                axis_labels += 1;
                assert!(
                    ink.top() >= titles_bottom - 0.5 && ink.bottom() <= keys_top + 0.5,
                    "{what}: the axis label \"{content}\" spans {} to {} pt, beyond its plot (the titles \
                     end at {titles_bottom}, the keys start at {keys_top})",
                    ink.top(),
                    ink.bottom()
                );
            }
        }
        assert!(hats >= 7, "{what}: {hats} key entries with θ̂ checked");
        assert!(
            axis_labels >= titles.len(),
            "{what}: {axis_labels} axis labels for {} plots",
            titles.len()
        );
    }
}
