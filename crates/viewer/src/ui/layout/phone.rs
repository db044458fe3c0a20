//! A phone-sized window: a bar along the top with the drawer's button, play/pause and the clock, and the
//! control panel as a drawer over the scene's left side.

use super::DRAWER_ID;
use super::panel::clock_text;
use crate::features::Action;
use crate::state::ViewerState;

/// The bar along the top; returns what the user asked for.
pub fn bar(state: &mut ViewerState, root: &mut egui::Ui, panel_frame: egui::Frame) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::Panel::top("phone bar")
        .frame(panel_frame)
        .show(root, |ui| {
            ui.horizontal(|ui| {
                let label = if state.panes.drawer_open {
                    "× close"
                } else {
                    "≡ controls"
                };
                if ui.button(label).clicked() {
                    actions.push(Action::ToggleDrawer);
                }
                let play = if state.playback.playing {
                    "Pause"
                } else {
                    "Play"
                };
                if ui.button(play).clicked() {
                    actions.push(Action::TogglePlay);
                }
                let live = state.scrub.as_ref().map(|s| s.live_time_s());
                ui.label(clock_text(state.session.sim.time_s(), live));
            });
        });
    actions
}

/// The control panel as a drawer over the scene's left side; returns what the user asked for.
pub fn drawer(state: &mut ViewerState, ctx: &egui::Context) -> Vec<Action> {
    let mut actions = Vec::new();
    let screen = ctx.content_rect();
    let top = state
        .scene_view
        .rect
        .map_or(screen.top() + 40.0, |r| r.top());
    let width = (screen.width() * 0.92).min(340.0);
    let frame = egui::Frame::side_top_panel(&ctx.global_style())
        .stroke(egui::Stroke::new(1.0, egui::Color32::from_gray(150)));
    // Down to the window's bottom edge, frame included, so that nothing under it (the timeline's buttons)
    // peeks out below.
    let height = (screen.bottom() - top - frame.total_margin().sum().y).max(0.0);
    egui::Area::new(egui::Id::unique(DRAWER_ID))
        .fixed_pos(egui::pos2(screen.left(), top))
        .order(egui::Order::Foreground)
        .show(ctx, |ui| {
            frame.show(ui, |ui| {
                ui.set_width(width);
                ui.set_height(height);
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .max_height(height)
                    .show(ui, |ui| actions.extend(state.controls_ui(ui)));
            });
        });
    actions
}
