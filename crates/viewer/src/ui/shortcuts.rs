//! The keyboard shortcuts, as actions.

use super::super::platform::Platform;
use crate::features::lecture::LectureAction;
use crate::features::view::ViewAction;
use crate::features::{Action, HostAction};

/// The keyboard shortcuts, as actions (none while a text field has focus).
pub fn shortcuts(ctx: &egui::Context, scrubbing: bool, platform: Platform) -> Vec<Action> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    let mut keys = vec![
        (egui::Key::Space, Action::TogglePlay),
        (egui::Key::ArrowRight, Action::Step),
        (egui::Key::R, Action::Reset),
        (egui::Key::F, ViewAction::Reframe.into()),
        (egui::Key::L, LectureAction::Toggle.into()),
        (platform.help_key().0, Action::ToggleHelp),
        (
            platform.screenshot_key().0,
            Action::Host(HostAction::Screenshot),
        ),
        (egui::Key::Home, Action::ScrubTo(Some(0.0))),
        (egui::Key::OpenBracket, Action::ScrubStep(-1)),
        (egui::Key::CloseBracket, Action::ScrubStep(1)),
    ];
    if scrubbing {
        keys.push((egui::Key::End, Action::ScrubTo(None)));
    }
    keys.into_iter()
        .filter(|(key, _)| ctx.input(|i| i.key_pressed(*key)))
        .map(|(_, action)| action)
        .collect()
}
