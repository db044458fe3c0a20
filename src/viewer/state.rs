//! Everything the viewer shows and edits, independent of the window: the session (scenario, simulations,
//! world, plots, events, timeline), the playback clock, the camera, which plots show, the moment being
//! scrubbed, and the layout of the panels. The UI returns [`Action`]s; [`ViewerState::apply`] carries out all
//! but the window's own (screenshots and recording). `egui_kittest` drives [`ViewerState::controls_ui`] and
//! [`ViewerState::timeline_ui`] directly.

use super::action::{Action, HostAction};
use super::platform::Platform;
use super::playback::Playback;
use super::plot_ui::{PlotData, PlotPanels};
use super::plots::PlotBuffers;
use super::scene_view::SceneView;
use super::session::Session;
use super::ui::{self, Controls, EventSettings, FileFields};
use crate::render::camera::{CameraPreset, CameraRig};
use crate::render::scene::FrameScene;
use crate::scenario::Scenario;
use crate::sim::{Divergence, ParamError, Snapshot};
use std::time::Duration;

/// A recorded moment being shown instead of the present.
#[derive(Debug, Clone)]
pub struct Scrub {
    /// Its index in the timeline.
    pub index: usize,
    /// Replaying onwards from it at the playback speed.
    pub replaying: bool,
    /// Recorded moments owed to the wall clock while replaying.
    debt: f64,
    /// Both robots' snapshots there, and the plots as they were then.
    view: Option<(Snapshot, Option<Snapshot>, PlotBuffers, Option<PlotBuffers>)>,
}

/// The viewer's state.
pub struct ViewerState {
    /// Scenario, simulations, world, plots, events and timeline.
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
    /// The moment shown, when scrubbing the timeline.
    pub scrub: Option<Scrub>,
    /// Messages about events that just fired: text and when they stop showing (simulated time, s).
    pub toasts: Vec<(String, f64)>,
    /// The second robot's overrides as typed, one per line.
    pub compare_text: String,
    /// The live-event settings: payload shift (m), push (N·s, direction in degrees), ice (μ).
    pub event_settings: EventSettings,
    /// The platform under the viewer (set by its host).
    pub platform: Platform,
    /// The first plot shown when they do not all fit (the others are tabs).
    pub first_plot: usize,
    /// Where the window is recorded to, as typed.
    pub record_path: String,
    /// Whether the window is recording (the window says).
    pub recording: bool,
    /// The sweep shown as a heat map.
    pub sweep: Option<super::sweep_panel::LoadedSweep>,
    /// The last scene's labels and camera, drawn over the scene by the UI.
    labels: (
        Vec<crate::render::scene::SceneLabel>,
        Option<crate::render::camera::Camera>,
    ),
    last_camera_t: Option<f64>,
    /// The centre of the last scene's deck top, world m.
    robot_world_m: Option<glam::Vec3>,
}

/// The longest simulated time the camera's smoothing catches up on in one frame, s.
const MAX_CAMERA_DT_S: f32 = 0.5;
/// How long an event's toast shows, simulated s.
const TOAST_S: f64 = 3.0;

