//! The control panel: time, world, controller, scenario, camera and plot toggles, and the shortcut help. The
//! panel edits parameters (through the same `Simulation` methods a test calls) and returns every other
//! request as an [`Action`].

use super::action::Action;
use super::playback::{Playback, SPEED_RANGE};
use super::plot_ui::PlotPanels;
use super::session::Session;
use super::timeline::Timeline;
use crate::render::camera::{CameraPreset, CameraRig};
use crate::scenario::builtin;
use crate::sim::{
    AdaptationLaw, AllocationMethod, Event, PlantChange, RegressorVariant, payload_moved,
};
use nalgebra::Vector3;

/// The settings of the live-event buttons.
#[derive(Debug, Clone, PartialEq)]
pub struct EventSettings {
    /// The payload "shift payload" slides: its mass (kg, part of the robot's) …
    pub payload_kg: f64,
    /// … and how far it slides, body frame (m); the CoG and the inertia follow (`sim::payload_moved`).
    pub payload_move_m: [f64; 2],
    /// The size of "push", N·s.
    pub push_n_s: f64,
    /// Its direction in the body frame, degrees from +x (right) towards +y (forward).
    pub push_direction_deg: f64,
    /// The friction "ice" sets.
    pub ice_friction: f64,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self {
            payload_kg: 10.0,
            payload_move_m: [0.2, -0.3],
            push_n_s: 20.0,
            push_direction_deg: 0.0,
            ice_friction: 0.3,
        }
    }
}

/// In a browser: F1 and F12 are the browser's (help, developer tools), so help and screenshot take letters
/// there, and the file system is the browser's file picker and downloads.
const IN_BROWSER: bool = cfg!(target_arch = "wasm32");
/// The help key and its name.
const HELP_KEY: (egui::Key, &str) = if IN_BROWSER {
    (egui::Key::H, "H")
} else {
    (egui::Key::F1, "F1")
};
/// The screenshot key and its name.
const SCREENSHOT_KEY: (egui::Key, &str) = if IN_BROWSER {
    (egui::Key::S, "S")
} else {
    (egui::Key::F12, "F12")
};

/// The text fields for opening and saving a scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileFields {
    /// Path typed into "open".
    pub open_path: String,
    /// Path typed into "save".
    pub save_path: String,
    /// Path typed into "sweep".
    pub sweep_path: String,
}

/// What the control panel shows and edits.
pub struct Controls<'a> {
    /// Scenario, simulation and plots.
    pub session: &'a mut Session,
    /// Play/pause and speed.
    pub playback: &'a mut Playback,
    /// The camera (follow toggle).
    pub camera: &'a mut CameraRig,
    /// Which plots are shown.
    pub panels: &'a mut PlotPanels,
    /// Open and save paths.
    pub files: &'a mut FileFields,
    /// The second robot's overrides, one `KEY=VALUE` per line.
    pub compare_text: &'a mut String,
    /// The live-event settings.
    pub events: &'a mut EventSettings,
    /// Where a recording goes.
    pub record_path: &'a mut String,
    /// Whether the window is recording.
    pub recording: bool,
    /// The sweep shown as a heat map, if one is open.
    pub sweep: Option<&'a super::sweep_panel::LoadedSweep>,
}

/// A slider's description: symbol, meaning, unit.
fn tip(symbol: &str, meaning: &str, unit: &str) -> String {
    format!("{symbol}: {meaning} [{unit}]")
}

