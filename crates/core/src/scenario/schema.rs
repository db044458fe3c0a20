//! The scenario file format (TOML) as serde types, and the list of valid field paths.
//!
//! A file is merged onto the `paper-flat` defaults before it is deserialized, so every field is present here
//! except the optional ones; the structs therefore mirror the file one to one and serialize back to a file that
//! `simulate` and `render` reproduce exactly.

use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Human-readable title (required).
    pub name: String,
    /// One or two sentences on what the scenario teaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The robot's body.
    pub robot: RobotSection,
    /// The plane it drives on.
    pub terrain: TerrainSection,
    /// The MRAC controller.
    pub controller: ControllerSection,
    /// Initial conditions.
    pub initial: InitialSection,
    /// The desired trajectory.
    pub reference: ReferenceSection,
    /// Integration settings.
    pub sim: SimSection,
    /// A second robot to compare against (`--compare` turns it on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareSection>,
    /// What happens during the run, in order of time.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<EventSection>,
}

/// `[compare]`: the second robot is this scenario with `set` applied, exactly like `--set`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSection {
    /// What to call it (plots, HUD, the floating label).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Dotted field paths and their values, e.g. `{ "controller.adapt" = false }`.
    #[serde(default)]
    pub set: toml::Table,
}

/// One `[[events]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSection {
    /// When, s from the start (a whole number of steps).
    pub at: f64,
    /// What to call it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// New values: dotted paths among [`EVENT_FIELDS`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub set: Option<toml::Table>,
    /// A push: (p_x, p_y) N·s along body x and y and L_z N·m·s about the vertical, added to the momentum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impulse: Option<[f64; 3]>,
    /// A payload that slides: the CoG and the inertia about c follow (`crate::sim::payload_moved`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadSection>,
}

/// `payload = { mass = 10.0, from = [0.0, 0.0], to = [0.3, -0.4] }`: a point mass, part of the robot's mass,
/// that moves from `from` to `to` (body frame, m, about the centre c).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSection {
    /// The payload's mass, kg: more than 0, less than the robot's.
    pub mass: f64,
    /// Where it was, m.
    pub from: [f64; 2],
    /// Where it goes, m.
    pub to: [f64; 2],
}

/// The fields an event may set: the plant's changeable parameters and the controller's gains and switches.
pub const EVENT_FIELDS: &[&str] = &[
    "robot.mass",
    "robot.inertia",
    "robot.cog",
    "terrain.slope",
    "terrain.friction",
    "terrain.gravity",
    "controller.lambda",
    "controller.k",
    "controller.gamma",
    "controller.adapt",
    "controller.regressor",
    "controller.adaptation",
    "controller.theta_min",
    "controller.theta_max",
    "controller.sigma",
    "controller.eta",
    "controller.freeze_when_saturated",
    "controller.allocation",
    "controller.allocation_weights",
];

/// `[robot]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// Mass m, kg.
    pub mass: f64,
    /// Inertia I_z about the vertical axis through the geometric centre c, kg·m².
    pub inertia: f64,
    /// l_x, m.
    pub half_width: f64,
    /// l_y, m.
    pub half_length: f64,
    /// (x_g, y_g) in the body frame, m.
    pub cog: [f64; 2],
    /// Wheel radius, m (drawing and wheel speeds only).
    pub wheel_radius: f64,
    /// `"exact"` or `"paper"`.
    pub coriolis: CoriolisName,
    /// Optional override of the moment arm L, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment_arm: Option<f64>,
}

/// `[terrain]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainSection {
    /// α, rad.
    pub slope: f64,
    /// μ.
    pub friction: f64,
    /// g, m/s².
    pub gravity: f64,
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// diag(Λ).
    pub lambda: [f64; 3],
    /// diag(K).
    pub k: [f64; 3],
    /// diag(Γ).
    pub gamma: [f64; 7],
    /// θ̂(0).
    pub theta0: [f64; 7],
    /// `"matched"` or `"printed"`.
    pub regressor: RegressorName,
    /// Whether θ̂ adapts.
    pub adapt: bool,
    /// `"plain"` (the paper), `"projection"`, `"sigma"` or `"emod"`.
    pub adaptation: AdaptationName,
    /// Lower corner of the projection box; derived from the robot's geometry when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta_min: Option<[f64; 7]>,
    /// Upper corner of the projection box; derived from the robot's geometry when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta_max: Option<[f64; 7]>,
    /// σ of σ-modification.
    pub sigma: f64,
    /// η of e-modification.
    pub eta: f64,
    /// θ̂̇ = 0 while a wheel's command exceeds its friction limit.
    pub freeze_when_saturated: bool,
    /// `"pseudo-inverse"` (the paper) or `"min-max"`.
    pub allocation: AllocationName,
    /// Weights of the min-max allocation, wheels 1..4.
    pub allocation_weights: [f64; 4],
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// (x, y, φ).
    pub pose: [f64; 3],
    /// (v_bx, v_by, ω), body frame.
    pub velocity: [f64; 3],
}

/// `[reference]`: one entry per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    /// x_d(t), m.
    pub x: AxisSection,
    /// y_d(t), m.
    pub y: AxisSection,
    /// φ_d(t), rad.
    pub phi: AxisSection,
}

