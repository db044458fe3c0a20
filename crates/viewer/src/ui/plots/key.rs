//! The key under each live plot: one entry per line (a short stroke in its colour and style, and its name),
//! wrapped onto as many rows as the plot's width needs, and measured before it is drawn so that the plots
//! above it leave it exactly that height.

use egui_plot::LineStyle;

/// The entries' text size, points.
const FONT_SIZE: f32 = 11.0;
/// The stroke before each name, and the gap after it, points.
const SWATCH_WIDTH: f32 = 16.0;
const SWATCH_GAP: f32 = 3.0;
/// Between entries in a row, and between rows, points.
const SPACING: egui::Vec2 = egui::vec2(6.0, 2.0);

/// One entry: the swatch's colour and style, and the name.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyEntry {
    /// The swatch's colour.
    pub colour: egui::Color32,
    /// The swatch's style.
    pub style: LineStyle,
    /// The name.
    pub name: String,
}

fn galley(ui: &egui::Ui, name: &str) -> std::sync::Arc<egui::Galley> {
    ui.painter().layout_no_wrap(
        name.to_string(),
        egui::FontId::proportional(FONT_SIZE),
        ui.visuals().text_color(),
    )
}

fn entry_size(galley: &egui::Galley) -> egui::Vec2 {
    egui::vec2(
        SWATCH_WIDTH + SWATCH_GAP + galley.size().x,
        galley.size().y.max(10.0),
    )
}

/// The height the key of `entries` takes at `width` points: its rows as a left-to-right wrapping layout
/// places them (an entry that does not fit after another starts the next row). Counted a point narrower
/// than drawn, so that egui's rounding of rects to fractions of a point can never wrap a row the count
/// did not (at worst a row is left empty).
pub fn height(ui: &egui::Ui, entries: &[KeyEntry], width: f32) -> f32 {
    let width = width - 1.0;
    let (mut x, mut top, mut row_height) = (0.0_f32, 0.0_f32, 0.0_f32);
    for entry in entries {
        let size = entry_size(&galley(ui, &entry.name));
        if x > 0.0 && x + size.x > width {
            top += row_height + SPACING.y;
            (x, row_height) = (0.0, 0.0);
        }
        x += size.x + SPACING.x;
        row_height = row_height.max(size.y);
    }
    top + row_height
}

/// Draws the key of `entries` into `rect` (as tall as [`height`] gave for its width).
pub fn show(ui: &mut egui::Ui, entries: &[KeyEntry], rect: egui::Rect) {
    let mut key = ui.new_child(
        egui::UiBuilder::new()
            .max_rect(rect)
            .layout(egui::Layout::left_to_right(egui::Align::Min).with_main_wrap(true)),
    );
    // Ink may reach above its row (θ̂'s hat over the first row's θ): the sides and the bottom are clipped.
    let clip = egui::Rect::from_min_max(egui::pos2(rect.left(), ui.clip_rect().top()), rect.max);
    key.set_clip_rect(clip.intersect(ui.clip_rect()));
    key.spacing_mut().item_spacing = SPACING;
    for entry in entries {
        entry_ui(&mut key, entry);
    }
}

/// One entry as one widget (swatch and name), so that a wrapping row never splits them; a screen reader
/// (and a UI test) reads it by its name.
fn entry_ui(ui: &mut egui::Ui, entry: &KeyEntry) {
    let galley = galley(ui, &entry.name);
    let (rect, response) = ui.allocate_exact_size(entry_size(&galley), egui::Sense::hover());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &entry.name));
    let y = rect.center().y;
    let (color, stroke) = (entry.colour, egui::Stroke::new(2.0, entry.colour));
    let (a, b) = (
        egui::pos2(rect.left(), y),
        egui::pos2(rect.left() + SWATCH_WIDTH, y),
    );
    match entry.style {
        LineStyle::Solid => {
            ui.painter().line_segment([a, b], stroke);
        }
        LineStyle::Dotted { .. } => {
            for k in 0..4 {
                let x = a.x + 1.0 + 4.5 * k as f32;
                ui.painter().circle_filled(egui::pos2(x, y), 1.2, color);
            }
        }
        LineStyle::Dashed { .. } => {
            ui.painter()
                .line_segment([a, egui::pos2(a.x + 6.0, y)], stroke);
            ui.painter()
                .line_segment([egui::pos2(b.x - 6.0, y), b], stroke);
        }
    }
    let text_pos = egui::pos2(a.x + SWATCH_WIDTH + SWATCH_GAP, y - galley.size().y / 2.0);
    ui.painter()
        .galley(text_pos, galley, ui.visuals().text_color());
}
