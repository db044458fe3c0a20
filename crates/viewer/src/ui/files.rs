//! The control panel's files: a built-in or a file to open, the settings to save, a sweep to show.

use super::super::action::{Action, HostAction};
use super::Controls;
use mecanum_core::scenario::builtin;

/// The text fields for opening and saving a scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileFields {
    /// Path typed into "open".
    pub open_path: String,
    /// Path typed into "save".
    pub save_path: String,
    /// Path typed into "sweep".
    pub sweep_path: String,
    /// Path typed into "run".
    pub run_path: String,
}

/// "Open run…" (`what`, replayed on the timeline) and "Compare with run…"; `request(compare)` is what the
/// host is asked for: a path's file on the desktop, the file picker in a browser.
fn run_buttons(
    ui: &mut egui::Ui,
    what: &str,
    request: impl Fn(bool) -> HostAction,
    actions: &mut Vec<Action>,
) {
    if ui
        .button("Open run…")
        .on_hover_text(format!("{what}: replayed on the timeline"))
        .clicked()
    {
        actions.push(Action::Host(request(false)));
    }
    if ui
        .button("Compare with run…")
        .on_hover_text(
            "a recording of this scenario as the second robot, beside the settings shown, both from t = 0",
        )
        .clicked()
    {
        actions.push(Action::Host(request(true)));
    }
}

impl Controls<'_> {
    pub(super) fn scenario(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let scenario = &self.session.scenario;
        ui.label(format!("Scenario: {}", scenario.file.name));
        egui::ComboBox::from_label("built-in scenario")
            .selected_text(scenario.slug.clone())
            .show_ui(ui, |ui| {
                for b in builtin::BUILTIN {
                    if ui.selectable_label(scenario.slug == b.key, b.key).clicked() {
                        actions.push(Action::Load(b.key.to_string()));
                    }
                }
            });
        let files = &mut *self.files;
        if self.platform.is_browser() {
            ui.horizontal(|ui| {
                if ui
                    .button("Open TOML…")
                    .on_hover_text("a scenario file from this computer")
                    .clicked()
                {
                    actions.push(Action::Host(HostAction::PickScenarioFile));
                }
                run_buttons(
                    ui,
                    "a recording (simulate --out run.mcap) from this computer",
                    |compare| HostAction::PickRunFile { compare },
                    actions,
                );
            });
            ui.horizontal(|ui| {
                if ui
                    .button("Copy link")
                    .on_hover_text(
                        "a link to this scenario with the settings as edited (set=… as the command line's --set)",
                    )
                    .clicked()
                {
                    actions.push(Action::Host(HostAction::CopyLink));
                }
            });
        }
        ui.horizontal(|ui| {
            if self.platform.is_browser() {
                return;
            }
            let label = ui.label("open");
            ui.add(
                egui::TextEdit::singleline(&mut files.open_path)
                    .hint_text("path/to/scenario.toml")
                    .desired_width(150.0),
            )
            .labelled_by(label.id);
            if ui.button("Open TOML").clicked() {
                actions.push(Action::Load(files.open_path.trim().to_string()));
            }
        });
        if !self.platform.is_browser() {
            ui.horizontal(|ui| {
                let label = ui.label("run");
                ui.add(
                    egui::TextEdit::singleline(&mut files.run_path)
                        .hint_text("run.mcap or run.csv")
                        .desired_width(150.0),
                )
                .labelled_by(label.id);
            });
            ui.horizontal(|ui| {
                let path = std::path::PathBuf::from(files.run_path.trim());
                run_buttons(
                    ui,
                    "a recording (simulate --out run.mcap), or a CSV with its metrics JSON beside it",
                    |compare| HostAction::OpenRun {
                        path: path.clone(),
                        compare,
                    },
                    actions,
                );
            });
        }
        ui.horizontal(|ui| {
            let label = ui.label("save");
            ui.add(egui::TextEdit::singleline(&mut files.save_path).desired_width(150.0))
                .labelled_by(label.id);
            let save = if self.platform.is_browser() {
                "Save as TOML (download)"
            } else {
                "Save as TOML"
            };
            if ui.button(save).clicked() {
                actions.push(Action::Host(HostAction::Save(
                    files.save_path.trim().into(),
                )));
            }
        });
    }

    /// "Open sweep…" and, once one is open, its heat map.
    pub(super) fn sweep(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let files = &mut *self.files;
        ui.horizontal(|ui| {
            let label = ui.label("sweep");
            ui.add(
                egui::TextEdit::singleline(&mut files.sweep_path)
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
                actions.push(Action::OpenSweep(files.sweep_path.trim().into()));
            }
        });
        if let Some(sweep) = self.sweep {
            crate::sweep_panel::sweep_ui(ui, sweep, actions);
        }
    }
}
