//! The plant: H·v̇_b + C(v_b)·v_b + G_b(φ) = B·u_s on the slope, q̇ = R(φ)·v_b (docs/MODEL.md).
//!
//! [`Model`] caches everything that only depends on the parameters (H, H⁻¹, B, its pseudo-inverse, the friction
//! limits, the true θ) so that evaluating the dynamics allocates nothing and inverts nothing.

use super::param_error::ParamError;
use super::params::{CoriolisModel, PlantParams};
use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, SVector, Vector3, Vector4};

/// The true parameter vector θ = [m, I_z, m·x_g, m·y_g, m·sin α, m·x_g·sin α, m·y_g·sin α].
pub type Theta = SVector<f64, 7>;

/// The yaw φ as its sine and cosine, computed once per evaluation and shared by every matrix that needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heading {
    /// sin φ.
    pub sin: f64,
    /// cos φ.
    pub cos: f64,
}

impl Heading {
    /// The heading of yaw `phi_rad`.
    #[inline]
    pub fn new(phi_rad: f64) -> Self {
        let (sin, cos) = super::math::sin_cos(phi_rad);
        Self { sin, cos }
    }

    /// The heading at yaw `to_rad`, from this one at `from_rad`, by the angle-sum formulas with sin Δ and
    /// cos Δ as Taylor series when the turn Δ is at most 1/64 rad (an RK4 stage turns far less): cheaper than
    /// a library sin_cos, and within a few ulp of it (the series' first omitted terms are below 1e-21). A
    /// larger or non-finite turn calls sin_cos.
    #[inline]
    pub fn turned(&self, from_rad: f64, to_rad: f64) -> Self {
        let d = to_rad - from_rad;
        if d.is_nan() || d.abs() > 1.0 / 64.0 {
            return Self::new(to_rad);
        }
        let d2 = d * d;
        let sin_d =
            d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
        let cos_d = 1.0
            - d2 * 0.5
                * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
        Self {
            sin: self.sin * cos_d + self.cos * sin_d,
            cos: self.cos * cos_d - self.sin * sin_d,
        }
    }

    /// R(φ): maps body-frame velocities to slope-plane velocities.
    #[inline]
    pub fn plane_from_body(&self) -> Matrix3<f64> {
        let (s, c) = (self.sin, self.cos);
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    /// d/dφ of Rᵀ(φ) (`body_from_plane`), used for the analytic v̇_r.
    #[inline]
    pub fn body_from_plane_dphi(&self) -> Matrix3<f64> {
        let (s, c) = (self.sin, self.cos);
        Matrix3::new(-s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0)
    }

    /// R(φ)·v without forming the matrix (the yaw component passes through).
    #[inline]
    pub fn to_plane(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
            v.z,
        )
    }

    /// Rᵀ(φ)·v without forming the matrix.
    #[inline]
    pub fn to_body(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.cos * v.x + self.sin * v.y,
            -self.sin * v.x + self.cos * v.y,
            v.z,
        )
    }

    /// (dRᵀ/dφ)·v without forming the matrix.
    #[inline]
    pub fn to_body_dphi(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            -self.sin * v.x + self.cos * v.y,
            -self.cos * v.x - self.sin * v.y,
            0.0,
        )
    }
}

/// R(φ): maps body-frame velocities to slope-plane velocities (`plane_from_body`).
pub fn plane_from_body(phi: f64) -> Matrix3<f64> {
    Heading::new(phi).plane_from_body()
}

/// The wheel configuration matrix B (3×4) that maps wheel forces to the body force and torque, with moment arm L.
pub fn wheel_to_body(moment_arm_m: f64) -> Matrix3x4<f64> {
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let l = moment_arm_m;
    Matrix3x4::new(-r, r, -r, r, r, r, r, r, l, -l, -l, l)
}

/// The plant with its parameter-dependent matrices precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    params: PlantParams,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    body_from_wheel: Matrix3x4<f64>,
    wheel_from_body: Matrix4x3<f64>,
    normal_n: Vector4<f64>,
    limits_n: Vector4<f64>,
    theta: Theta,
    /// m·g·sin α, N.
    weight_along_slope_n: f64,
}

