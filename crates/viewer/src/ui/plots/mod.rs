//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, the information λ_min,
//! V(t) and the feasibility ρ, each with a
//! compact key below it (never over the curves). The second robot of a comparison is dashed in the same
//! colours; references and true values are dotted; events are vertical marks. Hovering shows values.
//!
//! [`line`] thins a line to the screen, [`panel`] draws one plot, [`key`] the key under it.

pub mod key;
pub mod line;
mod panel;

pub use line::{Resolution, line};

use crate::plots::{PlotBuffers, PlotSample};
use egui_plot::LineStyle;
use key::KeyEntry;
use mecanum_scene::plot_spec::{self, PlotSpec, Role};
use panel::{Panel, spec_panel};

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
        .map(|(_, key)| key::height(ui, key, width))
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
