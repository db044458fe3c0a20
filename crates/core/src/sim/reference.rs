//! Desired trajectories q_d(t): per axis a polynomial plus a sum of sines, with analytic derivatives.

use nalgebra::Vector3;

/// One sine term A·sin(w·t + p).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineTerm {
    /// Amplitude A, in the axis's unit (m or rad).
    pub amplitude: f64,
    /// Angular frequency w, rad/s.
    pub angular_frequency_rad_s: f64,
    /// Phase p, rad.
    pub phase_rad: f64,
}

/// One axis of the reference: Σ poly[k]·t^k + Σ A·sin(w·t + p).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisReference {
    /// Polynomial coefficients, lowest power first (unit per s^k).
    pub poly: Vec<f64>,
    /// Sine terms.
    pub sines: Vec<SineTerm>,
}

/// Value, first and second time derivative of one axis at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisSample {
    /// Position.
    pub value: f64,
    /// First derivative.
    pub rate: f64,
    /// Second derivative.
    pub accel: f64,
}

impl AxisReference {
    /// A polynomial axis.
    pub fn polynomial(poly: Vec<f64>) -> Self {
        Self {
            poly,
            sines: Vec::new(),
        }
    }

    /// The axis and its first two derivatives at `t_s` (Horner's rule; no allocation).
    #[inline]
    pub fn sample(&self, t_s: f64) -> AxisSample {
        let mut out = AxisSample::default();
        // Horner on p, p' and p'' together.
        for &c in self.poly.iter().rev() {
            out.accel = out.accel * t_s + 2.0 * out.rate;
            out.rate = out.rate * t_s + out.value;
            out.value = out.value * t_s + c;
        }
        for term in &self.sines {
            let w = term.angular_frequency_rad_s;
            let (sin_arg, cos_arg) = super::math::sin_cos(w * t_s + term.phase_rad);
            out.value += term.amplitude * sin_arg;
            out.rate += term.amplitude * w * cos_arg;
            out.accel -= term.amplitude * w * w * sin_arg;
        }
        out
    }
}

/// q_d(t) with its derivatives, as vectors over (x, y, φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// q_d (m, m, rad).
    pub pose: Vector3<f64>,
    /// q̇_d.
    pub rate: Vector3<f64>,
    /// q̈_d.
    pub accel: Vector3<f64>,
}

/// The desired trajectory for x, y and φ in slope-plane coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The x axis, m.
    pub x: AxisReference,
    /// The y axis (uphill on the slope), m.
    pub y: AxisReference,
    /// The yaw axis, rad.
    pub phi: AxisReference,
}

impl Reference {
    /// The paper's reference: x_d = y_d = 2 + 0.01·t², φ_d = 0.
    pub fn paper() -> Self {
        Self {
            x: AxisReference::polynomial(vec![2.0, 0.0, 0.01]),
            y: AxisReference::polynomial(vec![2.0, 0.0, 0.01]),
            phi: AxisReference::polynomial(vec![0.0]),
        }
    }

    /// q_d, q̇_d and q̈_d at `t_s`.
    #[inline]
    pub fn sample(&self, t_s: f64) -> ReferenceSample {
        let (x, y, phi) = (self.x.sample(t_s), self.y.sample(t_s), self.phi.sample(t_s));
        ReferenceSample {
            pose: Vector3::new(x.value, y.value, phi.value),
            rate: Vector3::new(x.rate, y.rate, phi.rate),
            accel: Vector3::new(x.accel, y.accel, phi.accel),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_and_sine_derivatives_match_closed_form() {
        let axis = AxisReference {
            poly: vec![1.0, -2.0, 0.5, 0.25],
            sines: vec![SineTerm {
                amplitude: 0.3,
                angular_frequency_rad_s: 2.0,
                phase_rad: 0.1,
            }],
        };
        let t = 1.7_f64;
        let s = axis.sample(t);
        let arg = 2.0 * t + 0.1;
        let value = 1.0 - 2.0 * t + 0.5 * t * t + 0.25 * t * t * t + 0.3 * arg.sin();
        let rate = -2.0 + t + 0.75 * t * t + 0.6 * arg.cos();
        let accel = 1.0 + 1.5 * t - 1.2 * arg.sin();
        assert!((s.value - value).abs() < 1e-12, "{} vs {value}", s.value);
        assert!((s.rate - rate).abs() < 1e-12, "{} vs {rate}", s.rate);
        assert!((s.accel - accel).abs() < 1e-12, "{} vs {accel}", s.accel);
    }

    #[test]
    fn empty_axis_is_zero() {
        let s = AxisReference::default().sample(3.0);
        assert_eq!((s.value, s.rate, s.accel), (0.0, 0.0, 0.0));
    }
}
