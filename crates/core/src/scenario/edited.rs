//! The way back from a live simulation to a scenario file: the plant and controller as edited (in the
//! viewer) written into the scenario they came from, so that `simulate` and `render` reproduce them.

use super::Scenario;
use super::schema::{AdaptationName, AllocationName, CoriolisName, RegressorName, ScenarioFile};
use crate::sim::adaptation::default_box;
use crate::sim::{
    AdaptationLaw, AllocationMethod, ControllerConfig, CoriolisModel, PlantParams, RegressorVariant,
};

impl Scenario {
    /// This scenario's file with `plant` and `controller` in place of its own, named "… (edited)". Reference,
    /// initial state and timing stay the scenario's.
    pub fn edited_file(&self, plant: &PlantParams, controller: &ControllerConfig) -> ScenarioFile {
        let mut file = self.file.clone();
        let robot = &mut file.robot;
        robot.mass = plant.mass_kg;
        robot.inertia = plant.inertia_kg_m2;
        robot.half_width = plant.half_width_m;
        robot.half_length = plant.half_length_m;
        robot.cog = plant.cog_m;
        robot.wheel_radius = plant.wheel_radius_m;
        robot.moment_arm = plant.moment_arm_m;
        robot.coriolis = match plant.coriolis {
            CoriolisModel::Exact => CoriolisName::Exact,
            CoriolisModel::Paper => CoriolisName::Paper,
        };
        file.terrain.slope = plant.slope_rad;
        file.terrain.friction = plant.friction;
        file.terrain.gravity = plant.gravity_m_s2;
        let c = &mut file.controller;
        c.lambda = controller.gains.lambda.into();
        c.k = controller.gains.k.into();
        c.gamma = controller.gains.gamma.into();
        c.theta0 = controller.theta0.into();
        c.adapt = controller.adapt;
        c.regressor = match controller.regressor {
            RegressorVariant::Matched => RegressorName::Matched,
            RegressorVariant::Printed => RegressorName::Printed,
        };
        c.adaptation = match controller.adaptation {
            AdaptationLaw::Plain => AdaptationName::Plain,
            AdaptationLaw::Projection => AdaptationName::Projection,
            AdaptationLaw::Sigma => AdaptationName::Sigma,
            AdaptationLaw::Emod => AdaptationName::Emod,
        };
        // The box is written only where it is not the one the geometry gives.
        let (box_min, box_max) = default_box(plant.half_width_m, plant.half_length_m);
        let box_is_default = controller.theta_min == box_min && controller.theta_max == box_max;
        c.theta_min = (!box_is_default).then(|| controller.theta_min.into());
        c.theta_max = (!box_is_default).then(|| controller.theta_max.into());
        c.sigma = controller.sigma;
        c.eta = controller.eta;
        c.freeze_when_saturated = controller.freeze_when_saturated;
        c.allocation = match controller.allocation {
            AllocationMethod::PseudoInverse => AllocationName::PseudoInverse,
            AllocationMethod::MinMax => AllocationName::MinMax,
        };
        c.allocation_weights = controller.allocation_weights.into();
        if !file.name.ends_with("(edited)") {
            file.name = format!("{} (edited)", self.file.name);
        }
        file
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::Scenario;

    #[test]
    fn an_edited_file_loads_back_to_the_edited_plant_and_controller() {
        let scenario = Scenario::load("heavy-payload", &[]).expect("builtin");
        let mut plant = scenario.config.plant.clone();
        plant.mass_kg = 50.0;
        plant.slope_rad = 0.12;
        plant.friction = 0.7;
        plant.cog_m = [0.05, -0.1];
        let mut controller = scenario.config.controller.clone();
        controller.gains.k.x = 123.0;
        controller.adapt = false;
        controller.regressor = crate::sim::RegressorVariant::Printed;
        controller.adaptation = crate::sim::AdaptationLaw::Emod;
        controller.eta = 2.5;
        controller.theta_max[0] = 80.0;
        controller.allocation = crate::sim::AllocationMethod::MinMax;
        controller.allocation_weights.x = 3.0;
        controller.freeze_when_saturated = true;
        let file = scenario.edited_file(&plant, &controller);
        let text = toml::to_string(&file).expect("toml");
        let back = Scenario::from_toml("edited", "edited.toml", &text, &[]).expect("loads");
        assert_eq!(back.config.plant, plant);
        assert_eq!(back.config.controller, controller);
        assert_eq!(back.config.reference, scenario.config.reference);
        assert!(back.file.name.ends_with("(edited)"));
    }
}
