//! The second robot: the comparison toggle and its overrides (`KEY=VALUE` lines, as `--compare-set`).

use super::{Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use mecanum_core::scenario::Setting;

/// The second robot's overrides as typed.
#[derive(Debug, Default)]
pub struct SecondRobot {
    /// The overrides, one `KEY=VALUE` per line.
    pub text: String,
}

/// What the second robot's section (or a sweep point, or a link) asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum SecondAction {
    /// Add or remove the second robot.
    Compare(bool),
    /// Set the second robot's settings (its overrides' text becomes theirs) and start it again from now.
    Overrides(Vec<Setting>),
}

impl Feature for SecondRobot {
    type Action = SecondAction;
    const PLACE: Place = Place::Own;

    fn new(_session: &Session) -> Self {
        Self::default()
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let mut on = cx.session.second.is_some();
        let label = cx
            .session
            .second
            .as_ref()
            .map_or("compare with a second robot".to_string(), |s| {
                format!("compare with: {}", s.label)
            });
        if ui
            .checkbox(&mut on, label)
            .on_hover_text(
                "a second robot from the same state on the same path: the scenario's [compare], or \
                 adaptation off; the overrides below apply on top",
            )
            .changed()
        {
            actions.push(SecondAction::Compare(on).into());
        }
        let hint = "controller.adapt=false\ncontroller.k=[20,20,20]";
        let field = ui.label("second robot's overrides (KEY=VALUE per line)");
        ui.add(
            egui::TextEdit::multiline(&mut self.text)
                .hint_text(hint)
                .desired_rows(2)
                .desired_width(260.0),
        )
        .labelled_by(field.id);
        if ui.button("Apply overrides").clicked() {
            let settings: Result<Vec<_>, _> = self
                .text
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .map(|l| mecanum_core::scenario::Setting::parse("the second robot's overrides:", l))
                .collect();
            actions.push(match settings {
                Ok(settings) => SecondAction::Overrides(settings).into(),
                Err(e) => Action::Refuse(mecanum_core::error_text(&e)),
            });
        }
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: SecondAction) -> Vec<Action> {
        match action {
            SecondAction::Compare(on) => cx.session.set_compare(on),
            SecondAction::Overrides(settings) => {
                let lines: Vec<&str> = settings.iter().map(Setting::text).collect();
                self.text = lines.join("\n");
                cx.session.compare_overrides = settings;
                cx.session.set_compare(true);
            }
        }
        Vec::new()
    }
}
