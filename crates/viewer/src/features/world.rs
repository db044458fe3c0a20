//! The world section: slope, CoG, mass and friction, edited on the running plant (the controller is not
//! told), through the same `Simulation` methods a test calls.

use super::{Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use crate::ui::cog_pad::cog_pad;
use crate::ui::number::{Track, slider, tip};

/// The world's sliders (they keep no state: the plant is the simulation's).
#[derive(Debug, Default)]
pub struct WorldEdits;

/// The world section asks for nothing: its edits apply at once.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WorldAction {}

impl Feature for WorldEdits {
    type Action = WorldAction;
    const PLACE: Place = Place::Own;

    fn new(_session: &Session) -> Self {
        Self
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, _actions: &mut Vec<Action>) {
        ui.label("World (the controller is not told)");
        let mut plant = cx.session.sim.model().params().clone();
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
            cx.session.set_plant(plant);
        }
    }

    fn apply(&mut self, _cx: &mut Cx<'_>, action: WorldAction) -> Vec<Action> {
        match action {}
    }
}
