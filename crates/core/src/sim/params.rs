//! Physical parameters of the plant and the controller's gains, with the checks that keep the model valid.
//!
//! Every field is in SI units and radians. The checks live here, not in the scenario parser, so that a value
//! changed live (a viewer slider, a test) is refused with the same message as the same value in a file.

use super::adaptation::{AdaptationLaw, LawParams, default_box};
use super::allocation::AllocationMethod;
use super::param_error::ParamError;
use crate::text::{format_list, number};
use nalgebra::{SVector, Vector3, Vector4};

/// Which Coriolis/centrifugal matrix C(ω) the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoriolisModel {
    /// The skew-symmetric rigid-body matrix of docs/MODEL.md (physically exact).
    #[default]
    Exact,
    /// The matrix as printed in the paper (CoG rotated to (y_g, −x_g)); kept to show the typo.
    Paper,
}

/// Which regressor Y the controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RegressorVariant {
    /// Y·θ equals H·v̇_r + C(v_b)·v_r + G_b exactly for whichever C the plant uses.
    #[default]
    Matched,
    /// The paper's Y as printed, with ω_r where the paper writes it (does not converge on the slope).
    Printed,
}

fn check_finite(field: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            value,
            "must be a finite number (not NaN or infinite)",
        ))
    }
}

fn check_positive(field: &str, value: f64, unit: &str) -> Result<(), ParamError> {
    check_finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            value,
            format!("must be positive (> 0 {unit})"),
        ))
    }
}

/// Smallest and largest mass accepted, kg: beyond these the model's matrices lose all precision.
pub const MASS_RANGE_KG: (f64, f64) = (1e-3, 1e6);
/// Inertia about c accepted, kg·m².
pub const INERTIA_RANGE_KG_M2: (f64, f64) = (1e-9, 1e9);
/// Half-width, half-length, wheel radius and moment arm accepted, m.
pub const LENGTH_RANGE_M: (f64, f64) = (1e-3, 1e3);
/// Friction coefficient accepted (μ = 1e9 stands for "never slips").
/// Largest |θ̂ᵢ| a run keeps: beyond it the run counts as diverged, so θ̂(0) must lie within it.
pub const THETA_LIMIT: f64 = 1e12;
/// Largest |x|, |y| (m) and |φ| (rad) a run keeps, and so a start may have.
pub const POSE_LIMIT: f64 = 1e6;
/// Largest |v_bx|, |v_by| (m/s) and |ω| (rad/s) a run keeps, and so a start may have.
pub const VELOCITY_LIMIT: f64 = 1e4;
pub const FRICTION_RANGE: (f64, f64) = (1e-6, 1e12);
/// Gravitational acceleration accepted, m/s².
pub const GRAVITY_RANGE_M_S2: (f64, f64) = (1e-6, 1e4);

/// Positive (the message a zero or negative value gets), then inside `lo..=hi`.
fn check_range(
    field: &str,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), ParamError> {
    check_positive(field, value, unit)?;
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            value,
            format!("must lie between {} and {} {unit}", number(lo), number(hi)),
        ))
    }
}

/// The names of the four wheels, indexed 0..4 for wheels 1..4 (docs/MODEL.md numbering).
pub const WHEEL_NAMES: [&str; 4] = ["front-right", "front-left", "rear-left", "rear-right"];

/// Signs of the wheel positions: wheel i sits at (sx·l_x, sy·l_y) in the body frame.
pub const WHEEL_POSITION_SIGNS: [(f64, f64); 4] =
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];

/// Physical parameters of the robot and the terrain: what the plant integrates and the controller does not know
/// (mass, inertia, CoG, slope), plus the geometry both share.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantParams {
    /// Total mass m, kg. Typical 5–100; the paper uses 20.
    pub mass_kg: f64,
    /// Moment of inertia I_z about the vertical axis through the geometric centre c, kg·m². Must exceed
    /// m·(x_g² + y_g²). The paper uses 3.46.
    pub inertia_kg_m2: f64,
    /// Half the track width l_x (centre to wheel contact along body x), m. The paper uses 0.4.
    pub half_width_m: f64,
    /// Half the wheelbase l_y (centre to wheel contact along body y), m. The paper uses 0.6.
    pub half_length_m: f64,
    /// CoG offset (x_g, y_g) from c in the body frame, m. Must stay inside |x_g|/l_x + |y_g|/l_y < 1 so that
    /// every wheel keeps a positive load.
    pub cog_m: [f64; 2],
    /// Moment arm L of each wheel force about c, m; `None` uses (l_x + l_y)/√2 (docs/MODEL.md).
    pub moment_arm_m: Option<f64>,
    /// Wheel radius r, m: used for wheel speeds and drawing only. Typical 0.05–0.15.
    pub wheel_radius_m: f64,
    /// Slope angle α of the plane, rad, |α| < π/2; positive means +Y_s climbs. The paper uses π/18.
    pub slope_rad: f64,
    /// Coulomb friction coefficient μ between tyre and ground (dimensionless), > 0. Typical 0.3–1.2.
    pub friction: f64,
    /// Gravitational acceleration g, m/s². Known to the controller. Typically 9.81.
    pub gravity_m_s2: f64,
    /// Which Coriolis matrix the plant integrates.
    pub coriolis: CoriolisModel,
}