/// One reference axis: Σ poly[k]·t^k + Σ A·sin(w·t + p).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AxisSection {
    /// Polynomial coefficients, lowest power first.
    #[serde(default)]
    pub poly: Vec<f64>,
    /// Sine terms `[A, w, p]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sin: Vec<[f64; 3]>,
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSection {
    /// Simulated duration, s.
    pub duration: f64,
    /// The step, s: RK4's fixed step, or the grid the adaptive integrator's substeps land on (events, samples
    /// and the projection box sit on it).
    pub dt: f64,
    /// How the closed loop is integrated (absent: `rk4`, so that a file written before it keeps its meaning
    /// and `rk4` its bytes).
    #[serde(default, skip_serializing_if = "IntegratorName::is_rk4")]
    pub integrator: IntegratorName,
    /// `dopri5`'s relative tolerance (dimensionless); filled in with the default when a scenario loads.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// `dopri5`'s absolute tolerance, in each state component's unit; filled in like `rtol`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
}

/// `sim.integrator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorName {
    /// Classical RK4 at the fixed step `sim.dt`.
    #[default]
    Rk4,
    /// Dormand–Prince 5(4), adaptive substeps within each step of `sim.dt`.
    Dopri5,
}

impl IntegratorName {
    /// Whether it is `rk4` (left out when a scenario is written).
    pub fn is_rk4(&self) -> bool {
        *self == Self::Rk4
    }
}

/// `robot.coriolis`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CoriolisName {
    /// The exact skew-symmetric C.
    Exact,
    /// The paper's printed C.
    Paper,
}

/// `controller.regressor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RegressorName {
    /// Exactly matched to the plant's C.
    Matched,
    /// As printed in the paper.
    Printed,
}

/// `controller.adaptation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AdaptationName {
    /// θ̂̇ = −Γ·Yᵀ·s.
    Plain,
    /// Projection onto the box.
    Projection,
    /// σ-modification.
    Sigma,
    /// e-modification.
    Emod,
}

/// `controller.allocation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AllocationName {
    /// B⁺·F.
    PseudoInverse,
    /// B⁺·F + c·n, c minimising the largest weighted wheel force.
    MinMax,
}

/// How a field of the schema may be filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// A table whose keys are checked one by one.
    Table,
    /// A value (number, string, array); its type is checked by serde.
    Value,
    /// A reference axis: a table that replaces the default as a whole rather than merging into it.
    Axis,
}

/// Every valid field path, with its kind. Kept beside the structs above; a test checks they agree.
pub const FIELDS: &[(&str, FieldKind)] = &[
    ("name", FieldKind::Value),
    ("description", FieldKind::Value),
    ("robot", FieldKind::Table),
    ("robot.mass", FieldKind::Value),
    ("robot.inertia", FieldKind::Value),
    ("robot.half_width", FieldKind::Value),
    ("robot.half_length", FieldKind::Value),
    ("robot.cog", FieldKind::Value),
    ("robot.wheel_radius", FieldKind::Value),
    ("robot.coriolis", FieldKind::Value),
    ("robot.moment_arm", FieldKind::Value),
    ("terrain", FieldKind::Table),
    ("terrain.slope", FieldKind::Value),
    ("terrain.friction", FieldKind::Value),
    ("terrain.gravity", FieldKind::Value),
    ("controller", FieldKind::Table),
    ("controller.lambda", FieldKind::Value),
    ("controller.k", FieldKind::Value),
    ("controller.gamma", FieldKind::Value),
    ("controller.theta0", FieldKind::Value),
    ("controller.regressor", FieldKind::Value),
    ("controller.adapt", FieldKind::Value),
    ("controller.adaptation", FieldKind::Value),
    ("controller.theta_min", FieldKind::Value),
    ("controller.theta_max", FieldKind::Value),
    ("controller.sigma", FieldKind::Value),
    ("controller.eta", FieldKind::Value),
    ("controller.freeze_when_saturated", FieldKind::Value),
    ("controller.allocation", FieldKind::Value),
    ("controller.allocation_weights", FieldKind::Value),
    ("initial", FieldKind::Table),
    ("initial.pose", FieldKind::Value),
    ("initial.velocity", FieldKind::Value),
    ("reference", FieldKind::Table),
    ("reference.x", FieldKind::Axis),
    ("reference.x.poly", FieldKind::Value),
    ("reference.x.sin", FieldKind::Value),
    ("reference.y", FieldKind::Axis),
    ("reference.y.poly", FieldKind::Value),
    ("reference.y.sin", FieldKind::Value),
    ("reference.phi", FieldKind::Axis),
    ("reference.phi.poly", FieldKind::Value),
    ("reference.phi.sin", FieldKind::Value),
    ("sim", FieldKind::Table),
    ("sim.duration", FieldKind::Value),
    ("sim.dt", FieldKind::Value),
    ("sim.integrator", FieldKind::Value),
    ("sim.rtol", FieldKind::Value),
    ("sim.atol", FieldKind::Value),
    ("compare", FieldKind::Table),
    ("compare.label", FieldKind::Value),
    ("compare.set", FieldKind::Value),
    ("events", FieldKind::Value),
];

/// The kind of a dotted field path, or `None` if the schema has no such field.
pub fn field_kind(path: &str) -> Option<FieldKind> {
    FIELDS.iter().find(|(p, _)| *p == path).map(|(_, k)| *k)
}

/// The valid fields directly inside `parent` ("" for the top level), as full paths.
pub fn children_of(parent: &str) -> Vec<&'static str> {
    FIELDS
        .iter()
        .map(|(p, _)| *p)
        .filter(|p| match p.rsplit_once('.') {
            Some((head, _)) => head == parent,
            None => parent.is_empty(),
        })
        .collect()
}

/// Fields that take one of a few words, with the words (kept beside the enums above; a test checks they agree).
pub const CHOICES: &[(&str, &[&str])] = &[
    ("robot.coriolis", &["exact", "paper"]),
    ("controller.regressor", &["matched", "printed"]),
    (
        "controller.adaptation",
        &["plain", "projection", "sigma", "emod"],
    ),
    ("controller.allocation", &["pseudo-inverse", "min-max"]),
];
