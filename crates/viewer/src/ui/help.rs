//! The shortcut help window.

use super::super::platform::Platform;
use crate::features::Action;

/// The shortcut help window; `Some(ToggleHelp)` when it is closed.
pub fn help(ctx: &egui::Context, platform: Platform) -> Option<Action> {
    let mut close = false;
    egui::Window::new("Shortcuts")
        .collapsible(false)
        .show(ctx, |ui| {
            egui::Grid::new("keys").show(ui, |ui| {
                for (k, what) in [
                    ("Space", "play / pause"),
                    ("Right arrow", "single step of dt"),
                    ("R", "reset to t = 0 and θ̂ = θ̂(0)"),
                    ("F or double-click", "re-frame the robot"),
                    ("drag", "orbit"),
                    ("scroll", "zoom"),
                    (
                        "right-drag or shift-drag",
                        "pan (switches to the free camera)",
                    ),
                    (platform.screenshot_key().1, "screenshot"),
                    ("Home / End", "first recorded moment / back to the present"),
                    ("[ / ]", "one recorded moment back / forward"),
                    (
                        "L",
                        "lecture mode: large text, thick lines, legend, panel as a strip",
                    ),
                    (
                        "Ctrl + plus / minus / 0",
                        "larger / smaller / normal UI scale",
                    ),
                    (platform.help_key().1, "this help"),
                ] {
                    ui.label(k);
                    ui.label(what);
                    ui.end_row();
                }
            });
            close = ui.button("Close").clicked();
        });
    close.then_some(Action::ToggleHelp)
}
