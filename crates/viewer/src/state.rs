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
use mecanum_core::scenario::{Scenario, Setting};
use mecanum_core::sim::{Divergence, ParamError, Simulation, Snapshot};
use mecanum_scene::camera::{CameraPreset, CameraRig};
use mecanum_scene::scene::FrameScene;
use std::time::Duration;

/// A recorded moment being shown instead of the present. While it is, the session's simulations are that
/// moment's (restored exactly), so the panels show and edit its plant and controller, and "continue from
/// here" goes on with them; the live ones wait here.
#[derive(Debug, Clone)]
pub struct Scrub {
    /// Its index in the timeline.
    pub index: usize,
    /// Replaying onwards from it at the playback speed.
    pub replaying: bool,
    /// Recorded moments owed to the wall clock while replaying.
    debt: f64,
    /// Whether the second robot existed at that moment.
    second_then: bool,
    /// The plots as they were then (both robots').
    view: Option<(PlotBuffers, Option<PlotBuffers>)>,
    /// The live simulations (the robot's and the second robot's), put back on returning to the present.
    live: (Simulation, Option<Simulation>),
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
        Vec<mecanum_scene::scene::SceneLabel>,
        Option<mecanum_scene::camera::Camera>,
    ),
    last_camera_t: Option<f64>,
    /// The centre of the last scene's deck top, world m.
    robot_world_m: Option<glam::Vec3>,
    /// What the pointer can name in the last scene.
    pick_targets: Vec<mecanum_scene::picking::PickTarget>,
    /// Playing pauses when the run reaches the scenario's duration (on by default).
    pub pause_at_end: bool,
    /// Lecture mode (see [`Action::ToggleLecture`]).
    pub lecture: bool,
    /// The control panel is collapsed to a strip.
    pub panel_collapsed: bool,
    /// The status message shown over the scene, and until when (UI time, s).
    status_toast: Option<(String, f64)>,
    /// The status last seen, so that a new one is shown once.
    status_seen: String,
    /// A lost-robot notice the user dismissed (shown again when the cause changes).
    dismissed_lost: Option<String>,
    /// What the scene's corner said last frame.
    corner_said: String,
    /// The legend over the scene (on by default).
    pub legend: bool,
    /// The legend on a phone-sized window (folded by default).
    pub legend_narrow: bool,
    /// On a phone-sized window, the control panel's drawer is open.
    pub drawer_open: bool,
    /// The UI scale last set for lecture mode (so that Ctrl+plus and minus are not undone every frame).
    applied_zoom: Option<bool>,
}

/// The egui id of the phone layout's control drawer (an area over the scene).
pub const DRAWER_ID: &str = "controls drawer";

/// Below this window width (points, CSS px on the page) the layout is a phone's: the panel is a drawer,
/// the scene takes the full width, the plots show one at a time.
pub const NARROW_WIDTH_PT: f32 = 800.0;
/// The UI scale in lecture mode: egui's 12.5 pt body text becomes 20.6 px at one pixel per point.
pub const LECTURE_ZOOM: f32 = 1.65;
/// How much closer the camera comes in lecture mode.
const LECTURE_CAMERA_ZOOM: f32 = 0.6;
/// Plot line width in lecture mode, points (1.5 otherwise).
const LECTURE_LINE_WIDTH: f32 = 3.0;

/// How long a status message shows over the scene, s of wall time.
const STATUS_S: f64 = 8.0;

/// The longest simulated time the camera's smoothing catches up on in one frame, s.
const MAX_CAMERA_DT_S: f32 = 0.5;
/// How long an event's toast shows, simulated s.
const TOAST_S: f64 = 3.0;
/// Most event messages shown at once (the newest).
const MAX_TOASTS: usize = 3;

