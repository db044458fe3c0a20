//! Opening a recorded run in the viewer. A recording carries its scenario as run, and the simulation is
//! deterministic, so the viewer simulates that scenario again and checks it against every recorded sample,
//! all 32 columns to the last bit. The timeline then holds the recorded run's exact states (every 10 ms, also
//! between samples of a coarser recording). It scrubs, plays and continues like any run. A recording this
//! build does not reproduce is refused, naming the first sample and column that differ.

use super::plots::PlotBuffers;
use super::session::{Second, Session};
use crate::output::csv;
use crate::recorded::{RecordedRobot, Recording};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::{ParamError, Simulation};
use crate::text::seconds;

/// Why a recorded run cannot be shown.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// Its scenario does not start a simulation here.
    #[error("{name}: its scenario does not start: {source}")]
    Param {
        /// The file.
        name: String,
        /// Why.
        #[source]
        source: ParamError,
    },
    /// The live settings could not be turned into a scenario (not expected).
    #[error("{name}: the settings shown do not make a scenario: {source}")]
    Live {
        /// The file.
        name: String,
        /// Why.
        #[source]
        source: Box<ScenarioError>,
    },
    /// A sample this build simulates differently.
    #[error(
        "{name} does not replay here: at t = {t} s its {robot}'s `{column}` was recorded as {recorded} and \
         simulates to {simulated} (a recording of another version, or a CSV whose run had --set values its \
         JSON does not keep)"
    )]
    Differs {
        /// The file.
        name: String,
        /// "robot" or "second robot".
        robot: &'static str,
        /// Simulated time, as text.
        t: String,
        /// The CSV column.
        column: &'static str,
        /// The recorded value.
        recorded: f64,
        /// The simulated value.
        simulated: f64,
    },
    /// The simulation diverged before the recording's last sample.
    #[error(
        "{name} does not replay here: the simulation diverged at t = {t} s, before its last sample"
    )]
    Diverged {
        /// The file.
        name: String,
        /// When, as text.
        t: String,
    },
    /// A recording of another scenario cannot be the comparison robot.
    #[error(
        "{name} is a run of `{theirs}`; it compares only with a run of the same scenario (this is `{ours}`): \
         open it with \"Open run…\" instead"
    )]
    OtherScenario {
        /// The file.
        name: String,
        /// Its scenario.
        theirs: String,
        /// The one shown.
        ours: String,
    },
}

/// The robots whose recorded samples a replay checks.
struct Checked<'a> {
    robot: Option<&'a RecordedRobot>,
    second: Option<&'a RecordedRobot>,
}

fn second_of(scenario: &Scenario, label: String) -> Result<Second, ParamError> {
    Ok(Second {
        sim: Simulation::new(scenario.config.clone())?,
        label,
        plots: PlotBuffers::default(),
    })
}

/// The first column where `simulated` and `recorded` differ (NaN equals NaN).
fn first_difference(
    simulated: &[f64; csv::COLUMNS],
    recorded: &[f64; csv::COLUMNS],
) -> Option<usize> {
    (0..csv::COLUMNS).find(|&i| {
        let (s, r) = (simulated[i], recorded[i]);
        s.to_bits() != r.to_bits() && !(s.is_nan() && r.is_nan())
    })
}

/// The step of a simulation with steps of `dt_s` at which `row` was sampled.
fn step_of(row: &[f64; csv::COLUMNS], dt_s: f64) -> u64 {
    (row[0] / dt_s).round() as u64
}