impl Controls<'_> {
    /// The whole panel; returns what the user asked for.
    pub fn show(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        let mut actions = Vec::new();
        ui.heading("mecanum-mrac");
        ui.horizontal(|ui| {
            let label = if self.playback.playing {
                "Pause (Space)"
            } else {
                "Play (Space)"
            };
            if ui.button(label).clicked() {
                actions.push(Action::TogglePlay);
            }
            if ui.button("Step (Right)").clicked() {
                actions.push(Action::Step);
            }
            if ui.button("Reset (R)").clicked() {
                actions.push(Action::Reset);
            }
            if ui
                .button(format!("? ({})", HELP_KEY.1))
                .on_hover_text("keyboard and mouse shortcuts")
                .clicked()
            {
                actions.push(Action::ToggleHelp);
            }
        });
        ui.label(format!("t = {:.3} s", self.session.sim.time_s()));
        let playback = &mut *self.playback;
        ui.add_enabled(
            !playback.as_fast_as_possible,
            egui::Slider::new(&mut playback.speed, SPEED_RANGE)
                .logarithmic(true)
                .text("speed ×"),
        )
        .on_hover_text("playback speed as a multiple of real time");
        ui.checkbox(&mut playback.as_fast_as_possible, "as fast as possible");
        if playback.falling_behind {
            ui.colored_label(
                egui::Color32::from_rgb(200, 90, 0),
                "falling behind the requested speed",
            );
        }
        if !self.session.status.is_empty() {
            ui.colored_label(egui::Color32::from_rgb(160, 40, 40), &self.session.status);
        }
        ui.separator();
        self.world(ui);
        ui.separator();
        self.controller(ui, &mut actions);
        ui.separator();
        self.compare(ui, &mut actions);
        ui.separator();
        self.live_events(ui, &mut actions);
        ui.separator();
        self.scenario(ui, &mut actions);
        if !IN_BROWSER {
            self.sweep(ui, &mut actions);
        }
        ui.separator();
        self.camera_and_plots(ui, &mut actions);
        ui.horizontal(|ui| {
            if ui
                .button(format!("Screenshot ({})", SCREENSHOT_KEY.1))
                .clicked()
            {
                actions.push(Action::Screenshot);
            }
            if IN_BROWSER {
                // Recording pipes frames to ffmpeg, which a page does not have.
                return;
            }
            let label = if self.recording {
                "Stop recording"
            } else {
                "Record video"
            };
            if ui.button(label).clicked() {
                actions.push(Action::Record(
                    (!self.recording).then(|| self.record_path.trim().into()),
                ));
            }
            let field = ui.label("to");
            ui.add(egui::TextEdit::singleline(self.record_path).desired_width(110.0))
                .labelled_by(field.id);
        });
        actions
    }

    fn compare(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let mut on = self.session.second.is_some();
        let label = self
            .session
            .second
            .as_ref()
            .map_or("compare with a second robot".to_string(), |s| {
                format!("compare with: {}", s.label)
            });
        if ui
            .checkbox(&mut on, label)
            .on_hover_text(
                "a second robot from the same state on the same path: the scenario's [compare], or \
                 adaptation off; the overrides below apply on top",
            )
            .changed()
        {
            actions.push(Action::Compare(on));
        }
        let hint = "controller.adapt=false\ncontroller.k=[20,20,20]";
        let field = ui.label("second robot's overrides (KEY=VALUE per line)");
        ui.add(
            egui::TextEdit::multiline(self.compare_text)
                .hint_text(hint)
                .desired_rows(2)
                .desired_width(260.0),
        )
        .labelled_by(field.id);
        if ui.button("Apply overrides").clicked() {
            let overrides = self
                .compare_text
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .map(str::to_string)
                .collect();
            actions.push(Action::CompareOverrides(overrides));
        }
    }

    fn live_events(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Events now (both robots; the controller is not told)");
        let settings = &mut *self.events;
        let plant = self.session.sim.model().params();
        ui.horizontal(|ui| {
            if ui.button("shift payload").clicked() {
                // The payload sits at c while the CoG is the scenario's; where it is now follows from the CoG.
                let loaded = self.session.scenario.config.plant.cog_m;
                let share = plant.mass_kg / settings.payload_kg;
                let from = [
                    share * (plant.cog_m[0] - loaded[0]),
                    share * (plant.cog_m[1] - loaded[1]),
                ];
                let to = [
                    from[0] + settings.payload_move_m[0],
                    from[1] + settings.payload_move_m[1],
                ];
                actions.push(Action::Fire(Box::new(Event {
                    label: "payload shift".into(),
                    plant: payload_moved(plant, settings.payload_kg, from, to),
                    ..Event::default()
                })));
            }
            ui.add(
                egui::DragValue::new(&mut settings.payload_kg)
                    .speed(0.5)
                    .range(0.5..=(plant.mass_kg - 0.5).max(0.5))
                    .suffix(" kg"),
            )
            .on_hover_text("the payload's mass, part of the robot's m");
            ui.add(
                egui::DragValue::new(&mut settings.payload_move_m[0])
                    .speed(0.01)
                    .range(-1.0..=1.0)
                    .prefix("Δx "),
            );
            ui.add(
                egui::DragValue::new(&mut settings.payload_move_m[1])
                    .speed(0.01)
                    .range(-1.0..=1.0)
                    .prefix("Δy "),
            );
        })
        .response
        .on_hover_text(
            "slides a point-mass payload by (Δx, Δy) m: the CoG moves by payload/m of that and the inertia \
             about c follows",
        );
        ui.horizontal(|ui| {
            if ui.button("push").clicked() {
                let a = settings.push_direction_deg.to_radians();
                let j = settings.push_n_s;
                actions.push(Action::Fire(Box::new(Event {
                    label: "push".into(),
                    impulse_body: Some(Vector3::new(j * a.cos(), j * a.sin(), 0.0)),
                    ..Event::default()
                })));
            }
            ui.add(
                egui::DragValue::new(&mut settings.push_n_s)
                    .speed(0.5)
                    .range(0.0..=200.0)
                    .suffix(" N·s"),
            );
            ui.add(
                egui::DragValue::new(&mut settings.push_direction_deg)
                    .speed(1.0)
                    .range(-180.0..=180.0)
                    .suffix("° from +x"),
            );
        });
        ui.horizontal(|ui| {
            if ui.button("ice").clicked() {
                actions.push(Action::Fire(Box::new(Event {
                    label: format!("ice (μ = {})", settings.ice_friction),
                    plant: PlantChange {
                        friction: Some(settings.ice_friction),
                        ..PlantChange::default()
                    },
                    ..Event::default()
                })));
            }
            ui.add(
                egui::DragValue::new(&mut settings.ice_friction)
                    .speed(0.01)
                    .range(0.05..=1.5)
                    .prefix("μ "),
            );
        });
    }

    fn world(&mut self, ui: &mut egui::Ui) {
        ui.label("World (the controller is not told)");
        let mut plant = self.session.sim.model().params().clone();
        let before = plant.clone();
        let mut slope_deg = plant.slope_rad.to_degrees();
        let slope = ui
            .add(egui::Slider::new(&mut slope_deg, -25.0..=25.0).text("slope α (°)"))
            .on_hover_text(tip(
                "α",
                "slope angle of the plane, +Y climbs",
                "degrees here, radians in files",
            ));
        // Only a moved slider sets α: degrees and back would change it by a rounding error every frame.
        if slope.changed() {
            plant.slope_rad = slope_deg.to_radians();
        }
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
            self.session.set_plant(plant);
        }
    }

    fn controller(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Controller");
        let mut gains = self.session.sim.controller().gains.clone();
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
            self.session.set_gains(gains);
        }
        let sim = &mut self.session.sim;
        let mut regressor = sim.controller().regressor;
        egui::ComboBox::from_label("regressor Y")
            .selected_text(match regressor {
                RegressorVariant::Matched => "matched (exact)",
                RegressorVariant::Printed => "printed (paper)",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut regressor, RegressorVariant::Matched, "matched (exact)");
                ui.selectable_value(&mut regressor, RegressorVariant::Printed, "printed (paper)");
            });
        if regressor != sim.controller().regressor {
            sim.set_regressor(regressor);
        }
        let mut adapt = sim.controller().adapt;
        if ui
            .checkbox(&mut adapt, "adapt θ̂")
            .on_hover_text("off freezes θ̂: the non-adaptive baseline")
            .changed()
        {
            sim.set_adapt(adapt);
        }
        self.laws(ui);
        ui.horizontal(|ui| {
            if ui.button("reset θ̂ to θ̂(0)").clicked() {
                actions.push(Action::ResetThetaHat);
            }
            if ui.button("Restore scenario values").clicked() {
                actions.push(Action::Restore);
            }
        });
    }

    /// The adaptation law with its parameters, freezing under saturation, and the allocation.
    fn laws(&mut self, ui: &mut egui::Ui) {
        let before = self.session.sim.controller().clone();
        let mut c = before.clone();
        let law_name = |law: AdaptationLaw| match law {
            AdaptationLaw::Plain => "plain (the paper)",
            AdaptationLaw::Projection => "projection onto a box",
            AdaptationLaw::Sigma => "σ-modification",
            AdaptationLaw::Emod => "e-modification",
        };
        egui::ComboBox::from_label("adaptation law")
            .selected_text(law_name(c.adaptation))
            .show_ui(ui, |ui| {
                for (law, tip_text) in [
                    (AdaptationLaw::Plain, "θ̂̇ = −Γ·Yᵀ·s: no protection against wind-up"),
                    (
                        AdaptationLaw::Projection,
                        "θ̂ stays in the box controller.theta_min..theta_max (physical bounds): a component at a \
                         face does not move outward",
                    ),
                    (
                        AdaptationLaw::Sigma,
                        "θ̂̇ = −Γ·Yᵀ·s − Γ·σ·θ̂: a constant leak toward 0. It biases the estimates (y settles \
                         σ·θ̂5/(λg) low on the slope) and does NOT stop wind-up under saturation",
                    ),
                    (
                        AdaptationLaw::Emod,
                        "θ̂̇ = −Γ·Yᵀ·s − Γ·η·‖s‖·θ̂: a leak that acts only while the error is large; bounds θ̂ \
                         and the forces on the μ = 0.3 slope",
                    ),
                ] {
                    ui.selectable_value(&mut c.adaptation, law, law_name(law))
                        .on_hover_text(tip_text);
                }
            });
        match c.adaptation {
            AdaptationLaw::Sigma => {
                ui.add(
                    egui::Slider::new(&mut c.sigma, 1e-4..=10.0)
                        .logarithmic(true)
                        .text("σ"),
                )
                .on_hover_text(
                    "σ-modification's leak Γ·σ·θ̂. Not a fix for wind-up: on the μ = 0.3 slope θ̂ still grows \
                     to hundreds of kg; on paper-slope it costs a steady y error of σ·θ̂5/(λg)",
                );
            }
            AdaptationLaw::Emod => {
                ui.add(
                    egui::Slider::new(&mut c.eta, 1e-3..=100.0)
                        .logarithmic(true)
                        .text("η"),
                )
                .on_hover_text(
                    "e-modification's leak Γ·η·‖s‖₂·θ̂: strong while tracking is poor, gone when s → 0",
                );
            }
            AdaptationLaw::Projection => {
                ui.label(format!(
                    "box: θ_min = {}\nθ_max = {}",
                    crate::sim::params::format_list(c.theta_min.as_slice()),
                    crate::sim::params::format_list(c.theta_max.as_slice())
                ))
                .on_hover_text(
                    "set controller.theta_min / theta_max in the scenario file to change it",
                );
            }
            AdaptationLaw::Plain => {}
        }
        ui.checkbox(&mut c.freeze_when_saturated, "freeze θ̂ while a wheel slips")
            .on_hover_text(
                "θ̂̇ = 0 while any commanded wheel force exceeds its friction limit μ·N_i (with any law)",
            );
        let allocation_name = |a: AllocationMethod| match a {
            AllocationMethod::PseudoInverse => "pseudo-inverse (the paper)",
            AllocationMethod::MinMax => "min-max",
        };
        egui::ComboBox::from_label("allocation")
            .selected_text(allocation_name(c.allocation))
            .show_ui(ui, |ui| {
                ui.selectable_value(
                    &mut c.allocation,
                    AllocationMethod::PseudoInverse,
                    allocation_name(AllocationMethod::PseudoInverse),
                )
                .on_hover_text("u = B⁺·F: the minimum-norm split");
                ui.selectable_value(
                    &mut c.allocation,
                    AllocationMethod::MinMax,
                    allocation_name(AllocationMethod::MinMax),
                )
                .on_hover_text(
                    "u = B⁺·F + c·n along B's null direction n, c minimising max_i |u_i|/w_i: the same wrench \
                     with the largest weighted wheel force as small as it can be",
                );
            });
        if c.allocation == AllocationMethod::MinMax {
            ui.horizontal(|ui| {
                ui.label("w");
                for i in 0..4 {
                    ui.add(
                        egui::DragValue::new(&mut c.allocation_weights[i])
                            .range(1e-3..=1e6)
                            .speed(0.5),
                    )
                    .on_hover_text(format!("weight of wheel {}", i + 1));
                }
            });
            if ui
                .button("weights = nominal loads")
                .on_hover_text(
                    "w_i = N_i of the scenario's plant: the split then spares lightly loaded wheels (the \
                     controller is given the loads; by default it knows nothing of them)",
                )
                .clicked()
            {
                c.allocation_weights =
                    nalgebra::Vector4::from(self.session.scenario.config.plant.normal_forces_n());
            }
        }
        if c != before
            && let Err(e) = self.session.sim.set_controller(c)
        {
            self.session.status = e.to_string();
        }
    }

    fn scenario(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let scenario = &self.session.scenario;
        ui.label(format!("Scenario: {}", scenario.file.name));
        egui::ComboBox::from_label("built-in scenario")
            .selected_text(scenario.slug.clone())
            .show_ui(ui, |ui| {
                for b in builtin::BUILTIN {
                    if ui.selectable_label(scenario.slug == b.key, b.key).clicked() {
                        actions.push(Action::Load(b.key.to_string()));
                    }
                }
            });
        let files = &mut *self.files;
        if IN_BROWSER {
            ui.horizontal(|ui| {
                if ui
                    .button("Open TOML…")
                    .on_hover_text("a scenario file from this computer")
                    .clicked()
                {
                    actions.push(Action::PickScenarioFile);
                }
                if ui
                    .button("Copy link")
                    .on_hover_text(
                        "a link to this scenario with the settings as edited (set=… as the command line's --set)",
                    )
                    .clicked()
                {
                    actions.push(Action::CopyLink);
                }
            });
        }
        ui.horizontal(|ui| {
            if IN_BROWSER {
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
                actions.push(Action::Load(files.open_path.trim().to_string()));
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("save");
            ui.add(egui::TextEdit::singleline(&mut files.save_path).desired_width(150.0))
                .labelled_by(label.id);
            let save = if IN_BROWSER {
                "Save as TOML (download)"
            } else {
                "Save as TOML"
            };
            if ui.button(save).clicked() {
                actions.push(Action::Save(files.save_path.trim().into()));
            }
        });
    }

    /// "Open sweep…" and, once one is open, its heat map.
    fn sweep(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let files = &mut *self.files;
        ui.horizontal(|ui| {
            let label = ui.label("sweep");
            ui.add(
                egui::TextEdit::singleline(&mut files.sweep_path)
                    .hint_text("dir/sweep.csv")
                    .desired_width(150.0),
            )
            .labelled_by(label.id);
            if ui
                .button("Open sweep…")
                .on_hover_text(
                    "a sweep.csv written by `mecanum-mrac sweep` (its manifest.json beside it)",
                )
                .clicked()
            {
                actions.push(Action::OpenSweep(files.sweep_path.trim().into()));
            }
        });
        if let Some(sweep) = self.sweep {
            super::sweep_panel::sweep_ui(ui, sweep, actions);
        }
    }

    fn camera_and_plots(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Camera");
        ui.horizontal(|ui| {
            let mut follow = self.camera.following();
            if ui.checkbox(&mut follow, "follow robot").changed() {
                self.camera.set_following(follow);
            }
            for (name, preset) in [
                ("top", CameraPreset::Top),
                ("side", CameraPreset::Side),
                ("chase", CameraPreset::Chase),
            ] {
                if ui.button(name).clicked() {
                    actions.push(Action::Camera(preset));
                }
            }
            if ui.button("re-frame (F)").clicked() {
                actions.push(Action::Reframe);
            }
        });
        ui.label("Plots");
        let panels = &mut *self.panels;
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut panels.tracking, "x y φ");
            ui.checkbox(&mut panels.errors, "errors");
            ui.checkbox(&mut panels.forces, "wheel forces");
            ui.checkbox(&mut panels.estimates, "θ̂ vs θ");
            ui.checkbox(&mut panels.information, "information λ_min")
                .on_hover_text(
                    "λ_min of ∫YᵀY dt over the last 10 s: 0 means some combination of θ cannot be learnt on \
                     this trajectory (the paper's parabola); identify-slope keeps it well above 0",
                );
            ui.checkbox(&mut panels.lyapunov, "V(t)");
            ui.checkbox(&mut panels.feasibility, "feasibility ρ").on_hover_text(
                "ρ: the best wheel utilisation any split of the commanded force could reach with the true \
                 friction limits; above 1 no wheel forces within friction give it",
            );
        });
    }
}

