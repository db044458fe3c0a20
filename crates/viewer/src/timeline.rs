//! The recording of a run, for scrubbing and replay: the exact state of both robots every 10 ms (100 Hz at
//! dt = 1 ms), with the plant and controller each had then, so that any recorded moment can be shown again or
//! continued from, bit for bit. Bounded: past [`MAX_FRAMES`] the oldest moments are dropped.

use mecanum_core::sim::Integrator;
use mecanum_core::sim::adaptive::Resume;
use mecanum_core::sim::simulation::State;
use mecanum_core::sim::{
    Checkpoint, ControllerConfig, ParamError, PlantParams, Simulation, Snapshot,
};
use std::collections::VecDeque;
use std::sync::Arc;

/// Recorded moments per simulated second (at most: a coarser dt records every step).
pub const FRAMES_PER_S: f64 = 100.0;
/// The most moments kept: one hour at 100 Hz (`tests/timeline_memory.rs` measures what an hour with a second
/// robot allocates; docs/PERFORMANCE.md has the figure).
pub const MAX_FRAMES: usize = 360_000;

/// The plant and controller of both robots at a moment (shared by the moments between two edits).
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// The robot's plant.
    pub plant: PlantParams,
    /// The robot's controller.
    pub controller: ControllerConfig,
    /// The second robot's, when there is one.
    pub second: Option<(PlantParams, ControllerConfig)>,
}

/// One recorded moment: both robots' checkpoints, kept in parts so that a fixed-step run's moment is no
/// larger than its states. An adaptive run keeps the substeps that cover a moment only at key moments (every
/// [`KEY_EVERY`]th, and wherever the integration started again); a moment between is restored from the key
/// before it and stepped on, which gives the same bits.
#[derive(Debug, Clone)]
pub struct Moment {
    /// Steps since the start.
    pub step: u64,
    /// The robot's exact state.
    pub robot: State,
    /// The second robot's, when there is one.
    pub second: Option<State>,
    /// At a key moment of an adaptive run, the substeps that cover it (robot, second robot; either may be
    /// none, right after a start); `None` at every other moment, and in a fixed-step run.
    resumes: Option<Box<Resumes>>,
    /// Both robots' parameters then.
    pub configuration: Arc<Configuration>,
}

type Resumes = [Option<Arc<Resume<13>>>; 2];

impl Moment {
    /// The robot's checkpoint.
    pub fn robot_checkpoint(&self) -> Checkpoint {
        Checkpoint {
            step: self.step,
            state: self.robot,
            resume: self.resumes.as_ref().and_then(|r| r[0].clone()),
        }
    }

    /// The second robot's checkpoint, when there is one.
    pub fn second_checkpoint(&self) -> Option<Checkpoint> {
        self.second.map(|state| Checkpoint {
            step: self.step,
            state,
            resume: self.resumes.as_ref().and_then(|r| r[1].clone()),
        })
    }
}

/// An adaptive run's key moments come at least this often (a restore between steps on from the key before).
pub const KEY_EVERY: usize = 10;

/// The recorded moments of a run, oldest first.
#[derive(Debug, Clone)]
pub struct Timeline {
    every_steps: u64,
    dt_s: f64,
    moments: VecDeque<Moment>,
    max_moments: usize,
    /// Moments recorded since the last key moment, and both robots' restart counts then.
    since_key: usize,
    key_restarts: Option<(u64, Option<u64>)>,
}

fn adaptive(sim: &Simulation) -> bool {
    matches!(sim.integrator(), Integrator::Dopri5 { .. })
}

fn configuration(robot: &Simulation, second: Option<&Simulation>) -> Configuration {
    Configuration {
        plant: robot.model().params().clone(),
        controller: robot.controller().clone(),
        second: second.map(|s| (s.model().params().clone(), s.controller().clone())),
    }
}

impl Timeline {
    /// An empty recording for steps of `dt_s`, keeping at most [`MAX_FRAMES`] moments.
    pub fn new(dt_s: f64) -> Self {
        Self::with_capacity(dt_s, MAX_FRAMES)
    }

    /// An empty recording keeping at most `max_moments`.
    pub fn with_capacity(dt_s: f64, max_moments: usize) -> Self {
        Self {
            every_steps: ((1.0 / FRAMES_PER_S) / dt_s).round().max(1.0) as u64,
            dt_s,
            moments: VecDeque::new(),
            max_moments: max_moments.max(KEY_EVERY + 2),
            since_key: 0,
            key_restarts: None,
        }
    }

