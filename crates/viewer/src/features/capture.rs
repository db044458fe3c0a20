//! Capture: a screenshot of the window, and recording it as a video (where the platform has ffmpeg).

use super::{Cx, Feature, Place};
use crate::features::{Action, HostAction};
use crate::session::Session;

/// Where the video goes, and whether the window is recording.
#[derive(Debug)]
pub struct Capture {
    /// Where the window is recorded to, as typed.
    pub path: String,
    /// Whether the window is recording (the host says).
    pub recording: bool,
}

/// Capture asks the host, not the viewer: it has no actions of its own.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CaptureAction {}

impl Feature for Capture {
    type Action = CaptureAction;
    // Under the view: what is seen, kept.
    const PLACE: Place = Place::Beside;

    fn new(session: &Session) -> Self {
        Self {
            path: format!("{}.mp4", session.scenario.slug),
            recording: false,
        }
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let can_record = cx.platform.can_record();
        ui.horizontal_wrapped(|ui| {
            if ui
                .button(format!("Screenshot ({})", cx.platform.screenshot_key().1))
                .clicked()
            {
                actions.push(Action::Host(HostAction::Screenshot));
            }
            // Recording pipes frames to ffmpeg, which a page does not have.
            if can_record {
                let label = if self.recording {
                    "Stop recording"
                } else {
                    "Record video"
                };
                if ui.button(label).clicked() {
                    actions.push(Action::Host(HostAction::Record(
                        (!self.recording).then(|| self.path.trim().into()),
                    )));
                }
            }
        });
        // The video's path on a line of its own, as wide as the panel: "to" never ends a line without its
        // field, and more of a long path shows.
        if can_record {
            ui.horizontal(|ui| {
                let field = ui.label("to");
                ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(f32::INFINITY))
                    .labelled_by(field.id);
            });
        }
    }

    fn apply(&mut self, _cx: &mut Cx<'_>, action: CaptureAction) -> Vec<Action> {
        match action {}
    }
}
