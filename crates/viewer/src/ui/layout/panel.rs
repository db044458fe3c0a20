//! The control panel: the clock and playback at its top, then each feature's section in the order
//! [`crate::features`] registers them. The panel edits parameters (through the same `Simulation` methods a
//! test calls) and returns every other request as an [`Action`].

use crate::features::{Action, Cx, Features};
use crate::playback::SPEED_RANGE;
use crate::ui::number::{Track, slider};

/// The whole panel: the clock and playback, then every feature's section; returns what the user asked for.
pub fn control_panel(ui: &mut egui::Ui, cx: &mut Cx<'_>, features: &mut Features) -> Vec<Action> {
    let mut actions = Vec::new();
    // Help beside the title, so that play, step and reset keep one line in a phone's drawer.
    ui.horizontal(|ui| {
        ui.heading("mecanum-mrac");
        if ui
            .button(format!("? ({})", cx.platform.help_key().1))
            .on_hover_text("keyboard and mouse shortcuts")
            .clicked()
        {
            actions.push(Action::ToggleHelp);
        }
    });
    ui.horizontal_wrapped(|ui| {
        let label = if cx.playback.playing {
            "Pause (Space)"
        } else {
            "Play (Space)"
        };
        if ui.button(label).clicked() {
            actions.push(Action::TogglePlay);
        }
        if ui.button("Step (Right)").clicked() {
            actions.push(Action::Step);
        }
        if ui.button("Reset (R)").clicked() {
            actions.push(Action::Reset);
        }
    });
    ui.label(clock_text(cx.session.sim.time_s(), cx.live_time_s));
    let playback = &mut *cx.playback;
    ui.add_enabled_ui(!playback.as_fast_as_possible, |ui| {
        slider(
            ui,
            &mut playback.speed,
            SPEED_RANGE,
            "speed ×",
            "×",
            Track::Logarithmic,
        )
    })
    .inner
    .on_hover_text("playback speed as a multiple of real time");
    ui.checkbox(&mut playback.as_fast_as_possible, "as fast as possible");
    ui.checkbox(
        &mut playback.pause_at_end,
        format!(
            "pause at the scenario's end ({:.0} s)",
            cx.session.scenario.duration_s
        ),
    )
    .on_hover_text("off: the run goes on past the scenario's duration (the path and plane follow)");
    if playback.falling_behind {
        ui.colored_label(
            egui::Color32::from_rgb(200, 90, 0),
            "falling behind the requested speed",
        );
    }
    features.sections(cx, ui, &mut actions);
    actions
}

/// The clock: the moment shown, and while scrubbed the live run's time beside it.
pub fn clock_text(shown_s: f64, live_s: Option<f64>) -> String {
    match live_s {
        Some(live) => format!("t = {shown_s:.2} s (live {live:.2} s)"),
        None => format!("t = {shown_s:.2} s"),
    }
}
