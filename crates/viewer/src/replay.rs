//! Opening a recorded run in the viewer. A recording carries its scenario as run, and the simulation is
//! deterministic: every reader has checked that the scenario simulated here gives every recorded sample to
//! the last bit (`recording::check`), so the viewer simulates that scenario again to the last sample and its
//! timeline holds the recorded run's exact states (every 10 ms, also between samples of a coarser recording).
//! It scrubs, plays and continues like any run. A recording to compare with must follow the same reference
//! path from the same start.

use super::plots::PlotBuffers;
use super::session::{Second, Session};
use mecanum_core::recording::{RecordedRobot, Recording};
use mecanum_core::scenario::{Scenario, ScenarioError};
use mecanum_core::sim::{ParamError, Simulation};
use mecanum_core::text::{clip, seconds};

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
    /// A recording on another path, or from another start, cannot be the comparison robot.
    #[error(transparent)]
    OtherPath(Box<OtherPath>),
}

impl mecanum_core::exit::Classify for ReplayError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        mecanum_core::exit::ExitClass::Invalid
    }
}

/// A recording to compare with that follows another reference path or starts elsewhere.
#[derive(Debug, thiserror::Error)]
#[error(
    "{name} is a run of `{theirs}` whose {field} is {their_value}, where this scenario's (`{ours}`) is \
     {our_value}; it compares only with a run on the same reference path from the same start: open it with \
     \"Open run…\" instead"
)]
pub struct OtherPath {
    /// The file.
    pub name: String,
    /// Its scenario.
    pub theirs: String,
    /// The one shown.
    pub ours: String,
    /// The first field that differs (`reference.x`, `initial.pose`).
    pub field: &'static str,
    /// Its value in the recording, as TOML (cut when long).
    pub their_value: String,
    /// Its value here.
    pub our_value: String,
}

fn second_of(scenario: &Scenario, label: String) -> Result<Second, ParamError> {
    Ok(Second {
        sim: Simulation::new(scenario.config.clone())?,
        label,
        plots: PlotBuffers::default(),
    })
}

/// The step at which a robot's last recorded sample was taken (0 without samples).
fn last_step(robot: Option<&RecordedRobot>, dt_s: f64) -> u64 {
    robot
        .and_then(|r| r.rows.last())
        .map_or(0, |row| (row[0] / dt_s).round() as u64)
}

/// Steps `session` until each robot has reached its last recorded sample. The robots step together, so
/// when the first robot's run ends (it diverged) after its own last sample, the second stops there too:
/// `Some(t)` says when.
fn replay(
    session: &mut Session,
    name: &str,
    robot: Option<&RecordedRobot>,
    second: Option<&RecordedRobot>,
) -> Result<Option<f64>, ReplayError> {
    let robot_end = last_step(robot, session.sim.dt_s());
    let second_end = session
        .second
        .as_ref()
        .map_or(0, |s| last_step(second, s.sim.dt_s()));
    while session.sim.step_count() < robot_end
        || session
            .second
            .as_ref()
            .is_some_and(|s| s.sim.step_count() < second_end)
    {
        if session.step().is_err() {
            if session.sim.step_count() >= robot_end {
                return Ok(Some(session.sim.time_s()));
            }
            return Err(ReplayError::Diverged {
                name: name.to_string(),
                t: seconds(session.sim.time_s()),
            });
        }
    }
    Ok(None)
}

/// The opening message's note when the second robot was stopped with the first.
fn stopped_note(stopped_s: Option<f64>) -> String {
    stopped_s.map_or_else(String::new, |t| {
        format!(
            "; the robot's run ends at t = {} s (it diverged), and the second robot is shown to then",
            seconds(t)
        )
    })
}

/// The first of the fields that decide the path a robot follows where two scenarios differ, with both values.
fn path_difference(theirs: &Scenario, ours: &Scenario) -> Option<(&'static str, String, String)> {
    type Field = (&'static str, Result<toml::Value, toml::ser::Error>);
    let fields = |file: &mecanum_core::scenario::schema::ScenarioFile| -> [Field; 5] {
        [
            ("reference.x", toml::Value::try_from(&file.reference.x)),
            ("reference.y", toml::Value::try_from(&file.reference.y)),
            ("reference.phi", toml::Value::try_from(&file.reference.phi)),
            ("initial.pose", toml::Value::try_from(file.initial.pose)),
            (
                "initial.velocity",
                toml::Value::try_from(file.initial.velocity),
            ),
        ]
    };
    let text = |value: &Result<toml::Value, toml::ser::Error>| match value {
        Ok(v) => clip(&v.to_string()),
        Err(e) => e.to_string(),
    };
    fields(&theirs.file)
        .into_iter()
        .zip(fields(&ours.file))
        .find(|((_, a), (_, b))| a.as_ref().ok() != b.as_ref().ok() || a.is_err())
        .map(|((field, a), (_, b))| (field, text(&a), text(&b)))
}

impl Session {
    /// A session showing `run` (named `name`), which its reader has checked: its scenario (and second robot)
    /// simulated to its last sample, saying so.
    ///
    /// # Errors
    /// [`ReplayError`]: the scenario does not start.
    pub fn open_run(run: &Recording, name: &str) -> Result<Self, ReplayError> {
        let param = |source| ReplayError::Param {
            name: name.to_string(),
            source,
        };
        let second = match &run.compare_scenario {
            Some(scenario) => {
                let label = run
                    .metrics
                    .compare_label()
                    .map_or_else(|| "second robot".to_string(), clip);
                Some(second_of(scenario, label).map_err(param)?)
            }
            None => None,
        };
        let mut session = Self::with_second(run.scenario.clone(), second).map_err(param)?;
        let stopped = replay(&mut session, name, Some(&run.robot), run.compare.as_ref())?;
        let samples = run.robot.rows.len() + run.compare.as_ref().map_or(0, |c| c.rows.len());
        session.done(format!(
            "opened {name}: {samples} samples at {} Hz to t = {} s, each equal to its scenario simulated here{}",
            mecanum_core::text::number(run.sample_hz),
            seconds(run.checked.end_s),
            stopped_note(stopped)
        ));
        Ok(session)
    }

    /// This session's settings as shown (the panel's edits included) from t = 0, with `run` (named `name`)
    /// as the second robot, both simulated to its last sample.
    ///
    /// # Errors
    /// [`ReplayError`]: `run` follows another reference path or starts elsewhere, or does not start.
    pub fn compare_run(&self, run: &Recording, name: &str) -> Result<Self, ReplayError> {
        if let Some((field, their_value, our_value)) =
            path_difference(&run.scenario, &self.scenario)
        {
            return Err(ReplayError::OtherPath(Box::new(OtherPath {
                name: name.to_string(),
                theirs: run.scenario.slug.clone(),
                ours: self.scenario.slug.clone(),
                field,
                their_value,
                our_value,
            })));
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
        let stopped = replay(&mut session, name, None, Some(&run.robot))?;
        session.done(format!(
            "comparing with {name}: {} samples to t = {} s, each equal to its scenario simulated here{}",
            run.robot.rows.len(),
            seconds(run.checked.end_s),
            stopped_note(stopped)
        ));
        Ok(session)
    }
}
