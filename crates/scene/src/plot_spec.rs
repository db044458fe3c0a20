//! What each plot shows, defined once for the live plots (`viewer::ui::plots`) and the figures (`figures`):
//! its title, its value axis with the unit, its series (the quantity each draws, its name, colour and role)
//! and guide lines, and its key. Each front end lays the plots out and draws them its own way (egui_plot
//! live, plotters in the figures); what is drawn, and what it is called, comes from here.

use crate::palette::{self, Srgb8};

/// A quantity of a sample that a series draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Pose component: x (m), y (m), φ (rad).
    Pose(usize),
    /// Desired pose component.
    Desired(usize),
    /// Tracking error component.
    Error(usize),
    /// Applied force of wheel i, N.
    Applied(usize),
    /// Friction limit μ·N_i of wheel i, N.
    Limit(usize),
    /// Its negative.
    NegativeLimit(usize),
    /// θ̂_j.
    ThetaHat(usize),
    /// θ_j.
    Theta(usize),
    /// The Lyapunov function V.
    Lyapunov,
    /// Feasibility ρ.
    Rho,
    /// λ_min of the information window.
    InfoMin,
}

/// Reads [`Quantity`]s off a sample.
pub trait Sample {
    /// The value of `q`.
    fn quantity(&self, q: Quantity) -> f64;
}

impl Sample for mecanum_core::sim::Snapshot {
    fn quantity(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Pose(i) => self.pose[i],
            Quantity::Desired(i) => self.desired.pose[i],
            Quantity::Error(i) => self.pose_error[i],
            Quantity::Applied(i) => self.applied_n[i],
            Quantity::Limit(i) => self.limits_n[i],
            Quantity::NegativeLimit(i) => -self.limits_n[i],
            Quantity::ThetaHat(j) => self.theta_hat[j],
            Quantity::Theta(j) => self.theta[j],
            Quantity::Lyapunov => self.lyapunov,
            Quantity::Rho => self.rho,
            Quantity::InfoMin => self.info_min,
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The robot's own value: solid, in its colour.
    Value,
    /// What it should be (a reference, a true value): dotted, in its colour.
    Reference,
    /// A bound it cannot pass (a friction limit): dotted, paler.
    Limit,
    /// A guide line across the plot (a threshold): dashed, in the guide colour.
    Guide,
}

/// One series of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesSpec {
    /// What it draws.
    pub quantity: Quantity,
    /// Its name (hover text, the second robot's copy adds its label).
    pub name: String,
    /// Its colour.
    pub colour: Srgb8,
    /// How it is drawn.
    pub role: Role,
    /// Its unit (empty for a pure number), for the value shown under the pointer.
    pub unit: &'static str,
}

/// A horizontal guide line.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// Where, in the plot's units.
    pub value: f64,
    /// What it marks.
    pub label: &'static str,
}

/// One entry of a plot's key: a swatch of a colour (grey when `None`) in a role's style, and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyEntry {
    /// The swatch's colour; `None` for the neutral grey of an entry that names a style.
    pub colour: Option<Srgb8>,
    /// The swatch's style.
    pub role: Role,
    /// The text.
    pub text: String,
}

/// A plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// A stable id (the live plots link their time axes by it).
    pub id: &'static str,
    /// What it shows, in a few words.
    pub title: &'static str,
    /// The value axis's label, with its unit.
    pub y_label: &'static str,
    /// The label where the plot is too short for `y_label`: its quantity and unit in fewer words, leaving
    /// out what the key or the title already says.
    pub short_y_label: &'static str,
    /// The narrowest value range shown, in the plot's units: values that are all nearly equal (round-off
    /// around zero) are shown in a range this wide, not magnified.
    pub min_span: f64,
    /// Its series, in drawing order.
    pub series: Vec<SeriesSpec>,
    /// Horizontal guides, each drawn at ± when `symmetric`.
    pub guides: Vec<Guide>,
    /// Whether each guide is drawn at +value and −value.
    pub symmetric_guides: bool,
    /// Its key.
    pub key: Vec<KeyEntry>,
}

/// x, y, φ.
pub const AXIS_NAMES: [&str; 3] = ["x", "y", "φ"];
/// Their units.
pub const AXIS_UNITS: [&str; 3] = ["m", "m", "rad"];
/// The tracking errors' names.
pub const ERROR_NAMES: [&str; 3] = ["x − x_d", "y − y_d", "φ − φ_d"];
/// θ₁ … θ₇: what each is a combination of.
pub const THETA_MEANINGS: [&str; 7] = [
    "m",
    "I_z",
    "m·x_g",
    "m·y_g",
    "m·sin α",
    "m·x_g·sin α",
    "m·y_g·sin α",
];
/// Their units.
pub const THETA_UNITS: [&str; 7] = ["kg", "kg·m²", "kg·m", "kg·m", "kg", "kg·m", "kg·m"];
/// Subscript digits ₀ … ₉.
const SUBSCRIPTS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];

