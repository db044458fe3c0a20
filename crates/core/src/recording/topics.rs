//! What a recording is made of: its topics, attachments and metadata, by name (the contract with Foxglove
//! layouts, Python notebooks and docs/RECORDINGS.md).

/// The scene that does not move (ramp, reference path): `foxglove.SceneUpdate`, once at t = 0.
pub const STATIC_SCENE: &str = "/scene/static";
/// The scheduled events and the end of the run: `foxglove.Log`, each at its instant.
pub const EVENTS: &str = "/events";
/// Per robot (`/robot/…`, `/compare/…`): world → plane → body, `foxglove.FrameTransforms`, every sample.
pub const TRANSFORMS: &str = "transforms";
/// Per robot: chassis, wheels, force arrows, CoG markers, `foxglove.SceneUpdate`, every sample.
pub const SCENE: &str = "scene";
/// Per robot: the whole trail so far, `foxglove.SceneUpdate`, 10 times a simulated second.
pub const TRAIL: &str = "trail";
/// Per robot: the CSV row, `robotsample.RobotSample`, every sample.
pub const SAMPLE: &str = "sample";

/// The scenario as run (defaults and `--set`s applied), TOML: loads back to the same run.
pub const SCENARIO_ATTACHMENT: &str = "scenario.toml";
/// The comparison robot's scenario, when there is one.
pub const COMPARE_SCENARIO_ATTACHMENT: &str = "compare.toml";
/// The metrics JSON, the bytes `simulate --metrics` writes.
pub const METRICS_ATTACHMENT: &str = "metrics.json";
/// The metadata record: the scenario's name, the sample rate, the program's version.
pub const METADATA: &str = "mecanum-mrac";

/// The first robot's topics begin with this (`/robot/sample`).
pub const ROBOT_PREFIX: &str = "robot";
/// The comparison robot's.
pub const COMPARE_PREFIX: &str = "compare";
