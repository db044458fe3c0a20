//! Changes to the world and the controller at given steps of a run: a payload that shifts, a slope that
//! steepens, ground that turns icy, a push, or a gain changed on schedule. The plant's changes are not told to
//! the controller (it keeps its own estimates); controller changes are how gain scheduling is taught.

use super::adaptation::AdaptationLaw;
use super::allocation::AllocationMethod;
use super::params::{ControllerConfig, Gains, PlantParams, RegressorVariant};
use nalgebra::{SVector, Vector3, Vector4};

/// New values for some of the plant's parameters; `None` keeps the current one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlantChange {
    /// Mass m, kg.
    pub mass_kg: Option<f64>,
    /// Inertia about c, kg·m².
    pub inertia_kg_m2: Option<f64>,
    /// CoG offset (x_g, y_g), body frame, m.
    pub cog_m: Option<[f64; 2]>,
    /// Slope α, rad.
    pub slope_rad: Option<f64>,
    /// Friction coefficient μ.
    pub friction: Option<f64>,
    /// Gravitational acceleration, m/s².
    pub gravity_m_s2: Option<f64>,
}

impl PlantChange {
    /// Whether it changes nothing.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// `plant` with these changes (not validated: see [`PlantParams::validate`]).
    pub fn apply(&self, plant: &PlantParams) -> PlantParams {
        let mut p = plant.clone();
        p.mass_kg = self.mass_kg.unwrap_or(p.mass_kg);
        p.inertia_kg_m2 = self.inertia_kg_m2.unwrap_or(p.inertia_kg_m2);
        p.cog_m = self.cog_m.unwrap_or(p.cog_m);
        p.slope_rad = self.slope_rad.unwrap_or(p.slope_rad);
        p.friction = self.friction.unwrap_or(p.friction);
        p.gravity_m_s2 = self.gravity_m_s2.unwrap_or(p.gravity_m_s2);
        p
    }
}

/// The payload model: a point mass `payload_kg`, part of the robot's mass, that slides from `from_m` to `to_m`
/// (body frame, about the centre c). The total mass stays; the CoG moves by payload/m·(to − from); the
/// inertia about c changes by payload·(|to|² − |from|²) (the point mass's own inertia about c, before and
/// after). Not validated: the plant it gives is checked like any other.
pub fn payload_moved(
    plant: &PlantParams,
    payload_kg: f64,
    from_m: [f64; 2],
    to_m: [f64; 2],
) -> PlantChange {
    let share = payload_kg / plant.mass_kg;
    let [x, y] = plant.cog_m;
    let squared = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
    PlantChange {
        cog_m: Some([
            x + share * (to_m[0] - from_m[0]),
            y + share * (to_m[1] - from_m[1]),
        ]),
        inertia_kg_m2: Some(plant.inertia_kg_m2 + payload_kg * (squared(to_m) - squared(from_m))),
        ..PlantChange::default()
    }
}

/// New values for some of the controller's gains and switches; `None` keeps the current one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControllerChange {
    /// diag(Λ), 1/s.
    pub lambda: Option<Vector3<f64>>,
    /// diag(K).
    pub k: Option<Vector3<f64>>,
    /// diag(Γ).
    pub gamma: Option<SVector<f64, 7>>,
    /// Adaptation on or off.
    pub adapt: Option<bool>,
    /// The regressor.
    pub regressor: Option<RegressorVariant>,
    /// The adaptation law.
    pub adaptation: Option<AdaptationLaw>,
    /// The projection box's lower corner.
    pub theta_min: Option<SVector<f64, 7>>,
    /// The projection box's upper corner.
    pub theta_max: Option<SVector<f64, 7>>,
    /// σ of σ-modification.
    pub sigma: Option<f64>,
    /// η of e-modification.
    pub eta: Option<f64>,
    /// Freezing θ̂ while a wheel saturates.
    pub freeze_when_saturated: Option<bool>,
    /// The allocation.
    pub allocation: Option<AllocationMethod>,
    /// The min-max allocation's weights.
    pub allocation_weights: Option<Vector4<f64>>,
}

impl ControllerChange {
    /// Whether it changes nothing.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// `controller` with these changes (not validated: see [`ControllerConfig::validate`]).
    pub fn apply(&self, controller: &ControllerConfig) -> ControllerConfig {
        let mut c = controller.clone();
        c.gains = Gains {
            lambda: self.lambda.unwrap_or(c.gains.lambda),
            k: self.k.unwrap_or(c.gains.k),
            gamma: self.gamma.unwrap_or(c.gains.gamma),
        };
        c.adapt = self.adapt.unwrap_or(c.adapt);
        c.regressor = self.regressor.unwrap_or(c.regressor);
        c.adaptation = self.adaptation.unwrap_or(c.adaptation);
        c.theta_min = self.theta_min.unwrap_or(c.theta_min);
        c.theta_max = self.theta_max.unwrap_or(c.theta_max);
        c.sigma = self.sigma.unwrap_or(c.sigma);
        c.eta = self.eta.unwrap_or(c.eta);
        c.freeze_when_saturated = self
            .freeze_when_saturated
            .unwrap_or(c.freeze_when_saturated);
        c.allocation = self.allocation.unwrap_or(c.allocation);
        c.allocation_weights = self.allocation_weights.unwrap_or(c.allocation_weights);
        c
    }
}

/// Something that happens at one step of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Event {
    /// The step count at which it happens (after that many steps, before the next).
    pub step: u64,
    /// What to call it (plots, HUD, toasts); may be empty.
    pub label: String,
    /// Changes to the plant.
    pub plant: PlantChange,
    /// Changes to the controller.
    pub controller: ControllerChange,
    /// An impulse added to the body momentum H·v_b: (p_x, p_y) N·s along body x and y, L_z N·m·s about the
    /// vertical through c. A push.
    pub impulse_body: Option<Vector3<f64>>,
}

impl Event {
    /// The label, or "event N" (1-based) when it has none.
    pub fn name(&self, index: usize) -> String {
        if self.label.is_empty() {
            format!("event {}", index + 1)
        } else {
            self.label.clone()
        }
    }
}
