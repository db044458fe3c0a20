//! A plotted line thinned to what the screen can show: decimated into buckets of a few pixels, then
//! simplified within a quarter pixel (a software rasteriser pays per triangle).

use crate::plots::{decimate, simplify_on_screen};
use egui_plot::{Line, PlotPoints};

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
    pub(super) fn of(p: &egui_plot::PlotUi<'_>, span_s: f64, size_px: [f64; 2]) -> Self {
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
