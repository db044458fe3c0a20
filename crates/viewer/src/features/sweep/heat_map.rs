//! The sweep's heat map in the panel: its first metric over its first two keys, the axes in words; a click
//! on a cell asks to apply that point's values to the running robot (with Shift, to the second robot).

use super::SweepAction;
use super::loaded::LoadedSweep;
use crate::features::Action;
use mecanum_scene::labels::{key_label, metric_label, value_text};

/// The smallest and largest of `values` (infinite ends when there are none).
fn range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

fn viridis(f: f64) -> egui::Color32 {
    use plotters::style::colors::colormaps::ViridisRGB;
    let c = ViridisRGB::get_color(f.clamp(0.0, 1.0) as f32);
    egui::Color32::from_rgb(c.0, c.1, c.2)
}

/// The heat map; a click on a cell pushes [`SweepAction::ApplyPoint`].
pub fn sweep_ui(ui: &mut egui::Ui, sweep: &LoadedSweep, actions: &mut Vec<Action>) {
    let t = &sweep.table;
    let keys = sweep.keys();
    let (x_col, y_col) = (0, (keys.len() > 1).then_some(1));
    let metric = t.columns.metric(&sweep.metric);
    // Each point's key values as the table writes them.
    let texts: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|r| r.values.iter().map(ToString::to_string).collect())
        .collect();
    let distinct = |col: usize| -> Vec<&String> {
        let mut out: Vec<&String> = Vec::new();
        for r in &texts {
            if let Some(v) = r.get(col)
                && !out.contains(&v)
            {
                out.push(v);
            }
        }
        out
    };
    let xs = distinct(x_col);
    let ys = y_col.map_or_else(Vec::new, distinct);
    let value = |r: &mecanum_core::sweep::rows::SweepRow| {
        metric
            .and_then(|c| r.metrics.get(c))
            .and_then(|m| m.as_ref()?.as_f64())
    };
    let (lo, hi) = range(t.rows.iter().filter_map(value));
    let words = metric_label(&sweep.metric);
    ui.label(format!(
        "{} (click: apply; Shift+click: to the second robot)",
        words.long
    ));
    let width = ui.available_width().min(300.0);
    let (nx, ny) = (xs.len().max(1), ys.len().max(1));
    let cell = egui::vec2(
        width / nx as f32,
        (160.0 / ny as f32).min(width / nx as f32),
    );
    let (rect, _) =
        ui.allocate_exact_size(egui::vec2(width, cell.y * ny as f32), egui::Sense::hover());
    let shift = ui.input(|i| i.modifiers.shift);
    for (row, (r, text)) in t.rows.iter().zip(&texts).enumerate() {
        let Some(i) = xs.iter().position(|v| *v == &text[x_col]) else {
            continue;
        };
        let j = y_col
            .and_then(|c| ys.iter().position(|v| *v == &text[c]))
            .unwrap_or(0);
        let min = rect.left_bottom() + egui::vec2(cell.x * i as f32, -cell.y * (j + 1) as f32);
        let cell_rect = egui::Rect::from_min_size(min, cell);
        let fill = match value(r) {
            _ if r.diverged() => egui::Color32::from_gray(20),
            Some(v) if hi > lo => viridis((v - lo) / (hi - lo)),
            Some(_) => viridis(0.0),
            None => egui::Color32::from_gray(200),
        };
        ui.painter().rect_filled(cell_rect.shrink(0.5), 0.0, fill);
        let label = format!("sweep point {}", r.point);
        let response = ui
            .interact(
                cell_rect,
                ui.scope_id().with(("sweep cell", row)),
                egui::Sense::click(),
            )
            // Built only while the cell is hovered, not for every cell every frame.
            .on_hover_ui(|ui| {
                ui.label(sweep.describe(row));
            });
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, label.clone()));
        if response.clicked() {
            actions.push(SweepAction::ApplyPoint { row, second: shift }.into());
        }
    }
    // The axes below the map: what each key is, in words, and the range of its values.
    let axis = |arrow: &str, key: &str, values: &[&String]| {
        let numbers: Option<Vec<f64>> = values.iter().map(|v| v.parse().ok()).collect();
        let (first, last) = match numbers {
            Some(n) if !n.is_empty() => {
                let (lo, hi) = range(n);
                (format!("{lo}"), format!("{hi}"))
            }
            _ => (
                values.first().map_or(String::new(), |v| v.to_string()),
                values.last().map_or(String::new(), |v| v.to_string()),
            ),
        };
        let ends = match values.len() {
            0 => String::new(),
            1 => format!(": {}", value_text(&first)),
            _ => format!(": {} to {}", value_text(&first), value_text(&last)),
        };
        format!("{arrow} {}{ends}", key_label(key))
    };
    ui.label(axis("→", &keys[0], &xs));
    if let Some(y_key) = keys.get(1) {
        ui.label(axis("↑", y_key, &ys));
    }
    if lo.is_finite() {
        let unit = words.unit.map(|u| format!(" {u}")).unwrap_or_default();
        ui.label(format!(
            "dark {}{unit} · yellow {}{unit} · grey never · black diverged",
            value_text(&format!("{lo}")),
            value_text(&format!("{hi}"))
        ));
    }
}
