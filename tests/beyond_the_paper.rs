//! The adaptation laws, the min-max allocation, the feasibility ρ and the information λ_min (docs/CONTROL.md): each
//! law's defining property, the allocation and ρ against a brute-force scan, and `identify-slope`'s convergence.

mod common;

use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::allocation::{NULL_DIRECTION, weighted_peak};
use mecanum_mrac::sim::{Simulation, Snapshot};

/// Every step's snapshot of a whole run (stops at a divergence).
fn every_step(scenario: &Scenario) -> Vec<Snapshot> {
    let mut sim = Simulation::new(scenario.config.clone()).expect("valid");
    let mut out = vec![sim.snapshot()];
    while sim.step_count() < scenario.steps && sim.step().is_ok() {
        out.push(sim.snapshot());
    }
    out
}

fn peak_theta1(samples: &[Snapshot]) -> f64 {
    samples
        .iter()
        .map(|s| s.theta_hat[0].abs())
        .fold(0.0, f64::max)
}

fn peak_command(samples: &[Snapshot]) -> f64 {
    samples
        .iter()
        .flat_map(|s| s.command_n.iter().map(|u| u.abs()).collect::<Vec<_>>())
        .fold(0.0, f64::max)
}

#[test]
fn switches_that_change_nothing_leave_the_plain_law_bit_for_bit() {
    let plain = every_step(&common::scenario("paper-slope", &[]));
    let huge_box = [
        "controller.adaptation=\"projection\"",
        "controller.theta_min=[-1e12,-1e12,-1e12,-1e12,-1e12,-1e12,-1e12]",
        "controller.theta_max=[1e12,1e12,1e12,1e12,1e12,1e12,1e12]",
    ];
    let variants: [&[&str]; 3] = [
        &huge_box,
        &["controller.adaptation=\"sigma\"", "controller.sigma=0"],
        &["controller.adaptation=\"emod\"", "controller.eta=0"],
    ];
    for overrides in variants {
        let other = every_step(&common::scenario("paper-slope", overrides));
        assert_eq!(other.len(), plain.len());
        for (a, b) in plain.iter().zip(&other) {
            assert_eq!(a.pose, b.pose, "{overrides:?} at t = {}", a.t_s);
            assert_eq!(a.theta_hat, b.theta_hat, "{overrides:?} at t = {}", a.t_s);
        }
    }
    // Freezing changes nothing where no wheel saturates: paper-flat never does.
    let flat = every_step(&common::scenario("paper-flat", &[]));
    assert!(flat.iter().all(|s| (0..4).all(|i| !s.is_saturated(i))));
    let frozen = every_step(&common::scenario(
        "paper-flat",
        &["controller.freeze_when_saturated=true"],
    ));
    assert_eq!(
        flat.last().map(|s| s.theta_hat),
        frozen.last().map(|s| s.theta_hat)
    );
}

#[test]
fn projection_keeps_the_estimates_in_the_box_at_every_step_where_the_plain_law_winds_up() {
    let icy = ["terrain.friction=0.3", "sim.duration=40"];
    let plain = every_step(&common::scenario("icy-slope", &icy));
    assert!(peak_theta1(&plain) > 300.0, "the plain law winds up");
    let scenario = common::scenario(
        "icy-slope",
        &[icy[0], icy[1], "controller.adaptation=\"projection\""],
    );
    let (min, max) = (
        scenario.config.controller.theta_min,
        scenario.config.controller.theta_max,
    );
    let projected = every_step(&scenario);
    for s in &projected {
        for j in 0..7 {
            assert!(
                (min[j]..=max[j]).contains(&s.theta_hat[j]),
                "θ̂{} = {} outside [{}, {}] at t = {}",
                j + 1,
                s.theta_hat[j],
                min[j],
                max[j],
                s.t_s
            );
        }
    }
    assert!(
        projected.iter().any(|s| s.theta_hat[0] == max[0]),
        "θ̂1 reaches the box's face (the test is not vacuous)"
    );
    let peak = peak_command(&projected);
    assert!(
        peak < 0.5 * peak_command(&plain),
        "projection bounds the commanded force: {peak} N"
    );
}

