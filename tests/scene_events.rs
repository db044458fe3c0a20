//! Events drawn in the 3D scene, checked on the scene built for a frame (no adapter needed): a pin where each
//! event fired, named; a push's arrow at the robot, labelled in N·s, for a second after it; the α wedge beside
//! the robot, not through it.

mod common;

use mecanum_mrac::headless::SceneRunner;
use mecanum_mrac::render::camera::CameraPreset;
use mecanum_mrac::render::scene::{FrameScene, SceneOptions};

fn scene_at(t_s: f64) -> FrameScene {
    let scenario = common::scenario("push-recovery", &[]);
    let mut runner = SceneRunner::new(
        &scenario,
        CameraPreset::Default,
        SceneOptions::default(),
        None,
    )
    .expect("runner");
    let snapshot = runner.advance_to(t_s).expect("runs");
    runner.scene(&snapshot, None)
}

fn labels(scene: &FrameScene) -> Vec<String> {
    scene.labels.iter().map(|l| l.text.clone()).collect()
}

#[test]
fn a_push_is_an_arrow_labelled_in_newton_seconds_for_a_second() {
    let before = scene_at(19.5);
    let during = scene_at(20.4);
    let after = scene_at(21.5);
    assert!(
        !labels(&before).iter().any(|l| l.starts_with("push")),
        "{:?}",
        labels(&before)
    );
    assert!(
        labels(&during).iter().any(|l| l == "push 20.0 N·s"),
        "{:?}",
        labels(&during)
    );
    assert!(
        !labels(&after).iter().any(|l| l.contains("N·s")),
        "{:?}",
        labels(&after)
    );
    // The arrow is geometry: the robot's mesh holds more while it shows than a moment later.
    assert!(during.robot.vertices.len() > after.robot.vertices.len());
}

#[test]
fn an_event_leaves_a_named_pin_on_the_path() {
    let before = scene_at(19.5);
    let after = scene_at(25.0);
    assert!(!labels(&before).iter().any(|l| l.contains('@')));
    assert!(
        labels(&after).iter().any(|l| l == "push @ 20.00 s"),
        "{:?}",
        labels(&after)
    );
}

#[test]
fn the_slope_angle_sits_beside_the_robot() {
    let scene = scene_at(5.0);
    let alpha = scene
        .labels
        .iter()
        .find(|l| l.text.starts_with("α = "))
        .expect("the α label");
    let robot = scene.shadow_center;
    // Its label is beyond the wedge's arc, to the robot's +X side, clear of the robot (half-width 0.4 m).
    assert!(
        alpha.world_m.x - robot.x > 1.5,
        "α at {:?}, robot at {robot:?}",
        alpha.world_m
    );
}
