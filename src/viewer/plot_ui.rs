//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, V(t).
//! Hovering a plot shows the values under the cursor.

use super::plots::{PlotBuffers, PlotSample};
use super::state::PlotPanels;
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints};

const COLORS: [egui::Color32; 7] = [
    egui::Color32::from_rgb(31, 119, 180),
    egui::Color32::from_rgb(214, 39, 40),
    egui::Color32::from_rgb(44, 160, 44),
    egui::Color32::from_rgb(255, 127, 14),
    egui::Color32::from_rgb(148, 103, 189),
    egui::Color32::from_rgb(140, 86, 75),
    egui::Color32::from_rgb(227, 119, 194),
];

fn series(buffers: &PlotBuffers, f: impl Fn(&PlotSample) -> f64) -> PlotPoints<'static> {
    buffers.samples().iter().map(|s| [s.t_s, f(s)]).collect()
}

/// Draws the visible plots side by side.
#[expect(
    clippy::needless_range_loop,
    reason = "wheel and parameter indices select both the series and its colour"
)]
pub fn plots_ui(ui: &mut egui::Ui, buffers: &PlotBuffers, panels: &PlotPanels) {
    let shown = [
        panels.tracking,
        panels.errors,
        panels.forces,
        panels.estimates,
        panels.lyapunov,
    ]
    .iter()
    .filter(|v| **v)
    .count()
    .max(1);
    let width = (ui.available_width() - 8.0 * shown as f32) / shown as f32;
    let height = ui.available_height().max(120.0);
    let link = egui::Id::unique("mecanum-mrac time axis");
    let plot = |id: &str| {
        Plot::new(id.to_string())
            .width(width)
            .height(height)
            .legend(Legend::default())
            .link_axis(link, [true, false])
            .x_axis_label("t (s)")
    };
    ui.horizontal(|ui| {
        if panels.tracking {
            plot("tracking").y_axis_label("m, rad").show(ui, |p| {
                for (i, name) in ["x", "y", "φ"].iter().enumerate() {
                    p.line(
                        Line::new(name.to_string(), series(buffers, |s| s.pose[i]))
                            .color(COLORS[i]),
                    );
                    p.line(
                        Line::new(format!("{name}_d"), series(buffers, |s| s.desired[i]))
                            .color(COLORS[i])
                            .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.errors {
            plot("errors").y_axis_label("m, rad").show(ui, |p| {
                for (i, name) in ["x − x_d", "y − y_d", "φ − φ_d"].iter().enumerate() {
                    p.line(
                        Line::new(name.to_string(), series(buffers, |s| s.error[i]))
                            .color(COLORS[i]),
                    );
                }
            });
        }
        if panels.forces {
            plot("forces").y_axis_label("N").show(ui, |p| {
                for i in 0..4 {
                    p.line(
                        Line::new(format!("u_s{}", i + 1), series(buffers, |s| s.applied_n[i]))
                            .color(COLORS[i]),
                    );
                    for sign in [1.0, -1.0] {
                        p.line(
                            Line::new(
                                format!("±μN{}", i + 1),
                                series(buffers, |s| sign * s.limits_n[i]),
                            )
                            .color(COLORS[i].gamma_multiply(0.5))
                            .style(LineStyle::dashed_dense()),
                        );
                    }
                }
            });
        }
        if panels.estimates {
            plot("estimates").y_axis_label("θ").show(ui, |p| {
                for i in 0..7 {
                    p.line(
                        Line::new(
                            format!("θ{} est.", i + 1),
                            series(buffers, |s| s.theta_hat[i]),
                        )
                        .color(COLORS[i]),
                    );
                    p.line(
                        Line::new(format!("θ{} true", i + 1), series(buffers, |s| s.theta[i]))
                            .color(COLORS[i])
                            .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.lyapunov {
            plot("lyapunov").y_axis_label("V").show(ui, |p| {
                p.line(Line::new("V", series(buffers, |s| s.lyapunov)).color(COLORS[4]));
            });
        }
    });
}
