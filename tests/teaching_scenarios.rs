//! The claims the built-in teaching scenarios make in their descriptions, checked.

mod common;

use common::{run_collect, scenario};

#[test]
fn circle_slope_identifies_mass_and_cog_moments() {
    let (_, summary) = run_collect(&scenario("circle-slope", &[]), 10.0);
    let m = &summary.metrics;
    let rel = |i: usize| (m.theta_hat_final[i] - m.theta_true[i]).abs() / m.theta_true[i].abs();
    for i in [0, 2, 3, 4, 5] {
        assert!(
            rel(i) < 0.02,
            "θ̂{} = {} vs θ{} = {}",
            i + 1,
            m.theta_hat_final[i],
            i + 1,
            m.theta_true[i]
        );
    }
    assert!(
        rel(1) > 0.5,
        "I_z is not identified here, as the description says"
    );
    assert!(m.final_errors.x_m.abs() < 0.005 && m.final_errors.y_m.abs() < 0.005);
}

#[test]
fn heavy_payload_saturates_the_unloaded_wheel_and_recovers() {
    let (_, summary) = run_collect(&scenario("heavy-payload", &[]), 10.0);
    let m = &summary.metrics;
    assert!(
        (m.wheels[1].limit_n - 20.0).abs() < 0.5,
        "{}",
        m.wheels[1].limit_n
    );
    assert!(
        (1.0..4.0).contains(&m.wheels[1].saturated_s),
        "{}",
        m.wheels[1].saturated_s
    );
    assert!(m.settle_time_s.y_5cm.is_some());
}

#[test]
fn icy_slope_saturates_and_breaks_monotone_lyapunov() {
    let (_, summary) = run_collect(&scenario("icy-slope", &[]), 10.0);
    let m = &summary.metrics;
    assert!(
        m.wheels[2].saturated_s > 0.9 * 60.0,
        "wheel 3 saturated almost throughout"
    );
    assert!(m.wheels[1].saturated_s > 0.5 && m.wheels[3].saturated_s > 0.5);
    // Unsaturated, V falls every step (paper-flat's largest step change is negative); round-off is about
    // 1e-14 of V ≈ 100. A rise a hundred million times that is the saturation's, not the integrator's.
    let (_, flat) = run_collect(&scenario("paper-flat", &[]), 10.0);
    assert!(
        flat.metrics.lyapunov.max_step_increase < 0.0,
        "unsaturated V never rises: {}",
        flat.metrics.lyapunov.max_step_increase
    );
    assert!(
        m.lyapunov.max_step_increase > 1e-6,
        "V rises while wheels saturate: {}",
        m.lyapunov.max_step_increase
    );
    assert!(m.settle_time_s.y_5cm.is_some() && m.settle_time_s.x_5cm.is_none());
    let (_, lost) = run_collect(&scenario("icy-slope", &["terrain.friction=0.3"]), 10.0);
    assert!(
        lost.metrics.final_errors.y_m.abs() > 1.0,
        "at μ = 0.3 tracking is lost"
    );
}

#[test]
fn paper_typos_leaves_y_off_by_about_a_metre() {
    let (_, summary) = run_collect(&scenario("paper-typos", &[]), 10.0);
    assert!((-1.2..-0.95).contains(&summary.metrics.final_errors.y_m));
}
