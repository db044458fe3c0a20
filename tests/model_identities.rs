//! Algebraic identities of the model, the regressor and the allocation, on random states and parameters.

use mecanum_mrac::sim::controller::{Measured, reference_velocity};
use mecanum_mrac::sim::model::{Heading, Model, coriolis_matrix};
use mecanum_mrac::sim::regressor::{RegressorInput, regressor};
use mecanum_mrac::sim::{CoriolisModel, PlantParams, RegressorVariant, Simulation};
use nalgebra::{Matrix3, SVector, Vector3, Vector4};
use proptest::prelude::*;

mod common;

fn plant_strategy() -> impl Strategy<Value = PlantParams> {
    (
        1.0..100.0_f64,
        0.3..0.9_f64,
        0.2..1.0_f64,
        0.2..1.0_f64,
        -0.45..0.45_f64,
        -0.45..0.45_f64,
        -1.4..1.4_f64,
        0.2..1.5_f64,
        1.0..20.0_f64,
    )
        .prop_map(|(mass, cog_fx, lx, ly, fx, fy, slope, friction, g)| {
            // CoG within |x|/lx + |y|/ly ≤ 0.9 so every wheel keeps load.
            let cog = [fx * lx * cog_fx, fy * ly * cog_fx];
            let r2 = cog[0] * cog[0] + cog[1] * cog[1];
            PlantParams {
                mass_kg: mass,
                inertia_kg_m2: mass * (r2 + 0.05 + lx * ly),
                half_width_m: lx,
                half_length_m: ly,
                cog_m: cog,
                moment_arm_m: None,
                wheel_radius_m: 0.1,
                slope_rad: slope,
                friction,
                gravity_m_s2: g,
                coriolis: CoriolisModel::Exact,
            }
        })
}

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-3.0..3.0_f64, -3.0..3.0_f64, -3.0..3.0_f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// Y·θ = H·v̇_r + C(ω)·v_r + G_b(φ) for the matched regressor, with the C the plant uses.
    #[test]
    fn matched_regressor_is_exact(
        plant in plant_strategy(),
        paper_c in any::<bool>(),
        phi in -7.0..7.0_f64,
        omega in -4.0..4.0_f64,
        v_r in vec3(),
        v_r_dot in vec3(),
    ) {
        let coriolis = if paper_c { CoriolisModel::Paper } else { CoriolisModel::Exact };
        let model = Model::new(PlantParams { coriolis, ..plant }).expect("valid plant");
        let expected = model.inertia() * v_r_dot + model.coriolis(omega) * v_r + model.gravity_body(phi);
        let y = regressor(RegressorVariant::Matched, coriolis, &RegressorInput {
            heading: Heading::new(phi), omega, v_r, v_r_dot, gravity_m_s2: model.params().gravity_m_s2,
        });
        let got = y * model.theta();
        prop_assert!((got - expected).norm() <= 1e-9 * (1.0 + expected.norm()),
            "Y·θ = {got:?}, expected {expected:?}");
    }

    /// Both Coriolis matrices are skew-symmetric, so sᵀCs = 0 and the Lyapunov argument holds.
    #[test]
    fn coriolis_is_skew(mass in 1.0..100.0_f64, x in -0.5..0.5_f64, y in -0.5..0.5_f64, omega in -5.0..5.0_f64) {
        for model in [CoriolisModel::Exact, CoriolisModel::Paper] {
            let c = coriolis_matrix(model, mass, [x, y], omega);
            prop_assert!((c + c.transpose()).norm() < 1e-12);
        }
    }

    /// B·Bᵀ(BBᵀ)⁻¹ = I, the allocation reproduces the body force, and BBᵀ = diag(2, 2, 2(l_x + l_y)²).
    #[test]
    fn allocation_reproduces_body_force(plant in plant_strategy(), force in vec3()) {
        let model = Model::new(plant.clone()).expect("valid plant");
        let b = model.body_from_wheel();
        let b_pinv = model.wheel_from_body();
        prop_assert!((b * b_pinv - Matrix3::identity()).norm() < 1e-12);
        prop_assert!((b * (b_pinv * force) - force).norm() < 1e-12 * (1.0 + force.norm()));
        let gram = b * b.transpose();
        let s = plant.half_width_m + plant.half_length_m;
        let expected = Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, 2.0 * s * s));
        prop_assert!((gram - expected).norm() < 1e-12 * (1.0 + expected.norm()));
    }

    /// Σ N_i = m·g·cos α and the N_i moments put the load at the CoG.
    #[test]
    fn normal_forces_carry_the_weight_at_the_cog(plant in plant_strategy()) {
        let model = Model::new(plant.clone()).expect("valid plant");
        let n = model.normal_forces_n();
        let weight = plant.mass_kg * plant.gravity_m_s2 * plant.slope_rad.cos();
        prop_assert!((n.sum() - weight).abs() < 1e-9 * weight);
        // Wheel positions from docs/MODEL.md, written out here independently of the model's sign table.
        let xs = Vector4::new(1.0, -1.0, -1.0, 1.0) * plant.half_width_m;
        let ys = Vector4::new(1.0, 1.0, -1.0, -1.0) * plant.half_length_m;
        prop_assert!((n.dot(&xs) / weight - plant.cog_m[0]).abs() < 1e-9);
        prop_assert!((n.dot(&ys) / weight - plant.cog_m[1]).abs() < 1e-9);
        prop_assert!(n.iter().all(|&v| v > 0.0));
    }
}