impl PlantParams {
    /// The robot of the paper on flat ground with a centred CoG (Fig. 4).
    pub fn paper_flat() -> Self {
        Self {
            mass_kg: 20.0,
            inertia_kg_m2: 3.46,
            half_width_m: 0.4,
            half_length_m: 0.6,
            cog_m: [0.0, 0.0],
            moment_arm_m: None,
            wheel_radius_m: 0.1,
            slope_rad: 0.0,
            friction: 1.0,
            gravity_m_s2: 9.81,
            coriolis: CoriolisModel::Exact,
        }
    }

    /// The moment arm L actually used: the override, or (l_x + l_y)/√2.
    pub fn moment_arm(&self) -> f64 {
        self.moment_arm_m
            .unwrap_or((self.half_width_m + self.half_length_m) / std::f64::consts::SQRT_2)
    }

    /// The static normal force N_i on each wheel, N (docs/MODEL.md numbering; no load transfer).
    pub fn normal_forces_n(&self) -> [f64; 4] {
        let weight_n = self.mass_kg * self.gravity_m_s2 * super::math::cos(self.slope_rad);
        let [x_g, y_g] = self.cog_m;
        WHEEL_POSITION_SIGNS.map(|(sx, sy)| {
            weight_n / 4.0 * (1.0 + sx * x_g / self.half_width_m + sy * y_g / self.half_length_m)
        })
    }

    /// Whether the tyres cannot hold the robot on the slope at rest (tan|α| ≥ μ): allowed, but worth a warning.
    pub fn slope_exceeds_friction(&self) -> bool {
        self.slope_rad.abs().tan() >= self.friction
    }

    /// Checks every field.
    ///
    /// # Errors
    /// The first field that is non-finite or out of range, with its dotted scenario path, its value and what is
    /// allowed: non-positive mass, inertia, dimensions, μ or g; |α| ≥ π/2; a CoG outside the wheel rectangle or
    /// so far off-centre that a wheel lifts off; an inertia about c below m·|cog|².
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("robot.mass", self.mass_kg, MASS_RANGE_KG, "kg")?;
        check_range(
            "robot.inertia",
            self.inertia_kg_m2,
            INERTIA_RANGE_KG_M2,
            "kg·m²",
        )?;
        check_range("robot.half_width", self.half_width_m, LENGTH_RANGE_M, "m")?;
        check_range("robot.half_length", self.half_length_m, LENGTH_RANGE_M, "m")?;
        check_range(
            "robot.wheel_radius",
            self.wheel_radius_m,
            LENGTH_RANGE_M,
            "m",
        )?;
        if let Some(arm) = self.moment_arm_m {
            check_range("robot.moment_arm", arm, LENGTH_RANGE_M, "m")?;
        }
        check_finite("terrain.slope", self.slope_rad)?;
        if self.slope_rad.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(ParamError::new(
                "terrain.slope",
                self.slope_rad,
                "must satisfy |α| < π/2 (1.5707963 rad); the slope is in radians",
            ));
        }
        check_range(
            "terrain.friction",
            self.friction,
            FRICTION_RANGE,
            "(μ is dimensionless)",
        )?;
        check_range(
            "terrain.gravity",
            self.gravity_m_s2,
            GRAVITY_RANGE_M_S2,
            "m/s²",
        )?;
        let [x_g, y_g] = self.cog_m;
        let cog_text = format_list(&self.cog_m);
        if !x_g.is_finite() || !y_g.is_finite() {
            return Err(ParamError::new(
                "robot.cog",
                cog_text,
                "must be two finite numbers (x_g, y_g) in metres",
            ));
        }
        if x_g.abs() >= self.half_width_m || y_g.abs() >= self.half_length_m {
            return Err(ParamError::new(
                "robot.cog",
                cog_text,
                format!(
                    "must lie inside the wheel rectangle |x_g| < l_x = {} m, |y_g| < l_y = {} m",
                    self.half_width_m, self.half_length_m
                ),
            ));
        }
        let normal = self.normal_forces_n();
        if let Some(i) = normal.iter().position(|&n| n <= 0.0) {
            return Err(ParamError::new(
                "robot.cog",
                cog_text,
                format!(
                    "wheel {} ({}) lifts off (N{} = {:.3} N ≤ 0); the CoG must satisfy |x_g|/l_x + |y_g|/l_y < 1",
                    i + 1,
                    WHEEL_NAMES[i],
                    i + 1,
                    normal[i]
                ),
            ));
        }
        let min_inertia = self.mass_kg * (x_g * x_g + y_g * y_g);
        if self.inertia_kg_m2 <= min_inertia {
            return Err(ParamError::new(
                "robot.inertia",
                self.inertia_kg_m2,
                format!(
                    "must exceed m·(x_g² + y_g²) = {min_inertia:.6} kg·m² (the inertia is about the geometric \
                     centre c, so H must stay positive definite)"
                ),
            ));
        }
        Ok(())
    }
}

