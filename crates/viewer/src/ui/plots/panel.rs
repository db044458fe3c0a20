//! One live plot: its title, the egui_plot frame with round ticks and axis labels, its event marks, guides
//! and lines (the second robot dashed, the old branch faint), and its key below.

use super::key::{self, KeyEntry};
use super::line::{Resolution, line};
use super::{PlotData, SECOND, color, drawn, points};
use crate::plots::PlotSample;
use egui_plot::{HLine, LineStyle, Plot, VLine};
use mecanum_scene::plot_spec::{PlotSpec, Role, Sample};

/// One plot with its title and key: `width`×`height` points for the plot, and the heights the title and key
/// take under `plots_ui`'s measure (the same for every plot in the row).
pub(super) struct Panel<'a> {
    pub(super) id: &'a str,
    pub(super) width: f32,
    pub(super) height: f32,
    pub(super) size_px: [f64; 2],
    pub(super) title_height: f32,
    pub(super) key_height: f32,
}

/// Grid marks at round values across `bounds`, about `target` of them, for an axis `extent` points long.
fn round_marks(input: egui_plot::GridInput, target: usize) -> Vec<egui_plot::GridMark> {
    let (values, step) = mecanum_scene::axis::ticks(input.bounds.0, input.bounds.1, target);
    values
        .into_iter()
        .map(|value| egui_plot::GridMark {
            value,
            step_size: step,
        })
        .collect()
}

/// A tick's label on an axis showing `range`.
fn tick_text(mark: egui_plot::GridMark, range: &std::ops::RangeInclusive<f64>) -> String {
    let magnitude = range.start().abs().max(range.end().abs());
    mecanum_scene::axis::label(mark.value, mark.step_size, magnitude)
}

/// The value axis's label for a plot `plot_height` points high: the whole label where the frame is as long
/// as its text, else the short one.
fn y_label(ui: &egui::Ui, spec: &PlotSpec, plot_height: f32) -> &'static str {
    let font = egui::TextStyle::Body.resolve(ui.style());
    let row_height = ui.fonts_mut(|fonts| fonts.row_height(&font));
    // egui_plot's x axis under the frame: a row of tick labels, then its label and a quarter row's gap.
    let frame_height = plot_height - 2.25 * row_height;
    let text_width = ui
        .painter()
        .layout_no_wrap(spec.y_label.to_string(), font, egui::Color32::PLACEHOLDER)
        .size()
        .x;
    if text_width <= frame_height {
        spec.y_label
    } else {
        spec.short_y_label
    }
}

