//! The control panel: time and playback, the world (slope, CoG, mass, μ) and the buttons along its bottom;
//! the controller, the second robot and events, files and the view are its other sections
//! ([`super::controller`], [`super::second_robot`], [`super::files`], [`super::view`]). The panel edits
//! parameters (through the same `Simulation` methods a test calls) and returns every other request as an
//! [`Action`].

use super::super::action::{Action, HostAction};
use super::super::platform::Platform;
use super::super::playback::{Playback, SPEED_RANGE};
use super::super::plot_ui::PlotPanels;
use super::super::session::Session;
use super::cog_pad::cog_pad;
use super::number::{Track, slider};
use super::{EventSettings, FileFields, tip};
use mecanum_scene::camera::CameraRig;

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
    pub sweep: Option<&'a super::super::sweep_panel::LoadedSweep>,
    /// The platform (its keys, files and recording).
    pub platform: Platform,
    /// The live run's time (s) while a recorded moment is shown (the session then holds that moment).
    pub live_time_s: Option<f64>,
    /// Whether playing pauses at the scenario's end.
    pub pause_at_end: &'a mut bool,
}

impl Controls<'_> {
    /// The whole panel; returns what the user asked for.
    pub fn show(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        let mut actions = Vec::new();
        // Help beside the title, so that play, step and reset keep one line in a phone's drawer.
        ui.horizontal(|ui| {
            ui.heading("mecanum-mrac");
            if ui
                .button(format!("? ({})", self.platform.help_key().1))
                .on_hover_text("keyboard and mouse shortcuts")
                .clicked()
            {
                actions.push(Action::ToggleHelp);
            }
        });
        ui.horizontal_wrapped(|ui| {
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
        });
        ui.label(clock_text(self.session.sim.time_s(), self.live_time_s));
        let playback = &mut *self.playback;
        ui.add_enabled_ui(!playback.as_fast_as_possible, |ui| {
            slider(
                ui,
                &mut playback.speed,
                SPEED_RANGE,
                "speed ×",
                "×",
                Track::Logarithmic,
            )
        })
        .inner
        .on_hover_text("playback speed as a multiple of real time");
        ui.checkbox(&mut playback.as_fast_as_possible, "as fast as possible");
        ui.checkbox(
            self.pause_at_end,
            format!(
                "pause at the scenario's end ({:.0} s)",
                self.session.scenario.duration_s
            ),
        )
        .on_hover_text(
            "off: the run goes on past the scenario's duration (the path and plane follow)",
        );
        if playback.falling_behind {
            ui.colored_label(
                egui::Color32::from_rgb(200, 90, 0),
                "falling behind the requested speed",
            );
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
        if self.platform.opens_paths() {
            self.sweep(ui, &mut actions);
        }
        ui.separator();
        self.camera_and_plots(ui, &mut actions);
        let can_record = self.platform.can_record();
        ui.horizontal_wrapped(|ui| {
            if ui
                .button(format!("Screenshot ({})", self.platform.screenshot_key().1))
                .clicked()
            {
                actions.push(Action::Host(HostAction::Screenshot));
            }
            // Recording pipes frames to ffmpeg, which a page does not have.
            if can_record {
                let label = if self.recording {
                    "Stop recording"
                } else {
                    "Record video"
                };
                if ui.button(label).clicked() {
                    actions.push(Action::Host(HostAction::Record(
                        (!self.recording).then(|| self.record_path.trim().into()),
                    )));
                }
            }
        });
        // The video's path on a line of its own, as wide as the panel: "to" never ends a line without its
        // field, and more of a long path shows.
        if can_record {
            ui.horizontal(|ui| {
                let field = ui.label("to");
                ui.add(egui::TextEdit::singleline(self.record_path).desired_width(f32::INFINITY))
                    .labelled_by(field.id);
            });
        }
        actions
    }

    fn world(&mut self, ui: &mut egui::Ui) {
        ui.label("World (the controller is not told)");
        let mut plant = self.session.sim.model().params().clone();
        let before = plant.clone();
        let mut slope_deg = plant.slope_rad.to_degrees();
        let slope = slider(
            ui,
            &mut slope_deg,
            -25.0..=25.0,
            "slope α (°)",
            "°",
            Track::Linear,
        )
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
        slider(
            ui,
            &mut plant.cog_m[0],
            -x_max..=x_max,
            "CoG x_g (m)",
            " m",
            Track::Linear,
        )
        .on_hover_text(tip(
            "x_g",
            "CoG offset to the right of the centre c, body frame",
            "m",
        ));
        let y_max = ly * (0.98 - plant.cog_m[0].abs() / lx).max(0.0);
        slider(
            ui,
            &mut plant.cog_m[1],
            -y_max..=y_max,
            "CoG y_g (m)",
            " m",
            Track::Linear,
        )
        .on_hover_text(tip(
            "y_g",
            "CoG offset forward of the centre c, body frame",
            "m",
        ));
        cog_pad(ui, &mut plant.cog_m, lx, ly);
        slider(
            ui,
            &mut plant.mass_kg,
            5.0..=100.0,
            "mass m (kg)",
            " kg",
            Track::Linear,
        )
        .on_hover_text(tip("m", "total mass of robot and payload", "kg"));
        slider(
            ui,
            &mut plant.friction,
            0.05..=1.5,
            "friction μ",
            "",
            Track::Linear,
        )
        .on_hover_text(tip(
            "μ",
            "tyre–ground friction coefficient; limits each wheel to μ·N_i",
            "dimensionless",
        ));
        if plant != before {
            self.session.set_plant(plant);
        }
    }
}

/// The clock: the moment shown, and while scrubbed the live run's time beside it.
pub fn clock_text(shown_s: f64, live_s: Option<f64>) -> String {
    match live_s {
        Some(live) => format!("t = {shown_s:.2} s (live {live:.2} s)"),
        None => format!("t = {shown_s:.2} s"),
    }
}