impl ViewerState {
    /// A viewer on `scenario`, paused at t = 0 unless `play`.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario, play: bool) -> Result<Self, ParamError> {
        let files = FileFields {
            open_path: String::new(),
            sweep_path: String::new(),
            save_path: format!("{}-edited.toml", scenario.slug),
        };
        Ok(Self {
            record_path: format!("{}.mp4", scenario.slug),
            session: Session::new(scenario)?,
            playback: Playback::new(play),
            camera: CameraRig::new(CameraPreset::Default),
            panels: PlotPanels::default(),
            show_help: false,
            files,
            scene_view: SceneView::default(),
            scrub: None,
            toasts: Vec::new(),
            compare_text: String::new(),
            event_settings: EventSettings::default(),
            platform: Platform::default(),
            first_plot: 0,
            recording: false,
            sweep: None,
            labels: (Vec::new(), None),
            last_camera_t: None,
            robot_world_m: None,
        })
    }

    /// Advances the simulation (or the replay of a scrubbed moment) by `wall_dt_s` of wall time at the
    /// playback speed, within `budget`.
    pub fn advance(&mut self, wall_dt_s: f64, budget: Duration) {
        if let Some(scrub) = &mut self.scrub {
            if scrub.replaying {
                scrub.debt += wall_dt_s.clamp(0.0, 0.25)
                    * self.playback.speed
                    * super::timeline::FRAMES_PER_S;
                let steps = scrub.debt.floor();
                scrub.debt -= steps;
                let last = self.session.timeline.len().saturating_sub(1);
                let next = (scrub.index + steps as usize).min(last);
                if next == last {
                    scrub.replaying = false;
                }
                if next != scrub.index {
                    scrub.index = next;
                    scrub.view = None;
                }
            }
            return;
        }
        self.playback.advance(&mut self.session, wall_dt_s, budget);
        let now = self.session.sim.time_s();
        for name in self.session.fired.drain(..) {
            self.toasts.push((name, now + TOAST_S));
        }
        self.toasts.retain(|(_, until)| *until > now);
    }

    /// Simulates until `t_s` (to open with the plots' window already full).
    ///
    /// # Errors
    /// The [`Divergence`] if the simulation diverges on the way.
    pub fn run_to(&mut self, t_s: f64) -> Result<(), Divergence> {
        self.session.run_to(t_s)
    }

    /// Frames follow one another: the simulation runs, or a scrubbed moment is being replayed.
    pub fn running(&self) -> bool {
        match &self.scrub {
            Some(scrub) => scrub.replaying,
            None => self.playback.playing && self.session.sim.divergence().is_none(),
        }
    }

    /// The simulated time shown: the scrubbed moment's, or the present.
    pub fn shown_time_s(&self) -> f64 {
        self.scrub
            .as_ref()
            .and_then(|s| self.session.timeline.time_s(s.index))
            .unwrap_or_else(|| self.session.sim.time_s())
    }

    /// Carries out `action`, except a [`HostAction`], which it returns for the host to carry out.
    pub fn apply(&mut self, action: Action) -> Option<HostAction> {
        match action {
            Action::TogglePlay => match &mut self.scrub {
                Some(scrub) => scrub.replaying = !scrub.replaying,
                None => self.playback.playing = !self.playback.playing,
            },
            Action::Step => {
                self.playback.playing = false;
                // A divergence shows as the status.
                let _ = self.session.step();
            }
            Action::Reset => {
                self.scrub = None;
                self.session.reset();
                self.playback.clear_debt();
            }
            Action::Restore => {
                self.scrub = None;
                self.session.restore();
                self.playback.clear_debt();
            }
            Action::ResetThetaHat => self.session.sim.reset_theta_hat(),
            Action::Load(spec) => {
                self.scrub = None;
                self.session.load(&spec);
                self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
                self.playback.clear_debt();
            }
            Action::LoadText { name, text } => {
                self.scrub = None;
                self.session.load_text(&name, &text);
                self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
                self.playback.clear_debt();
            }
            Action::Camera(preset) => self.camera.set_preset(preset),
            Action::Reframe => self.camera.reframe(),
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::Compare(on) => self.session.set_compare(on),
            Action::CompareOverrides(overrides) => {
                self.session.compare_overrides = overrides;
                self.session.set_compare(true);
            }
            Action::Fire(event) => self.session.fire(&event),
            Action::OpenSweep(path) => match super::sweep_panel::LoadedSweep::load(&path) {
                Ok(sweep) => {
                    self.session.status.clear();
                    self.sweep = Some(sweep);
                }
                Err(e) => self.session.status = e.to_string(),
            },
            Action::ApplySweepPoint { row, second } => {
                if let Some(sweep) = &self.sweep {
                    match self.session.sweep_point_overrides(sweep, row) {
                        Ok(overrides) if second => {
                            self.compare_text = overrides.join("\n");
                            self.session.compare_overrides = overrides;
                            self.session.set_compare(true);
                        }
                        Ok(overrides) => self
                            .session
                            .apply_overrides(&overrides, &sweep.describe(row)),
                        Err(e) => self.session.status = e.to_string(),
                    }
                }
            }
            Action::ScrubTo(None) => self.scrub = None,
            Action::ScrubTo(Some(t_s)) => {
                let index = self.session.timeline.index_at(t_s);
                self.scrub_to(index);
            }
            Action::ScrubStep(delta) => {
                let last = self.session.timeline.len().saturating_sub(1);
                let from = self.scrub.as_ref().map_or(last, |s| s.index);
                let index = from.saturating_add_signed(delta as isize).min(last);
                self.scrub_to(index);
            }
            Action::ContinueHere => {
                if let Some(scrub) = self.scrub.take() {
                    self.session.continue_from(scrub.index);
                    self.playback.clear_debt();
                }
            }
            Action::Host(request) => return Some(request),
        }
        None
    }

    fn scrub_to(&mut self, index: usize) {
        let replaying = self.scrub.as_ref().is_some_and(|s| s.replaying);
        self.playback.playing = false;
        self.scrub = Some(Scrub {
            index,
            replaying,
            debt: 0.0,
            view: None,
        });
    }

    /// The snapshots and plots shown: the scrubbed moment's (computed once per moment), or the present's.
    fn shown(&mut self) -> (Snapshot, Option<Snapshot>) {
        let Some(scrub) = &mut self.scrub else {
            return (
                self.session.sim.snapshot(),
                self.session.second.as_ref().map(|s| s.sim.snapshot()),
            );
        };
        if scrub.view.is_none() {
            let (robot, second) = self.session.snapshots_at(scrub.index);
            let plots = self.session.plots_until(scrub.index, false);
            let second_plots = second.map(|_| self.session.plots_until(scrub.index, true));
            scrub.view = Some((robot, second, plots, second_plots));
        }
        match &scrub.view {
            Some((robot, second, _, _)) => (*robot, *second),
            None => (self.session.sim.snapshot(), None),
        }
    }

    /// The scene for this frame, with the camera advanced by the simulated time since the last one (snapped
    /// while paused, so a camera change shows at once).
    pub fn frame_scene(&mut self) -> FrameScene {
        let (robot, second) = self.shown();
        let t = robot.t_s;
        let dt = if self.running() {
            self.last_camera_t
                .map_or(0.0, |last| (t - last).max(0.0) as f32)
                .min(MAX_CAMERA_DT_S)
        } else {
            f32::INFINITY
        };
        self.last_camera_t = Some(t);
        let scene = self
            .session
            .frame(&mut self.camera, dt, &robot, second.as_ref());
        self.labels = (scene.labels.clone(), Some(scene.camera));
        let plant = self.session.sim.model().params();
        let pose = [robot.pose.x, robot.pose.y, robot.pose.z];
        self.robot_world_m = Some(
            crate::render::scene::world_from_body(plant.slope_rad, pose).transform_point3(
                glam::Vec3::new(0.0, 0.0, crate::render::scene::deck_top_m(plant)),
            ),
        );
        scene
    }

    /// Where the last scene drew the centre of the robot's deck, egui points (window coordinates); `None`
    /// before a scene, or off the scene's area.
    pub fn robot_point(&self) -> Option<egui::Pos2> {
        let (rect, camera, world) = (
            self.scene_view.rect?,
            self.labels.1.as_ref()?,
            self.robot_world_m?,
        );
        let (w, h) = (rect.width().round() as u32, rect.height().round() as u32);
        if w == 0 || h == 0 {
            return None;
        }
        let (x, y) = camera.project_to_pixel(world, w, h)?;
        let point = rect.min + egui::vec2(x, y);
        rect.contains(point).then_some(point)
    }

    /// The control panel alone (what the UI tests drive); returns what the user asked for.
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        Controls {
            session: &mut self.session,
            playback: &mut self.playback,
            camera: &mut self.camera,
            panels: &mut self.panels,
            files: &mut self.files,
            compare_text: &mut self.compare_text,
            events: &mut self.event_settings,
            record_path: &mut self.record_path,
            recording: self.recording,
            sweep: self.sweep.as_ref(),
            platform: self.platform,
        }
        .show(ui)
    }

    /// The timeline bar alone (what the UI tests drive); returns what the user asked for.
    pub fn timeline_ui(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        ui::timeline_bar::timeline(
            ui,
            &self.session.timeline,
            self.scrub.as_ref().map(|s| s.index),
            &self.session.events,
        )
    }

    /// The whole UI: controls on the left, the timeline and plots at the bottom, the scene and its camera in
    /// the centre, toasts for events. Returns what the user asked for (shortcuts included).
    pub fn ui(&mut self, root: &mut egui::Ui) -> Vec<Action> {
        let ctx = root.ctx().clone();
        let mut actions = ui::shortcuts::shortcuts(&ctx, self.scrub.is_some(), self.platform);
        let panel_frame = super::style::unfilled_panel(&ctx.global_style());
        egui::Panel::left("controls")
            .frame(panel_frame)
            .resizable(true)
            .default_size(300.0)
            .show(root, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| actions.extend(self.controls_ui(ui)));
            });
        egui::Panel::bottom("timeline")
            .frame(panel_frame)
            .show(root, |ui| actions.extend(self.timeline_ui(ui)));
        if self.panels.any() {
            self.shown();
            let (robot_plots, second_plots) =
                match self.scrub.as_ref().and_then(|s| s.view.as_ref()) {
                    Some((_, _, plots, second)) => (plots, second.as_ref()),
                    None => (
                        &self.session.plots,
                        self.session.second.as_ref().map(|s| &s.plots),
                    ),
                };
            let label = self.session.second.as_ref().map(|s| s.label.as_str());
            let data = PlotData {
                robot: robot_plots,
                second: second_plots.zip(label),
                events: &self.session.events,
            };
            let panels = self.panels;
            let mut first_plot = self.first_plot;
            egui::Panel::bottom("plots")
                .frame(panel_frame)
                .resizable(true)
                .default_size(280.0)
                .show(root, |ui| {
                    super::plot_ui::plots_ui(ui, &data, &panels, &mut first_plot);
                });
            self.first_plot = first_plot;
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(root, |ui| {
                actions.extend(self.scene_view.show(ui, &mut self.camera));
                if let (Some(rect), Some(camera)) = (self.scene_view.rect, &self.labels.1) {
                    crate::render::hud::paint_labels(
                        &ui.painter_at(rect),
                        &self.labels.0,
                        camera,
                        rect,
                    );
                }
            });
        if let Some(rect) = self.scene_view.rect {
            ui::toasts::toasts(&ctx, rect, &self.toasts);
        }
        if self.show_help {
            actions.extend(ui::help::help(&ctx, self.platform));
        }
        actions
    }
}
