//! "Open sweep…": a `sweep.csv` written by `mecanum-mrac sweep` shown as a heat map ([`heat_map`]); a cell
//! clicked applies that point's values to the running robot, or with Shift to the second robot.

pub mod heat_map;
pub mod loaded;

use super::second_robot::SecondAction;
use super::{AtMoment, Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use loaded::LoadedSweep;
use std::path::PathBuf;

/// The sweep panel: the path typed and the sweep open.
#[derive(Debug, Default)]
pub struct SweepPanel {
    /// Path typed into "sweep".
    pub path: String,
    /// The sweep shown as a heat map.
    pub loaded: Option<LoadedSweep>,
}

/// What the sweep panel asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SweepAction {
    /// Load a sweep table (a `sweep.csv` or its directory) to show as a heat map.
    Open(PathBuf),
    /// Apply row `row` of the loaded sweep to the running robot, or (`second`) to the second robot.
    ApplyPoint {
        /// The row.
        row: usize,
        /// To the second robot instead.
        second: bool,
    },
}

impl Feature for SweepPanel {
    type Action = SweepAction;
    // Under the scenario's files: a sweep is another file to open.
    const PLACE: Place = Place::Beside;

    fn new(_session: &Session) -> Self {
        Self::default()
    }

    /// "Open sweep…" and, once one is open, its heat map (where the platform opens paths).
    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        if !cx.platform.opens_paths() {
            return;
        }
        ui.horizontal(|ui| {
            let label = ui.label("sweep");
            ui.add(
                egui::TextEdit::singleline(&mut self.path)
                    .hint_text("dir/sweep.csv")
                    .desired_width(150.0),
            )
            .labelled_by(label.id);
            if ui
                .button("Open sweep…")
                .on_hover_text(
                    "a sweep.csv written by `mecanum-mrac sweep` (its manifest.json beside it)",
                )
                .clicked()
            {
                actions.push(SweepAction::Open(self.path.trim().into()).into());
            }
        });
        if let Some(sweep) = &self.loaded {
            heat_map::sweep_ui(ui, sweep, actions);
        }
    }

    fn at_moment(action: &SweepAction) -> AtMoment {
        match action {
            SweepAction::Open(_) => AtMoment::Keep,
            SweepAction::ApplyPoint { .. } => AtMoment::Leave,
        }
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: SweepAction) -> Vec<Action> {
        match action {
            SweepAction::Open(path) => match LoadedSweep::load(&path) {
                Ok(sweep) => {
                    cx.session.notices.hush();
                    self.loaded = Some(sweep);
                }
                Err(e) => cx.session.refused(e.to_string()),
            },
            SweepAction::ApplyPoint { row, second } => {
                let Some(sweep) = &self.loaded else {
                    return Vec::new();
                };
                match sweep.point_settings(row) {
                    Ok(settings) if second => {
                        return vec![SecondAction::Overrides(settings).into()];
                    }
                    Ok(settings) => cx.session.apply_settings(&settings, &sweep.describe(row)),
                    Err(e) => cx.session.refused(e.to_string()),
                }
            }
        }
        Vec::new()
    }
}
