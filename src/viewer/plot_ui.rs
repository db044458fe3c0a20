//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, the information λ_min,
//! V(t) and the feasibility ρ, each with a
//! compact key below it (never over the curves). The second robot of a comparison is dashed in the same
//! colours; references and true values are dotted; events are vertical marks. Hovering shows values.

use super::plots::{PlotBuffers, PlotSample, decimate, simplify_on_screen};
use crate::plot_spec::{self, PlotSpec, Role, Sample};
use egui_plot::{HLine, Line, LineStyle, Plot, PlotPoints, VLine};

fn color([r, g, b]: crate::palette::Srgb8) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}

/// Which plot panels are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlotPanels {
    /// x, y, φ with references.
    pub tracking: bool,
    /// Tracking errors.
    pub errors: bool,
    /// Wheel forces with limits.
    pub forces: bool,
    /// θ̂ against θ.
    pub estimates: bool,
    /// λ_min of the information window (how much the trajectory tells about θ).
    pub information: bool,
    /// V(t).
    pub lyapunov: bool,
    /// Feasibility ρ with the line ρ = 1.
    pub feasibility: bool,
}

impl Default for PlotPanels {
    fn default() -> Self {
        Self {
            tracking: true,
            errors: true,
            forces: true,
            estimates: true,
            information: false,
            lyapunov: true,
            feasibility: false,
        }
    }
}

impl PlotPanels {
    /// Whether any panel is shown.
    pub fn any(&self) -> bool {
        self.tracking
            || self.errors
            || self.forces
            || self.estimates
            || self.information
            || self.lyapunov
            || self.feasibility
    }
}

/// Physical pixels per decimation bucket: a line keeps at most four points (usually two) per bucket.
const BUCKET_PX: f64 = 3.0;
/// How far (physical pixels) a drawn line may stray from the samples after [`simplify_on_screen`].
const TOLERANCE_PX: f64 = 0.25;
/// Height of the key under each plot, points.
const KEY_HEIGHT: f32 = 46.0;

/// How the plot maps data to pixels: the time one decimation bucket spans and the data units per pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Seconds per decimation bucket.
    pub bucket_s: f64,
    /// Data units per physical pixel, (t, value).
    pub units_per_px: [f64; 2],
}

impl Resolution {
    /// For the plot `p` (its bounds as last drawn) of `size_px` physical pixels over data spanning `span_s`.
    fn of(p: &egui_plot::PlotUi<'_>, span_s: f64, size_px: [f64; 2]) -> Self {
        let bounds = p.plot_bounds();
        Self {
            bucket_s: bucket_seconds(span_s, bounds.width(), size_px[0]),
            units_per_px: [bounds.width() / size_px[0], bounds.height() / size_px[1]],
        }
    }
}

/// A plotted line of `points` (time, value), thinned to `resolution` (see [`decimate`] and
/// [`simplify_on_screen`]: a software rasteriser pays per triangle). egui_plot's own "band" aggregation is off:
/// it fills the envelope of points closer than a pixel, which drew a solid wedge at every jump and broke steep
/// stretches into dashes.
pub fn line(name: String, points: &[[f64; 2]], resolution: Resolution) -> Line<'static> {
    let thinned = decimate(points, resolution.bucket_s);
    let kept = simplify_on_screen(&thinned, resolution.units_per_px, TOLERANCE_PX);
    Line::new(name, PlotPoints::from(kept)).allow_band(false)
}

/// Seconds per decimation bucket for a plot showing `visible_s` seconds over `width_px` pixels; the data's own
/// span bounds it while the axes settle.
fn bucket_seconds(span_s: f64, visible_s: f64, width_px: f64) -> f64 {
    if span_s.is_nan() || span_s <= 0.0 {
        return 0.0;
    }
    let shown_s = if visible_s.is_finite() && visible_s > 0.0 {
        visible_s.min(span_s)
    } else {
        span_s
    };
    shown_s / (width_px / BUCKET_PX).max(1.0)
}

/// The plots' data: the robot, and optionally the second robot with its name, and events to mark.
pub struct PlotData<'a> {
    /// The robot's samples.
    pub robot: &'a PlotBuffers,
    /// The second robot's samples and name.
    pub second: Option<(&'a PlotBuffers, &'a str)>,
    /// Events: time (s) and name.
    pub events: &'a [(f64, String)],
}

impl PlotData<'_> {
    fn span_s(&self) -> f64 {
        let samples = self.robot.samples();
        match (samples.front(), samples.back()) {
            (Some(a), Some(b)) => b.t_s - a.t_s,
            _ => 0.0,
        }
    }
}

/// The points of `f` over `buffers`.
fn points(buffers: &PlotBuffers, f: impl Fn(&PlotSample) -> f64) -> Vec<[f64; 2]> {
    buffers.samples().iter().map(|s| [s.t_s, f(s)]).collect()
}

