//! Everything the viewer shows and edits, independent of the window: the running simulation, playback,
//! parameter edits, the orbit camera, the panels. The UI edits parameters through the same `Simulation`
//! methods a test calls; `egui_kittest` drives [`ViewerState::controls_ui`] directly.

use super::plots::PlotBuffers;
use crate::headless::{camera_target, plane_extent, reference_path, reference_path_between};
use crate::output::atomic;
use crate::render::camera::Camera;
use crate::render::scene::{FrameInput, FrameScene, PlaneExtent, SceneHistory, SceneOptions};
use crate::scenario::{Scenario, builtin};
use crate::sim::{Gains, PlantParams, RegressorVariant, Simulation};
use glam::{Vec2, Vec3};
use std::time::{Duration, Instant};

/// Playback speeds offered, as multiples of real time.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=10.0;

/// The orbit camera: angles and distance about a target that follows the robot or stays put.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// Azimuth about world Z, rad.
    pub azimuth_rad: f32,
    /// Elevation, rad.
    pub elevation_rad: f32,
    /// Distance, m.
    pub distance_m: f32,
    /// Follow the robot (true) or keep a free target.
    pub follow: bool,
    /// Offset of the target from the follow point (follow) or the target itself (free), world m.
    pub target: Vec3,
    smoothed: Option<Vec3>,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            azimuth_rad: (-105_f32).to_radians(),
            elevation_rad: 35_f32.to_radians(),
            distance_m: 5.5,
            follow: true,
            target: Vec3::ZERO,
            smoothed: None,
        }
    }
}

impl OrbitCamera {
    /// Sets a preset view (`top`, `side`, `chase`-like from behind the heading, or the default).
    pub fn preset(&mut self, name: &str, heading_rad: f32) {
        let (az, el, d) = match name {
            "top" => (-90.0_f32, 89.0_f32, 9.0_f32),
            "side" => (0.0, 8.0, 7.0),
            "chase" => ((heading_rad + std::f32::consts::PI).to_degrees(), 20.0, 3.6),
            _ => (-105.0, 35.0, 5.5),
        };
        self.azimuth_rad = az.to_radians();
        self.elevation_rad = el.to_radians();
        self.distance_m = d;
        self.follow = true;
        self.target = Vec3::ZERO;
    }

    fn camera(&mut self, follow_point: Vec3, dt_s: f32) -> Camera {
        let wanted = if self.follow {
            follow_point + self.target
        } else {
            self.target
        };
        let alpha = 1.0 - (-dt_s.max(0.0) / 0.3).exp();
        let smoothed = match self.smoothed {
            Some(prev) if self.follow => prev + (wanted - prev) * alpha,
            _ => wanted,
        };
        self.smoothed = Some(smoothed);
        let offset = Vec3::new(
            self.elevation_rad.cos() * self.azimuth_rad.cos(),
            self.elevation_rad.cos() * self.azimuth_rad.sin(),
            self.elevation_rad.sin(),
        ) * self.distance_m;
        Camera {
            eye: smoothed + offset,
            target: smoothed,
            fov_y_rad: 45_f32.to_radians(),
        }
    }
}

/// Which plot panels are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlotPanels {
    /// x, y, φ with references.
    pub tracking: bool,
    /// Tracking errors.
    pub errors: bool,
    /// Wheel forces with limits.
    pub forces: bool,
    /// θ̂ against θ.
    pub estimates: bool,
    /// V(t).
    pub lyapunov: bool,
}

impl Default for PlotPanels {
    fn default() -> Self {
        Self {
            tracking: true,
            errors: true,
            forces: true,
            estimates: true,
            lyapunov: true,
        }
    }
}

