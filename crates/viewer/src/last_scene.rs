//! What the last scene drew, kept for the UI over it: the labels and the camera (to draw the labels and to
//! project points), what the pointer can name, and where the robot's deck is.

use mecanum_scene::camera::Camera;
use mecanum_scene::picking::PickTarget;
use mecanum_scene::scene::SceneLabel;

/// The last scene's facts.
#[derive(Debug, Default)]
pub struct LastScene {
    /// Its labels, drawn over the scene by the UI.
    pub labels: Vec<SceneLabel>,
    /// Its camera.
    pub camera: Option<Camera>,
    /// What the pointer can name in it.
    pub pick_targets: Vec<PickTarget>,
    /// The centre of the robot's deck top, world m.
    pub robot_world_m: Option<glam::Vec3>,
    /// The simulated time it showed, s (the camera's smoothing catches up from there).
    pub t_s: Option<f64>,
}

impl LastScene {
    /// Where the camera drew `world` (world m) in the scene's area `rect` (egui points); `None` behind it
    /// or off the area.
    pub fn project(&self, rect: egui::Rect, world: glam::Vec3) -> Option<egui::Pos2> {
        let camera = self.camera.as_ref()?;
        let (w, h) = (rect.width().round() as u32, rect.height().round() as u32);
        if w == 0 || h == 0 {
            return None;
        }
        let (x, y) = camera.project_to_pixel(world, w, h)?;
        let point = rect.min + egui::vec2(x, y);
        rect.contains(point).then_some(point)
    }

    /// The part the pointer at `point` (egui points) would name in the area `rect`: the nearest within 22
    /// points.
    pub fn part_at(&self, rect: egui::Rect, point: egui::Pos2) -> Option<&PickTarget> {
        mecanum_scene::picking::nearest(
            &self.pick_targets,
            glam::Vec2::new(point.x, point.y),
            22.0,
            |w| self.project(rect, w).map(|p| glam::Vec2::new(p.x, p.y)),
        )
    }
}
