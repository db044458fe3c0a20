//! The world around the robot, as both `render` and the viewer draw it: the reference path, the part of the
//! plane that is drawn, the trail and wheel spin, and where the camera looks. It turns snapshots into
//! [`FrameScene`]s; it knows nothing of windows or files.

use crate::camera::Camera;
use crate::scene::{
    EventMark, FrameInput, FrameScene, PlaneExtent, SceneHistory, SceneOptions, SecondRobot,
    world_from_plane,
};
use glam::{Vec2, Vec3};
use mecanum_core::scenario::Scenario;
use mecanum_core::sim::{Event, PlantParams, Reference, Snapshot};

/// How far the drawn reference path reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Horizon {
    /// The scenario's whole run, fixed (headless frames never go past the duration).
    Scenario,
    /// Past the duration too: the path is drawn 5–30 s ahead of the robot and the plane follows it (the
    /// viewer keeps running).
    Rolling,
}

/// Margin around the path and start drawn as plane, m.
const PLANE_MARGIN_M: f32 = 2.5;
/// Reference path samples per simulated second.
pub const PATH_SAMPLES_PER_S: f64 = 20.0;
/// Longest run whose whole reference path is drawn from the start; a longer one (and any run past its end in
/// the viewer) draws the last [`PATH_BEHIND_S`] and the next [`PATH_AHEAD_S`], so that the world's memory and
/// each frame's triangles do not grow with the scenario's duration.
pub const WHOLE_PATH_MAX_S: f64 = 120.0;
/// Seconds of reference path drawn behind the robot once the path is drawn in part.
const PATH_BEHIND_S: f64 = 60.0;
/// Seconds of reference path drawn ahead of the robot once the path is drawn in part (at least 5 s are).
const PATH_AHEAD_S: f64 = 30.0;

/// The world of one scenario.
#[derive(Debug, Clone)]
pub struct World {
    reference: Reference,
    duration_s: f64,
    start: Vec2,
    horizon: Horizon,
    history: SceneHistory,
    /// The second robot's trail and wheel spin, when there is one.
    second_history: SceneHistory,
    /// The trail the robot took after the last "continue from here" moment (plane m), drawn faint.
    branch: Vec<Vec2>,
    /// Where events fired, oldest first.
    events: Vec<EventMark>,
    path: Vec<Vec2>,
    /// Simulated times (s) from and up to which `path` is drawn.
    path_start_s: f64,
    path_end_s: f64,
    extent: PlaneExtent,
    /// Drawing options.
    pub options: SceneOptions,
}

impl World {
    /// The world of `scenario` at t = 0.
    pub fn new(scenario: &Scenario, options: SceneOptions, horizon: Horizon) -> Self {
        let pose = scenario.config.initial_pose;
        let mut world = Self {
            reference: scenario.config.reference.clone(),
            duration_s: scenario.duration_s,
            start: Vec2::new(pose.x as f32, pose.y as f32),
            horizon,
            history: SceneHistory::default(),
            second_history: SceneHistory::default(),
            branch: Vec::new(),
            events: Vec::new(),
            path: Vec::new(),
            path_start_s: 0.0,
            path_end_s: 0.0,
            extent: PlaneExtent::covering([], 0.0),
            options,
        };
        world.reset();
        world
    }

    /// Back to t = 0: no trail, the scenario's own path and plane.
    pub fn reset(&mut self) {
        self.history = SceneHistory::default();
        self.second_history = SceneHistory::default();
        self.branch.clear();
        self.events.clear();
        self.path_start_s = 0.0;
        self.path_end_s = if self.duration_s <= WHOLE_PATH_MAX_S {
            self.duration_s
        } else {
            PATH_AHEAD_S
        };
        self.path = self.path_between(0.0, self.path_end_s);
        self.extent = PlaneExtent::covering(
            self.path.iter().copied().chain([self.start]),
            PLANE_MARGIN_M,
        );
    }

    /// Records one simulation state (call it at every step): trail and wheel spin.
    pub fn record(&mut self, snapshot: &Snapshot, wheel_radius_m: f64) {
        self.history
            .record(snapshot, wheel_radius_m, self.options.trail_max_points);
    }

    /// Records the second robot's state (call it at every step of its simulation).
    pub fn record_second(&mut self, snapshot: &Snapshot, wheel_radius_m: f64) {
        self.second_history
            .record(snapshot, wheel_radius_m, self.options.trail_max_points);
    }

