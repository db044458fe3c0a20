//! The control panel: time, world, controller, scenario, camera and plot toggles, and the shortcut help. The
//! panel edits parameters (through the same `Simulation` methods a test calls) and returns every other
//! request as an [`Action`].

use super::action::Action;
use super::playback::{Playback, SPEED_RANGE};
use super::plot_ui::PlotPanels;
use super::session::Session;
use crate::render::camera::{CameraPreset, CameraRig};
use crate::scenario::builtin;
use crate::sim::RegressorVariant;

/// The text fields for opening and saving a scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileFields {
    /// Path typed into "open".
    pub open_path: String,
    /// Path typed into "save".
    pub save_path: String,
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
                .button("? (F1)")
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
        self.scenario(ui, &mut actions);
        ui.separator();
        self.camera_and_plots(ui, &mut actions);
        if ui.button("Screenshot (F12)").clicked() {
            actions.push(Action::Screenshot);
        }
        actions
    }

    fn world(&mut self, ui: &mut egui::Ui) {
        ui.label("World (the controller is not told)");
        let mut plant = self.session.sim.model().params().clone();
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
        ui.horizontal(|ui| {
            if ui.button("reset θ̂ to θ̂(0)").clicked() {
                actions.push(Action::ResetThetaHat);
            }
            if ui.button("Restore scenario values").clicked() {
                actions.push(Action::Restore);
            }
        });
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
        ui.horizontal(|ui| {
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
            if ui.button("Save as TOML").clicked() {
                actions.push(Action::Save(files.save_path.trim().into()));
            }
        });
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
            ui.checkbox(&mut panels.lyapunov, "V(t)");
        });
    }
}

/// The keyboard shortcuts, as actions (none while a text field has focus).
pub fn shortcuts(ctx: &egui::Context) -> Vec<Action> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    [
        (egui::Key::Space, Action::TogglePlay),
        (egui::Key::ArrowRight, Action::Step),
        (egui::Key::R, Action::Reset),
        (egui::Key::F, Action::Reframe),
        (egui::Key::F1, Action::ToggleHelp),
        (egui::Key::F12, Action::Screenshot),
    ]
    .into_iter()
    .filter(|(key, _)| ctx.input(|i| i.key_pressed(*key)))
    .map(|(_, action)| action)
    .collect()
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
                    ("F12", "screenshot"),
                    ("F1", "this help"),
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
