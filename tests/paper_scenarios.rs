//! The paper's two scenarios against the independent reference solutions and the facts of docs/MODEL.md.

mod common;

use common::{data_path, read_csv, run_collect, scenario};
use mecanum_mrac::sim::Snapshot;

/// Compares a run with a reference CSV at every 100 Hz sample.
fn check_against_reference(name: &str) {
    let text = std::fs::read_to_string(data_path(&format!("{name}.csv"))).expect("reference data");
    let (header, rows) = read_csv(&text);
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let (samples, summary) = run_collect(&scenario(name, &[]), 100.0);
    assert!(summary.divergence.is_none());
    assert_eq!(samples.len(), rows.len(), "one sample per reference row");
    let mut worst = [0.0_f64; 3];
    for (s, row) in samples.iter().zip(&rows) {
        assert!(
            (s.t_s - row[col("t")]).abs() < 1e-9,
            "time {} vs {}",
            s.t_s,
            row[col("t")]
        );
        for (i, c) in ["x", "y", "phi"].iter().enumerate() {
            let d = (s.pose[i] - row[col(c)]).abs();
            worst[0] = worst[0].max(d);
            assert!(
                d <= 1e-5,
                "{name} {c} at t = {}: {} vs {}",
                s.t_s,
                s.pose[i],
                row[col(c)]
            );
        }
        for i in 0..4 {
            let c = format!("us{}", i + 1);
            let d = (s.applied_n[i] - row[col(&c)]).abs();
            worst[1] = worst[1].max(d);
            assert!(
                d <= 1e-3,
                "{name} {c} at t = {}: {} vs {}",
                s.t_s,
                s.applied_n[i],
                row[col(&c)]
            );
        }
        for i in 0..7 {
            let c = format!("theta_hat{}", i + 1);
            let d = (s.theta_hat[i] - row[col(&c)]).abs();
            worst[2] = worst[2].max(d);
            assert!(
                d <= 1e-4,
                "{name} {c} at t = {}: {} vs {}",
                s.t_s,
                s.theta_hat[i],
                row[col(&c)]
            );
        }
    }
    eprintln!(
        "{name}: worst |Δpose| {:e}, |Δu_s| {:e} N, |Δθ̂| {:e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn paper_flat_agrees_with_the_reference_solution() {
    check_against_reference("paper-flat");
}

#[test]
fn paper_slope_agrees_with_the_reference_solution() {
    check_against_reference("paper-slope");
}

fn metrics_json(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(data_path(&format!("{name}.metrics.json")))
        .expect("reference metrics");
    serde_json::from_str(&text).expect("json")
}

#[test]
fn settling_times_match_the_reference_metrics() {
    for name in ["paper-flat", "paper-slope"] {
        let reference = metrics_json(name);
        let (_, summary) = run_collect(&scenario(name, &[]), 100.0);
        let settle = serde_json::to_value(&summary.metrics.settle_time_s).expect("json");
        for key in ["x_5cm", "x_1cm", "y_5cm", "y_1cm", "phi_0.01rad"] {
            let ours = settle[key].as_f64();
            let theirs = reference["settle_time_s"][key].as_f64();
            match (ours, theirs) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 0.0015, "{name} {key}: {a} vs {b}"),
                (None, None) => {}
                _ => panic!("{name} {key}: {ours:?} vs {theirs:?}"),
            }
        }
    }
}

#[test]
fn paper_flat_lyapunov_function_never_increases() {
    // No wheel saturates on flat ground (limits 49.05 N > 45.25 N), so V̇ = −sᵀKs ≤ 0 exactly; the
    // integrated V may only rise by integration error. Also check V̇ ≈ −sᵀKs step by step.
    let s = scenario("paper-flat", &[]);
    let k = s.config.controller.gains.k;
    let dt = s.config.dt_s;
    let (samples, summary) = run_collect(&s, 1000.0);
    assert_eq!(samples.len(), 40_001);
    assert!(
        samples.iter().all(|x| (0..4).all(|i| !x.is_saturated(i))),
        "flat run must not saturate"
    );
    let v0 = samples[0].lyapunov;
    let mut worst_rate_error: f64 = 0.0;
    for w in samples.windows(2) {
        let increase = w[1].lyapunov - w[0].lyapunov;
        assert!(
            increase <= 1e-10 * v0,
            "V rose by {increase} at t = {}",
            w[1].t_s
        );
        let dissipation = |x: &Snapshot| x.s.component_mul(&k).dot(&x.s);
        let expected_rate = -0.5 * (dissipation(&w[0]) + dissipation(&w[1]));
        worst_rate_error = worst_rate_error.max(((increase / dt) - expected_rate).abs());
    }
    assert!(
        worst_rate_error < 1e-3,
        "V̇ differs from −sᵀKs by {worst_rate_error}"
    );
    assert!(summary.metrics.lyapunov.max_step_increase <= 1e-10 * v0);
    assert!(samples.last().expect("samples").lyapunov < v0);
}

