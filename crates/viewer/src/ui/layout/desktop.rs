//! A wide window's control panel: a resizable side panel with the lecture toggle at its top, or the strip
//! it folds to.

use crate::features::Action;
use crate::features::lecture::LectureAction;
use crate::state::ViewerState;

/// The control panel on a wide window; returns what the user asked for.
pub fn side_panel(
    state: &mut ViewerState,
    root: &mut egui::Ui,
    panel_frame: egui::Frame,
) -> Vec<Action> {
    let mut actions = Vec::new();
    let mut lecture = state.features.lecture.on;
    if state.panes.panel_collapsed {
        egui::Panel::left("controls strip")
            .frame(panel_frame)
            .resizable(false)
            .exact_size(34.0)
            .show(root, |ui| {
                if ui
                    .button("▶")
                    .on_hover_text("show the control panel")
                    .clicked()
                {
                    actions.push(Action::TogglePanel);
                }
                if ui
                    .toggle_value(&mut lecture, "L")
                    .on_hover_text("lecture mode (L)")
                    .clicked()
                {
                    actions.push(LectureAction::Toggle.into());
                }
            });
    } else {
        egui::Panel::left("controls")
            .frame(panel_frame)
            .resizable(true)
            // Wide enough for the panel's widest row (play, step, reset, help) on one line; narrower
            // (dragged, or a phone's drawer) the rows wrap.
            .default_size(372.0)
            .show(root, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("◀ hide panel").clicked() {
                        actions.push(Action::TogglePanel);
                    }
                    if ui
                        .toggle_value(&mut lecture, "lecture mode (L)")
                        .on_hover_text(
                            "large text, thick lines, the legend on, the panel as a strip, the camera \
                             closer; Ctrl + plus / minus / 0 scale the UI",
                        )
                        .clicked()
                    {
                        actions.push(LectureAction::Toggle.into());
                    }
                });
                // A bar that takes its own width: egui's floating one lay over the rows' right ends, and a
                // bar that stays in sight tells a projector's audience that the panel scrolls.
                ui.spacing_mut().scroll = egui::style::ScrollStyle::solid();
                egui::ScrollArea::vertical().show(ui, |ui| actions.extend(state.controls_ui(ui)));
            });
    }
    actions
}
