//! Messages over the scene's top-right corner, where the eye is and where nothing in the panels moves: a
//! notice that needs an answer (the scenario ended, the robot is lost), the last status (a saved file with
//! its full path, a refused value, an error), and the events that just fired.

use super::super::action::Action;
use super::super::notice::Notice;

/// What the corner shows this frame.
pub struct CornerMessages<'a> {
    /// The notice, if any.
    pub notice: Option<&'a Notice>,
    /// The last status message, while it shows.
    pub status: Option<&'a str>,
    /// Events that just fired.
    pub events: &'a [(String, f64)],
    /// The keys named on the buttons (re-frame, reset).
    pub keys: (&'a str, &'a str),
}

/// What the user answered.
#[derive(Debug, Clone)]
pub enum Answer {
    /// A button that maps to an action.
    Act(Action),
    /// Close the status message.
    CloseStatus,
    /// Hide the notice until its cause returns.
    DismissNotice,
}

fn plate(dark: bool) -> egui::Frame {
    let fill = if dark {
        egui::Color32::from_rgba_unmultiplied(40, 40, 48, 225)
    } else {
        egui::Color32::from_rgba_unmultiplied(255, 250, 235, 240)
    };
    egui::Frame::new()
        .fill(fill)
        .stroke(egui::Stroke::new(1.0, egui::Color32::from_gray(120)))
        .inner_margin(egui::Margin::symmetric(10, 6))
}

/// Draws `messages` in the top-right corner of `scene`; returns what was clicked.
pub fn corner(
    ctx: &egui::Context,
    scene: egui::Rect,
    messages: &CornerMessages<'_>,
) -> Vec<Answer> {
    let mut answers = Vec::new();
    if messages.notice.is_none() && messages.status.is_none() && messages.events.is_empty() {
        return answers;
    }
    let width = (scene.width() * 0.45).clamp(220.0, 520.0);
    egui::Area::new(egui::Id::unique("scene corner messages"))
        .pivot(egui::Align2::RIGHT_TOP)
        .fixed_pos(scene.right_top() + egui::vec2(-10.0, 10.0))
        .show(ctx, |ui| {
            ui.set_max_width(width);
            if let Some(notice) = messages.notice {
                plate(false).show(ui, |ui| {
                    ui.set_max_width(width);
                    match notice {
                        Notice::Ended { duration_s } => {
                            ui.label(format!(
                                "The scenario ends at {duration_s:.2} s: paused there. The world \
                                 runs on past it if you continue."
                            ));
                            ui.horizontal(|ui| {
                                if ui.button("Continue past the end").clicked() {
                                    answers.push(Answer::Act(Action::TogglePlay));
                                }
                                if ui.button("Keep running at the end from now on").clicked() {
                                    answers.push(Answer::Act(Action::SetPauseAtEnd(false)));
                                    answers.push(Answer::Act(Action::TogglePlay));
                                }
                            });
                        }
                        Notice::Lost(why) => {
                            ui.colored_label(egui::Color32::from_rgb(160, 30, 30), why);
                            ui.horizontal(|ui| {
                                if ui
                                    .button(format!("Reset the run ({})", messages.keys.1))
                                    .clicked()
                                {
                                    answers.push(Answer::Act(Action::Reset));
                                }
                                if ui
                                    .button(format!("Re-frame ({})", messages.keys.0))
                                    .clicked()
                                {
                                    answers.push(Answer::Act(Action::Reframe));
                                }
                                if ui.button("Dismiss").clicked() {
                                    answers.push(Answer::DismissNotice);
                                }
                            });
                        }
                    }
                });
            }
            if let Some(status) = messages.status {
                plate(true).show(ui, |ui| {
                    ui.set_max_width(width);
                    // Top-aligned, the text wrapped within the plate: a long message (a run opened, a path)
                    // stays on screen at a phone's width instead of running off the left edge.
                    ui.horizontal_top(|ui| {
                        if ui.small_button("×").on_hover_text("close").clicked() {
                            answers.push(Answer::CloseStatus);
                        }
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(status).color(egui::Color32::WHITE),
                            )
                            .wrap(),
                        );
                    });
                });
            }
            for (text, _) in messages.events {
                plate(true).show(ui, |ui| {
                    ui.colored_label(egui::Color32::WHITE, format!("event: {text}"));
                });
            }
        });
    answers
}