#[test]
fn lyapunov_falls_under_projection_away_from_saturation() {
    // paper-flat starts at the box's face (θ̂1 = θ̂2 = 0 = θ_min) and never saturates.
    let samples = every_step(&common::scenario(
        "paper-flat",
        &["controller.adaptation=\"projection\""],
    ));
    assert!(
        samples.iter().any(|s| s.theta_hat[1] == 0.0 && s.t_s > 0.0),
        "the face is reached after the start"
    );
    let worst = samples
        .windows(2)
        .map(|w| w[1].lyapunov - w[0].lyapunov)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst <= 1e-9, "V rose by {worst} in one step");
}

#[test]
fn sigma_biases_y_by_sigma_theta5_over_lambda_g_and_does_not_stop_wind_up() {
    let samples = every_step(&common::scenario(
        "paper-slope",
        &["controller.adaptation=\"sigma\""],
    ));
    let end = samples.last().expect("samples");
    // Steady state: Yᵀs = −σ·θ̂, and Y's θ5 column is g·(sin φ, cos φ, 0), so s_y = λ·ỹ = −σ·θ̂5/g.
    let predicted = -0.01 * end.theta_hat[4] / (0.4 * 9.81);
    assert!(
        (end.pose_error.y - predicted).abs() < 0.05 * predicted.abs(),
        "ỹ = {} m, predicted {predicted} m",
        end.pose_error.y
    );
    let wound = every_step(&common::scenario(
        "icy-slope",
        &[
            "terrain.friction=0.3",
            "sim.duration=40",
            "controller.adaptation=\"sigma\"",
        ],
    ));
    assert!(
        peak_theta1(&wound) > 300.0,
        "σ = 0.01 does not bound θ̂ under saturation"
    );
}

#[test]
fn emod_bounds_the_estimates_and_forces_on_the_icy_slope() {
    let icy = ["terrain.friction=0.3", "sim.duration=40"];
    let plain = every_step(&common::scenario("icy-slope", &icy));
    let emod = every_step(&common::scenario(
        "icy-slope",
        &[icy[0], icy[1], "controller.adaptation=\"emod\""],
    ));
    assert!(peak_theta1(&emod) < 10.0, "θ̂1 peak {}", peak_theta1(&emod));
    assert!(peak_command(&emod) < 0.25 * peak_command(&plain));
}

#[test]
fn freezing_holds_theta_while_the_command_saturates() {
    let samples = every_step(&common::scenario(
        "icy-slope",
        &[
            "terrain.friction=0.3",
            "controller.freeze_when_saturated=true",
        ],
    ));
    let saturated = |s: &Snapshot| (0..4).any(|i| s.is_saturated(i));
    let mut held = 0;
    for w in samples.windows(2) {
        if saturated(&w[0]) && saturated(&w[1]) {
            held += 1;
            assert!(
                (w[1].theta_hat - w[0].theta_hat).norm() <= 1e-12,
                "θ̂ moved at t = {}",
                w[1].t_s
            );
        }
    }
    assert!(held > 1000, "saturated steps checked: {held}");
}

#[test]
fn min_max_allocation_keeps_the_wrench_and_with_nominal_loads_ends_saturation_on_heavy_payload() {
    let plain = common::run_collect(&common::scenario("heavy-payload", &[]), 100.0).1;
    assert!(plain.metrics.wheels[1].saturated_s > 1.0);
    let scenario = common::scenario(
        "heavy-payload",
        &[
            "controller.allocation=\"min-max\"",
            "controller.allocation_weights=[118.2,20.0,100.0,198.2]",
        ],
    );
    let (samples, summary) = common::run_collect(&scenario, 100.0);
    for wheel in &summary.metrics.wheels {
        assert_eq!(wheel.saturated_s, 0.0, "wheel {}", wheel.wheel);
    }
    // The same wrench as B⁺F: the difference lies along n, B's null direction.
    let sim = Simulation::new(scenario.config.clone()).expect("valid");
    let b = sim.model().body_from_wheel();
    let pinv = sim.model().wheel_from_body();
    for s in samples.iter().step_by(50) {
        let wrench = b * s.command_n;
        let d = s.command_n - pinv * wrench;
        let along = d.dot(&NULL_DIRECTION) / NULL_DIRECTION.norm_squared();
        assert!((d - NULL_DIRECTION * along).norm() < 1e-9);
    }
}

