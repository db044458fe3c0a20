//! The CoG pad: a top view of the chassis where the CoG is dragged.

/// A top view of the chassis where the CoG can be dragged; bounded to the no-lift-off diamond.
pub fn cog_pad(ui: &mut egui::Ui, cog: &mut [f64; 2], lx: f64, ly: f64) {
    let height = 120.0_f32;
    let width = (height as f64 * lx / ly) as f32;
    let (rect, response) =
        ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::click_and_drag());
    let to_screen = |x: f64, y: f64| {
        egui::pos2(
            rect.center().x + (x / lx) as f32 * width / 2.0,
            rect.center().y - (y / ly) as f32 * height / 2.0,
        )
    };
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 3.0, egui::Color32::from_rgb(58, 68, 84));
    let diamond = vec![
        to_screen(lx, 0.0),
        to_screen(0.0, ly),
        to_screen(-lx, 0.0),
        to_screen(0.0, -ly),
    ];
    painter.add(egui::Shape::closed_line(
        diamond,
        egui::Stroke::new(1.0, egui::Color32::from_gray(150)),
    ));
    painter.text(
        to_screen(0.0, ly * 0.85),
        egui::Align2::CENTER_CENTER,
        "front",
        egui::FontId::proportional(10.0),
        egui::Color32::from_gray(220),
    );
    if let Some(pos) = response
        .interact_pointer_pos()
        .filter(|_| response.dragged() || response.clicked())
    {
        let x = f64::from((pos.x - rect.center().x) / (width / 2.0)) * lx;
        let y = f64::from((rect.center().y - pos.y) / (height / 2.0)) * ly;
        let budget = (x.abs() / lx + y.abs() / ly) / 0.98;
        let k = if budget > 1.0 { 1.0 / budget } else { 1.0 };
        *cog = [x * k, y * k];
    }
    let c = to_screen(cog[0], cog[1]);
    painter.circle_filled(c, 6.0, egui::Color32::from_rgb(250, 200, 0));
    painter.circle_stroke(c, 6.0, egui::Stroke::new(1.5, egui::Color32::BLACK));
    response.on_hover_text(
        "drag the CoG (x_g, y_g) on a top view of the chassis; the diamond is where no wheel lifts off",
    );
}
