//! "Open sweep…" in the viewer through egui_kittest, by accessible labels: a sweep written by the command line
//! opens as a heat map, its metric said in words; a click on a cell applies its values to the running robot, a Shift+click to the second
//! robot; a file that is not a sweep is refused in the corner's message, and an empty field asks for a path.

mod common;

use common::{bin, ok};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use mecanum_mrac::viewer::state::ViewerState;

fn harness() -> Harness<'static, ViewerState> {
    common::viewer_harness(
        "paper-slope",
        egui::vec2(340.0, 1700.0),
        common::ViewerPart::Controls,
    )
}

fn open(h: &mut Harness<'static, ViewerState>, path: &str) {
    h.get_by_label("sweep").click();
    h.run();
    h.get_by_label("sweep").type_text(path);
    h.run();
    h.get_by_label("Open sweep…").click();
    h.run();
}

#[test]
fn a_clicked_cell_applies_its_point_and_shift_sends_it_to_the_second_robot() {
    let d = tempfile::tempdir().expect("dir");
    ok(bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=1"])
        .args(["--vary", "controller.k[*]=lin:20:200:3"])
        .args(["--vary", "controller.lambda[1]=log:0.1:2:3", "--out"])
        .arg(d.path())
        .output()
        .expect("runs"));
    let mut h = harness();
    h.run();
    open(&mut h, &d.path().display().to_string());
    assert!(
        h.state().features.sweep.loaded.is_some(),
        "{}",
        h.state().session.notices.text()
    );
    // The metric in words, with its unit; each axis's key in words and as `--vary` took it, with its range.
    common::label_rect(
        &h,
        "settling time of y to 5 cm (s) (click: apply; Shift+click: to the second robot)",
    );
    common::label_rect(
        &h,
        "→ K, x, y and φ alike (x: N·s/m, y: N·s/m, φ: N·m·s) · controller.k[*]: 20 to 200",
    );
    common::label_rect(&h, "↑ λ_y (1/s) · controller.lambda[1]: 0.1 to 2");
    // Point 4's tooltip: K = 110 and the middle λ_y to four significant digits (the CSV holds
    // 0.4472135954999579).
    h.get_by_label("sweep point 4").hover();
    h.run_steps(60);
    let tooltip =
        "controller.k[*] = 110, controller.lambda[1] = 0.4472, settling time of y to 5 cm (s) = ";
    assert_eq!(
        h.query_all(
            egui_kittest::kittest::by()
                .label_contains(tooltip)
                .include_labels()
        )
        .count(),
        1,
        "the hovered cell's tooltip, \"{tooltip}…\""
    );
    // Point 5: K = 110 on all three axes, λ_y = 2, the other λ as they were.
    h.get_by_label("sweep point 5").click();
    h.run();
    let gains = h.state().session.sim.controller().gains.clone();
    assert_eq!(gains.k.as_slice(), &[110.0, 110.0, 110.0]);
    assert_eq!(gains.lambda.as_slice(), &[0.4, 2.0, 0.4]);
    let status = h.state().session.notices.text();
    assert!(status.contains("applied"), "{status}");
    let (applied, value) = status
        .split_once(", settling time of y to 5 cm (s) = ")
        .unwrap_or_else(|| panic!("the metric in words: {status}"));
    assert!(
        applied.ends_with("applied controller.k[*] = 110, controller.lambda[1] = 2"),
        "the point's values as written: {status}"
    );
    let value = value.split(' ').next().unwrap_or_default();
    let digits = value.trim_start_matches(['0', '.']).replace('.', "");
    assert!(
        value == "never" || (value.parse::<f64>().is_ok() && digits.len() <= 4),
        "the metric to four significant digits: {status}"
    );
    assert!(h.state().session.second.is_none());
    h.get_by_label("sweep point 0")
        .click_modifiers(egui::Modifiers::SHIFT);
    h.run();
    let second = h.state().session.second.as_ref().expect("a second robot");
    assert_eq!(
        second.sim.controller().gains.k.as_slice(),
        &[20.0, 20.0, 20.0]
    );
    assert_eq!(
        h.state().session.sim.controller().gains.k.as_slice(),
        &[110.0, 110.0, 110.0],
        "the first robot keeps its point"
    );
}

#[test]
fn a_file_that_is_not_a_sweep_is_refused_in_the_status() {
    let d = tempfile::tempdir().expect("dir");
    let path = d.path().join("sweep.csv");
    std::fs::write(&path, "t,x\n0,1\n").expect("write");
    let mut h = harness();
    h.run();
    open(&mut h, &path.display().to_string());
    assert!(h.state().features.sweep.loaded.is_none());
    assert!(
        h.state()
            .session
            .notices
            .text()
            .contains("not a sweep table"),
        "{}",
        h.state().session.notices.text()
    );
}

#[test]
fn an_empty_sweep_field_asks_for_a_path() {
    let mut h = harness();
    h.run();
    h.get_by_label("Open sweep…").click();
    h.run();
    assert!(h.state().features.sweep.loaded.is_none());
    assert_eq!(
        h.state().session.notices.text(),
        "sweep: type the directory `mecanum-mrac sweep --out` wrote, or its sweep.csv, first"
    );
}