/// The viewer's state.
pub struct ViewerState {
    /// The scenario as loaded (what "Restore scenario values" returns to).
    pub scenario: Scenario,
    /// The running simulation.
    pub sim: Simulation,
    history: SceneHistory,
    path: Vec<Vec2>,
    /// Simulated time (s) up to which `path` is drawn.
    path_end_s: f64,
    extent: PlaneExtent,
    /// Scene drawing options.
    pub scene_options: SceneOptions,
    /// Whether time advances.
    pub playing: bool,
    /// Playback speed, multiple of real time (0.1–10).
    pub speed: f64,
    /// Step as fast as the frame budget allows instead of pacing by the wall clock.
    pub as_fast_as_possible: bool,
    /// True when the last frame could not keep up with the requested speed.
    pub falling_behind: bool,
    debt_s: f64,
    /// Rolling plot data.
    pub plots: PlotBuffers,
    /// Which plots are visible.
    pub panels: PlotPanels,
    /// The camera.
    pub camera: OrbitCamera,
    /// Show the shortcut help.
    pub show_help: bool,
    /// Set when the user asked for a screenshot; the window clears it.
    pub screenshot_requested: bool,
    /// Path typed into "Open TOML".
    pub open_path: String,
    /// Path typed into "Save as TOML".
    pub save_path: String,
    /// The last message for the user (a refused value, a saved file).
    pub status: String,
    /// Where the 3D scene is drawn, egui points (the central area left by the panels); set by [`Self::ui`].
    pub scene_rect: Option<egui::Rect>,
    scene_shape: Option<(egui::Rect, egui::Shape)>,
    last_camera_t: Option<f64>,
}

/// The viewer's look: egui's light theme with square corners. A rounded widget costs egui about a hundred
/// triangles (each corner is a curve, feathered for anti-aliasing), a square one about twenty; on the software
/// rasterisers this viewer runs on in CI, triangles are what a frame pays for.
pub fn apply_style(ctx: &egui::Context) {
    ctx.set_visuals(egui::Visuals::light());
    ctx.all_styles_mut(|style| {
        let visuals = &mut style.visuals;
        let square = egui::CornerRadius::ZERO;
        for widget in [
            &mut visuals.widgets.noninteractive,
            &mut visuals.widgets.inactive,
            &mut visuals.widgets.hovered,
            &mut visuals.widgets.active,
            &mut visuals.widgets.open,
        ] {
            widget.corner_radius = square;
        }
        visuals.window_corner_radius = square;
        visuals.menu_corner_radius = square;
    });
}

/// One slider's description: label, symbol, meaning, unit.
fn tip(symbol: &str, meaning: &str, unit: &str) -> String {
    format!("{symbol}: {meaning} [{unit}]")
}