    /// Records the moment if it falls on the recording's grid (every 10 ms); call it after every step.
    pub fn record(&mut self, robot: &Simulation, second: Option<&Simulation>) {
        if !robot.step_count().is_multiple_of(self.every_steps) {
            return;
        }
        if self
            .moments
            .back()
            .is_some_and(|m| m.step >= robot.step_count())
        {
            return;
        }
        let now = configuration(robot, second);
        let configuration = match self.moments.back() {
            Some(last) if *last.configuration == now => last.configuration.clone(),
            _ => Arc::new(now),
        };
        // The oldest goes before the newest comes, and growth stops exactly at the cap, so the deque never
        // holds more slots than `max_moments`.
        while self.moments.len() >= self.max_moments {
            self.moments.pop_front();
            // A moment cannot be restored without the key before it: the oldest kept is always a key.
            while self
                .moments
                .front()
                .is_some_and(|m| m.resumes.is_none() && self.key_restarts.is_some())
            {
                self.moments.pop_front();
            }
        }
        if self.moments.len() == self.moments.capacity() {
            let extra = self
                .moments
                .len()
                .max(64)
                .min(self.max_moments - self.moments.len());
            self.moments.reserve_exact(extra);
        }
        let restarts = (robot.restarts(), second.map(Simulation::restarts));
        let key = (adaptive(robot) || second.is_some_and(adaptive))
            && (self.key_restarts != Some(restarts)
                || self.since_key + 1 >= KEY_EVERY
                || self.moments.is_empty()
                || !self
                    .moments
                    .back()
                    .is_some_and(|m| Arc::ptr_eq(&m.configuration, &configuration)));
        let (robot, second) = (robot.checkpoint(), second.map(Simulation::checkpoint));
        let resumes =
            key.then(|| Box::new([robot.resume, second.as_ref().and_then(|s| s.resume.clone())]));
        if key {
            self.since_key = 0;
            self.key_restarts = Some(restarts);
        } else {
            self.since_key += 1;
        }
        self.moments.push_back(Moment {
            step: robot.step,
            robot: robot.state,
            second: second.map(|s| s.state),
            resumes,
            configuration,
        });
    }

    /// Moments the recording has room for without allocating (never more than its cap).
    pub fn allocated(&self) -> usize {
        self.moments.capacity()
    }

    /// The number of recorded moments.
    pub fn len(&self) -> usize {
        self.moments.len()
    }

    /// Whether nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.moments.is_empty()
    }

    /// Moment `index`.
    pub fn moment(&self, index: usize) -> Option<&Moment> {
        self.moments.get(index)
    }

    /// The simulated time of moment `index`, s.
    pub fn time_s(&self, index: usize) -> Option<f64> {
        self.moments.get(index).map(|m| m.step as f64 * self.dt_s)
    }

    /// The recorded span (first, last), s.
    pub fn span_s(&self) -> Option<(f64, f64)> {
        Some((self.time_s(0)?, self.time_s(self.len().checked_sub(1)?)?))
    }

    /// The latest moment at or before `t_s` (the first one if `t_s` is earlier).
    pub fn index_at(&self, t_s: f64) -> usize {
        let step = (t_s / self.dt_s).round().max(0.0) as u64;
        self.moments
            .partition_point(|m| m.step <= step)
            .saturating_sub(1)
    }

    /// Drops the moments after `index` (the run continues from there).
    pub fn truncate_after(&mut self, index: usize) {
        self.moments.truncate(index + 1);
        self.since_key = self
            .moments
            .iter()
            .rev()
            .position(|m| m.resumes.is_some())
            .unwrap_or(0);
    }

    /// Drops everything.
    pub fn clear(&mut self) {
        self.moments.clear();
        self.since_key = 0;
        self.key_restarts = None;
    }

    /// Puts `robot` (and `second`) back at moment `index`, with the parameters they had then.
    ///
    /// # Errors
    /// A recorded parameter that is no longer valid (not expected: it was valid when recorded).
    pub fn restore(
        &self,
        index: usize,
        robot: &mut Simulation,
        second: Option<&mut Simulation>,
    ) -> Result<(), ParamError> {
        let Some(moment) = self.moments.get(index) else {
            return Ok(());
        };
        // Between an adaptive run's key moments: from the key before, stepped on to this one.
        if moment.resumes.is_none()
            && adaptive(robot)
            && let Some(key) = (0..index)
                .rev()
                .find(|&k| self.moments[k].resumes.is_some())
        {
            let mut second = second;
            self.restore(key, robot, second.as_deref_mut())?;
            for _ in key..index {
                // The recorded run went on past this moment, so these steps are finite as they were then.
                let _ = robot.step();
                if let Some(sim) = second.as_deref_mut() {
                    let _ = sim.step();
                }
            }
            return Ok(());
        }
        let c = &moment.configuration;
        robot.restore(
            &moment.robot_checkpoint(),
            c.plant.clone(),
            c.controller.clone(),
        )?;
        if let (Some(sim), Some(checkpoint), Some((plant, controller))) =
            (second, moment.second_checkpoint(), &c.second)
        {
            sim.restore(&checkpoint, plant.clone(), controller.clone())?;
        }
        Ok(())
    }

    /// The snapshots at moment `index` (the robot's, and the second robot's when recorded), computed from
    /// copies of the simulations.
    pub fn snapshots(
        &self,
        index: usize,
        robot: &Simulation,
        second: Option<&Simulation>,
    ) -> Option<(Snapshot, Option<Snapshot>)> {
        let mut robot = robot.clone();
        let mut second = second.cloned();
        self.restore(index, &mut robot, second.as_mut()).ok()?;
        let has_second = self.moments.get(index)?.second.is_some();
        Some((
            robot.snapshot(),
            second.filter(|_| has_second).map(|s| s.snapshot()),
        ))
    }
}
