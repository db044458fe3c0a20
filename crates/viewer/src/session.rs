//! What the viewer is showing: the scenario as loaded, the running simulation (and a second robot to compare
//! against), the world drawn around them, the plot buffers, the events so far and the timeline; and what can
//! be done to them as a whole (step, reset, restore, load, save, fire an event, continue from a moment).

use super::notices::{Kind, Notices};
use super::plots::PlotBuffers;
use super::timeline::Timeline;
use mecanum_core::scenario::{Scenario, ScenarioError, Setting};
use mecanum_core::sim::{Divergence, Event, Gains, ParamError, PlantParams, Simulation, Snapshot};
use mecanum_scene::camera::CameraRig;
use mecanum_scene::scene::{FrameScene, SceneOptions};
use mecanum_scene::world::{Horizon, World};

/// Why a scenario could not be opened in the viewer.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file or name is not a valid scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The scenario is valid but its simulation cannot start.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// The second robot of a comparison.
pub struct Second {
    /// Its simulation.
    pub sim: Simulation,
    /// Its name.
    pub label: String,
    /// Its plot buffers.
    pub plots: PlotBuffers,
}

/// The viewer's scenario, simulations, world, plots, events and timeline.
pub struct Session {
    /// The scenario as loaded (what "Restore scenario values" returns to).
    pub scenario: Scenario,
    /// The running simulation.
    pub sim: Simulation,
    /// The second robot, when comparing.
    pub second: Option<Second>,
    /// The overrides of the second robot (`KEY=VALUE`, like `--compare-set`).
    pub compare_overrides: Vec<Setting>,
    /// The world drawn around the robots (it runs on past the scenario's duration).
    pub world: World,
    /// Rolling plot data.
    pub plots: PlotBuffers,
    /// Events that have happened: time (s) and name, in order.
    pub events: Vec<(f64, String)>,
    /// Every state recorded, for scrubbing.
    pub timeline: Timeline,
    /// What the viewer said: what was done, what was refused and why, the events that fired.
    pub notices: Notices,
    /// The future abandoned by the last "continue from here", drawn faint until dismissed.
    pub branch: Option<Branch>,
}

/// The run as it went on before "continue from here" took an earlier moment: its plot lines after the fork
/// (the 3D trail is kept by the world).
#[derive(Debug, Clone)]
pub struct Branch {
    /// Where the runs part, simulated s.
    pub from_s: f64,
    /// The robot's samples after the fork (up to a plot window's length).
    pub plots: PlotBuffers,
}