/// `n` (a small index) in subscript digits: `θ₁`.
pub fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .filter_map(|c| c.to_digit(10).map(|d| SUBSCRIPTS[d as usize]))
        .collect()
}

/// The estimate of θ_j (j from 0), written as an estimate: `θ̂₁`.
pub fn theta_hat_name(j: usize) -> String {
    format!("θ\u{302}{}", subscript(j + 1))
}

/// θ_j (j from 0): `θ₁`.
pub fn theta_name(j: usize) -> String {
    format!("θ{}", subscript(j + 1))
}

fn entry(colour: Option<Srgb8>, role: Role, text: impl Into<String>) -> KeyEntry {
    KeyEntry {
        colour,
        role,
        text: text.into(),
    }
}

fn series(
    quantity: Quantity,
    name: impl Into<String>,
    colour: Srgb8,
    role: Role,
    unit: &'static str,
) -> SeriesSpec {
    SeriesSpec {
        quantity,
        name: name.into(),
        colour,
        role,
        unit,
    }
}

/// One pose component against its reference (the paper's panels a, b, c).
pub fn pose_axis(i: usize) -> PlotSpec {
    let c = palette::AXES[i];
    PlotSpec {
        id: ["x", "y", "phi"][i],
        title: [
            "x(t) and x_d(t)",
            "y(t) and y_d(t)",
            "heading φ(t) and φ_d(t)",
        ][i],
        y_label: ["x (m)", "y (m)", "φ (rad)"][i],
        short_y_label: ["x (m)", "y (m)", "φ (rad)"][i],
        min_span: [0.02, 0.02, 0.02][i],
        series: vec![
            series(
                Quantity::Pose(i),
                AXIS_NAMES[i],
                c,
                Role::Value,
                AXIS_UNITS[i],
            ),
            series(
                Quantity::Desired(i),
                format!("{}_d", AXIS_NAMES[i]),
                c,
                Role::Reference,
                AXIS_UNITS[i],
            ),
        ],
        guides: Vec::new(),
        symmetric_guides: false,
        key: vec![
            entry(
                Some(c),
                Role::Value,
                format!("{} ({})", AXIS_NAMES[i], AXIS_UNITS[i]),
            ),
            entry(None, Role::Reference, "desired"),
        ],
    }
}

