//! Rolling time series for the live plots: the last `window_s` seconds at a fixed rate, bounded memory.

use crate::sim::Snapshot;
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
