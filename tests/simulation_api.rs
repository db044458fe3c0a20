//! The stepping API the renderer and viewer use: live plant and gain changes, reset, frozen adaptation.

mod common;

use mecanum_mrac::sim::{Gains, PlantParams, RegressorVariant, Simulation};
use nalgebra::Vector3;

fn paper_slope() -> Simulation {
    Simulation::new(common::scenario("paper-slope", &[]).config).expect("sim")
}

fn steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step().expect("step");
    }
}

#[test]
fn changing_the_slope_changes_the_plant_not_the_controller() {
    let mut sim = paper_slope();
    steps(&mut sim, 500);
    let controller_before = sim.controller().clone();
    let mut twin = sim.clone();
    let plant = PlantParams {
        slope_rad: 0.3,
        ..sim.model().params().clone()
    };
    sim.set_plant(plant).expect("valid");
    assert_eq!(sim.model().params().slope_rad, 0.3);
    assert_eq!(
        sim.controller(),
        &controller_before,
        "the controller is not told"
    );
    assert_eq!(
        sim.snapshot().theta[4],
        20.0 * 0.3_f64.sin(),
        "true θ5 follows the plant"
    );
    // Same state, so the same command now; the dynamics differ, so the states part after a step.
    assert_eq!(sim.snapshot().command_n, twin.snapshot().command_n);
    steps(&mut sim, 1);
    steps(&mut twin, 1);
    assert_ne!(sim.snapshot().velocity_b, twin.snapshot().velocity_b);
    // The friction limits (normal forces) follow the new slope.
    assert!(sim.snapshot().normal_n.sum() < twin.snapshot().normal_n.sum());
}

#[test]
fn changing_k_changes_the_next_control_force() {
    let mut sim = paper_slope();
    steps(&mut sim, 1500);
    let before = sim.snapshot().command_n;
    let gains = Gains {
        k: Vector3::new(160.0, 160.0, 160.0),
        ..sim.controller().gains.clone()
    };
    sim.set_gains(gains).expect("valid gains");
    let after = sim.snapshot().command_n;
    assert!((after - before).norm() > 1e-3, "{before:?} vs {after:?}");
}

#[test]
fn invalid_live_changes_are_refused_and_leave_the_simulation_unchanged() {
    let mut sim = paper_slope();
    steps(&mut sim, 100);
    let before = sim.snapshot();
    let err = sim
        .set_plant(PlantParams {
            cog_m: [0.35, 0.3],
            ..sim.model().params().clone()
        })
        .expect_err("lifts a wheel");
    assert!(err.to_string().contains("lifts off"), "{err}");
    let err = sim
        .set_gains(Gains {
            lambda: Vector3::new(0.4, -1.0, 0.4),
            ..sim.controller().gains.clone()
        })
        .expect_err("negative");
    assert_eq!(err.field, "controller.lambda");
    assert_eq!(sim.snapshot(), before);
}

#[test]
fn reset_returns_to_t0_and_theta0_keeping_edits() {
    let mut sim = paper_slope();
    let start = sim.snapshot();
    steps(&mut sim, 2000);
    sim.set_regressor(RegressorVariant::Printed);
    assert_ne!(sim.snapshot().theta_hat, start.theta_hat);
    sim.reset();
    let s = sim.snapshot();
    assert_eq!(s.t_s, 0.0);
    assert_eq!(sim.step_count(), 0);
    assert_eq!(s.theta_hat, sim.controller().theta0);
    assert_eq!(s.pose, start.pose);
    assert_eq!(
        sim.controller().regressor,
        RegressorVariant::Printed,
        "edits survive a reset"
    );
}

#[test]
fn reset_theta_hat_keeps_time_and_pose() {
    let mut sim = paper_slope();
    steps(&mut sim, 3000);
    let before = sim.snapshot();
    sim.reset_theta_hat();
    let after = sim.snapshot();
    assert_eq!(after.t_s, before.t_s);
    assert_eq!(after.pose, before.pose);
    assert_eq!(after.theta_hat, sim.controller().theta0);
    assert_ne!(before.theta_hat, after.theta_hat);
}

