//! The viewer's look.

/// egui's light theme with square corners: a rounded widget costs egui about a hundred triangles (each
/// corner is a curve, feathered for anti-aliasing), a square one about twenty, and on a software rasteriser
/// triangles are what a frame pays for.
pub fn apply_style(ctx: &egui::Context) {
    ctx.set_visuals(egui::Visuals::light());
    ctx.all_styles_mut(|style| {
        let visuals = &mut style.visuals;
        let square = egui::CornerRadius::ZERO;
        for widget in [
            &mut visuals.widgets.noninteractive,
            &mut visuals.widgets.inactive,
            &mut visuals.widgets.hovered,
            &mut visuals.widgets.active,
            &mut visuals.widgets.open,
        ] {
            widget.corner_radius = square;
        }
        visuals.window_corner_radius = square;
        visuals.menu_corner_radius = square;
    });
}
