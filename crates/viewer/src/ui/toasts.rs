//! Messages over the scene's top-right corner, where the eye is and where nothing in the panels moves: a
//! notice that needs an answer (the scenario ended, the robot is lost), the newest message of the notice
//! queue (a saved file with its full path, a refused value, an error), and the events that just fired.

use crate::features::Action;
use crate::features::view::ViewAction;
use crate::notice::Notice;
use crate::notices::Notices;

/// How long a message shows over the scene, s of wall time.
const MESSAGE_S: f64 = 8.0;
/// How long an event's message shows, simulated s.
const EVENT_S: f64 = 3.0;
/// Most event messages shown at once (the newest).
const MOST_EVENTS: usize = 3;

/// What the corner remembers between frames.
#[derive(Debug, Default)]
pub struct CornerState {
    /// The message shown (its serial in the notices) and until when, UI time s.
    shown: Option<(u64, f64)>,
    /// The newest message seen, so that a new one shows once.
    seen: u64,
    /// A lost-robot notice the user dismissed (shown again when the cause changes).
    pub dismissed_lost: Option<String>,
    /// What the corner said last frame.
    said: String,
}

impl CornerState {
    /// Draws the corner of `scene` for this frame: `notice`, the newest message of `notices` for a few
    /// seconds (until closed), and the events said within the few simulated seconds up to `shown_t_s`;
    /// returns the actions its buttons ask for.
    pub fn show(
        &mut self,
        ctx: &egui::Context,
        scene: egui::Rect,
        notice: Option<&Notice>,
        notices: &Notices,
        shown_t_s: f64,
    ) -> Vec<Action> {
        let now = ctx.input(|i| i.time);
        match notices.latest() {
            Some(latest) if latest.serial != self.seen => {
                self.seen = latest.serial;
                self.shown = Some((latest.serial, now + MESSAGE_S));
            }
            Some(_) => {}
            None => self.shown = None,
        }
        if let Some((_, until)) = self.shown {
            if until <= now {
                self.shown = None;
            } else {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(until - now));
            }
        }
        let message = self
            .shown
            .and_then(|_| notices.latest())
            .map(|s| s.text.as_str());
        let events: Vec<&str> = notices
            .events_in(shown_t_s - EVENT_S, shown_t_s, MOST_EVENTS)
            .into_iter()
            .map(|s| s.text.as_str())
            .collect();
        // egui shows a new area from its second frame: one more frame when what the corner says changes, or
        // a paused viewer would never show it.
        let said = format!("{notice:?}|{message:?}|{events:?}");
        if said != self.said {
            self.said = said;
            ctx.request_repaint();
        }
        let answers = corner(
            ctx,
            scene,
            &CornerMessages {
                notice,
                message,
                events: &events,
                keys: ("F", "R"),
            },
        );
        let mut actions = Vec::new();
        for answer in answers {
            match answer {
                Answer::Act(action) => actions.push(action),
                Answer::CloseMessage => self.shown = None,
                Answer::DismissNotice => {
                    if let Some(Notice::Lost(why)) = notice {
                        self.dismissed_lost = Some(why.clone());
                    }
                }
            }
        }
        actions
    }
}

/// What the corner shows this frame.
pub struct CornerMessages<'a> {
    /// The notice, if any.
    pub notice: Option<&'a Notice>,
    /// The newest message, while it shows.
    pub message: Option<&'a str>,
    /// Events that just fired.
    pub events: &'a [&'a str],
    /// The keys named on the buttons (re-frame, reset).
    pub keys: (&'a str, &'a str),
}

/// What the user answered.
#[derive(Debug, Clone)]
pub enum Answer {
    /// A button that maps to an action.
    Act(Action),
    /// Close the message.
    CloseMessage,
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
    if messages.notice.is_none() && messages.message.is_none() && messages.events.is_empty() {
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
                                    answers.push(Answer::Act(ViewAction::Reframe.into()));
                                }
                                if ui.button("Dismiss").clicked() {
                                    answers.push(Answer::DismissNotice);
                                }
                            });
                        }
                    }
                });
            }
            if let Some(message) = messages.message {
                plate(true).show(ui, |ui| {
                    ui.set_max_width(width);
                    // Top-aligned, the text wrapped within the plate: a long message (a run opened, a path)
                    // stays on screen at a phone's width instead of running off the left edge.
                    ui.horizontal_top(|ui| {
                        if ui.small_button("×").on_hover_text("close").clicked() {
                            answers.push(Answer::CloseMessage);
                        }
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(message).color(egui::Color32::WHITE),
                            )
                            .wrap(),
                        );
                    });
                });
            }
            for text in messages.events {
                plate(true).show(ui, |ui| {
                    ui.colored_label(egui::Color32::WHITE, format!("event: {text}"));
                });
            }
        });
    answers
}