#[test]
fn adapt_off_freezes_theta_hat() {
    let mut sim = paper_slope();
    steps(&mut sim, 1000);
    sim.set_adapt(false);
    let frozen = sim.snapshot().theta_hat;
    steps(&mut sim, 1000);
    assert_eq!(sim.snapshot().theta_hat, frozen);
    sim.set_adapt(true);
    steps(&mut sim, 10);
    assert_ne!(sim.snapshot().theta_hat, frozen);
}

#[test]
fn time_does_not_drift() {
    let mut sim = paper_slope();
    steps(&mut sim, 40_000);
    assert_eq!(sim.time_s(), 40.0);
}

fn with_events(events: Vec<mecanum_mrac::sim::Event>) -> Simulation {
    let mut config = common::scenario("paper-slope", &[]).config;
    config.events = events;
    Simulation::new(config).expect("sim")
}

#[test]
fn an_impulse_adds_to_the_momentum_at_its_step() {
    use mecanum_mrac::sim::Event;
    let impulse = nalgebra::Vector3::new(20.0, -5.0, 3.0);
    let mut sim = with_events(vec![Event {
        step: 1000,
        impulse_body: Some(impulse),
        ..Event::default()
    }]);
    let mut plain = paper_slope();
    steps(&mut sim, 999);
    steps(&mut plain, 1000);
    sim.step().expect("step");
    let pushed = sim.snapshot().velocity_b;
    let unpushed = plain.snapshot().velocity_b;
    let h = sim.model().inertia();
    let delta = h * (pushed - unpushed);
    assert!(
        (delta - impulse).norm() < 1e-9,
        "H·Δv = {delta:?}, impulse {impulse:?}"
    );
    assert_eq!(sim.snapshot().last_event, Some(0));
}

#[test]
fn a_plant_event_is_not_told_to_the_controller_and_reset_undoes_it() {
    use mecanum_mrac::sim::{Event, PlantChange};
    let mut sim = with_events(vec![Event {
        step: 500,
        label: "heavier".into(),
        plant: PlantChange {
            mass_kg: Some(30.0),
            ..PlantChange::default()
        },
        ..Event::default()
    }]);
    let controller = sim.controller().clone();
    steps(&mut sim, 499);
    assert_eq!(sim.model().params().mass_kg, 20.0);
    steps(&mut sim, 1);
    assert_eq!(sim.model().params().mass_kg, 30.0);
    assert_eq!(sim.controller(), &controller, "the controller is not told");
    sim.reset();
    assert_eq!(
        sim.model().params().mass_kg,
        20.0,
        "reset returns to before the event"
    );
    steps(&mut sim, 500);
    assert_eq!(sim.model().params().mass_kg, 30.0, "and it fires again");
}

#[test]
fn restoring_a_checkpoint_continues_bit_for_bit() {
    let mut sim = paper_slope();
    steps(&mut sim, 1500);
    let checkpoint = sim.checkpoint();
    let (plant, controller) = (sim.model().params().clone(), sim.controller().clone());
    steps(&mut sim, 1500);
    let expected = sim.snapshot();
    steps(&mut sim, 700);
    sim.restore(&checkpoint, plant, controller)
        .expect("restore");
    assert_eq!(sim.time_s(), 1.5);
    steps(&mut sim, 1500);
    // The information window is not part of a checkpoint: it restarts empty (docs/CONTROL.md).
    let without_window =
        |s: mecanum_mrac::sim::Snapshot| mecanum_mrac::sim::Snapshot { info_min: 0.0, ..s };
    assert_eq!(
        without_window(sim.snapshot()),
        without_window(expected),
        "the same states, bit for bit"
    );
}