/// The keyboard shortcuts, as actions (none while a text field has focus).
pub fn shortcuts(ctx: &egui::Context, scrubbing: bool) -> Vec<Action> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    let mut keys = vec![
        (egui::Key::Space, Action::TogglePlay),
        (egui::Key::ArrowRight, Action::Step),
        (egui::Key::R, Action::Reset),
        (egui::Key::F, Action::Reframe),
        (HELP_KEY.0, Action::ToggleHelp),
        (SCREENSHOT_KEY.0, Action::Screenshot),
        (egui::Key::Home, Action::ScrubTo(Some(0.0))),
        (egui::Key::OpenBracket, Action::ScrubStep(-1)),
        (egui::Key::CloseBracket, Action::ScrubStep(1)),
    ];
    if scrubbing {
        keys.push((egui::Key::End, Action::ScrubTo(None)));
    }
    keys.into_iter()
        .filter(|(key, _)| ctx.input(|i| i.key_pressed(*key)))
        .map(|(_, action)| action)
        .collect()
}

/// The timeline bar: the recorded span as a slider (drag to scrub), the moment's time, the way back to the
/// present, and "continue from here". Events are listed under it.
pub fn timeline(
    ui: &mut egui::Ui,
    timeline: &Timeline,
    scrubbed: Option<usize>,
    events: &[(f64, String)],
) -> Vec<Action> {
    let mut actions = Vec::new();
    let Some((first, last)) = timeline.span_s() else {
        return actions;
    };
    ui.horizontal(|ui| {
        if ui
            .button("|< (Home)")
            .on_hover_text("the first recorded moment")
            .clicked()
        {
            actions.push(Action::ScrubTo(Some(first)));
        }
        if ui
            .button("< ([)")
            .on_hover_text("one recorded moment back")
            .clicked()
        {
            actions.push(Action::ScrubStep(-1));
        }
        let mut t = scrubbed.and_then(|i| timeline.time_s(i)).unwrap_or(last);
        // What follows the rail on this row: the value, the label and one button.
        let width = (ui.available_width() - 210.0).max(120.0);
        ui.spacing_mut().slider_width = width;
        // At least two decimals shown, none rounded away: a rounded value would read as a drag.
        let response = ui.add(
            egui::Slider::new(&mut t, first..=last.max(first + 1e-3))
                .text("timeline (s)")
                .min_decimals(2),
        );
        if response.changed() {
            actions.push(Action::ScrubTo(Some(t)));
        }
        if ui
            .button("(]) >")
            .on_hover_text("one recorded moment forward")
            .clicked()
        {
            actions.push(Action::ScrubStep(1));
        }
    });
    // A second row that is always there, so that the panel keeps its height when scrubbing starts.
    ui.horizontal_wrapped(|ui| {
        let scrubbing = scrubbed.is_some();
        if ui
            .add_enabled(scrubbing, egui::Button::new("live (End)"))
            .on_hover_text("back to the present")
            .clicked()
        {
            actions.push(Action::ScrubTo(None));
        }
        if ui
            .add_enabled(scrubbing, egui::Button::new("continue from here"))
            .on_hover_text(
                "restore this moment exactly and simulate on from it (what came after is dropped)",
            )
            .clicked()
        {
            actions.push(Action::ContinueHere);
        }
        if !events.is_empty() {
            ui.separator();
            ui.label("events:");
            for (t, name) in events {
                if ui.small_button(format!("{name} @ {t:.2} s")).clicked() {
                    actions.push(Action::ScrubTo(Some(*t)));
                }
            }
        }
    });
    actions
}