impl ViewerState {
    /// A viewer on `scenario`, paused at t = 0 unless `play`.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario, play: bool) -> Result<Self, ParamError> {
        let files = FileFields {
            open_path: String::new(),
            sweep_path: String::new(),
            run_path: String::new(),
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
            pick_targets: Vec::new(),
            pause_at_end: true,
            lecture: false,
            panel_collapsed: false,
            status_toast: None,
            status_seen: String::new(),
            dismissed_lost: None,
            corner_said: String::new(),
            legend: true,
            legend_narrow: false,
            drawer_open: false,
            applied_zoom: None,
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
                    self.scrub_to(next);
                }
            }
            return;
        }
        let (t, dt) = (self.session.sim.time_s(), self.session.sim.dt_s());
        let end = self.session.scenario.duration_s;
        self.playback.stop_at_s = (self.pause_at_end && t + 0.5 * dt < end).then_some(end);
        self.playback.advance(&mut self.session, wall_dt_s, budget);
        let now = self.session.sim.time_s();
        for name in self.session.fired.drain(..) {
            self.toasts.push((name, now + TOAST_S));
        }
        self.toasts.retain(|(_, until)| *until > now);
        // The newest few: a run opened late, or many events at once, do not fill the corner.
        let older = self.toasts.len().saturating_sub(MAX_TOASTS);
        self.toasts.drain(..older);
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

    /// The live run's simulated time (the present), also while a moment is shown.
    pub fn live_time_s(&self) -> f64 {
        self.scrub
            .as_ref()
            .map_or_else(|| self.session.sim.time_s(), |s| s.live.0.time_s())
    }

    /// The live simulation (the robot's), also while a moment is shown.
    pub fn live_sim(&self) -> &Simulation {
        self.scrub.as_ref().map_or(&self.session.sim, |s| &s.live.0)
    }

    /// Back to the present: the live simulations return (edits made to the shown moment are dropped).
    fn leave_scrub(&mut self) {
        if let Some(scrub) = self.scrub.take() {
            let (robot, second) = scrub.live;
            self.session.sim = robot;
            if let (Some(s), Some(sim)) = (&mut self.session.second, second) {
                s.sim = sim;
            }
        }
    }

    /// Shows a recorded run (`name`: its file name) from its first moment, paused (Play replays it): on its
    /// own, or (`compare`) as the second robot beside the live settings. A moment shown is left first;
    /// nothing else changes on failure.
    ///
    /// # Errors
    /// [`ReplayError`](super::replay::ReplayError): the run is of another scenario (to compare), or does not
    /// replay here.
    pub fn show_run(
        &mut self,
        run: &mecanum_core::recording::Recording,
        name: &str,
        compare: bool,
    ) -> Result<(), super::replay::ReplayError> {
        self.leave_scrub();
        let opened = if compare {
            self.session.compare_run(run, name)
        } else {
            Session::open_run(run, name)
        }?;
        self.session = opened;
        self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
        self.playback.clear_debt();
        self.scrub_to(0);
        Ok(())
    }

    /// Carries out `action`, except a [`HostAction`], which it returns for the host to carry out.
    pub fn apply(&mut self, action: Action) -> Option<HostAction> {
        match action {
            Action::TogglePlay => match &mut self.scrub {
                Some(scrub) => scrub.replaying = !scrub.replaying,
                None => {
                    self.playback.playing = !self.playback.playing;
                    self.playback.stopped_at_end = false;
                }
            },
            Action::Step if self.scrub.is_some() => return self.apply(Action::ScrubStep(1)),
            Action::Step => {
                self.playback.playing = false;
                // A divergence shows as the status.
                let _ = self.session.step();
            }
            Action::Reset => {
                self.leave_scrub();
                self.playback.stopped_at_end = false;
                self.session.reset();
                self.playback.clear_debt();
            }
            Action::Restore => {
                self.leave_scrub();
                self.session.restore();
                self.playback.clear_debt();
            }
            Action::ResetThetaHat => self.session.sim.reset_theta_hat(),
            Action::Load(spec) => {
                self.leave_scrub();
                self.session.load(&spec);
                self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
                self.playback.clear_debt();
            }
            Action::LoadText { name, text } => {
                self.leave_scrub();
                self.session.load_text(&name, &text);
                self.files.save_path = format!("{}-edited.toml", self.session.scenario.slug);
                self.playback.clear_debt();
            }
            Action::Camera(preset) => self.camera.set_preset(preset),
            Action::Reframe => self.camera.reframe(),
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::Compare(on) => {
                self.leave_scrub();
                self.session.set_compare(on);
            }
            Action::CompareOverrides(settings) => {
                self.leave_scrub();
                self.session.compare_overrides = settings;
                self.session.set_compare(true);
            }
            Action::Refuse(message) => self.session.status = message,
            Action::Fire(event) => {
                // An event fired at a shown moment happens there: the run continues from it.
                self.apply(Action::ContinueHere);
                self.session.fire(&event);
            }
            Action::DismissBranch => self.session.dismiss_branch(),
            Action::SetPauseAtEnd(on) => self.pause_at_end = on,
            Action::ToggleLecture => {
                self.lecture = !self.lecture;
                self.panel_collapsed = self.lecture;
                self.legend = self.legend || self.lecture;
                if self.lecture {
                    self.camera.reframe();
                    self.camera.zoom(LECTURE_CAMERA_ZOOM);
                } else {
                    self.camera.reframe();
                }
            }
            Action::TogglePanel => self.panel_collapsed = !self.panel_collapsed,
            Action::ToggleDrawer => self.drawer_open = !self.drawer_open,
            Action::OpenSweep(path) => match super::sweep_panel::LoadedSweep::load(&path) {
                Ok(sweep) => {
                    self.session.status.clear();
                    self.sweep = Some(sweep);
                }
                Err(e) => self.session.status = e.to_string(),
            },
            Action::ShowRun { run, name, compare } => {
                if let Err(e) = self.show_run(&run, &name, compare) {
                    self.session.status = e.to_string();
                }
            }
            Action::ApplySweepPoint { row, second } => {
                self.leave_scrub();
                if let Some(sweep) = &self.sweep {
                    match self.session.sweep_point_settings(sweep, row) {
                        Ok(settings) if second => {
                            let lines: Vec<&str> = settings.iter().map(Setting::text).collect();
                            self.compare_text = lines.join("\n");
                            self.session.compare_overrides = settings;
                            self.session.set_compare(true);
                        }
                        Ok(settings) => {
                            self.session.apply_settings(&settings, &sweep.describe(row))
                        }
                        Err(e) => self.session.status = e.to_string(),
                    }
                }
            }
            Action::ScrubTo(None) => self.leave_scrub(),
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
                // The live simulations are dropped: the shown moment's (with its edits) go on.
                if let Some(scrub) = self.scrub.take() {
                    self.session.continue_from(scrub.index);
                    self.playback.clear_debt();
                }
            }
            Action::Host(request) => return Some(request),
        }
        None
    }

    /// Shows moment `index`: the session's simulations become that moment's, exactly (the live ones are kept
    /// aside the first time).
    fn scrub_to(&mut self, index: usize) {
        self.playback.playing = false;
        let second_then = self
            .session
            .timeline
            .moment(index)
            .is_some_and(|m| m.second.is_some());
        let scrub = match self.scrub.take() {
            Some(scrub) => Scrub {
                index,
                second_then,
                view: None,
                ..scrub
            },
            None => Scrub {
                index,
                replaying: false,
                debt: 0.0,
                second_then,
                view: None,
                live: (
                    self.session.sim.clone(),
                    self.session.second.as_ref().map(|s| s.sim.clone()),
                ),
            },
        };
        let second = self.session.second.as_mut().map(|s| &mut s.sim);
        if let Err(e) = self
            .session
            .timeline
            .restore(index, &mut self.session.sim, second)
        {
            self.session.status = e.to_string();
        }
        self.scrub = Some(scrub);
    }

    /// The snapshots shown: the session's simulations' (a scrubbed moment's, with any edit made there, or the
    /// present's); the scrubbed moment's plots are computed once per moment.
    fn shown(&mut self) -> (Snapshot, Option<Snapshot>) {
        let robot = self.session.sim.snapshot();
        let second = self.session.second.as_ref().map(|s| s.sim.snapshot());
        let Some(scrub) = &mut self.scrub else {
            return (robot, second);
        };
        if scrub.view.is_none() {
            let plots = self.session.plots_until(scrub.index, false);
            let second_plots = scrub
                .second_then
                .then(|| self.session.plots_until(scrub.index, true));
            scrub.view = Some((plots, second_plots));
        }
        (robot, second.filter(|_| scrub.second_then))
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
        self.pick_targets = mecanum_scene::picking::targets(
            &robot,
            plant,
            self.session.world.options,
            self.session.world.events(),
        );
        let pose = [robot.pose.x, robot.pose.y, robot.pose.z];
        self.robot_world_m = Some(
            mecanum_scene::scene::world_from_body(plant.slope_rad, pose).transform_point3(
                glam::Vec3::new(0.0, 0.0, mecanum_scene::scene::deck_top_m(plant)),
            ),
        );
        scene
    }

    /// Where the last scene drew the centre of the robot's deck, egui points (window coordinates); `None`
    /// before a scene, or off the scene's area.
    pub fn robot_point(&self) -> Option<egui::Pos2> {
        self.project(self.robot_world_m?)
    }

    /// The part of the last scene the pointer at `point` (egui points) would name: the nearest within 22
    /// points.
    pub fn scene_part_at(&self, point: egui::Pos2) -> Option<&mecanum_scene::picking::PickTarget> {
        mecanum_scene::picking::nearest(
            &self.pick_targets,
            glam::Vec2::new(point.x, point.y),
            22.0,
            |w| self.project(w).map(|p| glam::Vec2::new(p.x, p.y)),
        )
    }

    /// Where the last scene's camera draws `world` (world m), egui points; `None` behind it or off the scene.
    pub fn project(&self, world: glam::Vec3) -> Option<egui::Pos2> {
        let (rect, camera) = (self.scene_view.rect?, self.labels.1.as_ref()?);
        let (w, h) = (rect.width().round() as u32, rect.height().round() as u32);
        if w == 0 || h == 0 {
            return None;
        }
        let (x, y) = camera.project_to_pixel(world, w, h)?;
        let point = rect.min + egui::vec2(x, y);
        rect.contains(point).then_some(point)
    }

    /// The notice the run calls for now, if any (the scenario ended, the robot is lost).
    pub fn notice(&self) -> Option<super::notice::Notice> {
        if self.scrub.is_none() {
            let diverged = self.session.sim.divergence().map(|d| d.to_string());
            if let Some(why) = super::notice::lost(&self.session.sim.snapshot(), diverged)
                && self.dismissed_lost.as_deref() != Some(why.as_str())
            {
                return Some(super::notice::Notice::Lost(why));
            }
        }
        (self.scrub.is_none() && self.playback.stopped_at_end && !self.playback.playing).then_some(
            super::notice::Notice::Ended {
                duration_s: self.session.scenario.duration_s,
            },
        )
    }

    /// The messages over the scene's corner; returns the actions their buttons ask for.
    fn corner_messages(&mut self, ctx: &egui::Context, scene: egui::Rect) -> Vec<Action> {
        let now = ctx.input(|i| i.time);
        if self.session.status != self.status_seen {
            self.status_seen = self.session.status.clone();
            self.status_toast =
                (!self.status_seen.is_empty()).then(|| (self.status_seen.clone(), now + STATUS_S));
        }
        if let Some((_, until)) = &self.status_toast {
            if *until <= now {
                self.status_toast = None;
            } else {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(until - now));
            }
        }
        let notice = self.notice();
        // egui shows a new area from its second frame: one more frame when what the corner says changes, or
        // a paused viewer would never show it.
        let said = format!("{notice:?}|{:?}|{:?}", self.status_toast, self.toasts);
        if said != self.corner_said {
            self.corner_said = said;
            ctx.request_repaint();
        }
        let answers = ui::toasts::corner(
            ctx,
            scene,
            &ui::toasts::CornerMessages {
                notice: notice.as_ref(),
                status: self.status_toast.as_ref().map(|(s, _)| s.as_str()),
                events: &self.toasts,
                keys: ("F", "R"),
            },
        );
        let mut actions = Vec::new();
        for answer in answers {
            match answer {
                ui::toasts::Answer::Act(action) => actions.push(action),
                ui::toasts::Answer::CloseStatus => self.status_toast = None,
                ui::toasts::Answer::DismissNotice => {
                    if let Some(super::notice::Notice::Lost(why)) = &notice {
                        self.dismissed_lost = Some(why.clone());
                    }
                }
            }
        }
        actions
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
            live_time_s: self.scrub.as_ref().map(|s| s.live.0.time_s()),
            pause_at_end: &mut self.pause_at_end,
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
            self.session.branch.as_ref().map(|b| b.from_s),
        )
    }

    /// The whole UI: controls on the left, the timeline and plots at the bottom, the scene and its camera in
    /// the centre, toasts for events. Returns what the user asked for (shortcuts included).
    pub fn ui(&mut self, root: &mut egui::Ui) -> Vec<Action> {
        let ctx = root.ctx().clone();
        if self.applied_zoom != Some(self.lecture) {
            // Only on a change of mode: Ctrl+plus and minus adjust from there.
            ctx.set_zoom_factor(if self.lecture { LECTURE_ZOOM } else { 1.0 });
            self.applied_zoom = Some(self.lecture);
        }
        let mut actions = ui::shortcuts::shortcuts(&ctx, self.scrub.is_some(), self.platform);
        let panel_frame = super::style::unfilled_panel(&ctx.global_style());
        let narrow = ctx.content_rect().width() < NARROW_WIDTH_PT;
        if narrow {
            actions.extend(self.phone_bar(root, panel_frame));
        } else {
            actions.extend(self.side_panel(root, panel_frame));
        }
        egui::Panel::bottom("timeline")
            .frame(panel_frame)
            .show(root, |ui| actions.extend(self.timeline_ui(ui)));
        if self.panels.any() {
            self.shown();
            let (robot_plots, second_plots) =
                match self.scrub.as_ref().and_then(|s| s.view.as_ref()) {
                    Some((plots, second)) => (plots, second.as_ref()),
                    None => (
                        &self.session.plots,
                        self.session.second.as_ref().map(|s| &s.plots),
                    ),
                };
            let label = self.session.second.as_ref().map(|s| s.label.as_str());
            let data = PlotData {
                line_width: if self.lecture {
                    LECTURE_LINE_WIDTH
                } else {
                    1.5
                },
                robot: robot_plots,
                second: second_plots.zip(label),
                events: &self.session.events,
                branch: self.session.branch.as_ref().map(|b| &b.plots),
            };
            let panels = self.panels;
            let mut first_plot = self.first_plot;
            egui::Panel::bottom(if self.lecture {
                "plots (lecture)"
            } else {
                "plots"
            })
            .frame(panel_frame)
            .resizable(true)
            // A phone shows one plot; a lecture's larger text wraps titles and keys onto more rows.
            .default_size(if narrow {
                160.0
            } else if self.lecture {
                175.0
            } else {
                280.0
            })
            .show(root, |ui| {
                let layout = if narrow {
                    super::plot_ui::PlotLayout::Phone
                } else {
                    super::plot_ui::PlotLayout::Window
                };
                super::plot_ui::plots_ui(ui, &data, &panels, &mut first_plot, layout);
            });
            self.first_plot = first_plot;
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(root, |ui| {
                actions.extend(self.scene_view.show(ui, &mut self.camera));
                if let (Some(rect), Some(camera)) = (self.scene_view.rect, &self.labels.1) {
                    mecanum_render::hud::paint_labels(
                        &ui.painter_at(rect),
                        &self.labels.0,
                        camera,
                        rect,
                    );
                }
            });
        if let Some(rect) = self.scene_view.rect
            && let Some(pointer) = ctx.pointer_hover_pos()
            && rect.contains(pointer)
            && !ctx.input(|i| i.pointer.any_down())
            && let Some(part) = self.scene_part_at(pointer)
        {
            egui::Area::new(egui::Id::unique("scene hover"))
                .fixed_pos(pointer + egui::vec2(16.0, 16.0))
                .order(egui::Order::Tooltip)
                .interactable(false)
                .show(&ctx, |ui| {
                    egui::Frame::popup(&ctx.global_style()).show(ui, |ui| {
                        ui.label(egui::RichText::new(&part.name).strong());
                        ui.label(&part.detail);
                    });
                });
        }
        if let Some(rect) = self.scene_view.rect {
            let facts = ui::legend::LegendFacts {
                second: self.session.second.as_ref().map(|s| s.label.as_str()),
                branch: self.session.branch.is_some(),
                gravity: self.session.world.options.show_gravity,
                force_scale_n_per_m: self.session.world.options.force_scale_n_per_m,
            };
            // On a phone or a small scene the legend starts folded (it would cover most of the scene); one
            // tap opens it.
            let compact = narrow || rect.width() < 700.0 || rect.height() < 400.0;
            let shown = if compact {
                self.legend_narrow
            } else {
                self.legend
            };
            if ui::legend::legend(&ctx, rect, shown, &facts) {
                if compact {
                    self.legend_narrow = !self.legend_narrow;
                } else {
                    self.legend = !self.legend;
                }
            }
            actions.extend(self.corner_messages(&ctx, rect));
        }
        if narrow && self.drawer_open {
            actions.extend(self.drawer(&ctx));
        }
        if self.show_help {
            actions.extend(ui::help::help(&ctx, self.platform));
        }
        actions
    }

    /// The control panel on a wide window: a resizable side panel, or the strip it collapses to.
    fn side_panel(&mut self, root: &mut egui::Ui, panel_frame: egui::Frame) -> Vec<Action> {
        let mut actions = Vec::new();
        if self.panel_collapsed {
            egui::Panel::left("controls strip")
                .frame(panel_frame)
                .resizable(false)
                .exact_size(34.0)
                .show(root, |ui| {
                    if ui
                        .button("▶")
                        .on_hover_text("show the control panel")
                        .clicked()
                    {
                        actions.push(Action::TogglePanel);
                    }
                    let mut lecture = self.lecture;
                    if ui
                        .toggle_value(&mut lecture, "L")
                        .on_hover_text("lecture mode (L)")
                        .clicked()
                    {
                        actions.push(Action::ToggleLecture);
                    }
                });
        } else {
            egui::Panel::left("controls")
                .frame(panel_frame)
                .resizable(true)
                // Wide enough for the panel's widest row (play, step, reset, help) on one line; narrower
                // (dragged, or a phone's drawer) the rows wrap.
                .default_size(372.0)
                .show(root, |ui| {
                    ui.horizontal(|ui| {
                        if ui.button("◀ hide panel").clicked() {
                            actions.push(Action::TogglePanel);
                        }
                        let mut lecture = self.lecture;
                        if ui
                            .toggle_value(&mut lecture, "lecture mode (L)")
                            .on_hover_text(
                                "large text, thick lines, the legend on, the panel as a strip, the \
                                 camera closer; Ctrl + plus / minus / 0 scale the UI",
                            )
                            .clicked()
                        {
                            actions.push(Action::ToggleLecture);
                        }
                    });
                    // A bar that takes its own width: egui's floating one lay over the rows' right ends, and a
                    // bar that stays in sight tells a projector's audience that the panel scrolls.
                    ui.spacing_mut().scroll = egui::style::ScrollStyle::solid();
                    egui::ScrollArea::vertical()
                        .show(ui, |ui| actions.extend(self.controls_ui(ui)));
                });
        }
        actions
    }

    /// On a phone: a bar along the top with the drawer's button, play/pause and the clock.
    fn phone_bar(&mut self, root: &mut egui::Ui, panel_frame: egui::Frame) -> Vec<Action> {
        let mut actions = Vec::new();
        egui::Panel::top("phone bar")
            .frame(panel_frame)
            .show(root, |ui| {
                ui.horizontal(|ui| {
                    let label = if self.drawer_open {
                        "× close"
                    } else {
                        "≡ controls"
                    };
                    if ui.button(label).clicked() {
                        actions.push(Action::ToggleDrawer);
                    }
                    let play = if self.playback.playing {
                        "Pause"
                    } else {
                        "Play"
                    };
                    if ui.button(play).clicked() {
                        actions.push(Action::TogglePlay);
                    }
                    let live = self.scrub.as_ref().map(|s| s.live.0.time_s());
                    ui.label(ui::controls::clock_text(self.session.sim.time_s(), live));
                });
            });
        actions
    }

    /// On a phone: the control panel as a drawer over the scene's left side.
    fn drawer(&mut self, ctx: &egui::Context) -> Vec<Action> {
        let mut actions = Vec::new();
        let screen = ctx.content_rect();
        let top = self
            .scene_view
            .rect
            .map_or(screen.top() + 40.0, |r| r.top());
        let width = (screen.width() * 0.92).min(340.0);
        let frame = egui::Frame::side_top_panel(&ctx.global_style())
            .stroke(egui::Stroke::new(1.0, egui::Color32::from_gray(150)));
        // Down to the window's bottom edge, frame included, so that nothing under it (the timeline's buttons)
        // peeks out below.
        let height = (screen.bottom() - top - frame.total_margin().sum().y).max(0.0);
        egui::Area::new(egui::Id::unique(DRAWER_ID))
            .fixed_pos(egui::pos2(screen.left(), top))
            .order(egui::Order::Foreground)
            .show(ctx, |ui| {
                frame.show(ui, |ui| {
                    ui.set_width(width);
                    ui.set_height(height);
                    egui::ScrollArea::vertical()
                        .auto_shrink([false, false])
                        .max_height(height)
                        .show(ui, |ui| actions.extend(self.controls_ui(ui)));
                });
            });
        actions
    }
}
