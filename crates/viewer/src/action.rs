//! What the UI asks for beyond editing a parameter: the viewer state carries out most actions itself
//! ([`crate::state::ViewerState::apply`]); the [`HostAction`]s go to the host (files, downloads,
//! links, screenshots and recording differ between the desktop and a browser).

use mecanum_core::sim::Event;
use mecanum_scene::camera::CameraPreset;
use std::path::PathBuf;

/// A request from the UI.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Play or pause.
    TogglePlay,
    /// Pause and take one step of dt.
    Step,
    /// Back to t = 0 and θ̂ = θ̂(0), keeping the edits.
    Reset,
    /// Undo every edit and reset.
    Restore,
    /// θ̂ back to θ̂(0), time running on.
    ResetThetaHat,
    /// Open a scenario (built-in name or path).
    Load(String),
    /// Open a scenario from TOML text (a file picked in the browser): its name for messages, and the text.
    LoadText {
        /// The file's name (`robot.toml`).
        name: String,
        /// Its contents.
        text: String,
    },
    /// A camera preset (following the robot again).
    Camera(CameraPreset),
    /// Follow the robot at the preset's distance, keeping the angles.
    Reframe,
    /// Show or hide the shortcuts.
    ToggleHelp,
    /// Add or remove the second robot.
    Compare(bool),
    /// Set the second robot's settings and start it again from now.
    CompareOverrides(Vec<mecanum_core::scenario::Setting>),
    /// Say why what was typed was not taken (a setting that does not parse).
    Refuse(String),
    /// Fire an event now, at both robots.
    Fire(Box<Event>),
    /// Show the recorded moment at this time, s (scrubbing); `None` returns to the present.
    ScrubTo(Option<f64>),
    /// One recorded moment back (−1) or forward (+1) while scrubbing.
    ScrubStep(i32),
    /// Continue the run from the moment shown (dropping what came after it).
    ContinueHere,
    /// Forget the faint branch "continue from here" left.
    DismissBranch,
    /// Whether playing pauses at the scenario's end.
    SetPauseAtEnd(bool),
    /// Lecture mode on or off: a large UI scale, thick plot lines, the legend on, the panel as a strip,
    /// the camera closer.
    ToggleLecture,
    /// Show or hide the control panel (hidden, it is a narrow strip).
    TogglePanel,
    /// Open or close the control panel's drawer (a phone-sized window).
    ToggleDrawer,
    /// Load a sweep table (a `sweep.csv` or its directory) to show as a heat map.
    OpenSweep(PathBuf),
    /// What only the host can do.
    Host(HostAction),
    /// Show a recorded run read by the host (`name`: its file name): on its own, or (`compare`) as the
    /// second robot beside the run shown, both from t = 0 on one timeline.
    ShowRun {
        /// The run.
        run: Box<mecanum_core::recording::Recording>,
        /// Its file name, for messages.
        name: String,
        /// As the second robot.
        compare: bool,
    },
    /// Apply row `row` of the loaded sweep to the running robot, or (`second`) to the comparison robot.
    ApplySweepPoint {
        /// The row.
        row: usize,
        /// To the second robot instead.
        second: bool,
    },
}

/// A request only the host can carry out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HostAction {
    /// Show the browser's file picker for a scenario (the page answers with [`Action::LoadText`]).
    PickScenarioFile,
    /// Save the current settings as a scenario file (in a browser: download it under this file name).
    Save(PathBuf),
    /// Put a link to the current settings on the clipboard and in the address bar (in a browser).
    CopyLink,
    /// Write the window (scene and UI) as a PNG (in a browser: download it).
    Screenshot,
    /// Start or stop recording the window as a video to this path.
    Record(Option<PathBuf>),
    /// Read a recorded run (`run.mcap`, or `run.csv` with its `run.json`) and show it ([`Action::ShowRun`]).
    OpenRun {
        /// The file.
        path: PathBuf,
        /// As the second robot beside the run shown.
        compare: bool,
    },
    /// Show the browser's file picker for a recording (the page answers with [`Action::ShowRun`]).
    PickRunFile {
        /// As the second robot beside the run shown.
        compare: bool,
    },
}