impl Panel<'_> {
    fn show(
        &self,
        ui: &mut egui::Ui,
        data: &PlotData<'_>,
        spec: &PlotSpec,
        lines: impl FnOnce(&mut egui_plot::PlotUi<'_>, Resolution),
        key: &[KeyEntry],
    ) {
        let link = egui::Id::unique("mecanum-mrac time axis");
        // The values' range, at least the plot's narrowest span (round-off is shown as the zero it is).
        let (lo, hi) = data
            .robot
            .samples()
            .iter()
            .flat_map(|s| spec.series.iter().map(move |x| s.quantity(x.quantity)))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let (lo, hi) = mecanum_scene::axis::shown_range(lo, hi, spec.min_span);
        let x_target = ((self.width / 60.0) as usize).clamp(2, 8);
        let y_target = ((self.height / 40.0) as usize).clamp(2, 8);
        let units: Vec<(String, &'static str)> = spec
            .series
            .iter()
            .map(|x| (x.name.clone(), x.unit))
            .collect();
        let hover = move |position: &egui_plot::HoverPosition<'_>| -> Option<String> {
            match position {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => {
                    let unit = units
                        .iter()
                        .find(|(name, _)| plot_name.starts_with(name.as_str()))
                        .map_or("", |(_, unit)| *unit);
                    Some(format!(
                        "{plot_name} = {}\nt = {} s",
                        mecanum_scene::axis::with_unit(position.y, unit),
                        mecanum_scene::axis::with_unit(position.x, "")
                    ))
                }
                egui_plot::HoverPosition::Elsewhere { .. } => None,
            }
        };
        ui.vertical(|ui| {
            ui.set_width(self.width);
            // The title and key take exactly the heights measured for them, whatever their text takes of it:
            // the plots in a row line up, and content a fraction taller than the panel would make the
            // resizable panel creep, and every plot move, each frame. The title's lines are centred.
            ui.allocate_ui_with_layout(
                egui::vec2(self.width, self.title_height),
                egui::Layout::top_down(egui::Align::Center),
                |ui| {
                    ui.set_min_size(egui::vec2(self.width, self.title_height));
                    ui.add(egui::Label::new(egui::RichText::new(spec.title).strong()).wrap());
                },
            );
            Plot::new(self.id)
                .show_background(crate::style::PLOT_BACKGROUND)
                .width(self.width)
                .height(self.height)
                .link_axis(link, [true, false])
                .include_y(lo)
                .include_y(hi)
                .custom_x_axes(vec![
                    egui_plot::AxisHints::new_x()
                        .label("t (s)")
                        .formatter(tick_text)
                        .label_spacing(24.0..=36.0),
                ])
                .custom_y_axes(vec![
                    egui_plot::AxisHints::new_y()
                        .label(y_label(ui, spec, self.height))
                        .formatter(tick_text)
                        .label_spacing(14.0..=20.0),
                ])
                .x_grid_spacer(move |input| round_marks(input, x_target))
                .y_grid_spacer(move |input| round_marks(input, y_target))
                .label_formatter(hover)
                .show(ui, |p| {
                    let resolution = Resolution::of(p, data.span_s(), self.size_px);
                    for (t, name) in data.shown_events() {
                        p.vline(
                            VLine::new(format!("event: {name}"), *t)
                                .color(egui::Color32::from_gray(120))
                                .style(LineStyle::Dashed { length: 3.0 }),
                        );
                    }
                    lines(p, resolution);
                });
            let (rect, _) = ui.allocate_exact_size(
                egui::vec2(self.width, self.key_height),
                egui::Sense::hover(),
            );
            key::show(ui, key, rect);
        });
    }
}

/// One plot as `spec` defines it: its guides, its series (and the second robot's copy of each of the
/// robot's own values, dashed), and its key.
pub(super) fn spec_panel(
    ui: &mut egui::Ui,
    data: &PlotData<'_>,
    panel: &Panel<'_>,
    spec: &PlotSpec,
    key: &[KeyEntry],
) {
    let second = data.second;
    panel.show(
        ui,
        data,
        spec,
        |p, r| {
            for guide in &spec.guides {
                let (c, style) = drawn(color(mecanum_scene::palette::GUIDE), Role::Guide);
                let mut at = vec![guide.value];
                if spec.symmetric_guides {
                    at.push(-guide.value);
                }
                for y in at {
                    p.hline(HLine::new(guide.label.to_string(), y).color(c).style(style));
                }
            }
            for s in &spec.series {
                let (c, style) = drawn(color(s.colour), s.role);
                let value = |x: &PlotSample| x.quantity(s.quantity);
                p.line(
                    line(s.name.clone(), &points(data.robot, value), r)
                        .color(c)
                        .style(style)
                        .width(data.line_width),
                );
                if let (Some((b, label)), Role::Value) = (second, s.role) {
                    p.line(
                        line(format!("{} ({label})", s.name), &points(b, value), r)
                            .color(c)
                            .style(SECOND),
                    );
                }
                if let (Some(b), Role::Value) = (data.branch, s.role) {
                    p.line(
                        line(format!("{} (old branch)", s.name), &points(b, value), r)
                            .color(c.gamma_multiply(0.35))
                            .width(1.0),
                    );
                }
            }
        },
        key,
    );
}