    /// Marks that `event` fired with the robot at `snapshot` (its push, if any, turned into plane axes).
    pub fn mark_event(&mut self, snapshot: &Snapshot, event: &Event, name: String) {
        let phi = snapshot.pose.z as f32;
        let impulse_ns = event.impulse_body.map(|p| {
            let (s, c) = phi.sin_cos();
            let (px, py) = (p.x as f32, p.y as f32);
            Vec2::new(c * px - s * py, s * px + c * py)
        });
        self.events.push(EventMark {
            t_s: snapshot.t_s,
            at_m: Vec2::new(snapshot.pose.x as f32, snapshot.pose.y as f32),
            name,
            impulse_ns,
        });
    }

    /// Forgets the trails and event marks after `t_s` (the timeline continues from an earlier moment).
    pub fn truncate_after(&mut self, t_s: f64) {
        self.events.retain(|e| e.t_s <= t_s);
        self.history.truncate_after(t_s);
        self.second_history.truncate_after(t_s);
    }

    /// Keeps the trail after `t_s` as the abandoned branch (from the last point before it, so that it joins
    /// the trail), then forgets it like [`Self::truncate_after`].
    pub fn fork_after(&mut self, t_s: f64) {
        self.branch = self.history.trail_from(t_s).collect();
        self.truncate_after(t_s);
    }

    /// Forgets the abandoned branch.
    pub fn clear_branch(&mut self) {
        self.branch.clear();
    }

    /// The events marked so far, oldest first.
    pub fn events(&self) -> &[EventMark] {
        &self.events
    }

    /// The abandoned branch's trail, plane m (empty when there is none).
    pub fn branch(&self) -> &[Vec2] {
        &self.branch
    }

    /// Forgets the second robot's trail (it is switched off, or starts again).
    pub fn clear_second(&mut self) {
        self.second_history = SceneHistory::default();
    }

    /// The reference path drawn, plane coordinates.
    pub fn reference_path(&self) -> &[Vec2] {
        &self.path
    }

    /// The reference path of the whole run (sampled at 20 Hz, plane coordinates) and the plane around it: what
    /// a recording's static scene holds (its length is bounded by the recording's size check).
    pub fn whole_path(&self) -> (Vec<Vec2>, PlaneExtent) {
        let path = self.path_between(0.0, self.duration_s);
        let extent =
            PlaneExtent::covering(path.iter().copied().chain([self.start]), PLANE_MARGIN_M);
        (path, extent)
    }

    /// The drawn part of the plane.
    pub fn extent(&self) -> PlaneExtent {
        self.extent
    }

    /// The reference path from `start_s` to `end_s` (sampled at 20 Hz), plane coordinates.
    fn path_between(&self, start_s: f64, end_s: f64) -> Vec<Vec2> {
        let span_s = (end_s - start_s).max(0.0);
        let n = (span_s * PATH_SAMPLES_PER_S).ceil().max(2.0) as usize;
        (0..=n)
            .map(|k| {
                let t = start_s + span_s * k as f64 / n as f64;
                let p = self.reference.sample(t).pose;
                Vec2::new(p.x as f32, p.y as f32)
            })
            .collect()
    }

    /// Keeps the path 5 s or more ahead of the simulated time (up to the duration, with a fixed horizon) and
    /// the robot on the drawn plane. Once the whole path is not drawn, the path drawn is the last 60 s and the
    /// next 30 s, so its cost stays bounded, and the plane follows it; a moment scrubbed to before the drawn
    /// stretch draws its own.
    fn keep_ahead(&mut self, snapshot: &Snapshot) {
        let fixed = self.horizon == Horizon::Scenario;
        let whole = self.path_start_s <= 0.0 && self.path_end_s >= self.duration_s;
        if fixed && whole {
            return;
        }
        let robot = Vec2::new(snapshot.pose.x as f32, snapshot.pose.y as f32);
        let margin_m = 1.0;
        let on_plane = robot.cmpge(self.extent.min + margin_m).all()
            && robot.cmple(self.extent.max - margin_m).all();
        let ahead_short =
            snapshot.t_s + 5.0 > self.path_end_s && !(fixed && self.path_end_s >= self.duration_s);
        if ahead_short || snapshot.t_s < self.path_start_s {
            self.path_start_s = (snapshot.t_s - PATH_BEHIND_S).max(0.0);
            self.path_end_s = snapshot.t_s + PATH_AHEAD_S;
            if fixed {
                self.path_end_s = self.path_end_s.min(self.duration_s);
            }
            self.path = self.path_between(self.path_start_s, self.path_end_s);
        } else if on_plane {
            return;
        }
        self.extent =
            PlaneExtent::covering(self.path.iter().copied().chain([robot]), PLANE_MARGIN_M);
    }