#[test]
fn paper_flat_initial_forces_and_settling() {
    let (samples, summary) = run_collect(&scenario("paper-flat", &[]), 100.0);
    let first = &samples[0];
    let expected = 64.0 / 2.0_f64.sqrt();
    assert!(
        (first.applied_n[1] - expected).abs() < 1e-9
            && (first.applied_n[3] - expected).abs() < 1e-9
    );
    assert!(first.applied_n[0].abs() < 1e-9 && first.applied_n[2].abs() < 1e-9);
    let m = &summary.metrics;
    for w in [1, 3] {
        assert!(
            (m.wheels[w].peak_abs_applied_n - 45.2548).abs() < 1e-3,
            "{:?}",
            m.wheels[w]
        );
        assert_eq!(m.wheels[w].peak_time_s, 0.0);
    }
    for w in [0, 2] {
        assert!(
            m.wheels[w].peak_abs_applied_n < 10.0,
            "wheels 1 and 3 stay small: {:?}",
            m.wheels[w]
        );
    }
    let x = m.settle_time_s.x_5cm.expect("x settles");
    let y = m.settle_time_s.y_5cm.expect("y settles");
    assert!((9.0..9.2).contains(&x), "x within 5 cm from {x} s");
    assert!((9.3..9.5).contains(&y), "y within 5 cm from {y} s");
    // x keeps a lag of m·ẍ_d/(λK) ≈ 1.25 cm (no integral action in x at φ = 0).
    assert!(
        (m.final_errors.x_m + 0.0125).abs() < 0.001,
        "{}",
        m.final_errors.x_m
    );
}

#[test]
fn paper_slope_saturation_and_yaw_dip() {
    let (_, summary) = run_collect(&scenario("paper-slope", &[]), 100.0);
    let m = &summary.metrics;
    assert!((m.wheels[1].limit_n - 44.28).abs() < 0.01);
    assert!(
        (0.008..=0.010).contains(&m.wheels[1].saturated_s),
        "wheel 2 saturates ~9 ms: {}",
        m.wheels[1].saturated_s
    );
    for w in [0, 2, 3] {
        assert_eq!(m.wheels[w].saturated_s, 0.0);
    }
    assert!(
        (m.max_abs_phi_error_rad - 0.035).abs() < 0.001,
        "{}",
        m.max_abs_phi_error_rad
    );
    assert!((2.0..2.4).contains(&m.max_abs_phi_error_time_s));
    assert!((14.4..14.8).contains(&m.settle_time_s.y_5cm.expect("y settles")));
    // Only θ̂5 ≈ m sin α and θ̂6 ≈ m x_g sin α approach their true values (no persistent excitation).
    let th = m.theta_hat_final;
    let tr = m.theta_true;
    assert!((th[4] - tr[4]).abs() / tr[4] < 0.02 && (th[5] - tr[5]).abs() / tr[5] < 0.02);
    assert!(th[0].abs() < 1.0, "θ̂1 stays near 0, not 20: {}", th[0]);
}

#[test]
fn printed_regressor_fails_to_settle_y_on_the_slope() {
    let (_, summary) = run_collect(
        &scenario("paper-slope", &["controller.regressor=printed"]),
        100.0,
    );
    let m = &summary.metrics;
    assert_eq!(
        m.settle_time_s.y_5cm, None,
        "the printed regressor must not settle y"
    );
    assert!(
        (-1.2..-0.95).contains(&m.final_errors.y_m),
        "y error settles near −1.08 m: {}",
        m.final_errors.y_m
    );
}

#[test]
fn adaptation_off_is_worse_than_mrac_on_the_slope() {
    let (_, mrac) = run_collect(&scenario("paper-slope", &[]), 100.0);
    let (_, fixed) = run_collect(&scenario("paper-slope", &["controller.adapt=false"]), 100.0);
    assert!(
        fixed.metrics.theta_hat_final.iter().all(|&v| v == 0.0),
        "θ̂ frozen at θ̂(0) = 0"
    );
    assert!(fixed.metrics.final_errors.y_m.abs() > 0.5);
    assert!(mrac.metrics.final_errors.y_m.abs() < 0.01);
}
