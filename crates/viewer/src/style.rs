//! The viewer's look.

/// egui's light theme with square corners: a rounded widget costs egui about a hundred triangles (each
/// corner is a curve, feathered for anti-aliasing), a square one about twenty, and on a software rasteriser
/// triangles are what a frame pays for.
pub fn apply_style(ctx: &egui::Context) {
    mecanum_render::fonts::install(ctx);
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

/// The colour under the whole UI, the compositor's backdrop: the panel colour. Panels and plots are drawn
/// without a fill of their own ([`unfilled_panel`], [`PLOT_BACKGROUND`]) because this colour already shows
/// through, and a fill would shade every pixel under it again whenever a part is repainted. The one place
/// that assumption is made.
pub fn backdrop(ctx: &egui::Context) -> egui::Color32 {
    ctx.global_style().visuals.panel_fill
}

/// A side or top panel's frame without a fill: the [`backdrop`] shows through.
pub fn unfilled_panel(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
}

/// Whether a plot paints a background of its own: no, the [`backdrop`] is its background.
pub const PLOT_BACKGROUND: bool = false;
