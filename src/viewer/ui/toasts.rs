//! Short messages over the scene.

/// Short messages for events that just fired, at the top of the scene.
pub fn toasts(ctx: &egui::Context, scene: egui::Rect, toasts: &[(String, f64)]) {
    if toasts.is_empty() {
        return;
    }
    egui::Area::new(egui::Id::unique("event toasts"))
        .fixed_pos(scene.center_top() + egui::vec2(-120.0, 12.0))
        .interactable(false)
        .show(ctx, |ui| {
            for (text, _) in toasts {
                egui::Frame::new()
                    .fill(egui::Color32::from_rgba_unmultiplied(40, 40, 48, 220))
                    .inner_margin(egui::Margin::symmetric(10, 6))
                    .show(ui, |ui| {
                        ui.colored_label(egui::Color32::WHITE, format!("event: {text}"));
                    });
            }
        });
}
