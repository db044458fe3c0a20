//! The live plots (egui_plot): tracking, errors, wheel forces with limits, θ̂ against θ, V(t).
//! Hovering a plot shows the values under the cursor.

use super::plots::{PlotBuffers, PlotSample, decimate, simplify_on_screen};
use crate::palette::{AXES, LYAPUNOV, PARAMETERS, WHEELS};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints};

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
    /// V(t).
    pub lyapunov: bool,
}

impl Default for PlotPanels {
    fn default() -> Self {
        Self {
            tracking: true,
            errors: true,
            forces: true,
            estimates: true,
            lyapunov: true,
        }
    }
}

impl PlotPanels {
    /// Whether any panel is shown.
    pub fn any(&self) -> bool {
        self.tracking || self.errors || self.forces || self.estimates || self.lyapunov
    }
}

/// Physical pixels per decimation bucket: a line keeps at most four points (usually two) per bucket.
const BUCKET_PX: f64 = 3.0;
/// How far (physical pixels) a drawn line may stray from the samples after [`simplify_on_screen`].
const TOLERANCE_PX: f64 = 0.25;

/// How the plot maps data to pixels: the time one decimation bucket spans and the data units per pixel.
#[derive(Clone, Copy)]
struct Resolution {
    bucket_s: f64,
    units_per_px: [f64; 2],
}

impl Resolution {
    /// For the plot `p` (its bounds as last drawn) of `size_px` physical pixels.
    fn of(p: &egui_plot::PlotUi<'_>, buffers: &PlotBuffers, size_px: [f64; 2]) -> Self {
        let bounds = p.plot_bounds();
        Self {
            bucket_s: bucket_seconds(buffers, bounds.width(), size_px[0]),
            units_per_px: [bounds.width() / size_px[0], bounds.height() / size_px[1]],
        }
    }
}

/// One series, thinned to the plot's resolution (see [`decimate`] and [`simplify_on_screen`]): the software
/// rasterisers this viewer runs on in CI pay per triangle, and a 30 s window holds 600 samples per series for a
/// plot about 140 px wide.
fn series(
    buffers: &PlotBuffers,
    resolution: Resolution,
    f: impl Fn(&PlotSample) -> f64,
) -> PlotPoints<'static> {
    let points: Vec<[f64; 2]> = buffers.samples().iter().map(|s| [s.t_s, f(s)]).collect();
    let thinned = decimate(&points, resolution.bucket_s);
    PlotPoints::from(simplify_on_screen(
        &thinned,
        resolution.units_per_px,
        TOLERANCE_PX,
    ))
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
    let ppp = f64::from(ui.ctx().pixels_per_point());
    let size_px = [f64::from(width) * ppp, f64::from(height) * ppp];
    let link = egui::Id::unique("mecanum-mrac time axis");
    let plot = |id: &str| {
        // No background fill of its own: the panel colour under it is the window's backdrop, which costs no
        // shading when a plot is repainted.
        Plot::new(id.to_string())
            .show_background(false)
            .width(width)
            .height(height)
            .legend(Legend::default())
            .link_axis(link, [true, false])
            .x_axis_label("t (s)")
    };
    ui.horizontal(|ui| {
        if panels.tracking {
            plot("tracking").y_axis_label("m, rad").show(ui, |p| {
                let resolution = Resolution::of(p, buffers, size_px);
                for (i, name) in ["x", "y", "φ"].iter().enumerate() {
                    p.line(
                        Line::new(name.to_string(), series(buffers, resolution, |s| s.pose[i]))
                            .color(color(AXES[i])),
                    );
                    p.line(
                        Line::new(
                            format!("{name}_d"),
                            series(buffers, resolution, |s| s.desired[i]),
                        )
                        .color(color(AXES[i]))
                        .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.errors {
            plot("errors").y_axis_label("m, rad").show(ui, |p| {
                let resolution = Resolution::of(p, buffers, size_px);
                for (i, name) in ["x − x_d", "y − y_d", "φ − φ_d"].iter().enumerate() {
                    p.line(
                        Line::new(
                            name.to_string(),
                            series(buffers, resolution, |s| s.error[i]),
                        )
                        .color(color(AXES[i])),
                    );
                }
            });
        }
        if panels.forces {
            plot("forces").y_axis_label("N").show(ui, |p| {
                let resolution = Resolution::of(p, buffers, size_px);
                for i in 0..4 {
                    p.line(
                        Line::new(
                            format!("u_s{}", i + 1),
                            series(buffers, resolution, |s| s.applied_n[i]),
                        )
                        .color(color(WHEELS[i])),
                    );
                    for sign in [1.0, -1.0] {
                        p.line(
                            Line::new(
                                format!("±μN{}", i + 1),
                                series(buffers, resolution, |s| sign * s.limits_n[i]),
                            )
                            .color(color(WHEELS[i]).gamma_multiply(0.5))
                            .style(LineStyle::dashed_dense()),
                        );
                    }
                }
            });
        }
        if panels.estimates {
            plot("estimates").y_axis_label("θ").show(ui, |p| {
                let resolution = Resolution::of(p, buffers, size_px);
                for i in 0..7 {
                    p.line(
                        Line::new(
                            format!("θ{} est.", i + 1),
                            series(buffers, resolution, |s| s.theta_hat[i]),
                        )
                        .color(color(PARAMETERS[i])),
                    );
                    p.line(
                        Line::new(
                            format!("θ{} true", i + 1),
                            series(buffers, resolution, |s| s.theta[i]),
                        )
                        .color(color(PARAMETERS[i]))
                        .style(LineStyle::dashed_loose()),
                    );
                }
            });
        }
        if panels.lyapunov {
            plot("lyapunov").y_axis_label("V").show(ui, |p| {
                let resolution = Resolution::of(p, buffers, size_px);
                p.line(
                    Line::new("V", series(buffers, resolution, |s| s.lyapunov))
                        .color(color(LYAPUNOV)),
                );
            });
        }
    });
}
