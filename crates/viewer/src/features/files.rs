//! Scenario files and recorded runs: a built-in or a file to open, the settings to save (or, in a browser,
//! download and link), and a recording to replay on the timeline or to compare with.

use super::{Cx, Feature, Place};
use crate::features::{Action, HostAction};
use crate::replay::ReplayError;
use crate::session::Session;
use mecanum_core::recording::Recording;
use mecanum_core::scenario::builtin;

/// The text fields for opening and saving a scenario, and opening a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileFields {
    /// Path typed into "open".
    pub open_path: String,
    /// Path typed into "save".
    pub save_path: String,
    /// Path typed into "run".
    pub run_path: String,
}

/// The files section's fields.
#[derive(Debug)]
pub struct Files {
    /// What was typed.
    pub fields: FileFields,
}

/// What the files section (or the host, with a file read) asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum FilesAction {
    /// Open a scenario (built-in name or path).
    Load(String),
    /// Open a scenario from TOML text (a file picked in the browser): its name for messages, and the text.
    LoadText {
        /// The file's name (`robot.toml`).
        name: String,
        /// Its contents.
        text: String,
    },
    /// Show a recorded run read by the host (`name`: its file name) from its first moment, paused: on its
    /// own, or (`compare`) as the second robot beside the settings shown, both from t = 0 on one timeline.
    ShowRun {
        /// The run.
        run: Box<Recording>,
        /// Its file name, for messages.
        name: String,
        /// As the second robot.
        compare: bool,
    },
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

/// The file a scenario's edited settings are saved to by default.
fn save_path(session: &Session) -> String {
    format!("{}-edited.toml", session.scenario.slug)
}

impl Feature for Files {
    type Action = FilesAction;
    const PLACE: Place = Place::Own;

    fn new(session: &Session) -> Self {
        Self {
            fields: FileFields {
                save_path: save_path(session),
                ..FileFields::default()
            },
        }
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let scenario = &cx.session.scenario;
        ui.label(format!("Scenario: {}", scenario.file.name));
        egui::ComboBox::from_label("built-in scenario")
            .selected_text(scenario.slug.clone())
            .show_ui(ui, |ui| {
                for b in builtin::BUILTIN {
                    if ui.selectable_label(scenario.slug == b.key, b.key).clicked() {
                        actions.push(FilesAction::Load(b.key.to_string()).into());
                    }
                }
            });
        let files = &mut self.fields;
        if cx.platform.is_browser() {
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
            if cx.platform.is_browser() {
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
                actions.push(FilesAction::Load(files.open_path.trim().to_string()).into());
            }
        });
        if !cx.platform.is_browser() {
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
            let save = if cx.platform.is_browser() {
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

    fn apply(&mut self, cx: &mut Cx<'_>, action: FilesAction) -> Vec<Action> {
        match action {
            FilesAction::Load(spec) => cx.session.load(&spec),
            FilesAction::LoadText { name, text } => cx.session.load_text(&name, &text),
            FilesAction::ShowRun { run, name, compare } => {
                match self.show_run(cx, &run, &name, compare) {
                    Ok(shown) => return shown,
                    Err(e) => {
                        cx.session.refused(e.to_string());
                        return Vec::new();
                    }
                }
            }
        }
        self.opened(cx);
        Vec::new()
    }
}

impl Files {
    /// Shows the recorded run `run` (`name`: its file name) in place of the session: on its own, or
    /// (`compare`) as the second robot beside the settings shown. Returns what shows its first moment,
    /// paused (Play replays it); nothing changes on failure.
    ///
    /// # Errors
    /// [`ReplayError`]: the run is of another path (to compare), or does not replay here.
    pub fn show_run(
        &mut self,
        cx: &mut Cx<'_>,
        run: &Recording,
        name: &str,
        compare: bool,
    ) -> Result<Vec<Action>, ReplayError> {
        let opened = if compare {
            cx.session.compare_run(run, name)
        } else {
            Session::open_run(run, name)
        }?;
        *cx.session = opened;
        self.opened(cx);
        Ok(vec![Action::ScrubTo(Some(0.0))])
    }

    /// A session was opened: its file name to save to, and no time owed.
    fn opened(&mut self, cx: &mut Cx<'_>) {
        self.fields.save_path = save_path(cx.session);
        cx.playback.clear_debt();
    }
}
