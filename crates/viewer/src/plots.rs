//! Rolling time series for the live plots: the last `window_s` seconds at a fixed rate, bounded memory.

use mecanum_core::sim::Snapshot;
use std::collections::VecDeque;

/// One plotted instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotSample {
    /// Time, s.
    pub t_s: f64,
    /// Pose (x, y, φ).
    pub pose: [f64; 3],
    /// Desired pose.
    pub desired: [f64; 3],
    /// Tracking errors.
    pub error: [f64; 3],
    /// Applied wheel forces, N.
    pub applied_n: [f64; 4],
    /// Friction limits μN_i, N.
    pub limits_n: [f64; 4],
    /// θ̂.
    pub theta_hat: [f64; 7],
    /// True θ.
    pub theta: [f64; 7],
    /// Lyapunov function V.
    pub lyapunov: f64,
    /// Feasibility ρ (best wheel utilisation any allocation could reach).
    pub rho: f64,
    /// λ_min of the information window.
    pub info_min: f64,
}

impl mecanum_scene::plot_spec::Sample for PlotSample {
    fn quantity(&self, q: mecanum_scene::plot_spec::Quantity) -> f64 {
        use mecanum_scene::plot_spec::Quantity;
        match q {
            Quantity::Pose(i) => self.pose[i],
            Quantity::Desired(i) => self.desired[i],
            Quantity::Error(i) => self.error[i],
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

impl From<&Snapshot> for PlotSample {
    fn from(s: &Snapshot) -> Self {
        Self {
            t_s: s.t_s,
            pose: s.pose.into(),
            desired: s.desired.pose.into(),
            error: s.pose_error.into(),
            applied_n: s.applied_n.into(),
            limits_n: s.limits_n.into(),
            theta_hat: s.theta_hat.into(),
            theta: s.theta.into(),
            lyapunov: s.lyapunov,
            rho: s.rho,
            info_min: s.info_min,
        }
    }
}

/// The last `window_s` seconds of samples, one every `period_s`.
#[derive(Debug, Clone)]
pub struct PlotBuffers {
    /// Window length, s (30 by default).
    pub window_s: f64,
    /// Sampling period, s.
    pub period_s: f64,
    samples: VecDeque<PlotSample>,
}

impl Default for PlotBuffers {
    fn default() -> Self {
        Self {
            window_s: 30.0,
            period_s: 0.05,
            samples: VecDeque::new(),
        }
    }
}

impl PlotBuffers {
    /// Offers a state; kept if at least one period after the last kept one (or if time went backwards, after a
    /// reset, which clears the buffer).
    pub fn offer(&mut self, s: &Snapshot) {
        match self.samples.back() {
            Some(last) if s.t_s < last.t_s => self.samples.clear(),
            Some(last) if s.t_s - last.t_s < self.period_s - 1e-9 => return,
            _ => {}
        }
        self.samples.push_back(PlotSample::from(s));
        while self
            .samples
            .front()
            .is_some_and(|f| s.t_s - f.t_s > self.window_s)
        {
            self.samples.pop_front();
        }
    }

    /// Drops everything.
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// The samples, oldest first.
    pub fn samples(&self) -> &VecDeque<PlotSample> {
        &self.samples
    }

    /// The most samples the window can hold.
    pub fn capacity_bound(&self) -> usize {
        (self.window_s / self.period_s).ceil() as usize + 2
    }
}

/// Thins a time series for drawing: per bucket of `bucket_s` seconds only its lowest and highest points are kept
/// (in time order), and runs of equal values shrink to their two ends, so a line looks the same at the plot's
/// resolution but costs a fraction of the triangles. A constant series becomes two points.
///
/// `bucket_s` is typically the time one pixel of the plot spans; `bucket_s <= 0` or non-finite keeps every
/// point (runs of equal values still shrink).
pub fn decimate(points: &[[f64; 2]], bucket_s: f64) -> Vec<[f64; 2]> {
    let mut kept: Vec<[f64; 2]> = Vec::with_capacity(points.len().min(1024));
    let Some(first) = points.first() else {
        return kept;
    };
    let bucketed = bucket_s > 0.0 && bucket_s.is_finite();
    let bucket_of = |t: f64| {
        if bucketed {
            ((t - first[0]) / bucket_s).floor()
        } else {
            t
        }
    };
    let mut i = 0;
    while i < points.len() {
        let bucket = bucket_of(points[i][0]);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < points.len() && bucket_of(points[j][0]) == bucket {
            if points[j][1] < points[lo][1] {
                lo = j;
            }
            if points[j][1] > points[hi][1] {
                hi = j;
            }
            j += 1;
        }
        // First and last of each bucket keep the joins between buckets exact; extremes keep the peaks.
        let mut picks = [i, lo, hi, j - 1];
        picks.sort_unstable();
        let mut previous = None;
        for k in picks {
            if previous != Some(k) {
                push_shrinking_runs(&mut kept, points[k]);
                previous = Some(k);
            }
        }
        i = j;
    }
    kept
}

/// Leaves out the points of a plotted line that lie within `tolerance_px` of the line through their
/// neighbours as drawn, one pixel spanning `units_per_px` (x and y data units). A smooth curve keeps a handful of
/// points and looks the same. Units that are not finite and positive leave `points` as they are.
pub fn simplify_on_screen(
    points: &[[f64; 2]],
    units_per_px: [f64; 2],
    tolerance_px: f64,
) -> Vec<[f64; 2]> {
    let [ux, uy] = units_per_px;
    if !(ux.is_finite() && uy.is_finite() && ux > 0.0 && uy > 0.0) {
        return points.to_vec();
    }
    let on_screen = |p: [f64; 2]| [p[0] / ux, p[1] / uy];
    mecanum_scene::polyline::simplify(points.len(), tolerance_px, |a, b, k| {
        mecanum_scene::polyline::segment_distance(
            on_screen(points[k]),
            on_screen(points[a]),
            on_screen(points[b]),
        )
    })
    .into_iter()
    .map(|i| points[i])
    .collect()
}

/// Appends `p`, dropping the middle of a run of three equal values.
fn push_shrinking_runs(kept: &mut Vec<[f64; 2]>, p: [f64; 2]) {
    if let [.., a, b] = kept.as_slice()
        && a[1] == p[1]
        && b[1] == p[1]
    {
        kept.pop();
    }
    kept.push(p);
}

#[cfg(test)]
mod tests {
    use super::{decimate, simplify_on_screen};

    #[test]
    fn on_screen_simplification_keeps_a_smooth_curve_within_a_quarter_pixel() {
        // V(t)-like decay over 30 s, drawn 140 px wide and 200 px tall over 0..100.
        let points = series(600, |t| 100.0 * (-t / 3.0).exp());
        let units_per_px = [30.0 / 140.0, 100.0 / 200.0];
        let kept = simplify_on_screen(&points, units_per_px, 0.25);
        assert!(kept.len() < 60, "{} points kept", kept.len());
        let px = |p: [f64; 2]| [p[0] / units_per_px[0], p[1] / units_per_px[1]];
        for p in &points {
            let d = kept
                .windows(2)
                .map(|w| mecanum_scene::polyline::segment_distance(px(*p), px(w[0]), px(w[1])))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 0.25 + 1e-9, "{p:?} is {d} px off");
        }
        // A step stays sharp.
        let step = series(100, |t| if t < 2.5 { 0.0 } else { 1.0 });
        let kept = simplify_on_screen(&step, [0.05, 0.01], 0.25);
        assert!(kept.iter().any(|p| p[1] == 0.0 && p[0] > 2.4));
        assert!(kept.iter().any(|p| p[1] == 1.0 && p[0] < 2.6));
        // No scale yet: untouched.
        assert_eq!(simplify_on_screen(&step, [0.0, 1.0], 0.25), step);
    }

    fn series(n: usize, f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
        (0..n).map(|k| k as f64 * 0.05).map(|t| [t, f(t)]).collect()
    }

    #[test]
    fn a_constant_series_becomes_its_two_ends() {
        let points = series(600, |_| 45.25);
        assert_eq!(decimate(&points, 0.2), vec![[0.0, 45.25], points[599]]);
        assert_eq!(decimate(&points, 0.0), vec![[0.0, 45.25], points[599]]);
    }

    #[test]
    fn a_step_keeps_both_levels_and_the_edge() {
        let points = series(600, |t| if t < 10.0 { 1.0 } else { 2.0 });
        let kept = decimate(&points, 0.0);
        assert_eq!(kept.len(), 4, "{kept:?}");
        assert_eq!(kept[1][1], 1.0);
        assert_eq!(kept[2][1], 2.0);
        assert!((kept[2][0] - 10.0).abs() < 1e-9);
    }

    #[test]
    fn thinning_keeps_every_peak_and_the_ends_in_time_order() {
        let points = series(600, |t| {
            (7.0 * t).sin() + if (t - 13.0).abs() < 0.01 { 5.0 } else { 0.0 }
        });
        let bucket_s = 30.0 / 140.0;
        let kept = decimate(&points, bucket_s);
        assert!(kept.len() <= 4 * 141, "{}", kept.len());
        // A slow signal is monotone in most buckets, which keep only their two ends (a bucket holding a turning
        // point keeps three).
        let slow = series(600, |t| (0.3 * t).sin());
        let thinned = decimate(&slow, bucket_s);
        assert!(thinned.len() <= 2 * 141 + 3, "{}", thinned.len());
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
        assert!(kept.windows(2).all(|w| w[0][0] < w[1][0]));
        let max = |v: &[[f64; 2]]| v.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        let min = |v: &[[f64; 2]]| v.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
        assert_eq!(max(&kept), max(&points), "the spike at t = 13 s survives");
        assert_eq!(min(&kept), min(&points));
        // Every bucket's extremes survive.
        for bucket in points.chunk_by(|a, b| (a[0] / bucket_s).floor() == (b[0] / bucket_s).floor())
        {
            assert!(
                kept.contains(
                    &bucket
                        .iter()
                        .copied()
                        .fold(bucket[0], |m, p| if p[1] > m[1] { p } else { m })
                )
            );
        }
    }

    #[test]
    fn empty_and_single_points_pass_through() {
        assert!(decimate(&[], 0.1).is_empty());
        assert_eq!(decimate(&[[1.0, 2.0]], 0.1), vec![[1.0, 2.0]]);
    }
}
