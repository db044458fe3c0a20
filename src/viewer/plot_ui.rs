//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, V(t).
//! Hovering a plot shows the values under the cursor.

use super::plots::{PlotBuffers, PlotSample, decimate};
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

/// Physical pixels per decimation bucket: a line keeps at most four points (usually two) per bucket.
const BUCKET_PX: f64 = 3.0;

/// One series, thinned to the plot's resolution (see [`decimate`]): the software rasterisers this viewer runs on
/// in CI pay per triangle, and a 30 s window holds 600 samples per series for a plot about 140 px wide.
fn series(
    buffers: &PlotBuffers,
    bucket_s: f64,
    f: impl Fn(&PlotSample) -> f64,
) -> PlotPoints<'static> {
    let points: Vec<[f64; 2]> = buffers.samples().iter().map(|s| [s.t_s, f(s)]).collect();
    PlotPoints::from(decimate(&points, bucket_s))
}

/// Seconds per decimation bucket for a plot showing `visible_s` seconds over `width_px` pixels; the data's own
/// span bounds it while the axes settle.
fn bucket_seconds(buffers: &PlotBuffers, visible_s: f64, width_px: f64) -> f64 {
    let samples = buffers.samples();
    let span_s = match (samples.front(), samples.back()) {
        (Some(a), Some(b)) => b.t_s - a.t_s,
        _ => return 0.0,
    };
    let shown_s = if visible_s.is_finite() && visible_s > 0.0 {
        visible_s.min(span_s)
    } else {
        span_s
    };
    shown_s / (width_px / BUCKET_PX).max(1.0)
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
    let width_px = f64::from(width * ui.ctx().pixels_per_point());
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
                let bucket_s = bucket_seconds(buffers, p.plot_bounds().width(), width_px);
                for (i, name) in ["x", "y", "φ"].iter().enumerate() {
                    p.line(
                        Line::new(name.to_string(), series(buffers, bucket_s, |s| s.pose[i]))
                            .color(COLORS[i]),
                    );
                    p.line(
                        Line::new(
                            format!("{name}_d"),
                            series(buffers, bucket_s, |s| s.desired[i]),
                        )
                        .color(COLORS[i])
                        .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.errors {
            plot("errors").y_axis_label("m, rad").show(ui, |p| {
                let bucket_s = bucket_seconds(buffers, p.plot_bounds().width(), width_px);
                for (i, name) in ["x − x_d", "y − y_d", "φ − φ_d"].iter().enumerate() {
                    p.line(
                        Line::new(name.to_string(), series(buffers, bucket_s, |s| s.error[i]))
                            .color(COLORS[i]),
                    );
                }
            });
        }
        if panels.forces {
            plot("forces").y_axis_label("N").show(ui, |p| {
                let bucket_s = bucket_seconds(buffers, p.plot_bounds().width(), width_px);
                for i in 0..4 {
                    p.line(
                        Line::new(
                            format!("u_s{}", i + 1),
                            series(buffers, bucket_s, |s| s.applied_n[i]),
                        )
                        .color(COLORS[i]),
                    );
                    for sign in [1.0, -1.0] {
                        p.line(
                            Line::new(
                                format!("±μN{}", i + 1),
                                series(buffers, bucket_s, |s| sign * s.limits_n[i]),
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
                let bucket_s = bucket_seconds(buffers, p.plot_bounds().width(), width_px);
                for i in 0..7 {
                    p.line(
                        Line::new(
                            format!("θ{} est.", i + 1),
                            series(buffers, bucket_s, |s| s.theta_hat[i]),
                        )
                        .color(COLORS[i]),
                    );
                    p.line(
                        Line::new(
                            format!("θ{} true", i + 1),
                            series(buffers, bucket_s, |s| s.theta[i]),
                        )
                        .color(COLORS[i])
                        .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.lyapunov {
            plot("lyapunov").y_axis_label("V").show(ui, |p| {
                let bucket_s = bucket_seconds(buffers, p.plot_bounds().width(), width_px);
                p.line(Line::new("V", series(buffers, bucket_s, |s| s.lyapunov)).color(COLORS[4]));
            });
        }
    });
}
