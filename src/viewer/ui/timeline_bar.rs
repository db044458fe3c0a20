//! The timeline bar under the plots.

use super::super::action::Action;
use super::super::timeline::Timeline;

/// The timeline bar: the recorded span as a slider (drag to scrub), the moment's time, the way back to the
/// present, "continue from here", and dismissing the branch it leaves. Events are listed under it.
pub fn timeline(
    ui: &mut egui::Ui,
    timeline: &Timeline,
    scrubbed: Option<usize>,
    events: &[(f64, String)],
    branch_from_s: Option<f64>,
) -> Vec<Action> {
    let mut actions = Vec::new();
    let Some((first, last)) = timeline.span_s() else {
        return actions;
    };
    ui.horizontal(|ui| {
        if ui
            .button("|< (Home)")
            .on_hover_text("the first recorded moment")
            .clicked()
        {
            actions.push(Action::ScrubTo(Some(first)));
        }
        if ui
            .button("< ([)")
            .on_hover_text("one recorded moment back")
            .clicked()
        {
            actions.push(Action::ScrubStep(-1));
        }
        let mut t = scrubbed.and_then(|i| timeline.time_s(i)).unwrap_or(last);
        // What follows the rail on this row: the value, the label and one button.
        let width = (ui.available_width() - 210.0).max(120.0);
        ui.spacing_mut().slider_width = width;
        // At least two decimals shown, none rounded away: a rounded value would read as a drag.
        let response = ui.add(
            egui::Slider::new(&mut t, first..=last.max(first + 1e-3))
                .text("timeline (s)")
                .min_decimals(2),
        );
        if response.changed() {
            actions.push(Action::ScrubTo(Some(t)));
        }
        if ui
            .button("(]) >")
            .on_hover_text("one recorded moment forward")
            .clicked()
        {
            actions.push(Action::ScrubStep(1));
        }
    });
    // A second row that is always there, so that the panel keeps its height when scrubbing starts.
    ui.horizontal_wrapped(|ui| {
        let scrubbing = scrubbed.is_some();
        if ui
            .add_enabled(scrubbing, egui::Button::new("live (End)"))
            .on_hover_text("back to the present")
            .clicked()
        {
            actions.push(Action::ScrubTo(None));
        }
        if ui
            .add_enabled(scrubbing, egui::Button::new("continue from here"))
            .on_hover_text(
                "restore this moment exactly and simulate on from it (what came after is dropped)",
            )
            .clicked()
        {
            actions.push(Action::ContinueHere);
        }
        if let Some(t) = branch_from_s
            && ui
                .button(format!("dismiss old branch (from {t:.2} s)"))
                .on_hover_text(
                    "the faint trail and plot lines are the run as it went on before \
                     \"continue from here\"",
                )
                .clicked()
        {
            actions.push(Action::DismissBranch);
        }
        if !events.is_empty() {
            ui.separator();
            ui.label("events:");
            for (t, name) in events {
                if ui.small_button(format!("{name} @ {t:.2} s")).clicked() {
                    actions.push(Action::ScrubTo(Some(*t)));
                }
            }
        }
    });
    actions
}
