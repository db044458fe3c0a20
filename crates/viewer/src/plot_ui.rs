//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, the information λ_min,
//! V(t) and the feasibility ρ, each with a
//! compact key below it (never over the curves). The second robot of a comparison is dashed in the same
//! colours; references and true values are dotted; events are vertical marks. Hovering shows values.

use super::plot_key::KeyEntry;
use super::plots::{PlotBuffers, PlotSample, decimate, simplify_on_screen};
use egui_plot::{HLine, Line, LineStyle, Plot, PlotPoints, VLine};
use mecanum_scene::plot_spec::{self, PlotSpec, Role, Sample};

fn color([r, g, b]: mecanum_scene::palette::Srgb8) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}

/// Which plot panels are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlotPanels {
    /// x and y with references (m).
    pub position: bool,
    /// φ with its reference (rad).
    pub heading: bool,
    /// Position errors (m).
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
            position: true,
            heading: true,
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
        self.list().iter().any(|(on, _)| *on)
    }

    /// Each panel, on or off, with its definition, in their order across the window.
    fn list(&self) -> [(bool, fn() -> PlotSpec); 8] {
        [
            (self.position, plot_spec::position),
            (self.heading, plot_spec::heading),
            (self.errors, plot_spec::errors),
            (self.forces, plot_spec::forces),
            (self.estimates, plot_spec::estimates),
            (self.information, plot_spec::information),
            (self.lyapunov, plot_spec::lyapunov),
            (self.feasibility, plot_spec::feasibility),
        ]
    }
}

/// Physical pixels per decimation bucket: a line keeps at most four points (usually two) per bucket.
const BUCKET_PX: f64 = 3.0;
/// How far (physical pixels) a drawn line may stray from the samples after [`simplify_on_screen`].
const TOLERANCE_PX: f64 = 0.25;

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

/// Most event marks a plot draws (the latest within its span).
pub const EVENT_MARKS: usize = 20;

/// The plots' data: the robot, and optionally the second robot with its name, and events to mark.
pub struct PlotData<'a> {
    /// The robot's samples.
    pub robot: &'a PlotBuffers,
    /// The second robot's samples and name.
    pub second: Option<(&'a PlotBuffers, &'a str)>,
    /// Events: time (s) and name.
    pub events: &'a [(f64, String)],
    /// The run abandoned by "continue from here", after the fork: drawn faint.
    pub branch: Option<&'a PlotBuffers>,
    /// The width of the robot's lines, points.
    pub line_width: f32,
}

impl PlotData<'_> {
    /// The events marked: those within the plotted samples' time span, the latest [`EVENT_MARKS`] of them (a
    /// scenario's hundreds of events cost no more per frame than these).
    fn shown_events(&self) -> &[(f64, String)] {
        let samples = self.robot.samples();
        let (Some(first), Some(last)) = (samples.front(), samples.back()) else {
            return &[];
        };
        let start = self.events.partition_point(|(t, _)| *t < first.t_s);
        let end = self
            .events
            .partition_point(|(t, _)| *t <= last.t_s)
            .max(start);
        &self.events[start.max(end.saturating_sub(EVENT_MARKS))..end]
    }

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

/// The line styles: the robot solid, references and true values dotted, the second robot dashed, guides
/// long-dashed.
const REFERENCE: LineStyle = LineStyle::Dotted { spacing: 4.0 };
const SECOND: LineStyle = LineStyle::Dashed { length: 6.0 };
const GUIDE: LineStyle = LineStyle::Dashed { length: 6.0 };

/// One plot with its title and key: `width`×`height` points for the plot, and the heights the title and key
/// take under `plots_ui`'s measure (the same for every plot in the row).
struct Panel<'a> {
    id: &'a str,
    width: f32,
    height: f32,
    size_px: [f64; 2],
    title_height: f32,
    key_height: f32,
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
                .show_background(super::style::PLOT_BACKGROUND)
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
            super::plot_key::show(ui, key, rect);
        });
    }
}

/// The shown plots' definitions, in their order across the window.
pub fn shown_specs(panels: &PlotPanels) -> Vec<PlotSpec> {
    panels
        .list()
        .into_iter()
        .filter(|(on, _)| *on)
        .map(|(_, spec)| spec())
        .collect()
}

/// The narrowest a plot is drawn, points: narrower, and the shown plots become tabs.
const MIN_PLOT_WIDTH: f32 = 170.0;

/// Where the plots are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotLayout {
    /// A window: as many side by side as fit, the tabs of the rest wrapped onto as many lines as they need,
    /// every tab in sight.
    Window,
    /// A phone: one plot at a time, its tab in one row that swipes (or wheel-scrolls) sideways.
    Phone,
}

