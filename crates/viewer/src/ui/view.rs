//! The control panel's view section: camera presets and the plots shown.

use super::super::action::Action;
use super::Controls;
use mecanum_scene::camera::CameraPreset;

impl Controls<'_> {
    pub(super) fn camera_and_plots(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Camera");
        // Wrapped, so that a narrow panel or a phone's drawer gets a second line instead of cutting the
        // row (and, widening the panel's content, the rows below) at its edge.
        ui.horizontal_wrapped(|ui| {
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
            ui.checkbox(&mut panels.position, "x, y");
            ui.checkbox(&mut panels.heading, "heading φ");
            ui.checkbox(&mut panels.errors, "position error");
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
