//! Frame pacing: when the next frame is due (continuously while the simulation runs, when egui asked, or on
//! input; otherwise the viewer sleeps), how much wall time the simulation advances by, and the intervals
//! between presents that the frame-time report and the page's status read.

use std::time::Duration;
use web_time::Instant;

/// How often a sleeping viewer wakes to let its host look for a reason to stop (a Ctrl-C).
pub const IDLE_POLL: Duration = Duration::from_millis(250);

/// How a viewer run went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewerSummary {
    /// Frames presented.
    pub frames: u64,
    /// The median interval between successive presents (with two frames or more).
    pub median_frame: Option<Duration>,
    /// Its 90th percentile.
    pub p90_frame: Option<Duration>,
}

/// The viewer's clock of frames.
#[derive(Debug, Default)]
pub struct Pacing {
    /// Frames presented.
    pub frames: u64,
    /// The intervals between successive presents.
    pub frame_times: Vec<Duration>,
    last_prepare: Option<Instant>,
    last_present: Option<Instant>,
    /// When egui asked to be run again (an animation, a tooltip's delay); `None`: only on input.
    repaint_at: Option<Instant>,
}

/// What the event loop should do while it waits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wait {
    /// Draw again at once.
    Now,
    /// Sleep until then (or input).
    Until(Instant),
}

impl Pacing {
    /// The wall time since the last frame's CPU side, s (0 for the first), and the clock restarted.
    pub fn wall_dt_s(&mut self) -> f64 {
        let now = Instant::now();
        let dt = self
            .last_prepare
            .map_or(0.0, |t| now.duration_since(t).as_secs_f64());
        self.last_prepare = Some(now);
        dt
    }

    /// egui's "run me again in …" (`Duration::MAX` when it needs nothing until the next input).
    pub fn repaint_after(&mut self, delay: Option<Duration>) {
        self.repaint_at = delay.and_then(|d| Instant::now().checked_add(d));
    }

    /// A frame was presented now.
    pub fn presented(&mut self) {
        self.frames += 1;
        let now = Instant::now();
        if let Some(previous) = self.last_present.replace(now) {
            self.frame_times.push(now.duration_since(previous));
        }
    }

    /// Whether to draw now or how long to sleep, given whether frames follow one another.
    pub fn wait(&mut self, continuous: bool) -> Wait {
        let now = Instant::now();
        let due = self.repaint_at.is_some_and(|at| at <= now);
        if continuous || due {
            self.repaint_at = None;
            return Wait::Now;
        }
        Wait::Until(
            self.repaint_at
                .map_or(now + IDLE_POLL, |at| at.min(now + IDLE_POLL)),
        )
    }

    /// The run's frame count and frame times.
    pub fn summary(&self) -> ViewerSummary {
        let mut sorted = self.frame_times.clone();
        sorted.sort();
        let at = |q: f64| {
            sorted
                .get(((sorted.len() as f64 * q) as usize).min(sorted.len().saturating_sub(1)))
                .copied()
        };
        ViewerSummary {
            frames: self.frames,
            median_frame: at(0.5),
            p90_frame: at(0.9),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_idle_viewer_sleeps_until_egui_asks_or_the_poll_and_a_running_one_draws() {
        let mut p = Pacing::default();
        assert_eq!(p.wait(true), Wait::Now);
        let Wait::Until(at) = p.wait(false) else {
            panic!("idle draws nothing");
        };
        let wait = at.duration_since(Instant::now());
        assert!(wait <= IDLE_POLL && wait > IDLE_POLL / 2, "{wait:?}");
        p.repaint_after(Some(Duration::ZERO));
        std::thread::sleep(Duration::from_millis(1));
        assert_eq!(p.wait(false), Wait::Now, "egui's request is due");
        p.repaint_after(Some(Duration::MAX));
        assert!(matches!(p.wait(false), Wait::Until(_)), "MAX is never");
    }

    #[test]
    fn the_summary_is_the_median_and_90th_percentile_of_the_intervals() {
        let p = Pacing {
            frames: 11,
            frame_times: (1..=10).map(Duration::from_millis).collect(),
            ..Pacing::default()
        };
        let s = p.summary();
        assert_eq!(s.frames, 11);
        assert_eq!(s.median_frame, Some(Duration::from_millis(6)));
        assert_eq!(s.p90_frame, Some(Duration::from_millis(10)));
        assert_eq!(Pacing::default().summary().median_frame, None);
    }
}