/// The controller's gains, each a diagonal matrix given by its diagonal.
#[derive(Debug, Clone, PartialEq)]
pub struct Gains {
    /// Λ: convergence rate of the position error in q̇_r = q̇_d − Λ·q̃, 1/s, per axis (x, y, φ). Typical 0.1–5.
    pub lambda: Vector3<f64>,
    /// K: feedback on the filtered error s, N·s/m (x, y) and N·m·s/rad (φ). Typical 10–500.
    pub k: Vector3<f64>,
    /// Γ: adaptation gain of each θ̂ component (units of θ_i² per unit of Yᵀs). Typical 0.01–100.
    pub gamma: SVector<f64, 7>,
}

impl Gains {
    /// The paper's gains: Λ = 0.4·I, K = 80·I, Γ = diag(2.5, 10, 10, 10, 0.25, 0.5, 0.5).
    pub fn paper() -> Self {
        Self {
            lambda: Vector3::repeat(0.4),
            k: Vector3::repeat(80.0),
            gamma: SVector::<f64, 7>::from_column_slice(&[2.5, 10.0, 10.0, 10.0, 0.25, 0.5, 0.5]),
        }
    }

    /// Checks that every gain is finite and positive.
    ///
    /// # Errors
    /// The first gain vector with an entry that is not a positive finite number.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_gain_vector("controller.lambda", self.lambda.as_slice())?;
        check_gain_vector("controller.k", self.k.as_slice())?;
        check_gain_vector("controller.gamma", self.gamma.as_slice())
    }
}

fn check_gain_vector(field: &str, values: &[f64]) -> Result<(), ParamError> {
    if values.iter().all(|v| v.is_finite() && *v > 0.0) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format_list(values),
            "every gain must be a positive finite number (the matrices are diagonal and positive definite)",
        ))
    }
}

/// Everything the controller is configured with (it is not told the plant's mass, CoG or slope).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    /// The gains Λ, K, Γ.
    pub gains: Gains,
    /// Which regressor Y to use.
    pub regressor: RegressorVariant,
    /// Whether θ̂ adapts (`false` freezes it at θ̂(0): the non-adaptive baseline).
    pub adapt: bool,
    /// The initial estimate θ̂(0) = [m, I_z, m·x_g, m·y_g, m·sin α, m·x_g·sin α, m·y_g·sin α].
    pub theta0: SVector<f64, 7>,
    /// Which adaptation law updates θ̂ (the paper's by default).
    pub adaptation: AdaptationLaw,
    /// Lower corner of the projection box, θ's units; used by [`AdaptationLaw::Projection`].
    pub theta_min: SVector<f64, 7>,
    /// Upper corner of the projection box; each entry above the same entry of `theta_min`.
    pub theta_max: SVector<f64, 7>,
    /// σ of σ-modification: the leak Γ·σ·θ̂ pulls θ̂ toward 0 (units of Yᵀs per unit θ), 0–100; typical
    /// 0.001–0.1.
    pub sigma: f64,
    /// η of e-modification: the leak Γ·η·‖s‖₂·θ̂ (η per unit of ‖s‖₂), 0–100; typical 0.1–10.
    pub eta: f64,
    /// Whether θ̂̇ = 0 while the commanded force of any wheel exceeds its friction limit (a real robot sees its
    /// wheels slip), combinable with any law.
    pub freeze_when_saturated: bool,
    /// How the body force is split over the four wheels.
    pub allocation: AllocationMethod,
    /// Weights w_i of the min-max allocation (max_i |u_i|/w_i is minimised), N or any common unit, > 0.
    pub allocation_weights: Vector4<f64>,
}