/// Draws the visible plots side by side; when they do not all fit at [`MIN_PLOT_WIDTH`] (on a phone, when
/// there is more than one), as many as fit, chosen by tabs (`first` is the first plot shown).
pub fn plots_ui(
    ui: &mut egui::Ui,
    data: &PlotData<'_>,
    panels: &PlotPanels,
    first: &mut usize,
    layout: PlotLayout,
) {
    let specs = shown_specs(panels);
    let most = match layout {
        PlotLayout::Window => usize::MAX,
        PlotLayout::Phone => 1,
    };
    let fit = ((ui.available_width() / MIN_PLOT_WIDTH).floor() as usize).clamp(1, most);
    let shown = specs.len().min(fit).max(1);
    if specs.len() > shown {
        *first = (*first).min(specs.len() - shown);
        let tab_row = |ui: &mut egui::Ui| {
            for (i, spec) in specs.iter().enumerate() {
                let visible = (*first..*first + shown).contains(&i);
                if ui.selectable_label(visible, spec.title).clicked() && !visible {
                    *first = i.min(specs.len() - shown);
                }
            }
        };
        match layout {
            PlotLayout::Window => {
                ui.horizontal_wrapped(tab_row);
            }
            // No scroll bar over the tabs, where it would take their taps.
            PlotLayout::Phone => {
                egui::ScrollArea::horizontal()
                    .id_salt("plot tabs")
                    .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysHidden)
                    .show(ui, |ui| ui.horizontal(tab_row));
            }
        }
    } else {
        *first = 0;
    }
    let width = (ui.available_width() - 8.0 * shown as f32) / shown as f32;
    let row: Vec<(&PlotSpec, Vec<KeyEntry>)> = specs
        .iter()
        .skip(*first)
        .take(shown)
        .map(|spec| (spec, key_entries(spec, data)))
        .collect();
    // Every title and key whole, wrapped to the plots' width (measured a point narrower than drawn: egui's
    // rounding of rects must not wrap a line that the measure did not); the plots take what is left.
    let title_font = egui::TextStyle::Body.resolve(ui.style());
    let title_height = row
        .iter()
        .map(|(spec, _)| {
            let galley = ui.painter().layout(
                spec.title.to_string(),
                title_font.clone(),
                ui.visuals().strong_text_color(),
                width - 1.0,
            );
            galley.size().y
        })
        .fold(0.0, f32::max);
    let key_height = row
        .iter()
        .map(|(_, key)| super::plot_key::height(ui, key, width))
        .fold(0.0, f32::max);
    let spacing = ui.spacing().item_spacing.y;
    let height = (ui.available_height() - title_height - key_height - 2.0 * spacing).max(80.0);
    let ppp = f64::from(ui.ctx().pixels_per_point());
    let size_px = [f64::from(width) * ppp, f64::from(height) * ppp];
    ui.horizontal_top(|ui| {
        for (spec, key) in &row {
            let panel = Panel {
                id: spec.id,
                width,
                height,
                size_px,
                title_height,
                key_height,
            };
            spec_panel(ui, data, &panel, spec, key);
        }
    });
}

/// The key under `spec`'s plot: its own entries, then the second robot's style and the old branch's when
/// they are drawn.
fn key_entries(spec: &PlotSpec, data: &PlotData<'_>) -> Vec<KeyEntry> {
    let grey = egui::Color32::from_gray(90);
    let mut entries: Vec<KeyEntry> = spec
        .key
        .iter()
        .map(|entry| {
            let (colour, style) = drawn(entry.colour.map_or(grey, color), entry.role);
            KeyEntry {
                colour,
                style,
                name: entry.text.clone(),
            }
        })
        .collect();
    if let Some((_, label)) = data.second {
        entries.push(KeyEntry {
            colour: grey,
            style: SECOND,
            name: label.to_string(),
        });
    }
    if data.branch.is_some() {
        entries.push(KeyEntry {
            colour: grey.gamma_multiply(0.35),
            style: LineStyle::Solid,
            name: "faint: old branch".to_string(),
        });
    }
    entries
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
fn spec_panel(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_marks_the_latest_events_within_its_span_only() {
        let scenario = mecanum_core::scenario::Scenario::load("paper-flat", &[]).expect("built-in");
        let mut s = mecanum_core::sim::Simulation::new(scenario.config)
            .expect("starts")
            .snapshot();
        let mut robot = PlotBuffers::default();
        for k in 0..=1000 {
            s.t_s = f64::from(k) * 0.05;
            robot.offer(&s);
        }
        // 1,000 events every 0.05 s up to 49.95 s; the plot spans the last 30 s, 20 to 50 s.
        let events: Vec<(f64, String)> = (0..1000)
            .map(|k| (f64::from(k) * 0.05, format!("push {k}")))
            .collect();
        let data = PlotData {
            robot: &robot,
            second: None,
            events: &events,
            branch: None,
            line_width: 1.0,
        };
        let shown = data.shown_events();
        assert_eq!(shown.len(), EVENT_MARKS);
        assert_eq!(shown[EVENT_MARKS - 1].1, "push 999");
        // Few events: all of those within the span, none before it.
        let few = [(5.0, "early".to_string()), (30.0, "within".to_string())];
        let data = PlotData {
            events: &few,
            ..data
        };
        assert_eq!(data.shown_events(), &few[1..]);
    }
}
