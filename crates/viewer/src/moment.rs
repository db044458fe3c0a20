//! A recorded moment shown instead of the present (scrubbing the timeline). While one is, the session's
//! simulations are that moment's, restored exactly, so that the panels show and edit its plant and
//! controller and "continue from here" goes on with them; the live ones wait in the [`Scrub`].

use super::plots::PlotBuffers;
use super::session::Session;
use mecanum_core::sim::{Simulation, Snapshot};

/// The moment shown.
#[derive(Debug, Clone)]
pub struct Scrub {
    /// Its index in the timeline.
    pub index: usize,
    /// Replaying onwards from it at the playback speed.
    pub replaying: bool,
    /// Recorded moments owed to the wall clock while replaying.
    debt: f64,
    /// Whether the second robot existed at that moment.
    second_then: bool,
    /// The plots as they were then (both robots'), computed once per moment.
    view: Option<(PlotBuffers, Option<PlotBuffers>)>,
    /// The live simulations (the robot's and the second robot's), put back on returning to the present.
    live: (Simulation, Option<Simulation>),
}

impl Scrub {
    /// The live run's simulated time (the present).
    pub fn live_time_s(&self) -> f64 {
        self.live.0.time_s()
    }

    /// The live simulation (the robot's).
    pub fn live_sim(&self) -> &Simulation {
        &self.live.0
    }

    /// The plots as they were at the moment, once [`shown`] computed them.
    pub fn plots(&self) -> Option<(&PlotBuffers, Option<&PlotBuffers>)> {
        self.view.as_ref().map(|(p, s)| (p, s.as_ref()))
    }

    /// The moment to show next while replaying: `wall_dt_s` of wall time at `speed` after this one, at most
    /// `last`; `None` while it stays. Replaying stops at `last`.
    pub fn replay(&mut self, wall_dt_s: f64, speed: f64, last: usize) -> Option<usize> {
        if !self.replaying {
            return None;
        }
        self.debt += wall_dt_s.clamp(0.0, 0.25) * speed * super::timeline::FRAMES_PER_S;
        let steps = self.debt.floor();
        self.debt -= steps;
        let next = (self.index + steps as usize).min(last);
        if next == last {
            self.replaying = false;
        }
        (next != self.index).then_some(next)
    }
}

/// Shows moment `index` of the session's timeline: the session's simulations become that moment's, exactly
/// (the live ones are kept aside the first time). A moment that does not restore is said as refused.
pub fn show(scrub: &mut Option<Scrub>, session: &mut Session, index: usize) {
    let second_then = session
        .timeline
        .moment(index)
        .is_some_and(|m| m.second.is_some());
    let next = match scrub.take() {
        Some(scrub) => Scrub {
            index,
            second_then,
            view: None,
            ..scrub
        },
        None => Scrub {
            index,
            replaying: false,
            debt: 0.0,
            second_then,
            view: None,
            live: (
                session.sim.clone(),
                session.second.as_ref().map(|s| s.sim.clone()),
            ),
        },
    };
    let second = session.second.as_mut().map(|s| &mut s.sim);
    if let Err(e) = session.timeline.restore(index, &mut session.sim, second) {
        session.refused(e.to_string());
    }
    *scrub = Some(next);
}

/// Back to the present: the live simulations return (edits made to the moment shown are dropped).
pub fn leave(scrub: &mut Option<Scrub>, session: &mut Session) {
    if let Some(scrub) = scrub.take() {
        let (robot, second) = scrub.live;
        session.sim = robot;
        if let (Some(s), Some(sim)) = (&mut session.second, second) {
            s.sim = sim;
        }
    }
}

/// The snapshots shown: the session's simulations' (a moment's, with any edit made there, or the
/// present's); a moment's plots are computed here, once per moment.
pub fn shown(scrub: &mut Option<Scrub>, session: &Session) -> (Snapshot, Option<Snapshot>) {
    let robot = session.sim.snapshot();
    let second = session.second.as_ref().map(|s| s.sim.snapshot());
    let Some(scrub) = scrub else {
        return (robot, second);
    };
    if scrub.view.is_none() {
        let plots = session.plots_until(scrub.index, false);
        let second_plots = scrub
            .second_then
            .then(|| session.plots_until(scrub.index, true));
        scrub.view = Some((plots, second_plots));
    }
    (robot, second.filter(|_| scrub.second_then))
}
