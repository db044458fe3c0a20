//! Everything the viewer shows and edits, independent of the window: the session (scenario, simulations,
//! world, plots, events, timeline, what was said), the playback clock, the camera, the moment being
//! scrubbed, the [`features`](crate::features) and the panes open. The UI returns [`Action`]s;
//! [`ViewerState::apply`] carries out the core's, hands a feature's to it, and returns a [`HostAction`] for
//! the host. The UI itself is [`crate::ui::layout`]; `egui_kittest` drives it directly.

use super::features::{Action, AtMoment, Cx, Features, HostAction};
use super::last_scene::LastScene;
use super::moment::{self, Scrub};
use super::notice::{self, Notice};
use super::platform::Platform;
use super::playback::Playback;
use super::replay::ReplayError;
use super::scene_view::SceneView;
use super::session::Session;
use super::ui::panes::Panes;
use super::ui::toasts::CornerState;
use mecanum_core::scenario::Scenario;
use mecanum_core::sim::{Divergence, ParamError, Simulation};
use mecanum_scene::camera::{CameraPreset, CameraRig};
use mecanum_scene::scene::FrameScene;
use std::time::Duration;

/// The viewer's state.
pub struct ViewerState {
    /// Scenario, simulations, world, plots, events, timeline and what was said.
    pub session: Session,
    /// Play/pause and speed.
    pub playback: Playback,
    /// The camera.
    pub camera: CameraRig,
    /// The features, each with its state.
    pub features: Features,
    /// Which panes are open.
    pub panes: Panes,
    /// The platform under the viewer (set by its host).
    pub platform: Platform,
    /// The central area with the 3D scene.
    pub scene_view: SceneView,
    /// The moment shown, when scrubbing the timeline.
    pub scrub: Option<Scrub>,
    /// What the last scene drew.
    pub last_scene: LastScene,
    /// What the scene's corner remembers between frames.
    pub corner: CornerState,
}

/// The longest simulated time the camera's smoothing catches up on in one frame, s.
const MAX_CAMERA_DT_S: f32 = 0.5;