/// Short messages for events that just fired, at the top of the scene.
pub fn toasts(ctx: &egui::Context, scene: egui::Rect, toasts: &[(String, f64)]) {
    if toasts.is_empty() {
        return;
    }
    egui::Area::new(egui::Id::unique("event toasts"))
        .fixed_pos(scene.center_top() + egui::vec2(-120.0, 12.0))
        .interactable(false)
        .show(ctx, |ui| {
            for (text, _) in toasts {
                egui::Frame::new()
                    .fill(egui::Color32::from_rgba_unmultiplied(40, 40, 48, 220))
                    .inner_margin(egui::Margin::symmetric(10, 6))
                    .show(ui, |ui| {
                        ui.colored_label(egui::Color32::WHITE, format!("event: {text}"));
                    });
            }
        });
}

/// The shortcut help window; `Some(ToggleHelp)` when it is closed.
pub fn help(ctx: &egui::Context) -> Option<Action> {
    let mut close = false;
    egui::Window::new("Shortcuts")
        .collapsible(false)
        .show(ctx, |ui| {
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
                    (SCREENSHOT_KEY.1, "screenshot"),
                    ("Home / End", "first recorded moment / back to the present"),
                    ("[ / ]", "one recorded moment back / forward"),
                    (HELP_KEY.1, "this help"),
                ] {
                    ui.label(k);
                    ui.label(what);
                    ui.end_row();
                }
            });
            close = ui.button("Close").clicked();
        });
    close.then_some(Action::ToggleHelp)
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
    response.on_hover_text(
        "drag the CoG (x_g, y_g) on a top view of the chassis; the diamond is where no wheel lifts off",
    );
}