impl Model {
    /// Builds the model for `params`.
    ///
    /// # Errors
    /// The first parameter out of range (see [`PlantParams::validate`]).
    pub fn new(params: PlantParams) -> Result<Self, ParamError> {
        params.validate()?;
        let m = params.mass_kg;
        let [x_g, y_g] = params.cog_m;
        let inertia = Matrix3::new(
            m,
            0.0,
            -m * y_g,
            0.0,
            m,
            m * x_g,
            -m * y_g,
            m * x_g,
            params.inertia_kg_m2,
        );
        let inertia_inv = inertia.try_inverse().ok_or_else(|| {
            ParamError::new(
                "robot.inertia",
                params.inertia_kg_m2,
                "makes the inertia matrix H singular",
            )
        })?;
        let body_from_wheel = wheel_to_body(params.moment_arm());
        let gram = body_from_wheel * body_from_wheel.transpose();
        let gram_inv = gram.try_inverse().ok_or_else(|| {
            ParamError::new(
                "robot.moment_arm",
                params.moment_arm(),
                "makes B·Bᵀ singular",
            )
        })?;
        let wheel_from_body = body_from_wheel.transpose() * gram_inv;
        let normal_n = Vector4::from(params.normal_forces_n());
        let limits_n = normal_n * params.friction;
        let sin_a = super::math::sin(params.slope_rad);
        let theta = Theta::from_column_slice(&[
            m,
            params.inertia_kg_m2,
            m * x_g,
            m * y_g,
            m * sin_a,
            m * x_g * sin_a,
            m * y_g * sin_a,
        ]);
        let weight_along_slope_n = m * params.gravity_m_s2 * sin_a;
        Ok(Self {
            params,
            inertia,
            inertia_inv,
            body_from_wheel,
            wheel_from_body,
            normal_n,
            limits_n,
            theta,
            weight_along_slope_n,
        })
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The inertia matrix H about the geometric centre.
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// B: wheel forces (N) to body force and torque (N, N, N·m).
    pub fn body_from_wheel(&self) -> &Matrix3x4<f64> {
        &self.body_from_wheel
    }

    /// Bᵀ(BBᵀ)⁻¹: the minimum-norm allocation of a body force and torque to the four wheels.
    pub fn wheel_from_body(&self) -> &Matrix4x3<f64> {
        &self.wheel_from_body
    }

    /// Static normal forces N_i, N.
    pub fn normal_forces_n(&self) -> &Vector4<f64> {
        &self.normal_n
    }

    /// Friction limits μ·N_i, N.
    pub fn friction_limits_n(&self) -> &Vector4<f64> {
        &self.limits_n
    }

    /// The true parameter vector θ for these parameters.
    pub fn theta(&self) -> &Theta {
        &self.theta
    }

    /// The Coriolis/centrifugal matrix C(ω) of the configured variant.
    #[inline]
    pub fn coriolis(&self, omega: f64) -> Matrix3<f64> {
        coriolis_matrix(
            self.params.coriolis,
            self.params.mass_kg,
            self.params.cog_m,
            omega,
        )
    }

    /// C(ω)·v_b for ω = v_b's yaw rate, without the products of C's zero diagonal: the others are added in
    /// nalgebra's order, so the result is that of `coriolis(ω) * v_b` to the bit.
    #[inline]
    pub fn coriolis_times(&self, velocity_b: &Vector3<f64>) -> Vector3<f64> {
        let c = self.coriolis(velocity_b.z);
        let v = velocity_b;
        Vector3::new(
            c[(0, 1)] * v.y + c[(0, 2)] * v.z,
            c[(1, 0)] * v.x + c[(1, 2)] * v.z,
            c[(2, 0)] * v.x + c[(2, 1)] * v.y,
        )
    }

    /// G_b(φ): minus the gravity force and torque in the body frame (it sits on the left of the dynamics).
    pub fn gravity_body(&self, phi: f64) -> Vector3<f64> {
        self.gravity_body_at(Heading::new(phi))
    }

    /// G_b for a precomputed heading.
    #[inline]
    pub fn gravity_body_at(&self, heading: Heading) -> Vector3<f64> {
        let [x_g, y_g] = self.params.cog_m;
        let (s, c) = (heading.sin, heading.cos);
        Vector3::new(s, c, x_g * c - y_g * s) * self.weight_along_slope_n
    }

    /// Friction saturation u_s,i = sat(u_i, ±μ·N_i).
    #[inline]
    pub fn saturate(&self, u: &Vector4<f64>) -> Vector4<f64> {
        u.zip_map(&self.limits_n, |u_i, limit| u_i.clamp(-limit, limit))
    }

    /// Body acceleration v̇_b = H⁻¹·(B·u_s − C(ω)·v_b − G_b(φ)).
    #[inline]
    pub fn body_acceleration(
        &self,
        velocity_b: &Vector3<f64>,
        heading: Heading,
        applied_n: &Vector4<f64>,
    ) -> Vector3<f64> {
        let rhs = self.body_from_wheel * applied_n
            - self.coriolis_times(velocity_b)
            - self.gravity_body_at(heading);
        self.inertia_inv * rhs
    }
}

/// C(ω) for a variant, mass and CoG: the exact skew-symmetric matrix or the paper's printed one (docs/MODEL.md).
#[inline]
pub fn coriolis_matrix(
    model: CoriolisModel,
    mass_kg: f64,
    cog_m: [f64; 2],
    omega: f64,
) -> Matrix3<f64> {
    let [x_g, y_g] = cog_m;
    let mw = mass_kg * omega;
    match model {
        CoriolisModel::Exact => Matrix3::new(
            0.0,
            -mw,
            -mw * x_g,
            mw,
            0.0,
            -mw * y_g,
            mw * x_g,
            mw * y_g,
            0.0,
        ),
        CoriolisModel::Paper => Matrix3::new(
            0.0,
            -mw,
            -mw * y_g,
            mw,
            0.0,
            mw * x_g,
            mw * y_g,
            -mw * x_g,
            0.0,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turned_heading_matches_sin_cos() {
        for from in [-3.0, -0.4, 0.0, 0.7, 2.9, 1234.5] {
            let start = Heading::new(from);
            for turn in [
                0.0,
                1e-9,
                -3e-6,
                4e-4,
                -0.01,
                1.0 / 64.0,
                -1.0 / 64.0,
                0.02,
                -1.5,
            ] {
                let turned = start.turned(from, from + turn);
                let exact = Heading::new(from + turn);
                assert!(
                    (turned.sin - exact.sin).abs() < 1e-15,
                    "sin at {from} + {turn}: {turned:?} vs {exact:?}"
                );
                assert!(
                    (turned.cos - exact.cos).abs() < 1e-15,
                    "cos at {from} + {turn}: {turned:?} vs {exact:?}"
                );
            }
        }
        assert!(Heading::new(0.0).turned(0.0, f64::NAN).sin.is_nan());
    }

    #[test]
    fn heading_rotations_match_the_matrices() {
        let h = Heading::new(0.7);
        let v = Vector3::new(0.3, -1.2, 0.5);
        let r = h.plane_from_body();
        assert!((h.to_plane(&v) - r * v).norm() < 1e-15);
        assert!((h.to_body(&v) - r.transpose() * v).norm() < 1e-15);
        assert!((h.to_body_dphi(&v) - h.body_from_plane_dphi() * v).norm() < 1e-15);
        // dRᵀ/dφ by central difference.
        let e = 1e-6;
        let fd = (plane_from_body(0.7 + e).transpose() - plane_from_body(0.7 - e).transpose())
            / (2.0 * e);
        assert!((fd - h.body_from_plane_dphi()).norm() < 1e-9);
    }

    #[test]
    fn the_coriolis_force_is_the_matrix_product_to_the_bit() {
        let mut uniform = crate::sim::uniform_sequence(0x6a09_e667_f3bc_c908);
        let mut next = move || 4.0 * uniform() - 2.0;
        for coriolis in [CoriolisModel::Exact, CoriolisModel::Paper] {
            let params = PlantParams {
                coriolis,
                cog_m: [0.1, -0.07],
                ..PlantParams::paper_flat()
            };
            let model = Model::new(params).expect("valid");
            for _ in 0..500 {
                let v = Vector3::new(next(), next(), next());
                let dense = model.coriolis(v.z) * v;
                let sparse = model.coriolis_times(&v);
                for i in 0..3 {
                    assert_eq!(
                        sparse[i].to_bits(),
                        dense[i].to_bits(),
                        "{coriolis:?} row {i}"
                    );
                }
            }
        }
    }
}
