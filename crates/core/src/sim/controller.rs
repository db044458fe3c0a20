//! The MRAC law: reference velocity, filtered error s, control force u = B⁺(Y·θ̂ − K·s) and θ̂̇ = −Γ·Yᵀ·s,
//! with the optional adaptation laws and allocation of [`super::adaptation`] and [`super::allocation`].
//!
//! The controller sees the measured state and the reference, and knows only the geometry (through B), g and
//! the structure of C; it never reads the plant's mass, CoG or slope.

use super::adaptation;
use super::allocation::{self, AllocationMethod};
use super::model::Heading;
use super::params::{ControllerConfig, CoriolisModel};
use super::reference::ReferenceSample;
use super::regressor::{Regressor, RegressorInput, regressor, times_theta, transpose_times};
use nalgebra::{Matrix4x3, SVector, Vector3, Vector4};

/// What the controller knows of the plant: its geometry, gravity and the form of its Coriolis matrix.
#[derive(Debug, Clone, Copy)]
pub struct KnownPlant<'a> {
    /// Bᵀ(BBᵀ)⁻¹, from the known wheel layout.
    pub wheel_from_body: &'a Matrix4x3<f64>,
    /// g, m/s².
    pub gravity_m_s2: f64,
    /// Which C a matched regressor must match.
    pub coriolis: CoriolisModel,
    /// The wheels' friction limits μ·N_i, N: read only to freeze adaptation while a wheel slips (a real robot
    /// sees its wheels slip); the control law itself never uses them.
    pub friction_limits_n: &'a Vector4<f64>,
}

/// The measured state the controller acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Pose q = (x, y, φ) on the slope plane (m, m, rad).
    pub pose: Vector3<f64>,
    /// Body velocity v_b = (v_bx, v_by, ω) (m/s, m/s, rad/s).
    pub velocity_b: Vector3<f64>,
    /// Current estimate θ̂.
    pub theta_hat: SVector<f64, 7>,
}

/// Everything the control law computes at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// The measured heading φ as sine and cosine.
    pub heading: Heading,
    /// Measured pose rate q̇ = R(φ)·v_b.
    pub pose_rate: Vector3<f64>,
    /// Tracking error q̃ = q − q_d.
    pub pose_error: Vector3<f64>,
    /// Reference velocity v_r = Rᵀ·q̇_r in the body frame.
    pub v_r: Vector3<f64>,
    /// Its analytic derivative v̇_r.
    pub v_r_dot: Vector3<f64>,
    /// Filtered error s = v_b − v_r.
    pub s: Vector3<f64>,
    /// The regressor Y.
    pub y: Regressor,
    /// The commanded body force and torque F = Y·θ̂ − K·s (N, N, N·m).
    pub body_force: Vector3<f64>,
    /// The minimum-norm split B⁺·F of the body force, N (what ρ is computed from).
    pub pseudo_inverse_n: Vector4<f64>,
    /// Commanded wheel forces u, N.
    pub command_n: Vector4<f64>,
    /// θ̂̇ (zero when adaptation is off).
    pub theta_hat_rate: SVector<f64, 7>,
}

/// The reference-velocity signals at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceVelocity {
    /// Measured q̇ = R(φ)·v_b.
    pub pose_rate: Vector3<f64>,
    /// q̃ = q − q_d.
    pub pose_error: Vector3<f64>,
    /// v_r = Rᵀ·q̇_r.
    pub v_r: Vector3<f64>,
    /// v̇_r, analytic.
    pub v_r_dot: Vector3<f64>,
}

/// Reference velocity v_r and its derivative v̇_r (docs/MODEL.md, "v̇_r"): v_r = Rᵀq̇_r,
/// v̇_r = (dRᵀ/dφ)·ω·q̇_r + Rᵀ·q̈_r with q̈_r = q̈_d − Λ·(q̇ − q̇_d) from the measured q̇ = R·v_b.
/// `heading` must be that of `measured.pose.z`.
#[inline(always)]
pub fn reference_velocity(
    lambda: &Vector3<f64>,
    measured: &Measured,
    heading: Heading,
    desired: &ReferenceSample,
) -> ReferenceVelocity {
    let omega = measured.velocity_b.z;
    let pose_error = measured.pose - desired.pose;
    let pose_rate = heading.to_plane(&measured.velocity_b);
    let q_r_dot = desired.rate - lambda.component_mul(&pose_error);
    let q_r_ddot = desired.accel - lambda.component_mul(&(pose_rate - desired.rate));
    let v_r = heading.to_body(&q_r_dot);
    let v_r_dot = heading.to_body_dphi(&q_r_dot) * omega + heading.to_body(&q_r_ddot);
    ReferenceVelocity {
        pose_rate,
        pose_error,
        v_r,
        v_r_dot,
    }
}

/// Evaluates the control law and the adaptation law; `heading` must be that of `measured.pose.z`.
#[inline(always)]
pub fn control(
    config: &ControllerConfig,
    known: KnownPlant<'_>,
    measured: &Measured,
    heading: Heading,
    desired: &ReferenceSample,
) -> ControlOutput {
    let gains = &config.gains;
    let ReferenceVelocity {
        pose_rate,
        pose_error,
        v_r,
        v_r_dot,
    } = reference_velocity(&gains.lambda, measured, heading, desired);
    let s = measured.velocity_b - v_r;
    let y = regressor(
        config.regressor,
        known.coriolis,
        &RegressorInput {
            heading,
            omega: measured.velocity_b.z,
            v_r,
            v_r_dot,
            gravity_m_s2: known.gravity_m_s2,
        },
    );
    let body_force = times_theta(&y, &measured.theta_hat) - gains.k.component_mul(&s);
    let pseudo_inverse_n = known.wheel_from_body * body_force;
    let command_n = match config.allocation {
        AllocationMethod::PseudoInverse => pseudo_inverse_n,
        AllocationMethod::MinMax => {
            allocation::min_max(&pseudo_inverse_n, &config.allocation_weights)
        }
    };
    let theta_hat_rate = if !config.adapt
        || (config.freeze_when_saturated && is_saturated(&command_n, known.friction_limits_n))
    {
        SVector::zeros()
    } else {
        let tau = -(gains.gamma.component_mul(&transpose_times(&y, &s)));
        adaptation::rate(&config.law(), tau, &measured.theta_hat, &s)
    };
    ControlOutput {
        heading,
        pose_rate,
        pose_error,
        v_r,
        v_r_dot,
        s,
        y,
        body_force,
        pseudo_inverse_n,
        command_n,
        theta_hat_rate,
    }
}

/// Whether max_i |u_i|/(μ·N_i) > 1.
#[inline]
fn is_saturated(command_n: &Vector4<f64>, limits_n: &Vector4<f64>) -> bool {
    (0..4).any(|i| command_n[i].abs() > limits_n[i])
}