impl ViewerState {
    /// A viewer on `scenario`, paused at t = 0 unless `play`.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(scenario: Scenario, play: bool) -> Result<Self, crate::sim::ParamError> {
        let sim = Simulation::new(scenario.config.clone())?;
        let path = reference_path(&scenario);
        let extent = plane_extent(&scenario, &path);
        let scenario_duration_s = scenario.duration_s;
        let mut state = Self {
            save_path: format!("{}-edited.toml", scenario.slug),
            scenario,
            sim,
            history: SceneHistory::default(),
            path,
            path_end_s: scenario_duration_s,
            extent,
            scene_options: SceneOptions::default(),
            playing: play,
            speed: 1.0,
            as_fast_as_possible: false,
            falling_behind: false,
            debt_s: 0.0,
            plots: PlotBuffers::default(),
            panels: PlotPanels::default(),
            camera: OrbitCamera::default(),
            show_help: false,
            screenshot_requested: false,
            open_path: String::new(),
            status: String::new(),
            scene_rect: None,
            scene_shape: None,
            last_camera_t: None,
        };
        state.record();
        Ok(state)
    }

    fn record(&mut self) {
        let s = self.sim.snapshot();
        let r = self.sim.model().params().wheel_radius_m;
        self.history
            .record(&s, r, self.scene_options.trail_max_points);
        self.plots.offer(&s);
    }

    /// Advances the simulation by `wall_dt_s` × speed of simulated time in fixed steps, spending at most
    /// `budget` of wall time; sets [`Self::falling_behind`] when it cannot keep up.
    pub fn advance(&mut self, wall_dt_s: f64, budget: Duration) {
        if !self.playing || self.sim.divergence().is_some() {
            self.debt_s = 0.0;
            self.falling_behind = false;
            return;
        }
        let start = Instant::now();
        let dt = self.sim.dt_s();
        if self.as_fast_as_possible {
            while start.elapsed() < budget && self.step_checked() {}
            self.falling_behind = false;
            return;
        }
        self.debt_s += wall_dt_s.clamp(0.0, 0.25) * self.speed;
        while self.debt_s >= dt {
            if start.elapsed() >= budget {
                break;
            }
            if !self.step_checked() {
                break;
            }
            self.debt_s -= dt;
        }
        self.falling_behind = self.debt_s > 4.0 * dt;
        if self.falling_behind {
            // Drop what cannot be caught up, so the lag does not grow without bound.
            self.debt_s = self.debt_s.min(0.1 * self.speed);
        }
    }

    /// Takes one step; false (with a status message) if the simulation diverged or ended.
    fn step_checked(&mut self) -> bool {
        match self.sim.step() {
            Ok(()) => {
                self.record();
                true
            }
            Err(d) => {
                self.status = d.to_string();
                self.playing = false;
                false
            }
        }
    }

    /// Simulates (recording trail and plots) until the simulated time reaches `t_s`, e.g. to open the viewer with
    /// its plot window already full.
    ///
    /// # Errors
    /// The divergence message if the simulation diverges on the way.
    pub fn run_to(&mut self, t_s: f64) -> Result<(), String> {
        let dt = self.sim.dt_s();
        while self.sim.time_s() + 0.5 * dt < t_s {
            if !self.step_checked() {
                return Err(self.status.clone());
            }
        }
        Ok(())
    }

    /// One step of dt (the `→` key).
    pub fn step_once(&mut self) {
        self.step_checked();
    }

    /// Back to t = 0, θ̂ = θ̂(0), keeping the edited parameters (the `R` key).
    pub fn reset(&mut self) {
        self.sim.reset();
        self.history = SceneHistory::default();
        self.path = reference_path(&self.scenario);
        self.path_end_s = self.scenario.duration_s;
        self.extent = plane_extent(&self.scenario, &self.path);
        self.plots.clear();
        self.debt_s = 0.0;
        self.status.clear();
        self.record();
    }

    /// Undoes every edit: the scenario's plant, gains and options, and resets.
    pub fn restore_scenario(&mut self) {
        match Simulation::new(self.scenario.config.clone()) {
            Ok(sim) => {
                self.sim = sim;
                self.reset();
                self.status = "restored the scenario's values".to_string();
            }
            Err(e) => self.status = e.to_string(),
        }
    }

    /// Loads another scenario (built-in name or path).
    pub fn load_scenario(&mut self, spec: &str) {
        match Scenario::load(spec, &[])
            .map_err(|e| e.to_string())
            .and_then(|s| {
                let sim = Simulation::new(s.config.clone()).map_err(|e| e.to_string())?;
                Ok((s, sim))
            }) {
            Ok((scenario, sim)) => {
                self.save_path = format!("{}-edited.toml", scenario.slug);
                self.scenario = scenario;
                self.sim = sim;
                self.reset();
                self.status = format!("loaded {spec}");
            }
            Err(e) => self.status = e,
        }
    }

    /// The current settings (edited plant and controller) as a scenario file that `simulate` and `render`
    /// reproduce.
    ///
    /// # Errors
    /// Serialization failure (not expected).
    pub fn current_scenario_toml(&self) -> Result<String, String> {
        let mut file = self.scenario.file.clone();
        let p = self.sim.model().params();
        let c = self.sim.controller();
        file.robot.mass = p.mass_kg;
        file.robot.inertia = p.inertia_kg_m2;
        file.robot.cog = p.cog_m;
        file.terrain.slope = p.slope_rad;
        file.terrain.friction = p.friction;
        file.controller.lambda = c.gains.lambda.into();
        file.controller.k = c.gains.k.into();
        file.controller.gamma = c.gains.gamma.into();
        file.controller.adapt = c.adapt;
        file.controller.regressor = match c.regressor {
            RegressorVariant::Matched => crate::scenario::schema::RegressorName::Matched,
            RegressorVariant::Printed => crate::scenario::schema::RegressorName::Printed,
        };
        file.name = format!("{} (edited in the viewer)", self.scenario.file.name);
        toml::to_string_pretty(&file).map_err(|e| e.to_string())
    }

    fn save(&mut self) {
        let path = std::path::PathBuf::from(self.save_path.trim());
        self.status = match self.current_scenario_toml() {
            Ok(text) => match atomic::write_bytes("save", &path, text.as_bytes()) {
                Ok(()) => format!("saved {}", path.display()),
                Err(e) => e.to_string(),
            },
            Err(e) => e,
        };
    }

    fn apply_plant(&mut self, plant: PlantParams) {
        if let Err(e) = self.sim.set_plant(plant) {
            self.status = e.to_string();
        }
    }

    fn apply_gains(&mut self, gains: Gains) {
        if let Err(e) = self.sim.set_gains(gains) {
            self.status = e.to_string();
        }
    }

    /// Keeps the drawn reference path 5 s or more ahead of the simulated time and the robot on the drawn plane:
    /// the viewer runs past the scenario's duration, where the headless frames stop. Past the duration the path
    /// drawn is the last 60 s and the next 30 s (so its cost stays bounded) and the plane follows it.
    fn keep_world_ahead(&mut self, snapshot: &crate::sim::Snapshot) {
        let robot = Vec2::new(snapshot.pose.x as f32, snapshot.pose.y as f32);
        let margin_m = 1.0;
        let on_plane = robot.cmpge(self.extent.min + margin_m).all()
            && robot.cmple(self.extent.max - margin_m).all();
        if snapshot.t_s + 5.0 > self.path_end_s {
            let start_s = (snapshot.t_s - 60.0).max(0.0);
            self.path_end_s = snapshot.t_s + 30.0;
            self.path = reference_path_between(&self.scenario, start_s, self.path_end_s);
        } else if on_plane {
            return;
        }
        self.extent = PlaneExtent::covering(self.path.iter().copied().chain([robot]), 2.5);
    }

    /// The scene for this frame, with the camera advanced by the simulated time since the last frame.
    pub fn frame_scene(&mut self) -> FrameScene {
        let snapshot = self.sim.snapshot();
        self.keep_world_ahead(&snapshot);
        let dt = self
            .last_camera_t
            .map_or(0.0, |t| (snapshot.t_s - t).max(0.0) as f32)
            .min(0.5);
        self.last_camera_t = Some(snapshot.t_s);
        let (follow_point, _) = camera_target(&self.scenario, &snapshot);
        let camera = self
            .camera
            .camera(follow_point, if self.playing { dt } else { 1.0 });
        FrameScene::build(&FrameInput {
            snapshot: &snapshot,
            plant: self.sim.model().params(),
            history: &self.history,
            reference_path: &self.path,
            extent: self.extent,
            options: self.scene_options,
            camera,
        })
    }

    /// Keyboard shortcuts (ignored while a text field has focus).
    pub fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let pressed = |key| ctx.input(|i| i.key_pressed(key));
        if pressed(egui::Key::Space) {
            self.playing = !self.playing;
        }
        if pressed(egui::Key::ArrowRight) {
            self.playing = false;
            self.step_once();
        }
        if pressed(egui::Key::R) {
            self.reset();
        }
        if pressed(egui::Key::F) {
            self.reframe();
        }
        if pressed(egui::Key::F1) {
            self.show_help = !self.show_help;
        }
        if pressed(egui::Key::F12) {
            self.screenshot_requested = true;
        }
    }

    /// Re-frames the robot: follow it at the default distance, keeping the current angles.
    pub fn reframe(&mut self) {
        self.camera.follow = true;
        self.camera.target = Vec3::ZERO;
        self.camera.distance_m = 5.5;
    }

    /// The whole UI: controls on the left, plots at the bottom, camera input in the centre.
    pub fn ui(&mut self, root: &mut egui::Ui) {
        let ctx = root.ctx().clone();
        self.handle_shortcuts(&ctx);
        // Panels without a fill of their own: the window image's backdrop is the panel colour already, and a
        // fill would shade every panel pixel again whenever a part of the panel is repainted.
        let panel_frame =
            egui::Frame::side_top_panel(&ctx.global_style()).fill(egui::Color32::TRANSPARENT);
        egui::Panel::left("controls")
            .frame(panel_frame)
            .resizable(true)
            .default_size(300.0)
            .show(root, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui));
            });
        if self.panels.tracking
            || self.panels.errors
            || self.panels.forces
            || self.panels.estimates
            || self.panels.lyapunov
        {
            egui::Panel::bottom("plots")
                .frame(panel_frame)
                .resizable(true)
                .default_size(260.0)
                .show(root, |ui| {
                    super::plot_ui::plots_ui(ui, &self.plots, &self.panels);
                });
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(root, |ui| self.camera_input(ui));
        if self.show_help {
            egui::Window::new("Shortcuts")
                .collapsible(false)
                .show(&ctx, |ui| {
                    egui::Grid::new("keys").show(ui, |ui| {
                        for (k, what) in [
                            ("Space", "play / pause"),
                            ("Right arrow", "single step of dt"),
                            ("R", "reset to t = 0 and θ̂ = θ̂(0)"),
                            ("F or double-click", "re-frame the robot"),
                            ("drag", "orbit"),
                            ("scroll", "zoom"),
                            (
                                "right-drag or shift-drag",
                                "pan (switches to the free camera)",
                            ),
                            ("F12", "screenshot"),
                            ("F1", "this help"),
                        ] {
                            ui.label(k);
                            ui.label(what);
                            ui.end_row();
                        }
                    });
                    if ui.button("Close").clicked() {
                        self.show_help = false;
                    }
                });
        }
    }

    fn camera_input(&mut self, ui: &mut egui::Ui) {
        let response = ui.allocate_response(ui.available_size(), egui::Sense::click_and_drag());
        // On whole physical pixels, the rectangle the scene is copied to.
        let ppp = ui.ctx().pixels_per_point();
        let snap = |p: egui::Pos2| egui::pos2((p.x * ppp).round() / ppp, (p.y * ppp).round() / ppp);
        let rect = egui::Rect::from_min_max(snap(response.rect.min), snap(response.rect.max));
        self.scene_rect = Some(rect);
        // The same shape while the rectangle stays, so that the damage tracker sees no change in it.
        let shape = match &self.scene_shape {
            Some((at, shape)) if *at == rect => shape.clone(),
            _ => super::compositor::SceneCallback::shape(rect),
        };
        self.scene_shape = Some((rect, shape.clone()));
        ui.painter().add(shape);
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Secondary)
            || (shift && response.dragged_by(egui::PointerButton::Primary))
        {
            let right = Vec3::new(
                -self.camera.azimuth_rad.sin(),
                self.camera.azimuth_rad.cos(),
                0.0,
            );
            let forward = Vec3::new(
                -self.camera.azimuth_rad.cos(),
                -self.camera.azimuth_rad.sin(),
                0.0,
            );
            let scale = self.camera.distance_m * 0.002;
            if self.camera.follow {
                if let Some(s) = self.camera.smoothed {
                    self.camera.target = s;
                }
                self.camera.follow = false;
            }
            self.camera.target += (-right * delta.x + forward * delta.y) * scale;
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.camera.azimuth_rad -= delta.x * 0.008;
            self.camera.elevation_rad =
                (self.camera.elevation_rad + delta.y * 0.006).clamp(0.02, 1.55);
        }
        if response.double_clicked() {
            self.reframe();
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.distance_m =
                    (self.camera.distance_m * (-scroll * 0.002).exp()).clamp(0.8, 80.0);
            }
        }
    }

    /// The control panel: time, world, controller, scenario, camera, panels.
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("mecanum-mrac");
        ui.horizontal(|ui| {
            let label = if self.playing {
                "Pause (Space)"
            } else {
                "Play (Space)"
            };
            if ui.button(label).clicked() {
                self.playing = !self.playing;
            }
            if ui.button("Step (Right)").clicked() {
                self.playing = false;
                self.step_once();
            }
            if ui.button("Reset (R)").clicked() {
                self.reset();
            }
            if ui
                .button("? (F1)")
                .on_hover_text("keyboard and mouse shortcuts")
                .clicked()
            {
                self.show_help = !self.show_help;
            }
        });
        ui.label(format!("t = {:.3} s", self.sim.time_s()));
        ui.add_enabled(
            !self.as_fast_as_possible,
            egui::Slider::new(&mut self.speed, SPEED_RANGE)
                .logarithmic(true)
                .text("speed ×"),
        )
        .on_hover_text("playback speed as a multiple of real time");
        ui.checkbox(&mut self.as_fast_as_possible, "as fast as possible");
        if self.falling_behind {
            ui.colored_label(
                egui::Color32::from_rgb(200, 90, 0),
                "falling behind the requested speed",
            );
        }
        if !self.status.is_empty() {
            ui.colored_label(egui::Color32::from_rgb(160, 40, 40), &self.status);
        }
        ui.separator();
        self.world_ui(ui);
        ui.separator();
        self.controller_ui(ui);
        ui.separator();
        self.scenario_ui(ui);
        ui.separator();
        ui.label("Camera");
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.camera.follow, "follow robot");
            let heading = self.sim.snapshot().pose.z as f32 + std::f32::consts::FRAC_PI_2;
            for name in ["top", "side", "chase"] {
                if ui.button(name).clicked() {
                    self.camera.preset(name, heading);
                }
            }
            if ui.button("re-frame (F)").clicked() {
                self.reframe();
            }
        });
        ui.label("Plots");
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.panels.tracking, "x y φ");
            ui.checkbox(&mut self.panels.errors, "errors");
            ui.checkbox(&mut self.panels.forces, "wheel forces");
            ui.checkbox(&mut self.panels.estimates, "θ̂ vs θ");
            ui.checkbox(&mut self.panels.lyapunov, "V(t)");
        });
        if ui.button("Screenshot (F12)").clicked() {
            self.screenshot_requested = true;
        }
    }

    fn world_ui(&mut self, ui: &mut egui::Ui) {
        ui.label("World (the controller is not told)");
        let mut plant = self.sim.model().params().clone();
        let before = plant.clone();
        let mut slope_deg = plant.slope_rad.to_degrees();
        ui.add(egui::Slider::new(&mut slope_deg, -25.0..=25.0).text("slope α (°)"))
            .on_hover_text(tip(
                "α",
                "slope angle of the plane, +Y climbs",
                "degrees here, radians in files",
            ));
        plant.slope_rad = slope_deg.to_radians();
        let (lx, ly) = (plant.half_width_m, plant.half_length_m);
        // Each CoG slider is bounded so that |x_g|/l_x + |y_g|/l_y stays below 0.98: no wheel lifts off.
        let x_max = lx * (0.98 - plant.cog_m[1].abs() / ly).max(0.0);
        ui.add(egui::Slider::new(&mut plant.cog_m[0], -x_max..=x_max).text("CoG x_g (m)"))
            .on_hover_text(tip(
                "x_g",
                "CoG offset to the right of the centre c, body frame",
                "m",
            ));
        let y_max = ly * (0.98 - plant.cog_m[0].abs() / lx).max(0.0);
        ui.add(egui::Slider::new(&mut plant.cog_m[1], -y_max..=y_max).text("CoG y_g (m)"))
            .on_hover_text(tip(
                "y_g",
                "CoG offset forward of the centre c, body frame",
                "m",
            ));
        cog_pad(ui, &mut plant.cog_m, lx, ly);
        ui.add(egui::Slider::new(&mut plant.mass_kg, 5.0..=100.0).text("mass m (kg)"))
            .on_hover_text(tip("m", "total mass of robot and payload", "kg"));
        ui.add(egui::Slider::new(&mut plant.friction, 0.05..=1.5).text("friction μ"))
            .on_hover_text(tip(
                "μ",
                "tyre–ground friction coefficient; limits each wheel to μ·N_i",
                "dimensionless",
            ));
        if plant != before {
            self.apply_plant(plant);
        }
    }

    fn controller_ui(&mut self, ui: &mut egui::Ui) {
        ui.label("Controller");
        let mut gains = self.sim.controller().gains.clone();
        let before = gains.clone();
        for (i, axis) in ["x", "y", "φ"].iter().enumerate() {
            ui.add(
                egui::Slider::new(&mut gains.lambda[i], 0.01..=10.0)
                    .logarithmic(true)
                    .text(format!("λ_{axis}")),
            )
            .on_hover_text(tip(
                &format!("λ_{axis}"),
                "convergence rate of the pose error in q̇_r = q̇_d − Λq̃",
                "1/s",
            ));
        }
        for (i, axis) in ["x", "y", "φ"].iter().enumerate() {
            let unit = if i == 2 { "N·m·s/rad" } else { "N·s/m" };
            ui.add(
                egui::Slider::new(&mut gains.k[i], 1.0..=1000.0)
                    .logarithmic(true)
                    .text(format!("K_{axis}")),
            )
            .on_hover_text(tip(
                &format!("K_{axis}"),
                "feedback gain on the filtered error s = v_b − v_r",
                unit,
            ));
        }
        let names = [
            "m",
            "I_z",
            "m·x_g",
            "m·y_g",
            "m·sin α",
            "m·x_g·sin α",
            "m·y_g·sin α",
        ];
        for (i, name) in names.iter().enumerate() {
            ui.add(
                egui::Slider::new(&mut gains.gamma[i], 1e-3..=1e3)
                    .logarithmic(true)
                    .text(format!("Γ_{}", i + 1)),
            )
            .on_hover_text(tip(
                &format!("Γ_{}", i + 1),
                &format!("adaptation gain of θ̂{} = {name} in θ̂̇ = −Γ·Yᵀ·s", i + 1),
                "θ_i² per unit of Yᵀs",
            ));
        }
        if gains != before {
            self.apply_gains(gains);
        }
        let mut regressor = self.sim.controller().regressor;
        egui::ComboBox::from_label("regressor Y")
            .selected_text(match regressor {
                RegressorVariant::Matched => "matched (exact)",
                RegressorVariant::Printed => "printed (paper)",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut regressor, RegressorVariant::Matched, "matched (exact)");
                ui.selectable_value(&mut regressor, RegressorVariant::Printed, "printed (paper)");
            });
        if regressor != self.sim.controller().regressor {
            self.sim.set_regressor(regressor);
        }
        let mut adapt = self.sim.controller().adapt;
        if ui
            .checkbox(&mut adapt, "adapt θ̂")
            .on_hover_text("off freezes θ̂: the non-adaptive baseline")
            .changed()
        {
            self.sim.set_adapt(adapt);
        }
        ui.horizontal(|ui| {
            if ui.button("reset θ̂ to θ̂(0)").clicked() {
                self.sim.reset_theta_hat();
            }
            if ui.button("Restore scenario values").clicked() {
                self.restore_scenario();
            }
        });
    }

    fn scenario_ui(&mut self, ui: &mut egui::Ui) {
        ui.label(format!("Scenario: {}", self.scenario.file.name));
        let mut chosen: Option<&str> = None;
        egui::ComboBox::from_label("built-in scenario")
            .selected_text(self.scenario.slug.clone())
            .show_ui(ui, |ui| {
                for b in builtin::BUILTIN {
                    if ui
                        .selectable_label(self.scenario.slug == b.key, b.key)
                        .clicked()
                    {
                        chosen = Some(b.key);
                    }
                }
            });
        if let Some(key) = chosen {
            self.load_scenario(key);
        }
        ui.horizontal(|ui| {
            let label = ui.label("open");
            ui.add(
                egui::TextEdit::singleline(&mut self.open_path)
                    .hint_text("path/to/scenario.toml")
                    .desired_width(150.0),
            )
            .labelled_by(label.id);
            if ui.button("Open TOML").clicked() {
                let path = self.open_path.trim().to_string();
                self.load_scenario(&path);
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("save");
            ui.add(egui::TextEdit::singleline(&mut self.save_path).desired_width(150.0))
                .labelled_by(label.id);
            if ui.button("Save as TOML").clicked() {
                self.save();
            }
        });
    }
}

