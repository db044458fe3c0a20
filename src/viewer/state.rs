//! Everything the viewer shows and edits, independent of the window: the session (scenario, simulation,
//! world, plots), the playback clock, the camera, which plots show, and the layout of the panels. The UI
//! returns [`Action`]s; [`ViewerState::apply`] carries out all but the window's own (a screenshot).
//! `egui_kittest` drives [`ViewerState::controls_ui`] directly.

use super::action::Action;
use super::panels::{self, Controls, FileFields};
use super::playback::Playback;
use super::plot_ui::PlotPanels;
use super::scene_view::SceneView;
use super::session::Session;
use crate::render::camera::{CameraPreset, CameraRig};
use crate::render::scene::FrameScene;
use crate::scenario::Scenario;
use crate::sim::{Divergence, ParamError};
use std::time::Duration;

/// The viewer's state.
pub struct ViewerState {
    /// Scenario, simulation, world and plots.
    pub session: Session,
    /// Play/pause and speed.
    pub playback: Playback,
    /// The camera.
    pub camera: CameraRig,
    /// Which plots are visible.
    pub panels: PlotPanels,
    /// Show the shortcut help.
    pub show_help: bool,
    /// Open and save paths typed in the panel.
    pub files: FileFields,
    /// The central area with the 3D scene.
    pub scene_view: SceneView,
    last_camera_t: Option<f64>,
}

/// The longest simulated time the camera's smoothing catches up on in one frame, s.
const MAX_CAMERA_DT_S: f32 = 0.5;

impl ViewerState {
    /// A viewer on `scenario`, paused at t = 0 unless `play`.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario, play: bool) -> Result<Self, ParamError> {
        let files = FileFields {
            open_path: String::new(),
            save_path: format!("{}-edited.toml", scenario.slug),
        };
        Ok(Self {
            session: Session::new(scenario)?,
            playback: Playback::new(play),
            camera: CameraRig::new(CameraPreset::Default),
            panels: PlotPanels::default(),
            show_help: false,
            files,
            scene_view: SceneView::default(),
            last_camera_t: None,
        })
    }

    /// Advances the simulation by `wall_dt_s` of wall time at the playback speed, within `budget`.
    pub fn advance(&mut self, wall_dt_s: f64, budget: Duration) {
        self.playback.advance(&mut self.session, wall_dt_s, budget);
    }

    /// Simulates until `t_s` (to open with the plots' window already full).
    ///
    /// # Errors
    /// The [`Divergence`] if the simulation diverges on the way.
    pub fn run_to(&mut self, t_s: f64) -> Result<(), Divergence> {
        self.session.run_to(t_s)
    }

    /// Frames follow one another: the simulation is running.
    pub fn running(&self) -> bool {
        self.playback.playing && self.session.sim.divergence().is_none()
    }

    /// Carries out `action`; [`Action::Screenshot`] is the window's and is ignored here.
    pub fn apply(&mut self, action: Action) {
        match action {
            Action::TogglePlay => self.playback.playing = !self.playback.playing,
            Action::Step => {
                self.playback.playing = false;
                // A divergence shows as the status.
                let _ = self.session.step();
            }
            Action::Reset => {
                self.session.reset();
                self.playback.clear_debt();
            }
            Action::Restore => {
                self.session.restore();
                self.playback.clear_debt();
            }
            Action::ResetThetaHat => self.session.sim.reset_theta_hat(),
            Action::Load(spec) => {
                self.session.load(&spec);
                self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
                self.playback.clear_debt();
            }
            Action::Save(path) => self.session.save(&path),
            Action::Camera(preset) => self.camera.set_preset(preset),
            Action::Reframe => self.camera.reframe(),
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::Screenshot => {}
        }
    }

    /// The scene for this frame, with the camera advanced by the simulated time since the last one (snapped
    /// while paused, so a camera change shows at once).
    pub fn frame_scene(&mut self) -> FrameScene {
        let t = self.session.sim.time_s();
        let dt = if self.playback.playing {
            self.last_camera_t
                .map_or(0.0, |last| (t - last).max(0.0) as f32)
                .min(MAX_CAMERA_DT_S)
        } else {
            f32::INFINITY
        };
        self.last_camera_t = Some(t);
        self.session.frame(&mut self.camera, dt)
    }

    /// The control panel alone (what the UI tests drive); returns what the user asked for.
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        Controls {
            session: &mut self.session,
            playback: &mut self.playback,
            camera: &mut self.camera,
            panels: &mut self.panels,
            files: &mut self.files,
        }
        .show(ui)
    }

    /// The whole UI: controls on the left, plots at the bottom, the scene and its camera in the centre.
    /// Returns what the user asked for (shortcuts included).
    pub fn ui(&mut self, root: &mut egui::Ui) -> Vec<Action> {
        let ctx = root.ctx().clone();
        let mut actions = panels::shortcuts(&ctx);
        // Panels without a fill of their own: the window image's backdrop is the panel colour already, and a
        // fill would shade every panel pixel again whenever a part of the panel is repainted.
        let panel_frame =
            egui::Frame::side_top_panel(&ctx.global_style()).fill(egui::Color32::TRANSPARENT);
        egui::Panel::left("controls")
            .frame(panel_frame)
            .resizable(true)
            .default_size(300.0)
            .show(root, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| actions.extend(self.controls_ui(ui)));
            });
        if self.panels.any() {
            egui::Panel::bottom("plots")
                .frame(panel_frame)
                .resizable(true)
                .default_size(260.0)
                .show(root, |ui| {
                    super::plot_ui::plots_ui(ui, &self.session.plots, &self.panels);
                });
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(root, |ui| {
                actions.extend(self.scene_view.show(ui, &mut self.camera));
            });
        if self.show_help {
            actions.extend(panels::help(&ctx));
        }
        actions
    }
}
