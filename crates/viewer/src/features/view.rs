//! The view: the camera (follow, presets, re-frame) and which plots show.

use super::{AtMoment, Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use crate::ui::plots::PlotPanels;
use mecanum_scene::camera::CameraPreset;

/// Which plots show, and the first shown when they do not all fit (the others are tabs).
#[derive(Debug, Default)]
pub struct View {
    /// Which plots are visible.
    pub panels: PlotPanels,
    /// The first plot shown when they do not all fit.
    pub first_plot: usize,
}

/// What the view section (or a key, or a double click on the scene) asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewAction {
    /// A camera preset (following the robot again).
    Camera(CameraPreset),
    /// Follow the robot at the preset's distance, keeping the angles.
    Reframe,
}

impl Feature for View {
    type Action = ViewAction;
    const PLACE: Place = Place::Own;

    fn new(_session: &Session) -> Self {
        Self::default()
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Camera");
        // Wrapped, so that a narrow panel or a phone's drawer gets a second line instead of cutting the
        // row (and, widening the panel's content, the rows below) at its edge.
        ui.horizontal_wrapped(|ui| {
            let mut follow = cx.camera.following();
            if ui.checkbox(&mut follow, "follow robot").changed() {
                cx.camera.set_following(follow);
            }
            for (name, preset) in [
                ("top", CameraPreset::Top),
                ("side", CameraPreset::Side),
                ("chase", CameraPreset::Chase),
            ] {
                if ui.button(name).clicked() {
                    actions.push(ViewAction::Camera(preset).into());
                }
            }
            if ui.button("re-frame (F)").clicked() {
                actions.push(ViewAction::Reframe.into());
            }
        });
        ui.label("Plots");
        let panels = &mut self.panels;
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

    fn at_moment(_action: &ViewAction) -> AtMoment {
        AtMoment::Keep
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: ViewAction) -> Vec<Action> {
        match action {
            ViewAction::Camera(preset) => cx.camera.set_preset(preset),
            ViewAction::Reframe => cx.camera.reframe(),
        }
        Vec::new()
    }
}
