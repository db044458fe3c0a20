//! Adaptation laws beyond the paper's θ̂̇ = −Γ·Yᵀ·s: projection onto a box, σ-modification, e-modification, and
//! freezing while a wheel saturates. Each starts from τ = −Γ·Yᵀ·s, what the paper's law would do.

use nalgebra::{SVector, Vector3};

/// Which adaptation law updates θ̂.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdaptationLaw {
    /// θ̂̇ = τ = −Γ·Yᵀ·s, the paper's law.
    #[default]
    Plain,
    /// τ, except that a component at a face of the box [θ_min, θ_max] may not move outward; θ̂ is clamped into
    /// the box after each step.
    Projection,
    /// θ̂̇ = τ − Γ·σ·θ̂: a leak toward 0 (biases the estimates; does not bound them under saturation).
    Sigma,
    /// θ̂̇ = τ − Γ·η·‖s‖₂·θ̂: a leak that acts only while the tracking error is large.
    Emod,
}

/// Largest mass the default projection box allows, kg.
pub const DEFAULT_MAX_MASS_KG: f64 = 100.0;
/// Largest |sin α| the default projection box allows.
pub const DEFAULT_MAX_SIN_SLOPE: f64 = 0.5;

/// The default projection box from physical bounds a user can state: 0 ≤ m ≤ 100 kg, |x_g| ≤ l_x, |y_g| ≤ l_y,
/// |sin α| ≤ 0.5 and I_z ≤ m_max·(l_x² + l_y²), for a robot of half-width `half_width_m` and half-length
/// `half_length_m`. Returns (θ_min, θ_max).
pub fn default_box(half_width_m: f64, half_length_m: f64) -> (SVector<f64, 7>, SVector<f64, 7>) {
    let m = DEFAULT_MAX_MASS_KG;
    let s = DEFAULT_MAX_SIN_SLOPE;
    let (lx, ly) = (half_width_m, half_length_m);
    let max = SVector::<f64, 7>::from_column_slice(&[
        m,
        m * (lx * lx + ly * ly),
        m * lx,
        m * ly,
        m * s,
        m * lx * s,
        m * ly * s,
    ]);
    let mut min = -max;
    min[0] = 0.0;
    min[1] = 0.0;
    (min, max)
}

/// What a law needs of the controller's configuration (borrowed from it for each evaluation).
#[derive(Debug, Clone, Copy)]
pub struct LawParams<'a> {
    /// The law.
    pub law: AdaptationLaw,
    /// diag(Γ).
    pub gamma: &'a SVector<f64, 7>,
    /// The projection box's lower corner, θ's units.
    pub theta_min: &'a SVector<f64, 7>,
    /// Its upper corner.
    pub theta_max: &'a SVector<f64, 7>,
    /// σ of σ-modification.
    pub sigma: f64,
    /// η of e-modification.
    pub eta: f64,
}

/// θ̂̇ for the configured law, given τ = −Γ·Yᵀ·s, the current θ̂ and s (freezing is applied by the caller,
/// which knows the commanded forces).
#[inline(always)]
pub fn rate(
    config: &LawParams<'_>,
    tau: SVector<f64, 7>,
    theta_hat: &SVector<f64, 7>,
    s: &Vector3<f64>,
) -> SVector<f64, 7> {
    let gamma = config.gamma;
    match config.law {
        AdaptationLaw::Plain => tau,
        AdaptationLaw::Projection => {
            let mut out = tau;
            for j in 0..7 {
                let outward = (theta_hat[j] >= config.theta_max[j] && tau[j] > 0.0)
                    || (theta_hat[j] <= config.theta_min[j] && tau[j] < 0.0);
                if outward {
                    out[j] = 0.0;
                }
            }
            out
        }
        AdaptationLaw::Sigma => tau - gamma.component_mul(theta_hat) * config.sigma,
        AdaptationLaw::Emod => tau - gamma.component_mul(theta_hat) * (config.eta * s.norm()),
    }
}

/// θ̂ clamped into the box (after each whole step under projection).
#[inline]
pub fn clamp_into_box(
    theta_hat: &SVector<f64, 7>,
    min: &SVector<f64, 7>,
    max: &SVector<f64, 7>,
) -> SVector<f64, 7> {
    theta_hat.zip_zip_map(min, max, |v, lo, hi| v.clamp(lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_box_for_the_papers_robot_is_the_documented_one() {
        let (min, max) = default_box(0.4, 0.6);
        let want_min = [0.0, 0.0, -40.0, -60.0, -50.0, -20.0, -30.0];
        let want_max = [100.0, 52.0, 40.0, 60.0, 50.0, 20.0, 30.0];
        for j in 0..7 {
            assert!((min[j] - want_min[j]).abs() < 1e-9, "min[{j}] = {}", min[j]);
            assert!((max[j] - want_max[j]).abs() < 1e-9, "max[{j}] = {}", max[j]);
        }
    }
}