impl ViewerState {
    /// A viewer on `scenario`, paused at t = 0 unless `play`.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario, play: bool) -> Result<Self, ParamError> {
        let session = Session::new(scenario)?;
        Ok(Self {
            features: Features::new(&session),
            session,
            playback: Playback::new(play),
            camera: CameraRig::new(CameraPreset::Default),
            panes: Panes::default(),
            platform: Platform::default(),
            scene_view: SceneView::default(),
            scrub: None,
            last_scene: LastScene::default(),
            corner: CornerState::default(),
        })
    }

    /// Advances the simulation (or the replay of a scrubbed moment) by `wall_dt_s` of wall time at the
    /// playback speed, within `budget`.
    pub fn advance(&mut self, wall_dt_s: f64, budget: Duration) {
        if let Some(scrub) = &mut self.scrub {
            let last = self.session.timeline.len().saturating_sub(1);
            if let Some(next) = scrub.replay(wall_dt_s, self.playback.speed, last) {
                moment::show(&mut self.scrub, &mut self.session, next);
            }
            return;
        }
        let (t, dt) = (self.session.sim.time_s(), self.session.sim.dt_s());
        let end = self.session.scenario.duration_s;
        self.playback.stop_at_s = (self.playback.pause_at_end && t + 0.5 * dt < end).then_some(end);
        self.playback.advance(&mut self.session, wall_dt_s, budget);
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
            .map_or_else(|| self.session.sim.time_s(), Scrub::live_time_s)
    }

    /// The live simulation (the robot's), also while a moment is shown.
    pub fn live_sim(&self) -> &Simulation {
        self.scrub
            .as_ref()
            .map_or(&self.session.sim, Scrub::live_sim)
    }

    /// The parts the features and the UI work on, borrowed together.
    pub fn parts(&mut self) -> (Cx<'_>, &mut Features) {
        let cx = Cx {
            session: &mut self.session,
            playback: &mut self.playback,
            camera: &mut self.camera,
            panes: &mut self.panes,
            platform: self.platform,
            live_time_s: self.scrub.as_ref().map(Scrub::live_time_s),
        };
        (cx, &mut self.features)
    }

    /// Carries out `action` and what it asks of others, except a [`HostAction`], which it returns for the
    /// host to carry out (the first one, when several are asked for).
    pub fn apply(&mut self, action: Action) -> Option<HostAction> {
        let mut queue = std::collections::VecDeque::from([action]);
        let mut host = None;
        while let Some(action) = queue.pop_front() {
            match self.apply_one(action) {
                Ok(then) => queue.extend(then),
                Err(request) => {
                    host.get_or_insert(request);
                }
            }
        }
        host
    }

    /// Carries out one action; returns what it asks of others, or the host's request.
    fn apply_one(&mut self, action: Action) -> Result<Vec<Action>, HostAction> {
        match action {
            Action::TogglePlay => match &mut self.scrub {
                Some(scrub) => scrub.replaying = !scrub.replaying,
                None => {
                    self.playback.playing = !self.playback.playing;
                    self.playback.stopped_at_end = false;
                }
            },
            Action::Step if self.scrub.is_some() => return Ok(vec![Action::ScrubStep(1)]),
            Action::Step => {
                self.playback.playing = false;
                // A divergence is said by the session.
                let _ = self.session.step();
            }
            Action::Reset => {
                moment::leave(&mut self.scrub, &mut self.session);
                self.playback.stopped_at_end = false;
                self.session.reset();
                self.playback.clear_debt();
            }
            Action::Restore => {
                moment::leave(&mut self.scrub, &mut self.session);
                self.session.restore();
                self.playback.clear_debt();
            }
            Action::ScrubTo(None) => moment::leave(&mut self.scrub, &mut self.session),
            Action::ScrubTo(Some(t_s)) => {
                let index = self.session.timeline.index_at(t_s);
                self.show_moment(index);
            }
            Action::ScrubStep(delta) => {
                let last = self.session.timeline.len().saturating_sub(1);
                let from = self.scrub.as_ref().map_or(last, |s| s.index);
                let index = from.saturating_add_signed(delta as isize).min(last);
                self.show_moment(index);
            }
            Action::ContinueHere => self.continue_here(),
            Action::DismissBranch => self.session.dismiss_branch(),
            Action::SetPauseAtEnd(on) => self.playback.pause_at_end = on,
            Action::ToggleHelp => self.panes.show_help = !self.panes.show_help,
            Action::TogglePanel => self.panes.panel_collapsed = !self.panes.panel_collapsed,
            Action::ToggleDrawer => self.panes.drawer_open = !self.panes.drawer_open,
            Action::Refuse(message) => self.session.refused(message),
            Action::Feature(action) => {
                match Features::at_moment(&action) {
                    AtMoment::Keep => {}
                    AtMoment::Leave => moment::leave(&mut self.scrub, &mut self.session),
                    AtMoment::Continue => self.continue_here(),
                }
                let (mut cx, features) = self.parts();
                return Ok(features.apply(&mut cx, action));
            }
            Action::Host(request) => return Err(request),
        }
        Ok(Vec::new())
    }

    /// Shows a recorded run (`name`: its file name) from its first moment, paused (Play replays it): on its
    /// own, or (`compare`) as the second robot beside the settings shown. A moment shown is left first;
    /// nothing else changes on failure.
    ///
    /// # Errors
    /// [`ReplayError`]: the run is of another path (to compare), or does not replay here.
    pub fn show_run(
        &mut self,
        run: &mecanum_core::recording::Recording,
        name: &str,
        compare: bool,
    ) -> Result<(), ReplayError> {
        moment::leave(&mut self.scrub, &mut self.session);
        let (mut cx, features) = self.parts();
        for then in features.files.show_run(&mut cx, run, name, compare)? {
            self.apply(then);
        }
        Ok(())
    }

    /// Shows moment `index` (paused).
    fn show_moment(&mut self, index: usize) {
        self.playback.playing = false;
        moment::show(&mut self.scrub, &mut self.session, index);
    }

    /// The run continues from the moment shown, if one is: the live simulations are dropped, the shown
    /// moment's (with its edits) go on.
    fn continue_here(&mut self) {
        if let Some(scrub) = self.scrub.take() {
            self.session.continue_from(scrub.index);
            self.playback.clear_debt();
        }
    }

    /// The scene for this frame, with the camera advanced by the simulated time since the last one (snapped
    /// while paused, so a camera change shows at once).
    pub fn frame_scene(&mut self) -> FrameScene {
        let (robot, second) = moment::shown(&mut self.scrub, &self.session);
        let t = robot.t_s;
        let dt = if self.running() {
            self.last_scene
                .t_s
                .map_or(0.0, |last| (t - last).max(0.0) as f32)
                .min(MAX_CAMERA_DT_S)
        } else {
            f32::INFINITY
        };
        let scene = self
            .session
            .frame(&mut self.camera, dt, &robot, second.as_ref());
        let plant = self.session.sim.model().params();
        let pose = [robot.pose.x, robot.pose.y, robot.pose.z];
        self.last_scene = LastScene {
            labels: scene.labels.clone(),
            camera: Some(scene.camera),
            pick_targets: mecanum_scene::picking::targets(
                &robot,
                plant,
                self.session.world.options,
                self.session.world.events(),
            ),
            robot_world_m: Some(
                mecanum_scene::scene::world_from_body(plant.slope_rad, pose).transform_point3(
                    glam::Vec3::new(0.0, 0.0, mecanum_scene::scene::deck_top_m(plant)),
                ),
            ),
            t_s: Some(t),
        };
        scene
    }

    /// Where the last scene drew the centre of the robot's deck, egui points (window coordinates); `None`
    /// before a scene, or off the scene's area.
    pub fn robot_point(&self) -> Option<egui::Pos2> {
        self.project(self.last_scene.robot_world_m?)
    }

    /// The part of the last scene the pointer at `point` (egui points) would name: the nearest within 22
    /// points.
    pub fn scene_part_at(&self, point: egui::Pos2) -> Option<&mecanum_scene::picking::PickTarget> {
        self.last_scene.part_at(self.scene_view.rect?, point)
    }

    /// Where the last scene's camera draws `world` (world m), egui points; `None` behind it or off the scene.
    pub fn project(&self, world: glam::Vec3) -> Option<egui::Pos2> {
        self.last_scene.project(self.scene_view.rect?, world)
    }

    /// The notice the run calls for now, if any (the scenario ended, the robot is lost).
    pub fn notice(&self) -> Option<Notice> {
        if self.scrub.is_none() {
            let diverged = self.session.sim.divergence().map(|d| d.to_string());
            if let Some(why) = notice::lost(&self.session.sim.snapshot(), diverged)
                && self.corner.dismissed_lost.as_deref() != Some(why.as_str())
            {
                return Some(Notice::Lost(why));
            }
        }
        (self.scrub.is_none() && self.playback.stopped_at_end && !self.playback.playing).then_some(
            Notice::Ended {
                duration_s: self.session.scenario.duration_s,
            },
        )
    }
}