impl Session {
    /// A session on `scenario` at t = 0 (without a second robot).
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario) -> Result<Self, ParamError> {
        Self::with_second(scenario, None)
    }

    /// A session on `scenario` at t = 0 with `second` (at t = 0 too) beside it from the first moment.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn with_second(scenario: Scenario, second: Option<Second>) -> Result<Self, ParamError> {
        let sim = Simulation::new(scenario.config.clone())?;
        let world = World::new(&scenario, SceneOptions::default(), Horizon::Rolling);
        let mut session = Self {
            timeline: Timeline::new(sim.dt_s()),
            scenario,
            sim,
            second,
            compare_overrides: Vec::new(),
            world,
            plots: PlotBuffers::default(),
            events: Vec::new(),
            notices: Notices::default(),
            branch: None,
        };
        session.record();
        Ok(session)
    }

    fn record(&mut self) {
        let s = self.sim.snapshot();
        let r = self.sim.model().params().wheel_radius_m;
        self.world.record(&s, r);
        self.plots.offer(&s);
        if let Some(second) = &mut self.second {
            let s2 = second.sim.snapshot();
            self.world
                .record_second(&s2, second.sim.model().params().wheel_radius_m);
            second.plots.offer(&s2);
        }
        self.timeline
            .record(&self.sim, self.second.as_ref().map(|s| &s.sim));
    }

    /// Takes one step of dt (both robots), recording it; `Err` (also said as refused) once the
    /// simulation diverged. A second robot that diverges stops where it is.
    ///
    /// # Errors
    /// The [`Divergence`].
    pub fn step(&mut self) -> Result<(), Divergence> {
        let before = self.sim.last_event();
        if let Err(d) = self.sim.step() {
            self.refused(d.to_string());
            return Err(d);
        }
        // A second robot that diverged stays where it is, said once.
        if let Some(second) = &mut self.second
            && second.sim.divergence().is_none()
            && let Err(d) = second.sim.step()
        {
            let said = format!("{}: {d}", second.label);
            self.refused(said);
        }
        if let Some(i) = self.sim.last_event()
            && before != Some(i)
        {
            let event = &self.sim.events()[i];
            let name = event.name(i);
            self.world
                .mark_event(&self.sim.snapshot(), event, name.clone());
            self.events.push((self.sim.time_s(), name.clone()));
            self.say(Kind::Event, name);
        }
        self.record();
        Ok(())
    }

    /// Simulates (recording trail and plots) until the simulated time reaches `t_s`.
    ///
    /// # Errors
    /// The [`Divergence`] if the simulation diverges on the way.
    pub fn run_to(&mut self, t_s: f64) -> Result<(), Divergence> {
        let dt = self.sim.dt_s();
        while self.sim.time_s() + 0.5 * dt < t_s {
            self.step()?;
        }
        Ok(())
    }

    /// Back to t = 0 and θ̂ = θ̂(0), keeping the edited parameters (and the second robot, from the same start).
    pub fn reset(&mut self) {
        self.sim.reset();
        if let Some(second) = &mut self.second {
            second.sim.reset();
            second.plots.clear();
        }
        self.world.reset();
        self.branch = None;
        self.plots.clear();
        self.events.clear();
        self.timeline.clear();
        self.notices.clear();
        self.record();
    }

    /// Undoes every edit: the scenario's plant, gains and options, and resets.
    pub fn restore(&mut self) {
        match Simulation::new(self.scenario.config.clone()) {
            Ok(sim) => {
                self.sim = sim;
                let compare = self.second.is_some();
                self.second = None;
                self.reset();
                if compare {
                    self.set_compare(true);
                }
                self.done("restored the scenario's values");
            }
            Err(e) => self.refused(e.to_string()),
        }
    }

    /// Opens another scenario (a built-in name or a path); on failure it says why and nothing changes.
    pub fn load(&mut self, spec: &str) {
        let opened = Scenario::load(spec, &[])
            .map_err(LoadError::from)
            .and_then(|s| Ok(Self::new(s)?));
        match opened {
            Ok(session) => {
                *self = session;
                self.done(format!("loaded {spec}"));
            }
            Err(e) => self.refused(e.to_string()),
        }
    }

    /// Opens a scenario from TOML `text` (a file named `name`, for messages and the slug); on failure  it
    /// says why and nothing changes.
    pub fn load_text(&mut self, name: &str, text: &str) {
        let slug = std::path::Path::new(name).file_stem().map_or_else(
            || "scenario".to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let opened = Scenario::from_toml(&slug, name, text, &[])
            .map_err(LoadError::from)
            .and_then(|s| Ok(Self::new(s)?));
        match opened {
            Ok(session) => {
                *self = session;
                self.done(format!("loaded {name}"));
            }
            Err(e) => self.refused(mecanum_core::error_text(&e)),
        }
    }

    /// Adds or removes the second robot. Switched on, it is the scenario's `[compare]` (or adaptation off)
    /// with [`Session::compare_overrides`], starting from the robot's state now.
    pub fn set_compare(&mut self, on: bool) {
        if !on {
            self.second = None;
            self.world.clear_second();
            return;
        }
        match self.scenario.comparison(&self.compare_overrides) {
            Ok(comparison) => match Simulation::new(comparison.scenario.config.clone()) {
                Ok(mut sim) => {
                    let c = &comparison.scenario.config;
                    let from_here = sim.restore(
                        &self.sim.checkpoint(),
                        c.plant.clone(),
                        c.controller.clone(),
                    );
                    match from_here {
                        Ok(()) => {
                            self.world.clear_second();
                            self.second = Some(Second {
                                sim,
                                label: comparison.label,
                                plots: PlotBuffers::default(),
                            });
                            self.record();
                            self.notices.hush();
                        }
                        Err(e) => self.refused(e.to_string()),
                    }
                }
                Err(e) => self.refused(e.to_string()),
            },
            Err(e) => self.refused(e.to_string()),
        }
    }

    /// Fires `event` now, at both robots (a push, a payload shift, ice).
    pub fn fire(&mut self, event: &Event) {
        let name = event.name(self.events.len());
        if let Err(e) = self.sim.apply_event(event) {
            self.refused(e.to_string());
        }
        if let Some(second) = &mut self.second
            && let Err(e) = second.sim.apply_event(event)
        {
            let said = format!("{}: {e}", second.label);
            self.refused(said);
        }
        self.world
            .mark_event(&self.sim.snapshot(), event, name.clone());
        self.events.push((self.sim.time_s(), name.clone()));
        self.say(Kind::Event, name);
    }

    /// The snapshots of both robots at timeline moment `index` (the present when out of range).
    pub fn snapshots_at(&self, index: usize) -> (Snapshot, Option<Snapshot>) {
        self.timeline
            .snapshots(index, &self.sim, self.second.as_ref().map(|s| &s.sim))
            .unwrap_or_else(|| {
                (
                    self.sim.snapshot(),
                    self.second.as_ref().map(|s| s.sim.snapshot()),
                )
            })
    }

    /// Continues the run from timeline moment `index` with the simulations as they are now (restored to that
    /// moment by the scrub, with any edit made there): everything recorded after it is dropped, and what the
    /// robot did after it becomes the faint [`Branch`] until dismissed.
    pub fn continue_from(&mut self, index: usize) {
        let Some(t) = self.timeline.time_s(index) else {
            return;
        };
        let mut branch = PlotBuffers::default();
        let end = self.timeline.index_at(t + branch.window_s);
        if end > index {
            self.fill_plots(&mut branch, index, end, false);
            self.branch = Some(Branch {
                from_s: t,
                plots: branch,
            });
            self.world.fork_after(t);
        }
        self.timeline.truncate_after(index);
        self.world.truncate_after(t);
        self.events.retain(|(at, _)| *at <= t);
        self.notices.forget_after(t);
        let had_second = self
            .timeline
            .moment(index)
            .is_some_and(|m| m.second.is_some());
        if !had_second {
            // The second robot was switched on after that moment: it did not exist then.
            self.second = None;
            self.world.clear_second();
        }
        self.plots = self.plots_until(index, false);
        let second_plots = self.second.is_some().then(|| self.plots_until(index, true));
        if let (Some(second), Some(plots)) = (&mut self.second, second_plots) {
            second.plots = plots;
        }
        self.done(format!("continued from t = {t:.2} s"));
    }

    /// Forgets the abandoned branch.
    pub fn dismiss_branch(&mut self) {
        self.branch = None;
        self.world.clear_branch();
    }

    /// The plot buffers as they were at timeline moment `index` (of the second robot when `second`).
    pub fn plots_until(&self, index: usize, second: bool) -> PlotBuffers {
        let mut plots = PlotBuffers::default();
        let Some(end_s) = self.timeline.time_s(index) else {
            return plots;
        };
        let start = self.timeline.index_at(end_s - plots.window_s);
        self.fill_plots(&mut plots, start, index, second);
        plots
    }

    /// Offers `plots` the recorded moments `start..=end` at its sampling period.
    fn fill_plots(&self, plots: &mut PlotBuffers, start: usize, end: usize, second: bool) {
        let stride = ((plots.period_s * super::timeline::FRAMES_PER_S).round() as usize).max(1);
        let mut i = start;
        while i <= end {
            let (robot, other) = self.snapshots_at(i);
            match (second, other) {
                (false, _) => plots.offer(&robot),
                (true, Some(s)) => plots.offer(&s),
                (true, None) => {}
            }
            i += stride;
        }
    }

    /// The current settings (edited plant and controller) as scenario TOML that `simulate` and `render`
    /// reproduce.
    ///
    /// # Errors
    /// Serialisation failure (not expected for a validated scenario).
    pub fn current_toml(&self) -> Result<String, toml::ser::Error> {
        let file = self
            .scenario
            .edited_file(self.sim.model().params(), self.sim.controller());
        toml::to_string_pretty(&file)
    }

    /// Applies `settings` to the running robot's plant and controller (the scenario's other fields, such as
    /// the initial state or the duration, need a new run and are not applied); it says what was done.
    pub fn apply_settings(&mut self, settings: &[Setting], what: &str) {
        let file = self
            .scenario
            .edited_file(self.sim.model().params(), self.sim.controller());
        let applied = Scenario::from_file_with(&self.scenario.slug, &file, settings)
            .map_err(|e| e.to_string())
            .and_then(|point| {
                self.sim
                    .set_plant(point.config.plant)
                    .and_then(|()| self.sim.set_controller(point.config.controller))
                    .map_err(|e| e.to_string())
            });
        match applied {
            Ok(()) => {
                self.done(format!(
                    "applied {what} (plant and controller; other fields need a new run)"
                ));
            }
            Err(e) => self.refused(e),
        }
    }

    /// Changes the plant (the controller is not told); a refused value is said.
    pub fn set_plant(&mut self, plant: PlantParams) {
        if let Err(e) = self.sim.set_plant(plant) {
            self.refused(e.to_string());
        }
    }

    /// Changes the gains; a refused value is said.
    pub fn set_gains(&mut self, gains: Gains) {
        if let Err(e) = self.sim.set_gains(gains) {
            self.refused(e.to_string());
        }
    }

    /// Says `text` of `kind` now (at the simulated time shown).
    pub fn say(&mut self, kind: Kind, text: impl Into<String>) {
        let t_s = self.sim.time_s();
        self.notices.say(kind, text, t_s);
    }

    /// Says what was done.
    pub fn done(&mut self, text: impl Into<String>) {
        self.say(Kind::Done, text);
    }

    /// Says what was refused, and why.
    pub fn refused(&mut self, text: impl Into<String>) {
        self.say(Kind::Refused, text);
    }

    /// The scene of `robot` (and `second`), seen by `camera` advanced by `dt_s` of simulated time (∞ snaps).
    pub fn frame(
        &mut self,
        camera: &mut CameraRig,
        dt_s: f32,
        robot: &Snapshot,
        second: Option<&Snapshot>,
    ) -> FrameScene {
        let plant = self.sim.model().params().clone();
        let (target, heading) = self.world.camera_target(robot, plant.slope_rad);
        let view = camera.update(target, heading, dt_s);
        let second_plant = self.second.as_ref().map(|s| s.sim.model().params().clone());
        let label = self.second.as_ref().map(|s| s.label.clone());
        let last_event = self
            .events
            .iter()
            .rev()
            .find(|(t, _)| *t <= robot.t_s)
            .cloned();
        let second_view = match (second, &second_plant, &label) {
            (Some(s), Some(p), Some(l)) => Some((s, p, l.as_str())),
            _ => None,
        };
        self.world.frame(
            robot,
            &plant,
            view,
            second_view,
            last_event.as_ref().map(|(t, name)| (name.as_str(), *t)),
        )
    }
}