/// Steps `session` from t = 0 to the last sample of the robots checked, comparing each sample when its
/// robot's simulation reaches its step (each robot with its own dt).
fn replay(session: &mut Session, name: &str, checked: &Checked<'_>) -> Result<(), ReplayError> {
    let mut next = [0_usize; 2];
    loop {
        let mut pending = false;
        for (k, label) in [(0, "robot"), (1, "second robot")] {
            let recorded = if k == 0 {
                checked.robot
            } else {
                checked.second
            };
            let sim = if k == 0 {
                Some(&session.sim)
            } else {
                session.second.as_ref().map(|s| &s.sim)
            };
            let (Some(recorded), Some(sim)) = (recorded, sim) else {
                continue;
            };
            let Some(row) = recorded.rows.get(next[k]) else {
                continue;
            };
            let simulated = csv::row_values(&sim.snapshot());
            let due = step_of(row, sim.dt_s());
            if due > sim.step_count() {
                pending = true;
                continue;
            }
            // A sample off the step grid (or out of order) is never reached: it differs in `t`.
            let differs = if due < sim.step_count() {
                Some(0)
            } else {
                first_difference(&simulated, row)
            };
            if let Some(i) = differs {
                return Err(ReplayError::Differs {
                    name: name.to_string(),
                    robot: label,
                    t: seconds(row[0]),
                    column: csv::column_names().nth(i).unwrap_or("?"),
                    recorded: row[i],
                    simulated: simulated[i],
                });
            }
            next[k] += 1;
            pending |= recorded.rows.get(next[k]).is_some();
        }
        if !pending {
            return Ok(());
        }
        if session.step().is_err() {
            return Err(ReplayError::Diverged {
                name: name.to_string(),
                t: seconds(session.sim.time_s()),
            });
        }
    }
}

impl Session {
    /// A session showing `run` (named `name`): its scenario (and second robot) simulated to its last sample
    /// and checked against every recorded one, the status saying so.
    ///
    /// # Errors
    /// [`ReplayError`]: the scenario does not start, or a sample differs.
    pub fn open_run(run: &Recording, name: &str) -> Result<Self, ReplayError> {
        let param = |source| ReplayError::Param {
            name: name.to_string(),
            source,
        };
        let second = match &run.compare_scenario {
            Some(scenario) => {
                let label = run
                    .metrics
                    .pointer("/compare/label")
                    .and_then(|l| l.as_str())
                    .unwrap_or("second robot")
                    .to_string();
                Some(second_of(scenario, label).map_err(param)?)
            }
            None => None,
        };
        let mut session = Self::with_second(run.scenario.clone(), second).map_err(param)?;
        let checked = Checked {
            robot: Some(&run.robot),
            second: run.compare.as_ref(),
        };
        replay(&mut session, name, &checked)?;
        let samples = run.robot.rows.len() + run.compare.as_ref().map_or(0, |c| c.rows.len());
        session.status = format!(
            "opened {name}: {samples} samples at {} Hz to t = {} s, each equal to its scenario simulated here",
            run.sample_hz,
            seconds(session.sim.time_s())
        );
        Ok(session)
    }

    /// This session's settings as shown (the panel's edits included) from t = 0, with `run` (named `name`)
    /// as the second robot, both simulated to its last sample; the recording's samples are checked.
    ///
    /// # Errors
    /// [`ReplayError`]: `run` is of another scenario, or does not replay here.
    pub fn compare_run(&self, run: &Recording, name: &str) -> Result<Self, ReplayError> {
        if run.scenario.slug != self.scenario.slug {
            return Err(ReplayError::OtherScenario {
                name: name.to_string(),
                theirs: run.scenario.slug.clone(),
                ours: self.scenario.slug.clone(),
            });
        }
        // The panel's edits as they stand, from before any scheduled event changed the plant.
        let (plant, controller) = self.sim.reset_params();
        let live = if *plant == self.scenario.config.plant
            && *controller == self.scenario.config.controller
        {
            self.scenario.clone()
        } else {
            Scenario::from_file(
                &self.scenario.slug,
                self.scenario.edited_file(plant, controller),
            )
            .map_err(|e| ReplayError::Live {
                name: name.to_string(),
                source: Box::new(e),
            })?
        };
        let param = |source| ReplayError::Param {
            name: name.to_string(),
            source,
        };
        let second = second_of(&run.scenario, name.to_string()).map_err(param)?;
        let mut session = Self::with_second(live, Some(second)).map_err(param)?;
        let checked = Checked {
            robot: None,
            second: Some(&run.robot),
        };
        replay(&mut session, name, &checked)?;
        session.status = format!(
            "comparing with {name}: {} samples to t = {} s, each equal to its scenario simulated here",
            run.robot.rows.len(),
            seconds(session.sim.time_s())
        );
        Ok(session)
    }
}