/// Largest σ and η accepted.
pub const LEAK_RANGE: (f64, f64) = (0.0, 100.0);

impl ControllerConfig {
    /// What the adaptation law reads of this configuration.
    #[inline(always)]
    pub fn law(&self) -> LawParams<'_> {
        LawParams {
            law: self.adaptation,
            gamma: &self.gains.gamma,
            theta_min: &self.theta_min,
            theta_max: &self.theta_max,
            sigma: self.sigma,
            eta: self.eta,
        }
    }

    /// The paper's controller: its gains, the matched regressor, adapting from θ̂(0) = 0 with the plain law and
    /// the pseudo-inverse allocation; the projection box is the default one for the paper's robot.
    pub fn paper() -> Self {
        let (theta_min, theta_max) = default_box(0.4, 0.6);
        Self {
            gains: Gains::paper(),
            regressor: RegressorVariant::Matched,
            adapt: true,
            theta0: SVector::zeros(),
            adaptation: AdaptationLaw::Plain,
            theta_min,
            theta_max,
            sigma: 0.01,
            eta: 1.0,
            freeze_when_saturated: false,
            allocation: AllocationMethod::PseudoInverse,
            allocation_weights: Vector4::repeat(1.0),
        }
    }

    /// Checks the gains, θ̂(0), the box, σ, η and the allocation weights.
    ///
    /// # Errors
    /// A non-positive or non-finite gain, a non-finite entry of θ̂(0), a box corner that is not finite or not
    /// below the other, θ̂(0) outside the box under projection, σ or η outside 0–100, or a weight that is not
    /// a positive finite number.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.gains.validate()?;
        if !self
            .theta0
            .iter()
            .all(|v| v.is_finite() && v.abs() < THETA_LIMIT)
        {
            return Err(ParamError::new(
                "controller.theta0",
                format_list(self.theta0.as_slice()),
                format!(
                    "must be seven finite numbers within ±{THETA_LIMIT:e} (beyond it a run counts as diverged)"
                ),
            ));
        }
        for (field, corner) in [
            ("controller.theta_min", &self.theta_min),
            ("controller.theta_max", &self.theta_max),
        ] {
            if !corner.iter().all(|v| v.is_finite()) {
                return Err(ParamError::new(
                    field,
                    format_list(corner.as_slice()),
                    "must be seven finite numbers",
                ));
            }
        }
        if let Some(j) = (0..7).find(|&j| self.theta_min[j] >= self.theta_max[j]) {
            return Err(ParamError::new(
                "controller.theta_max",
                format_list(self.theta_max.as_slice()),
                format!(
                    "every entry must exceed controller.theta_min's (entry {}: {} ≤ {})",
                    j + 1,
                    number(self.theta_max[j]),
                    number(self.theta_min[j])
                ),
            ));
        }
        if self.adaptation == AdaptationLaw::Projection
            && let Some(j) = (0..7)
                .find(|&j| self.theta0[j] < self.theta_min[j] || self.theta0[j] > self.theta_max[j])
        {
            return Err(ParamError::new(
                "controller.theta0",
                format_list(self.theta0.as_slice()),
                format!(
                    "must lie inside the projection box (entry {}: {} is outside [{}, {}]; see controller.theta_min \
                     and controller.theta_max)",
                    j + 1,
                    number(self.theta0[j]),
                    number(self.theta_min[j]),
                    number(self.theta_max[j])
                ),
            ));
        }
        for (field, value) in [
            ("controller.sigma", self.sigma),
            ("controller.eta", self.eta),
        ] {
            check_finite(field, value)?;
            if !(LEAK_RANGE.0..=LEAK_RANGE.1).contains(&value) {
                return Err(ParamError::new(
                    field,
                    value,
                    format!(
                        "must lie between {} and {} (0 turns the leak off)",
                        number(LEAK_RANGE.0),
                        number(LEAK_RANGE.1)
                    ),
                ));
            }
        }
        if !self
            .allocation_weights
            .iter()
            .all(|w| w.is_finite() && *w > 0.0)
        {
            return Err(ParamError::new(
                "controller.allocation_weights",
                format_list(self.allocation_weights.as_slice()),
                "must be four positive finite numbers (one per wheel, 1..4)",
            ));
        }
        Ok(())
    }
}