#[test]
fn rho_is_the_best_utilisation_a_scan_of_the_null_direction_finds() {
    let (samples, summary) = common::run_collect(&common::scenario("icy-slope", &[]), 10.0);
    for s in &samples {
        // With the pseudo-inverse allocation the command is B⁺F itself.
        let mut best = f64::INFINITY;
        for k in -4000..=4000 {
            best = best.min(weighted_peak(
                &s.command_n,
                f64::from(k) * 0.05,
                &s.limits_n,
            ));
        }
        assert!(
            s.rho <= best + 1e-12,
            "ρ = {} above the scan's {best}",
            s.rho
        );
        assert!(
            s.rho >= best - 0.05 / 9.0,
            "ρ = {} below the scan's {best}",
            s.rho
        );
    }
    assert!(summary.metrics.feasibility.peak_rho > 1.0);
    assert!(summary.metrics.feasibility.infeasible_s > 0.0);
}

#[test]
fn identify_slope_learns_all_seven_parameters_and_the_parabola_carries_no_information() {
    let (samples, summary) = common::run_collect(&common::scenario("identify-slope", &[]), 10.0);
    let theta = samples[0].theta;
    let last_outside = samples
        .iter()
        .filter(|s| (0..7).any(|j| (s.theta_hat[j] - theta[j]).abs() > 0.05 * theta[j].abs()))
        .map(|s| s.t_s)
        .fold(0.0, f64::max);
    assert!(
        (60.0..90.0).contains(&last_outside),
        "every θ̂ within 5 % from {last_outside} s on (the study: 74 s)"
    );
    for wheel in &summary.metrics.wheels {
        assert_eq!(wheel.saturated_s, 0.0);
    }
    let info = &summary.metrics.information;
    assert!(info.min.is_some_and(|m| m > 1.0), "{info:?}");
    let flat = common::run_collect(&common::scenario("paper-flat", &[]), 10.0).1;
    // Zero but for rounding (the window's λ_min is a Rayleigh quotient, about 1e-41 here).
    let flat_min = flat.metrics.information.min;
    assert!(
        flat_min.is_some_and(|m| (0.0..1e-12).contains(&m)),
        "{flat_min:?}"
    );
    // With the paper's Γ1 it takes much longer (the study: 176 s).
    let (slow, _) = common::run_collect(
        &common::scenario(
            "identify-slope",
            &["controller.gamma=[2.5,10,10,10,0.25,0.5,0.5]"],
        ),
        10.0,
    );
    let slow_last = slow
        .iter()
        .filter(|s| (0..7).any(|j| (s.theta_hat[j] - theta[j]).abs() > 0.05 * theta[j].abs()))
        .map(|s| s.t_s)
        .fold(0.0, f64::max);
    assert!(slow_last > 110.0, "{slow_last}");
}

#[test]
fn bad_settings_are_refused_naming_the_field() {
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "controller.adaptation=\"projection\"",
                "controller.theta0=[200,0,0,0,0,0,0]",
            ],
            "controller.theta0",
        ),
        (
            &["controller.theta_max=[1,1,1,1,1,1,-40]"],
            "controller.theta_max",
        ),
        (&["controller.sigma=-0.1"], "controller.sigma"),
        (&["controller.eta=1e3"], "controller.eta"),
        (
            &["controller.allocation_weights=[1,1,0,1]"],
            "controller.allocation_weights",
        ),
    ];
    for (overrides, field) in cases {
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let message = Scenario::load("paper-slope", &overrides)
            .expect_err("refused")
            .to_string();
        assert!(message.contains(field), "{message}");
    }
    let words = Scenario::load(
        "paper-slope",
        &["controller.allocation=\"minmax\"".to_string()],
    )
    .expect_err("refused")
    .to_string();
    assert!(words.contains("\"min-max\""), "{words}");
}
