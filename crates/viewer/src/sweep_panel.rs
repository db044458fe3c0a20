//! "Open sweep…": a `sweep.csv` (with the `manifest.json` beside it) shown as a heat map of its first metric
//! over its first two keys; clicking a cell asks to apply that point's values to the running robot (with Shift,
//! to the comparison robot).

use super::action::Action;
use mecanum_core::sweep::manifest::SweepManifest;
use mecanum_core::sweep::spec::Vary;
use mecanum_core::sweep::table::Table;
use mecanum_scene::labels::{key_label, metric_label, value_text};
use std::path::Path;

/// Most bytes of a sweep table the viewer opens (10⁶ points of about 1 KiB each).
const TABLE_LIMIT_BYTES: u64 = 1 << 30;

/// Why a sweep could not be opened: the message, naming the file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SweepOpenError(pub String);

/// A sweep loaded into the viewer.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSweep {
    /// The table.
    pub table: Table,
    /// The varied keys, in order.
    pub keys: Vec<String>,
    /// The metric coloured.
    pub metric: String,
}

impl LoadedSweep {
    /// Reads `path` (a `sweep.csv`, or the directory holding it) and its manifest.
    ///
    /// # Errors
    /// A message naming the file: unreadable, not a sweep table, or without a manifest; or asking for a path
    /// when `path` is empty.
    pub fn load(path: &Path) -> Result<Self, SweepOpenError> {
        if path.as_os_str().is_empty() {
            return Err(SweepOpenError(
                "sweep: type the directory `mecanum-mrac sweep --out` wrote, or its sweep.csv, first"
                    .to_string(),
            ));
        }
        let csv = if path.is_dir() {
            path.join("sweep.csv")
        } else {
            path.to_path_buf()
        };
        let text = mecanum_core::input::read_text(&csv, TABLE_LIMIT_BYTES, "sweep table")
            .map_err(|e| SweepOpenError(format!("open sweep {}: {e}", csv.display())))?;
        let table = Table::parse(&text);
        if table.header.first().map(String::as_str) != Some("point") {
            return Err(SweepOpenError(format!(
                "open sweep {}: not a sweep table (its first column is not `point`)",
                csv.display()
            )));
        }
        if let Some(row) = table
            .rows
            .iter()
            .position(|r| r.len() != table.header.len())
        {
            return Err(SweepOpenError(format!(
                "open sweep {}: row {} has {} cells, the table has {} columns (cut or edited?)",
                csv.display(),
                row + 1,
                table.rows[row].len(),
                table.header.len()
            )));
        }
        let manifest_path = csv.with_file_name("manifest.json");
        let manifest: SweepManifest = mecanum_core::input::read_text(
            &manifest_path,
            mecanum_core::input::MANIFEST_LIMIT_BYTES,
            "sweep manifest",
        )
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        .map_err(|e| {
            SweepOpenError(format!(
                "open sweep: {} is missing or not a sweep manifest ({e}; it names the keys and the metric)",
                manifest_path.display()
            ))
        })?;
        let keys = manifest.keys;
        let metric = manifest
            .metrics
            .into_iter()
            .next()
            .unwrap_or_else(|| mecanum_core::sweep::DEFAULT_METRIC.to_string());
        if keys.is_empty() || keys.iter().any(|k| table.column(k).is_none()) {
            return Err(SweepOpenError(format!(
                "open sweep {}: the manifest's keys are not columns of the table",
                csv.display()
            )));
        }
        Ok(Self {
            table,
            keys,
            metric,
        })
    }

    /// The `--vary`-like keys and the TOML values of row `row`.
    pub fn point(&self, row: usize) -> Option<(Vec<Vary>, Vec<toml::Value>)> {
        let cells = self.table.rows.get(row)?;
        let mut varies = Vec::new();
        let mut values = Vec::new();
        for key in &self.keys {
            let text = &cells[self.table.column(key)?];
            let value = format!("v = {text}")
                .parse::<toml::Table>()
                .ok()?
                .remove("v")?;
            varies.push(Vary::parse(&format!("{key}=list:{text}")).ok()?);
            values.push(value);
        }
        Some((varies, values))
    }

    /// The values of row `row` as `key = value` text, the metric in words ("settling time of y to 5 cm (s) =
    /// 2.19").
    pub fn describe(&self, row: usize) -> String {
        let Some(cells) = self.table.rows.get(row) else {
            return String::new();
        };
        let mut parts: Vec<String> = self
            .keys
            .iter()
            .filter_map(|k| {
                Some(format!(
                    "{k} = {}",
                    value_text(&cells[self.table.column(k)?])
                ))
            })
            .collect();
        if let Some(c) = self.table.column(&self.metric) {
            let value = cells.get(c).map_or("", String::as_str);
            parts.push(format!(
                "{} = {}",
                metric_label(&self.metric).long,
                if value.is_empty() {
                    "never".to_string()
                } else {
                    value_text(value)
                }
            ));
        }
        parts.join(", ")
    }
}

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

/// The heat map; a click on a cell pushes [`Action::ApplySweepPoint`].
pub fn sweep_ui(ui: &mut egui::Ui, sweep: &LoadedSweep, actions: &mut Vec<Action>) {
    let t = &sweep.table;
    let x_col = t.column(&sweep.keys[0]).unwrap_or(0);
    let y_col = sweep.keys.get(1).and_then(|k| t.column(k));
    let metric = t.column(&sweep.metric);
    let distinct = |col: usize| -> Vec<&String> {
        let mut out: Vec<&String> = Vec::new();
        for r in &t.rows {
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
    let value = |r: &Vec<String>| {
        metric
            .and_then(|c| r.get(c))
            .and_then(|s| s.parse::<f64>().ok())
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
    for (row, r) in t.rows.iter().enumerate() {
        let Some(i) = xs.iter().position(|v| *v == &r[x_col]) else {
            continue;
        };
        let j = y_col
            .and_then(|c| ys.iter().position(|v| *v == &r[c]))
            .unwrap_or(0);
        let min = rect.left_bottom() + egui::vec2(cell.x * i as f32, -cell.y * (j + 1) as f32);
        let cell_rect = egui::Rect::from_min_size(min, cell);
        let diverged = t
            .column("diverged")
            .and_then(|c| r.get(c))
            .is_some_and(|s| s == "true");
        let fill = match value(r) {
            _ if diverged => egui::Color32::from_gray(20),
            Some(v) if hi > lo => viridis((v - lo) / (hi - lo)),
            Some(_) => viridis(0.0),
            None => egui::Color32::from_gray(200),
        };
        ui.painter().rect_filled(cell_rect.shrink(0.5), 0.0, fill);
        let label = format!("sweep point {}", r[0]);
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
            actions.push(Action::ApplySweepPoint { row, second: shift });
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
    ui.label(axis("→", &sweep.keys[0], &xs));
    if let Some(y_key) = sweep.keys.get(1) {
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
