//! What the viewer is showing: the scenario as loaded, the running simulation, the world drawn around it and
//! the plot buffers; and what can be done to them as a whole (step, reset, restore, load, save).

use super::plots::PlotBuffers;
use crate::output::atomic;
use crate::render::camera::CameraRig;
use crate::render::scene::{FrameScene, SceneOptions};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::{Divergence, Gains, ParamError, PlantParams, Simulation};
use crate::world::{Horizon, World};
use std::path::Path;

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

/// The viewer's scenario, simulation, world and plots.
pub struct Session {
    /// The scenario as loaded (what "Restore scenario values" returns to).
    pub scenario: Scenario,
    /// The running simulation.
    pub sim: Simulation,
    /// The world drawn around the robot (it runs on past the scenario's duration).
    pub world: World,
    /// Rolling plot data.
    pub plots: PlotBuffers,
    /// The last message for the user (a refused value, a saved file), empty when there is none.
    pub status: String,
}

impl Session {
    /// A session on `scenario` at t = 0.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario) -> Result<Self, ParamError> {
        let sim = Simulation::new(scenario.config.clone())?;
        let world = World::new(&scenario, SceneOptions::default(), Horizon::Rolling);
        let mut session = Self {
            scenario,
            sim,
            world,
            plots: PlotBuffers::default(),
            status: String::new(),
        };
        session.record();
        Ok(session)
    }

    fn record(&mut self) {
        let s = self.sim.snapshot();
        let r = self.sim.model().params().wheel_radius_m;
        self.world.record(&s, r);
        self.plots.offer(&s);
    }

    /// Takes one step of dt, recording it; `Err` (also shown as the status) once the simulation diverged.
    ///
    /// # Errors
    /// The [`Divergence`].
    pub fn step(&mut self) -> Result<(), Divergence> {
        match self.sim.step() {
            Ok(()) => {
                self.record();
                Ok(())
            }
            Err(d) => {
                self.status = d.to_string();
                Err(d)
            }
        }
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

    /// Back to t = 0 and θ̂ = θ̂(0), keeping the edited parameters.
    pub fn reset(&mut self) {
        self.sim.reset();
        self.world.reset();
        self.plots.clear();
        self.status.clear();
        self.record();
    }

    /// Undoes every edit: the scenario's plant, gains and options, and resets.
    pub fn restore(&mut self) {
        match Simulation::new(self.scenario.config.clone()) {
            Ok(sim) => {
                self.sim = sim;
                self.reset();
                self.status = "restored the scenario's values".to_string();
            }
            Err(e) => self.status = e.to_string(),
        }
    }

    /// Opens another scenario (a built-in name or a path); on failure the status says why and nothing
    /// changes.
    pub fn load(&mut self, spec: &str) {
        let opened = Scenario::load(spec, &[])
            .map_err(LoadError::from)
            .and_then(|s| Ok(Self::new(s)?));
        match opened {
            Ok(session) => {
                *self = session;
                self.status = format!("loaded {spec}");
            }
            Err(e) => self.status = e.to_string(),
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

    /// Writes [`Self::current_toml`] to `path` atomically; the status says what happened.
    pub fn save(&mut self, path: &Path) {
        let written = self
            .current_toml()
            .map_err(|e| e.to_string())
            .and_then(|text| {
                atomic::write_bytes("save", path, text.as_bytes()).map_err(|e| e.to_string())
            });
        self.status = match written {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => e,
        };
    }

    /// Changes the plant (the controller is not told); a refused value shows as the status.
    pub fn set_plant(&mut self, plant: PlantParams) {
        if let Err(e) = self.sim.set_plant(plant) {
            self.status = e.to_string();
        }
    }

    /// Changes the gains; a refused value shows as the status.
    pub fn set_gains(&mut self, gains: Gains) {
        if let Err(e) = self.sim.set_gains(gains) {
            self.status = e.to_string();
        }
    }

    /// The scene now, seen by `camera` advanced by `dt_s` of simulated time (∞ snaps it).
    pub fn frame(&mut self, camera: &mut CameraRig, dt_s: f32) -> FrameScene {
        let snapshot = self.sim.snapshot();
        let plant = self.sim.model().params().clone();
        let (target, heading) = self.world.camera_target(&snapshot, plant.slope_rad);
        let view = camera.update(target, heading, dt_s);
        self.world.frame(&snapshot, &plant, view, None, None)
    }
}
