//! The playback clock: play/pause, speed, and how many fixed steps a frame takes so that simulated time
//! keeps pace with the wall clock without a frame waiting on the simulation.

use super::session::Session;
use std::time::Duration;
use web_time::Instant;

/// Playback speeds offered, as multiples of real time.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=10.0;

/// Play/pause and pacing.
#[derive(Debug, Clone, PartialEq)]
pub struct Playback {
    /// Whether time advances.
    pub playing: bool,
    /// Playback speed, multiple of real time (0.1–10).
    pub speed: f64,
    /// Step as fast as the frame budget allows instead of pacing by the wall clock.
    pub as_fast_as_possible: bool,
    /// True when the last frame could not keep up with the requested speed.
    pub falling_behind: bool,
    /// Where playing stops by itself (the scenario's end), simulated s; `None` runs on.
    pub stop_at_s: Option<f64>,
    /// Set when playing stopped at [`Self::stop_at_s`].
    pub stopped_at_end: bool,
    /// Playing pauses when the run reaches the scenario's duration (on by default).
    pub pause_at_end: bool,
    /// Simulated time owed to the wall clock, s.
    debt_s: f64,
}

impl Playback {
    fn stop_if_there(&mut self, there: bool) {
        if there {
            self.playing = false;
            self.stopped_at_end = true;
            self.debt_s = 0.0;
        }
    }

    /// Playing at 1× real time, or paused.
    pub fn new(playing: bool) -> Self {
        Self {
            playing,
            speed: 1.0,
            as_fast_as_possible: false,
            falling_behind: false,
            stop_at_s: None,
            stopped_at_end: false,
            pause_at_end: true,
            debt_s: 0.0,
        }
    }

    /// Forgets the time owed (after a reset).
    pub fn clear_debt(&mut self) {
        self.debt_s = 0.0;
    }

    /// Advances `session` by `wall_dt_s` × speed of simulated time in fixed steps, spending at most `budget`
    /// of wall time; sets [`Self::falling_behind`] when it cannot keep up, and pauses on a divergence.
    pub fn advance(&mut self, session: &mut Session, wall_dt_s: f64, budget: Duration) {
        if !self.playing || session.sim.divergence().is_some() {
            self.debt_s = 0.0;
            self.falling_behind = false;
            return;
        }
        let start = Instant::now();
        let dt = session.sim.dt_s();
        let stop_at = self.stop_at_s;
        let at_stop =
            |session: &Session| stop_at.is_some_and(|t| session.sim.time_s() + 0.5 * dt >= t);
        if at_stop(session) {
            self.playing = false;
            self.stopped_at_end = true;
            self.debt_s = 0.0;
            return;
        }
        if self.as_fast_as_possible {
            while start.elapsed() < budget && !at_stop(session) {
                if session.step().is_err() {
                    self.playing = false;
                    break;
                }
            }
            self.falling_behind = false;
            self.stop_if_there(at_stop(session));
            return;
        }
        self.debt_s += wall_dt_s.clamp(0.0, 0.25) * self.speed;
        while self.debt_s >= dt && start.elapsed() < budget && !at_stop(session) {
            if session.step().is_err() {
                self.playing = false;
                break;
            }
            self.debt_s -= dt;
        }
        self.stop_if_there(at_stop(session));
        self.falling_behind = self.debt_s > 4.0 * dt;
        if self.falling_behind {
            // Drop what cannot be caught up, so the lag does not grow without bound.
            self.debt_s = self.debt_s.min(0.1 * self.speed);
        }
    }
}
