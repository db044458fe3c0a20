//! The central area: where the 3D scene is shown (an `egui_wgpu::Callback` the compositor draws) and the
//! mouse moves the camera: drag to orbit, right-drag or shift-drag to pan, scroll to zoom, double-click to
//! re-frame; on a touch screen one finger orbits, a pinch zooms and two fingers pan.

use super::compositor::SceneCallback;
use crate::features::Action;
use crate::features::view::ViewAction;
use glam::Vec3;
use mecanum_scene::camera::CameraRig;

/// The scene's place in the UI, kept across frames.
#[derive(Default)]
pub struct SceneView {
    /// Where the scene was shown last frame, egui points on whole physical pixels.
    pub rect: Option<egui::Rect>,
    /// The shape showing it, reused while the rectangle stays so that the damage tracker sees no change.
    shape: Option<(egui::Rect, egui::Shape)>,
}

impl SceneView {
    /// Shows the scene in all of `ui`'s remaining space and applies the mouse to `camera`.
    pub fn show(&mut self, ui: &mut egui::Ui, camera: &mut CameraRig) -> Option<Action> {
        let response = ui.allocate_response(ui.available_size(), egui::Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        let snap = |p: egui::Pos2| egui::pos2((p.x * ppp).round() / ppp, (p.y * ppp).round() / ppp);
        let rect = egui::Rect::from_min_max(snap(response.rect.min), snap(response.rect.max));
        self.rect = Some(rect);
        let shape = match &self.shape {
            Some((at, shape)) if *at == rect => shape.clone(),
            _ => SceneCallback::shape(rect),
        };
        self.shape = Some((rect, shape.clone()));
        ui.painter().add(shape);

        // Two fingers: pinch zooms, moving both pans (one finger orbits, as a mouse drag does).
        if let Some(touch) = ui.input(|i| i.multi_touch())
            && response.contains_pointer()
        {
            if touch.zoom_delta != 1.0 && touch.zoom_delta > 0.0 {
                camera.zoom(1.0 / touch.zoom_delta);
            }
            let d = touch.translation_delta;
            if d != egui::Vec2::ZERO {
                pan(camera, d);
            }
            return None;
        }
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Secondary)
            || (shift && response.dragged_by(egui::PointerButton::Primary))
        {
            pan(camera, delta);
        } else if response.dragged_by(egui::PointerButton::Primary) {
            camera.orbit(-delta.x * 0.008, delta.y * 0.006);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                camera.zoom((-scroll * 0.002).exp());
            }
        }
        response
            .double_clicked()
            .then(|| ViewAction::Reframe.into())
    }
}

/// Pans `camera` by a drag of `delta` points across the screen.
fn pan(camera: &mut CameraRig, delta: egui::Vec2) {
    let azimuth = camera.azimuth_rad();
    let right = Vec3::new(-azimuth.sin(), azimuth.cos(), 0.0);
    let forward = Vec3::new(-azimuth.cos(), -azimuth.sin(), 0.0);
    let scale = camera.distance_m() * 0.002;
    camera.pan((-right * delta.x + forward * delta.y) * scale);
}
