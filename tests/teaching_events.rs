//! The event scenarios teach what their descriptions say: measured on the built-ins, with the comparison robot.

mod common;

use mecanum_mrac::run::{self, Sampling};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::{ParamError, Snapshot};

fn samples(scenario: &Scenario) -> Vec<Snapshot> {
    let mut out = Vec::new();
    run::run(
        scenario,
        Sampling::from_hz(100.0, scenario.config.dt_s).expect("sampling"),
        |s| -> Result<(), ParamError> {
            out.push(*s);
            Ok(())
        },
    )
    .expect("runs");
    out
}

fn max_abs(samples: &[Snapshot], from_s: f64, to_s: f64, f: impl Fn(&Snapshot) -> f64) -> f64 {
    samples
        .iter()
        .filter(|s| (from_s..=to_s).contains(&s.t_s))
        .map(|s| f(s).abs())
        .fold(0.0, f64::max)
}

#[test]
fn payload_shift_moves_the_load_and_theta6_relearns() {
    let scenario = common::scenario("payload-shift", &[]);
    let comparison = scenario.compare.clone().expect("a [compare] robot");
    assert_eq!(comparison.label, "adaptation off");
    let mrac = samples(&scenario);
    let off = samples(&comparison.scenario);
    let before = mrac
        .iter()
        .find(|s| (s.t_s - 14.99).abs() < 1e-9)
        .expect("t = 14.99");
    let after = mrac.last().expect("samples");
    assert!(
        before.theta[5].abs() < 1e-12,
        "θ6 = m·x_g·sin α is 0 before"
    );
    // The payload model: 10 kg sliding from c to (0.3, -0.4) m adds 10 · (0.3² + 0.4²) = 2.5 kg·m² about c.
    assert!(
        (before.theta[1] - 3.46).abs() < 1e-12,
        "I_z before: {}",
        before.theta[1]
    );
    assert!(
        (after.theta[1] - 5.96).abs() < 1e-9,
        "I_z after: {}",
        after.theta[1]
    );
    assert!(
        (after.theta[5] - 20.0 * 0.15 * 10_f64.to_radians().sin()).abs() < 1e-9,
        "θ6 after the shift: {}",
        after.theta[5]
    );
    assert!(
        (after.theta_hat[5] - after.theta[5]).abs() < 0.05,
        "θ̂6 re-learns: {} vs {}",
        after.theta_hat[5],
        after.theta[5]
    );
    assert!(
        after.limits_n[3] > 1.5 * before.limits_n[3]
            && after.limits_n[1] < 0.5 * before.limits_n[1],
        "the load moves onto wheel 4: {:?} → {:?}",
        before.limits_n,
        after.limits_n
    );
    let swing = max_abs(&mrac, 15.0, 25.0, |s| s.pose_error.z);
    assert!((0.03..0.07).contains(&swing), "heading swing {swing}");
    assert!(after.pose_error.z.abs() < 1e-3, "and dies away");
    let off_end = off.last().expect("samples").pose_error.z.abs();
    assert!(
        off_end > 0.1,
        "adaptation off keeps a heading error: {off_end}"
    );
}

#[test]
fn push_recovery_recovers_and_adaptation_off_keeps_the_slope_error() {
    let scenario = common::scenario("push-recovery", &[]);
    let comparison = scenario.compare.clone().expect("a [compare] robot");
    let mrac = samples(&scenario);
    let off = samples(&comparison.scenario);
    let kick = max_abs(&mrac, 20.0, 21.0, |s| s.pose_error.x);
    assert!(kick > 0.15, "the push knocks x off: {kick}");
    let settled = max_abs(&mrac, 30.0, 40.0, |s| s.pose_error.x.hypot(s.pose_error.y));
    assert!(settled < 0.05, "recovered within 10 s: {settled}");
    let kick_off = max_abs(&off, 20.0, 21.0, |s| s.pose_error.x);
    assert!(
        kick_off > 0.15,
        "the push hits the second robot too: {kick_off}"
    );
    let y_off = off.last().expect("samples").pose_error.y;
    assert!(
        y_off < -1.0,
        "adaptation off keeps the slope's y error: {y_off}"
    );
}