/// A top view of the chassis where the CoG can be dragged; bounded to the no-lift-off diamond.
fn cog_pad(ui: &mut egui::Ui, cog: &mut [f64; 2], lx: f64, ly: f64) {
    let height = 120.0_f32;
    let width = (height as f64 * lx / ly) as f32;
    let (rect, response) =
        ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::click_and_drag());
    let to_screen = |x: f64, y: f64| {
        egui::pos2(
            rect.center().x + (x / lx) as f32 * width / 2.0,
            rect.center().y - (y / ly) as f32 * height / 2.0,
        )
    };
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 3.0, egui::Color32::from_rgb(58, 68, 84));
    let diamond = vec![
        to_screen(lx, 0.0),
        to_screen(0.0, ly),
        to_screen(-lx, 0.0),
        to_screen(0.0, -ly),
    ];
    painter.add(egui::Shape::closed_line(
        diamond,
        egui::Stroke::new(1.0, egui::Color32::from_gray(150)),
    ));
    painter.text(
        to_screen(0.0, ly * 0.85),
        egui::Align2::CENTER_CENTER,
        "front",
        egui::FontId::proportional(10.0),
        egui::Color32::from_gray(220),
    );
    if let Some(pos) = response
        .interact_pointer_pos()
        .filter(|_| response.dragged() || response.clicked())
    {
        let x = f64::from((pos.x - rect.center().x) / (width / 2.0)) * lx;
        let y = f64::from((rect.center().y - pos.y) / (height / 2.0)) * ly;
        let budget = (x.abs() / lx + y.abs() / ly) / 0.98;
        let k = if budget > 1.0 { 1.0 / budget } else { 1.0 };
        *cog = [x * k, y * k];
    }
    let c = to_screen(cog[0], cog[1]);
    painter.circle_filled(c, 6.0, egui::Color32::from_rgb(250, 200, 0));
    painter.circle_stroke(c, 6.0, egui::Stroke::new(1.5, egui::Color32::BLACK));
    response.on_hover_text("drag the CoG (x_g, y_g) on a top view of the chassis; the diamond is where no wheel lifts off");
}