#[test]
fn printed_regressor_is_not_the_dynamics() {
    // The erratum as a fact: on the paper's slope at φ = 0, the printed θ5 column puts gravity on body x.
    let model = Model::new(PlantParams {
        slope_rad: std::f64::consts::PI / 18.0,
        cog_m: [0.1, 0.1],
        ..PlantParams::paper_flat()
    })
    .expect("valid");
    let input = RegressorInput {
        heading: Heading::new(0.0),
        omega: 0.0,
        v_r: Vector3::zeros(),
        v_r_dot: Vector3::zeros(),
        gravity_m_s2: 9.81,
    };
    let printed =
        regressor(RegressorVariant::Printed, CoriolisModel::Exact, &input) * model.theta();
    let exact = model.gravity_body(0.0);
    assert!(
        exact.x.abs() < 1e-12 && exact.y > 30.0,
        "gravity acts along body y: {exact:?}"
    );
    assert!(
        printed.x > 30.0 && printed.y.abs() < 1e-12,
        "printed Y compensates along x: {printed:?}"
    );
}

#[test]
fn v_r_dot_matches_a_finite_difference_along_a_trajectory() {
    // Along a real closed-loop trajectory (circle with a swinging heading), the analytic v̇_r agrees with the
    // central difference of v_r over two steps.
    let scenario = common::scenario("circle-slope", &[]);
    let lambda = scenario.config.controller.gains.lambda;
    let reference = scenario.config.reference.clone();
    let mut sim = Simulation::new(scenario.config.clone()).expect("sim");
    let dt = sim.dt_s();
    let measured = |sim: &Simulation| {
        let x = sim.state();
        Measured {
            pose: x.fixed_rows::<3>(0).into(),
            velocity_b: x.fixed_rows::<3>(3).into(),
            theta_hat: SVector::<f64, 7>::from(x.fixed_rows::<7>(6)),
        }
    };
    let mut history = Vec::new();
    for _ in 0..20_000 {
        let m = measured(&sim);
        let t = sim.time_s();
        let r = reference_velocity(&lambda, &m, Heading::new(m.pose.z), &reference.sample(t));
        history.push((r.v_r, r.v_r_dot));
        sim.step().expect("step");
    }
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in (1..history.len() - 1).step_by(37) {
        let fd = (history[k + 1].0 - history[k - 1].0) / (2.0 * dt);
        worst = worst.max((fd - history[k].1).norm());
        scale = scale.max(history[k].1.norm());
    }
    assert!(
        scale > 0.1,
        "trajectory must actually accelerate (max |v̇_r| = {scale})"
    );
    assert!(
        worst < 1e-4,
        "analytic v̇_r deviates from finite difference by {worst}"
    );
}
