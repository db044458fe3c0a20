//! The viewer's features, each owning its state, its actions and its section of the control panel (as bevy's
//! plugins do): the world and controller edits, the second robot, live events, scenario files and recorded
//! runs, the sweep panel, the camera and plots, capture (screenshots, video) and lecture mode. The playback
//! clock, the timeline and the moment shown are the viewer's core ([`crate::state`]); the layouts that place
//! the sections are in [`crate::ui`].
//!
//! A feature is a type implementing [`Feature`] in its own file or folder here, and one line in the
//! [`features!`] list below, which gives it a field of [`Features`], a variant of [`FeatureAction`] (with
//! `From` into [`Action`]), a place among the panel's sections, and its share of [`Features::apply`].

pub mod capture;
pub mod controller;
pub mod events;
pub mod files;
pub mod lecture;
pub mod second_robot;
pub mod sweep;
pub mod view;
pub mod world;

use crate::platform::Platform;
use crate::playback::Playback;
use crate::session::Session;
use crate::ui::panes::Panes;
use mecanum_scene::camera::CameraRig;
use std::path::PathBuf;

/// A request from the UI: the viewer's core carries out most ([`crate::state::ViewerState::apply`]), a
/// feature its own, the host the [`HostAction`]s.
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
    /// Show or hide the shortcuts.
    ToggleHelp,
    /// Show or hide the control panel (hidden, it is a narrow strip).
    TogglePanel,
    /// Open or close the control panel's drawer (a phone-sized window).
    ToggleDrawer,
    /// Say why what was typed was not taken (a setting that does not parse).
    Refuse(String),
    /// What one feature carries out.
    Feature(FeatureAction),
    /// What only the host can do.
    Host(HostAction),
}

/// A request only the host can carry out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HostAction {
    /// Show the browser's file picker for a scenario (the page answers with [`files::FilesAction::LoadText`]).
    PickScenarioFile,
    /// Save the current settings as a scenario file (in a browser: download it under this file name).
    Save(PathBuf),
    /// Put a link to the current settings on the clipboard and in the address bar (in a browser).
    CopyLink,
    /// Write the window (scene and UI) as a PNG (in a browser: download it).
    Screenshot,
    /// Start or stop recording the window as a video to this path.
    Record(Option<PathBuf>),
    /// Read a recorded run (`run.mcap`, or `run.csv` with its `run.json`) and show it ([`files::FilesAction::ShowRun`]).
    OpenRun {
        /// The file.
        path: PathBuf,
        /// As the second robot beside the run shown.
        compare: bool,
    },
    /// Show the browser's file picker for a recording (the page answers with [`files::FilesAction::ShowRun`]).
    PickRunFile {
        /// As the second robot beside the run shown.
        compare: bool,
    },
}

/// What a feature's section and actions work on: the viewer's shared core.
pub struct Cx<'a> {
    /// Scenario, simulations, world, plots, events, timeline and what was said.
    pub session: &'a mut Session,
    /// Play/pause and speed.
    pub playback: &'a mut Playback,
    /// The camera.
    pub camera: &'a mut CameraRig,
    /// Which panes of the window are open.
    pub panes: &'a mut Panes,
    /// The platform under the viewer.
    pub platform: Platform,
    /// The live run's time (s) while a recorded moment is shown (the session then holds that moment).
    pub live_time_s: Option<f64>,
}

/// Where a feature's section sits in the control panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// A section of its own, after a separator.
    Own,
    /// Right under the section before it (no separator).
    Beside,
    /// No section.
    None,
}

/// What a feature's action needs of a recorded moment shown when it arrives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtMoment {
    /// Nothing: it applies to the moment shown, or to neither.
    Keep,
    /// Back to the present first (edits made to the moment are dropped).
    Leave,
    /// The run continues from the moment first (an event fired there happens there).
    Continue,
}

/// One feature: its state is the type, its requests are [`Feature::Action`].
pub trait Feature {
    /// What its section (or anyone) can ask of it.
    type Action: std::fmt::Debug + Clone + PartialEq;
    /// Where its section sits.
    const PLACE: Place;

    /// The feature as a viewer on `session` starts it.
    fn new(session: &Session) -> Self;

    /// Its section of the control panel; requests go to `actions`.
    fn section(&mut self, _cx: &mut Cx<'_>, _ui: &mut egui::Ui, _actions: &mut Vec<Action>) {}

    /// What `action` needs of a moment shown.
    fn at_moment(_action: &Self::Action) -> AtMoment {
        AtMoment::Leave
    }

    /// Carries out `action`; returns what it asks of the others (carried out next, in order).
    fn apply(&mut self, cx: &mut Cx<'_>, action: Self::Action) -> Vec<Action>;
}

/// Declares the features: each `field: Type => Variant` line registers one.
macro_rules! features {
    ($($field:ident: $feature:ty => $variant:ident),* $(,)?) => {
        /// Every feature, in the order of their sections in the control panel.
        pub struct Features {
            $(
                #[doc = concat!("The `", stringify!($field), "` feature.")]
                pub $field: $feature,
            )*
        }

        /// An action of one feature.
        #[derive(Debug, Clone, PartialEq)]
        pub enum FeatureAction {
            $(
                #[doc = concat!("An action of [`", stringify!($feature), "`].")]
                $variant(<$feature as Feature>::Action),
            )*
        }

        $(
            impl From<<$feature as Feature>::Action> for Action {
                fn from(action: <$feature as Feature>::Action) -> Self {
                    Action::Feature(FeatureAction::$variant(action))
                }
            }
        )*

        impl Features {
            /// Every feature as a viewer on `session` starts them.
            pub fn new(session: &Session) -> Self {
                Self { $($field: <$feature as Feature>::new(session),)* }
            }

            /// The features' sections of the control panel, in order.
            pub fn sections(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
                $(
                    match <$feature as Feature>::PLACE {
                        Place::Own => {
                            ui.separator();
                            self.$field.section(cx, ui, actions);
                        }
                        Place::Beside => self.$field.section(cx, ui, actions),
                        Place::None => {}
                    }
                )*
            }

            /// What `action` needs of a moment shown.
            pub fn at_moment(action: &FeatureAction) -> AtMoment {
                match action {
                    $(FeatureAction::$variant(a) => <$feature as Feature>::at_moment(a),)*
                }
            }

            /// Carries out `action` by its feature; returns what it asks of the others.
            pub fn apply(&mut self, cx: &mut Cx<'_>, action: FeatureAction) -> Vec<Action> {
                match action {
                    $(FeatureAction::$variant(a) => self.$field.apply(cx, a),)*
                }
            }
        }
    };
}

features! {
    world: world::WorldEdits => World,
    controller: controller::ControllerEdits => Controller,
    second: second_robot::SecondRobot => Second,
    events: events::LiveEvents => Events,
    files: files::Files => Files,
    sweep: sweep::SweepPanel => Sweep,
    view: view::View => View,
    capture: capture::Capture => Capture,
    lecture: lecture::Lecture => Lecture,
}
