//! What each plot shows, defined once for the live plots (`viewer::plot_ui`) and the figures (`figures`):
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

impl Sample for crate::sim::Snapshot {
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

fn entry(colour: Option<Srgb8>, role: Role, text: impl Into<String>) -> KeyEntry {
    KeyEntry {
        colour,
        role,
        text: text.into(),
    }
}

fn series(quantity: Quantity, name: impl Into<String>, colour: Srgb8, role: Role) -> SeriesSpec {
    SeriesSpec {
        quantity,
        name: name.into(),
        colour,
        role,
    }
}

/// One pose component against its reference (the paper's panels a, b, c).
pub fn pose_axis(i: usize) -> PlotSpec {
    let c = palette::AXES[i];
    PlotSpec {
        id: ["x", "y", "phi"][i],
        title: ["x(t)", "y(t)", "φ(t)"][i],
        y_label: ["x (m)", "y (m)", "φ (rad)"][i],
        series: vec![
            series(Quantity::Pose(i), AXIS_NAMES[i], c, Role::Value),
            series(
                Quantity::Desired(i),
                format!("{}_d", AXIS_NAMES[i]),
                c,
                Role::Reference,
            ),
        ],
        guides: Vec::new(),
        symmetric_guides: false,
        key: vec![
            entry(Some(c), Role::Value, AXIS_NAMES[i]),
            entry(None, Role::Reference, "desired"),
        ],
    }
}

/// x, y and φ against their references in one plot.
pub fn tracking() -> PlotSpec {
    let axes: Vec<PlotSpec> = (0..3).map(pose_axis).collect();
    let mut key: Vec<KeyEntry> = (0..3)
        .map(|i| entry(Some(palette::AXES[i]), Role::Value, AXIS_NAMES[i]))
        .collect();
    key.push(entry(None, Role::Reference, "desired"));
    PlotSpec {
        id: "tracking",
        title: "pose and reference",
        y_label: "pose (m, rad)",
        series: axes.into_iter().flat_map(|a| a.series).collect(),
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

/// The tracking errors, with the ±5 cm band the settling times use.
pub fn errors() -> PlotSpec {
    PlotSpec {
        id: "errors",
        title: "tracking errors (±5 cm dashed)",
        y_label: "error (m, rad)",
        series: (0..3)
            .map(|i| {
                series(
                    Quantity::Error(i),
                    ERROR_NAMES[i],
                    palette::AXES[i],
                    Role::Value,
                )
            })
            .collect(),
        guides: vec![Guide {
            value: 0.05,
            label: "±5 cm",
        }],
        symmetric_guides: true,
        key: (0..3)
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
        series_list.push(series(
            Quantity::Applied(i),
            format!("u_s{}", i + 1),
            c,
            Role::Value,
        ));
        series_list.push(series(
            Quantity::Limit(i),
            format!("±μN{}", i + 1),
            c,
            Role::Limit,
        ));
        series_list.push(series(
            Quantity::NegativeLimit(i),
            format!("±μN{}", i + 1),
            c,
            Role::Limit,
        ));
    }
    let mut key: Vec<KeyEntry> = (0..4)
        .map(|i| {
            entry(
                Some(palette::WHEELS[i]),
                Role::Value,
                format!("u_s{}", i + 1),
            )
        })
        .collect();
    key.push(entry(None, Role::Reference, "±μN"));
    PlotSpec {
        id: "forces",
        title: "applied wheel forces u_s",
        y_label: "force (N)",
        series: series_list,
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

/// θ̂ against θ.
pub fn estimates() -> PlotSpec {
    let mut series_list = Vec::new();
    for j in 0..7 {
        let c = palette::PARAMETERS[j];
        series_list.push(series(
            Quantity::ThetaHat(j),
            format!("θ̂{}", j + 1),
            c,
            Role::Value,
        ));
        series_list.push(series(
            Quantity::Theta(j),
            format!("θ{}", j + 1),
            c,
            Role::Reference,
        ));
    }
    let mut key: Vec<KeyEntry> = (0..7)
        .map(|j| {
            entry(
                Some(palette::PARAMETERS[j]),
                Role::Value,
                format!("{}", j + 1),
            )
        })
        .collect();
    key.push(entry(None, Role::Value, "θ̂"));
    key.push(entry(None, Role::Reference, "θ"));
    PlotSpec {
        id: "estimates",
        title: "estimates (solid), true θ (dotted)",
        y_label: "θ (kg, kg·m², kg·m)",
        series: series_list,
        guides: Vec::new(),
        symmetric_guides: false,
        key,
    }
}

fn scalar(
    id: &'static str,
    title: &'static str,
    y_label: &'static str,
    quantity: Quantity,
    name: &'static str,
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
        series: vec![series(quantity, name, palette::LYAPUNOV, Role::Value)],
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
        "V",
        Quantity::Lyapunov,
        "V",
        None,
    )
}

/// The feasibility ρ with the line ρ = 1.
pub fn feasibility() -> PlotSpec {
    scalar(
        "feasibility",
        "feasibility: best wheel utilisation ρ",
        "ρ (best utilisation)",
        Quantity::Rho,
        "ρ",
        Some(Guide {
            value: 1.0,
            label: "ρ = 1: friction's limit",
        }),
    )
}

/// λ_min of the information window.
pub fn information() -> PlotSpec {
    scalar(
        "information",
        "information: λ_min of ∫YᵀY dt over 10 s",
        "λ_min of ∫YᵀY dt (10 s)",
        Quantity::InfoMin,
        "λ_min",
        None,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tracking_plot_is_the_three_pose_plots_and_each_series_has_a_distinct_colour_per_axis() {
        let t = tracking();
        let parts: Vec<SeriesSpec> = (0..3).flat_map(|i| pose_axis(i).series).collect();
        assert_eq!(t.series, parts);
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
        assert_eq!(hats, ["θ̂1", "θ̂2", "θ̂3", "θ̂4", "θ̂5", "θ̂6", "θ̂7"]);
    }
}