/// One key entry: a short stroke in the line's colour and style, and the name.
fn key(ui: &mut egui::Ui, color: egui::Color32, style: LineStyle, name: &str) {
    // One widget per entry (swatch and name), so that a wrapping row never splits them.
    let text_color = ui.visuals().text_color();
    let galley = ui.painter().layout_no_wrap(
        name.to_string(),
        egui::FontId::proportional(11.0),
        text_color,
    );
    let swatch_w = 16.0;
    let size = egui::vec2(swatch_w + 3.0 + galley.size().x, galley.size().y.max(10.0));
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let y = rect.center().y;
    let stroke = egui::Stroke::new(2.0, color);
    let (a, b) = (
        egui::pos2(rect.left(), y),
        egui::pos2(rect.left() + swatch_w, y),
    );
    match style {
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
    let text_pos = egui::pos2(
        a.x + swatch_w + 3.0,
        rect.center().y - galley.size().y / 2.0,
    );
    ui.painter().galley(text_pos, galley, text_color);
}

/// The line styles: the robot solid, references and true values dotted, the second robot dashed, guides
/// long-dashed.
const REFERENCE: LineStyle = LineStyle::Dotted { spacing: 4.0 };
const SECOND: LineStyle = LineStyle::Dashed { length: 6.0 };
const GUIDE: LineStyle = LineStyle::Dashed { length: 6.0 };

/// One plot and its key, `width`×`height` points.
struct Panel<'a> {
    id: &'a str,
    y_label: &'a str,
    width: f32,
    height: f32,
    size_px: [f64; 2],
}

impl Panel<'_> {
    fn show(
        &self,
        ui: &mut egui::Ui,
        data: &PlotData<'_>,
        lines: impl FnOnce(&mut egui_plot::PlotUi<'_>, Resolution),
        key_ui: impl FnOnce(&mut egui::Ui),
    ) {
        let link = egui::Id::unique("mecanum-mrac time axis");
        ui.vertical(|ui| {
            ui.set_width(self.width);
            Plot::new(self.id)
                .show_background(super::style::PLOT_BACKGROUND)
                .width(self.width)
                .height(self.height)
                .link_axis(link, [true, false])
                .x_axis_label("t (s)")
                .y_axis_label(self.y_label)
                .show(ui, |p| {
                    let resolution = Resolution::of(p, data.span_s(), self.size_px);
                    for (t, name) in data.events {
                        p.vline(
                            VLine::new(format!("event: {name}"), *t)
                                .color(egui::Color32::from_gray(120))
                                .style(LineStyle::Dashed { length: 3.0 }),
                        );
                    }
                    lines(p, resolution);
                });
            // The key takes exactly its fixed height (a longer key is cut), so that the panel never grows.
            let (rect, _) =
                ui.allocate_exact_size(egui::vec2(self.width, KEY_HEIGHT), egui::Sense::hover());
            let mut key = ui.new_child(
                egui::UiBuilder::new()
                    .max_rect(rect)
                    .layout(egui::Layout::left_to_right(egui::Align::Min).with_main_wrap(true)),
            );
            key.set_clip_rect(rect.intersect(ui.clip_rect()));
            key.spacing_mut().item_spacing = egui::vec2(6.0, 2.0);
            key_ui(&mut key);
        });
    }
}

/// The shown plots' definitions, in their order across the window.
pub fn shown_specs(panels: &PlotPanels) -> Vec<PlotSpec> {
    [
        (panels.tracking, plot_spec::tracking as fn() -> PlotSpec),
        (panels.errors, plot_spec::errors),
        (panels.forces, plot_spec::forces),
        (panels.estimates, plot_spec::estimates),
        (panels.information, plot_spec::information),
        (panels.lyapunov, plot_spec::lyapunov),
        (panels.feasibility, plot_spec::feasibility),
    ]
    .into_iter()
    .filter(|(on, _)| *on)
    .map(|(_, spec)| spec())
    .collect()
}

/// Draws the visible plots side by side.
pub fn plots_ui(ui: &mut egui::Ui, data: &PlotData<'_>, panels: &PlotPanels) {
    let specs = shown_specs(panels);
    let shown = specs.len().max(1);
    let width = (ui.available_width() - 8.0 * shown as f32) / shown as f32;
    let spacing = ui.spacing().item_spacing.y;
    let height = (ui.available_height() - KEY_HEIGHT - spacing).max(80.0);
    let ppp = f64::from(ui.ctx().pixels_per_point());
    let size_px = [f64::from(width) * ppp, f64::from(height) * ppp];
    ui.horizontal_top(|ui| {
        for spec in &specs {
            let panel = Panel {
                id: spec.id,
                y_label: spec.y_label,
                width,
                height,
                size_px,
            };
            spec_panel(ui, data, &panel, spec);
        }
    });
}

/// How a role is drawn live: the colour (paler for a limit) and the line style.
fn drawn(colour: egui::Color32, role: Role) -> (egui::Color32, LineStyle) {
    match role {
        Role::Value => (colour, LineStyle::Solid),
        Role::Reference => (colour, REFERENCE),
        Role::Limit => (colour.gamma_multiply(0.6), REFERENCE),
        Role::Guide => (colour, GUIDE),
    }
}

/// One plot as `spec` defines it: its guides, its series (and the second robot's copy of each of the
/// robot's own values, dashed), and its key.
fn spec_panel(ui: &mut egui::Ui, data: &PlotData<'_>, panel: &Panel<'_>, spec: &PlotSpec) {
    let second = data.second;
    panel.show(
        ui,
        data,
        |p, r| {
            for guide in &spec.guides {
                let (c, style) = drawn(color(crate::palette::GUIDE), Role::Guide);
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
                        .style(style),
                );
                if let (Some((b, label)), Role::Value) = (second, s.role) {
                    p.line(
                        line(format!("{} ({label})", s.name), &points(b, value), r)
                            .color(c)
                            .style(SECOND),
                    );
                }
            }
        },
        |ui| {
            for entry in &spec.key {
                let colour = entry.colour.map_or(egui::Color32::from_gray(90), color);
                let (colour, style) = drawn(colour, entry.role);
                key(ui, colour, style, &entry.text);
            }
            if let Some((_, label)) = second {
                key(ui, egui::Color32::from_gray(90), SECOND, label);
            }
        },
    );
}