    /// The camera's follow target on a plane tilted by `slope_rad`: the robot, pulled a little towards where
    /// the reference will be 2 s ahead; and the robot's world heading (direction of body +y), rad.
    pub fn camera_target(&self, snapshot: &Snapshot, slope_rad: f64) -> (Vec3, f32) {
        let ahead_s = snapshot.t_s + 2.0;
        let ahead_s = match self.horizon {
            Horizon::Scenario => ahead_s.min(self.duration_s),
            Horizon::Rolling => ahead_s,
        };
        let ahead = self.reference.sample(ahead_s).pose;
        let robot = Vec2::new(snapshot.pose.x as f32, snapshot.pose.y as f32);
        let offset =
            (Vec2::new(ahead.x as f32, ahead.y as f32) - robot).clamp_length_max(2.5) * 0.35;
        let target = world_from_plane(slope_rad).transform_point3((robot + offset).extend(0.2));
        let heading = snapshot.pose.z as f32 + std::f32::consts::FRAC_PI_2;
        (target, heading)
    }

    /// The scene of `snapshot` of the plant `plant`, seen by `camera`, with the second robot (its snapshot,
    /// plant and name) and the last event fired (its name and time, s) when there are.
    pub fn frame(
        &mut self,
        snapshot: &Snapshot,
        plant: &PlantParams,
        camera: Camera,
        second: Option<(&Snapshot, &PlantParams, &str)>,
        last_event: Option<(&str, f64)>,
    ) -> FrameScene {
        self.keep_ahead(snapshot);
        FrameScene::build(&FrameInput {
            snapshot,
            plant,
            history: &self.history,
            reference_path: &self.path,
            extent: self.extent,
            options: self.options,
            camera,
            branch: &self.branch,
            events: &self.events,
            second: second.map(|(snapshot, plant, label)| SecondRobot {
                snapshot,
                plant,
                history: &self.second_history,
                label,
            }),
            last_event,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_core::sim::Simulation;

    /// The path points drawn for `scenario` when its robot is at `t_s` (the frame built there).
    fn drawn_at(scenario: &Scenario, horizon: Horizon, t_s: f64) -> (usize, PlaneExtent) {
        let mut world = World::new(scenario, SceneOptions::default(), horizon);
        let mut snapshot = Simulation::new(scenario.config.clone())
            .expect("starts")
            .snapshot();
        snapshot.t_s = t_s;
        world.keep_ahead(&snapshot);
        (world.reference_path().len(), world.extent())
    }

    #[test]
    fn the_drawn_path_does_not_grow_with_the_duration_and_reaches_ahead_of_the_robot() {
        let short = Scenario::load("paper-slope", &[]).expect("built-in");
        let long = Scenario::load("paper-slope", &["sim.duration=100000".into()]).expect("long");
        // A 40 s run draws its whole path; a 100,000 s one draws 90 s of it wherever the robot is.
        let most = ((PATH_BEHIND_S + PATH_AHEAD_S) * PATH_SAMPLES_PER_S) as usize + 2;
        assert_eq!(drawn_at(&short, Horizon::Scenario, 0.0).0, 40 * 20 + 1);
        for horizon in [Horizon::Scenario, Horizon::Rolling] {
            for t_s in [0.0, 50_000.0, 99_990.0] {
                let (points, extent) = drawn_at(&long, horizon, t_s);
                assert!(points <= most, "{horizon:?} at {t_s} s: {points} points");
                // The path ahead of the robot is drawn: its reference 5 s on lies on the plane.
                let ahead = long
                    .config
                    .reference
                    .sample((t_s + 5.0).min(100_000.0))
                    .pose;
                let p = Vec2::new(ahead.x as f32, ahead.y as f32);
                assert!(
                    p.cmpge(extent.min).all() && p.cmple(extent.max).all(),
                    "{horizon:?} at {t_s} s: {p} off {extent:?}"
                );
            }
        }
        // Scrubbed back from late in the run to early: the stretch drawn is the early one.
        let mut world = World::new(&long, SceneOptions::default(), Horizon::Scenario);
        let mut snapshot = Simulation::new(long.config.clone())
            .expect("starts")
            .snapshot();
        for t_s in [500.0, 10.0] {
            snapshot.t_s = t_s;
            world.keep_ahead(&snapshot);
        }
        let at = |t_s: f64| {
            let p = long.config.reference.sample(t_s).pose;
            Vec2::new(p.x as f32, p.y as f32)
        };
        let path = world.reference_path();
        assert_eq!((path[0], path[path.len() - 1]), (at(0.0), at(40.0)));
        let (whole, _) = World::new(&long, SceneOptions::default(), Horizon::Scenario).whole_path();
        assert_eq!(
            whole.len(),
            100_000 * 20 + 1,
            "a recording's static scene keeps all of it"
        );
    }
}