/// x and y against their references (metres on one axis).
pub fn position() -> PlotSpec {
    let axes: Vec<PlotSpec> = (0..2).map(pose_axis).collect();
    let mut key: Vec<KeyEntry> = (0..2)
        .map(|i| entry(Some(palette::AXES[i]), Role::Value, AXIS_NAMES[i]))
        .collect();
    key.push(entry(None, Role::Reference, "desired"));
    PlotSpec {
        id: "position",
        title: "position x, y",
        y_label: "position (m)",
        short_y_label: "x, y (m)",
        min_span: 0.02,
        series: axes.into_iter().flat_map(|a| a.series).collect(),
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

/// φ against its reference (radians).
pub fn heading() -> PlotSpec {
    let mut spec = pose_axis(2);
    spec.id = "heading";
    spec.title = "heading φ";
    spec
}

/// The position errors, with the ±5 cm band the settling times use.
pub fn errors() -> PlotSpec {
    PlotSpec {
        id: "errors",
        title: "position error (±5 cm dashed)",
        y_label: "error (m)",
        short_y_label: "(m)",
        min_span: 0.02,
        series: (0..2)
            .map(|i| {
                series(
                    Quantity::Error(i),
                    ERROR_NAMES[i],
                    palette::AXES[i],
                    Role::Value,
                    "m",
                )
            })
            .collect(),
        guides: vec![Guide {
            value: 0.05,
            label: "±5 cm",
        }],
        symmetric_guides: true,
        key: (0..2)
            .map(|i| entry(Some(palette::AXES[i]), Role::Value, ERROR_NAMES[i]))
            .chain([entry(Some(palette::GUIDE), Role::Guide, "±5 cm")])
            .collect(),
    }
}

/// The applied wheel forces with their friction limits ±μ·N_i.
pub fn forces() -> PlotSpec {
    let mut series_list = Vec::new();
    for i in 0..4 {
        let c = palette::WHEELS[i];
        let n = subscript(i + 1);
        series_list.push(series(
            Quantity::Applied(i),
            format!("u_s{n}"),
            c,
            Role::Value,
            "N",
        ));
        series_list.push(series(
            Quantity::Limit(i),
            format!("+μN{n}"),
            c,
            Role::Limit,
            "N",
        ));
        series_list.push(series(
            Quantity::NegativeLimit(i),
            format!("−μN{n}"),
            c,
            Role::Limit,
            "N",
        ));
    }
    let mut key: Vec<KeyEntry> = (0..4)
        .map(|i| {
            entry(
                Some(palette::WHEELS[i]),
                Role::Value,
                format!("u_s{}", subscript(i + 1)),
            )
        })
        .collect();
    key.push(entry(None, Role::Limit, "±μN (friction limit)"));
    PlotSpec {
        id: "forces",
        title: "applied wheel forces u_s",
        y_label: "force (N)",
        short_y_label: "u_s (N)",
        min_span: 1.0,
        series: series_list,
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

/// θ̂ against θ.
pub fn estimates() -> PlotSpec {
    let mut series_list = Vec::new();
    for (j, (&c, &unit)) in palette::PARAMETERS.iter().zip(&THETA_UNITS).enumerate() {
        series_list.push(series(
            Quantity::ThetaHat(j),
            theta_hat_name(j),
            c,
            Role::Value,
            unit,
        ));
        series_list.push(series(
            Quantity::Theta(j),
            theta_name(j),
            c,
            Role::Reference,
            THETA_UNITS[j],
        ));
    }
    let mut key: Vec<KeyEntry> = (0..7)
        .map(|j| {
            entry(
                Some(palette::PARAMETERS[j]),
                Role::Value,
                format!("{} ({})", theta_hat_name(j), THETA_UNITS[j]),
            )
        })
        .collect();
    key.push(entry(None, Role::Reference, "θ true"));
    PlotSpec {
        id: "estimates",
        title: "estimates θ̂ (solid) and true θ (dotted)",
        y_label: "θ̂, θ (kg, kg·m², kg·m)",
        short_y_label: "θ̂, θ",
        min_span: 0.1,
        series: series_list,
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

#[allow(clippy::too_many_arguments)]
fn scalar(
    id: &'static str,
    title: &'static str,
    (y_label, short_y_label): (&'static str, &'static str),
    min_span: f64,
    quantity: Quantity,
    name: &'static str,
    unit: &'static str,
    guide: Option<Guide>,
) -> PlotSpec {
    let mut key = vec![entry(Some(palette::LYAPUNOV), Role::Value, name)];
    if let Some(g) = &guide {
        key.push(entry(Some(palette::GUIDE), Role::Guide, g.label));
    }
    PlotSpec {
        id,
        title,
        y_label,
        short_y_label,
        min_span,
        series: vec![series(quantity, name, palette::LYAPUNOV, Role::Value, unit)],
        guides: guide.into_iter().collect(),
        symmetric_guides: false,
        key,
    }
}

/// The Lyapunov function V.
pub fn lyapunov() -> PlotSpec {
    scalar(
        "lyapunov",
        "Lyapunov function V",
        ("V (J)", "V (J)"),
        1e-3,
        Quantity::Lyapunov,
        "V",
        "J",
        None,
    )
}

/// The feasibility ρ with the line ρ = 1.
pub fn feasibility() -> PlotSpec {
    scalar(
        "feasibility",
        "feasibility ρ: best wheel utilisation",
        ("ρ (1 = friction's limit)", "ρ"),
        0.1,
        Quantity::Rho,
        "ρ",
        "",
        Some(Guide {
            value: 1.0,
            label: "ρ = 1",
        }),
    )
}

/// λ_min of the information window.
pub fn information() -> PlotSpec {
    scalar(
        "information",
        "information λ_min of ∫YᵀY dt (10 s)",
        ("λ_min (Y's mixed units)", "λ_min"),
        1e-6,
        Quantity::InfoMin,
        "λ_min",
        "",
        None,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_position_plot_is_the_x_and_y_plots_and_estimates_are_written_as_estimates() {
        let t = position();
        let parts: Vec<SeriesSpec> = (0..2).flat_map(|i| pose_axis(i).series).collect();
        assert_eq!(t.series, parts);
        assert!(t.series.iter().all(|s| s.unit == "m"), "one unit per axis");
        let forces = forces();
        assert_eq!(forces.series.len(), 12, "four forces and their ± limits");
        assert!(forces.series.iter().all(|s| s.role != Role::Reference));
        let est = estimates();
        let hats: Vec<&str> = est
            .series
            .iter()
            .filter(|s| s.role == Role::Value)
            .map(|s| s.name.as_str())
            .collect();
        assert_eq!(hats, ["θ̂₁", "θ̂₂", "θ̂₃", "θ̂₄", "θ̂₅", "θ̂₆", "θ̂₇"]);
        assert!(
            hats.iter().all(|h| h.contains('\u{302}')),
            "a circumflex on each"
        );
        assert_eq!(est.key[1].text, "θ̂₂ (kg·m²)");
    }
}
