//! The timeline bar under the plots.

use super::super::timeline::Timeline;
use crate::features::Action;

/// The narrowest bar that keeps the step buttons and a usable rail on one row, points.
const ONE_ROW_MIN_WIDTH_PT: f32 = 560.0;

/// The slider's label.
const LABEL: &str = "timeline (s)";

/// What the step-forward button "(]) >" takes after them, points.
const STEP_BUTTON_WIDTH_PT: f32 = 80.0;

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
    let mut t = scrubbed.and_then(|i| timeline.time_s(i)).unwrap_or(last);
    let range = first..=last.max(first + 1e-3);
    if ui.available_width() >= ONE_ROW_MIN_WIDTH_PT {
        ui.horizontal(|ui| {
            step_back_buttons(ui, first, &mut actions);
            // What follows the rail on this row: the value, the label and one button (at least 225 pt of
            // rail are left at the narrowest width this row is used for).
            ui.spacing_mut().slider_width =
                ui.available_width() - label_and_value_width(ui, last) - STEP_BUTTON_WIDTH_PT;
            actions.extend(rail(ui, &mut t, range));
            step_forward_button(ui, &mut actions);
        });
    } else {
        // A phone: the rail has a row to itself and the step buttons take the row under it.
        ui.horizontal(|ui| {
            ui.spacing_mut().slider_width = ui.available_width() - label_and_value_width(ui, last);
            actions.extend(rail(ui, &mut t, range));
        });
        ui.horizontal(|ui| {
            step_back_buttons(ui, first, &mut actions);
            step_forward_button(ui, &mut actions);
        });
    }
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
            // The latest few, so that a scenario with hundreds of events keeps the bar one row.
            let earlier = events.len().saturating_sub(EVENT_BUTTONS);
            if earlier > 0 {
                ui.label(format!("{earlier} earlier,"))
                    .on_hover_text("scrub back to see them on the timeline and in the plots");
            }
            for (t, name) in &events[earlier..] {
                if ui.small_button(format!("{name} @ {t:.2} s")).clicked() {
                    actions.push(Action::ScrubTo(Some(*t)));
                }
            }
        }
    });
    actions
}

/// Most event buttons the bar shows (the latest).
const EVENT_BUTTONS: usize = 3;

fn step_back_buttons(ui: &mut egui::Ui, first_s: f64, actions: &mut Vec<Action>) {
    if ui
        .button("|< (Home)")
        .on_hover_text("the first recorded moment")
        .clicked()
    {
        actions.push(Action::ScrubTo(Some(first_s)));
    }
    if ui
        .button("< ([)")
        .on_hover_text("one recorded moment back")
        .clicked()
    {
        actions.push(Action::ScrubStep(-1));
    }
}

fn step_forward_button(ui: &mut egui::Ui, actions: &mut Vec<Action>) {
    if ui
        .button("(]) >")
        .on_hover_text("one recorded moment forward")
        .clicked()
    {
        actions.push(Action::ScrubStep(1));
    }
}

/// What the slider's value box and its label take beside the rail, points. Measured: the value's width grows
/// with the span's digits, and egui picks its decimals by the rail's resolution (three at 1.09 s on a phone;
/// four are reserved).
fn label_and_value_width(ui: &egui::Ui, last_s: f64) -> f32 {
    let text_width = |text: String, style: egui::TextStyle| {
        ui.painter()
            .layout_no_wrap(text, style.resolve(ui.style()), egui::Color32::WHITE)
            .size()
            .x
    };
    let spacing = ui.spacing();
    let value = (text_width(format!("{last_s:.4}"), egui::TextStyle::Button)
        + 2.0 * spacing.button_padding.x)
        .max(spacing.interact_size.x);
    // Rail, value and label are spaced apart; two points to spare for rounding.
    value
        + text_width(LABEL.to_string(), egui::TextStyle::Body)
        + 2.0 * spacing.item_spacing.x
        + 2.0
}

/// The recorded span as a slider at the width the row set; a drag asks to scrub to the moment under it.
fn rail(ui: &mut egui::Ui, t_s: &mut f64, range: std::ops::RangeInclusive<f64>) -> Option<Action> {
    // At least two decimals shown, none rounded away: a rounded value would read as a drag.
    let response = ui.add(egui::Slider::new(t_s, range).text(LABEL).min_decimals(2));
    response.changed().then_some(Action::ScrubTo(Some(*t_s)))
}
