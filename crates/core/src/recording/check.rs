//! The one check a run read back passes before anything shows it (messages name the file before them) (`inspect`, `view --run`, "Open run…" and
//! "Compare with run…", the page): its samples lie on its scenario's sampling grid from t = 0 without a gap,
//! and its scenario, simulated again here, gives every sample to the last bit (all 32 columns) and every event
//! it logged. The simulation is deterministic, so a recording of this program passes; an edited sample (its
//! CRC recomputed), another scenario attached, a duplicated or out-of-grid sample, or a forged event does not.
//! The time it takes is bounded by the scenario's steps (`limits::STEPS_LIMIT`).

use super::limits::STEPS_LIMIT;
use super::{RecordedRobot, Recording};
use crate::csv;
use crate::scenario::Scenario;
use crate::sim::{ParamError, Simulation};
use crate::text::{clip, number, seconds};

/// Why a run read back does not replay here. The caller names the file.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The sample rate does not fit the scenario's step.
    #[error(
        "has a sample rate of {hz} Hz, which does not divide its scenario's 1/sim.dt = {steps_per_s} Hz"
    )]
    Rate {
        /// The rate, as text.
        hz: String,
        /// Steps per second, as text.
        steps_per_s: String,
    },
    /// A sample off the sampling grid, repeated or missing.
    #[error(
        "has its {robot}'s sample {index} at t = {t} s, where sampling at {hz} Hz from t = 0 puts it at \
         {expected} s (a sample repeated, missing, out of order or beyond the run's end)"
    )]
    Grid {
        /// "robot" or "second robot".
        robot: &'static str,
        /// The sample, from 1.
        index: usize,
        /// Its time, as text.
        t: String,
        /// Where it belongs, as text.
        expected: String,
        /// The rate, as text.
        hz: String,
    },
    /// More samples than the scenario's run has.
    #[error("has {samples} samples of its {robot}; its scenario's run has {expected} at {hz} Hz")]
    TooMany {
        /// "robot" or "second robot".
        robot: &'static str,
        /// Samples recorded.
        samples: usize,
        /// Samples of the whole run.
        expected: u64,
        /// The rate, as text.
        hz: String,
    },
    /// Its scenario does not start a simulation here.
    #[error("has a {robot} whose scenario does not start: {source}")]
    Param {
        /// "robot" or "second robot".
        robot: &'static str,
        /// Why.
        #[source]
        source: ParamError,
    },
    /// A sample this build simulates differently.
    #[error(
        "does not replay here: at t = {t} s its {robot}'s `{column}` was recorded as {recorded} and \
         simulates to {simulated} (a recording of another version, or a CSV whose run had --set values its \
         JSON does not keep)"
    )]
    Differs {
        /// "robot" or "second robot".
        robot: &'static str,
        /// Simulated time, as text.
        t: String,
        /// The CSV column.
        column: &'static str,
        /// The recorded value.
        recorded: String,
        /// The simulated value.
        simulated: String,
    },
    /// The simulation diverged before the last sample.
    #[error(
        "does not replay here: its {robot}'s simulation diverged at t = {t} s, before its last sample"
    )]
    Diverged {
        /// "robot" or "second robot".
        robot: &'static str,
        /// When, as text.
        t: String,
    },
    /// More steps than a recording's scenario may take.
    #[error(
        "has a {robot} whose scenario takes {steps} steps, more than the {STEPS_LIMIT} a recording may (every \
         reader simulates them again)"
    )]
    TooLong {
        /// "robot" or "second robot".
        robot: &'static str,
        /// Its steps.
        steps: u64,
    },
    /// The events logged are not those the run fires.
    #[error("logs other events than its scenario fires: {0}")]
    Events(String),
}

/// What the check found: how far the run went and whether it reached its scenario's end.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Checked {
    /// The last sample's time, s (the later of the two robots').
    pub end_s: f64,
    /// Every robot's samples reach its scenario's end (the run did not diverge first).
    pub completed: bool,
}

/// The robot labels of messages, and the prefixes events are logged under.
const ROBOTS: [(&str, &str); 2] = [("robot", "robot"), ("second robot", "compare")];

/// Checks `run` (see the module's text).
///
/// # Errors
/// [`CheckError`]: the first thing that does not hold.
pub fn check(run: &Recording) -> Result<Checked, CheckError> {
    let mut checked = Checked {
        end_s: 0.0,
        completed: true,
    };
    let mut fired = Vec::new();
    let robots = [
        Some((&run.scenario, &run.robot)),
        run.compare_scenario.as_ref().zip(run.compare.as_ref()),
    ];
    for (k, robot) in robots.into_iter().enumerate() {
        let Some((scenario, recorded)) = robot else {
            continue;
        };
        let (label, prefix) = ROBOTS[k];
        let (end_s, complete) =
            replay(scenario, recorded, run.sample_hz, label, prefix, &mut fired)?;
        checked.end_s = checked.end_s.max(end_s);
        checked.completed &= complete;
    }
    // A CSV logs no events (it has no topics): only a recording's are compared.
    if run.topics.is_empty() {
        return Ok(checked);
    }
    let mut logged: Vec<(u64, &str, &str)> = run
        .events
        .iter()
        .filter(|(_, robot, _)| ROBOTS.iter().any(|(_, p)| p == robot))
        .map(|(t_s, robot, message)| (super::time_ns(*t_s), robot.as_str(), message.as_str()))
        .collect();
    let mut expected: Vec<(u64, &str, &str)> = fired
        .iter()
        .map(|(t_s, robot, name)| (super::time_ns(*t_s), *robot, name.as_str()))
        .collect();
    logged.sort_unstable();
    expected.sort_unstable();
    // A divergence is logged beside the scheduled events, at the last finite state.
    if let Some(extra) = first_missing(&expected, &logged) {
        let robot = ROBOTS
            .iter()
            .find(|(_, prefix)| *prefix == extra.1)
            .map_or("robot", |(label, _)| *label);
        return Err(CheckError::Events(format!(
            "its {robot} fires \"{}\" at t = {} s, which the recording does not log",
            clip(extra.2),
            seconds(extra.0 as f64 / 1e9)
        )));
    }
    if logged.len() > expected.len() + usize::from(!checked.completed) * ROBOTS.len() {
        return Err(CheckError::Events(format!(
            "the recording logs {} events where its run fires {}",
            logged.len(),
            expected.len()
        )));
    }
    Ok(checked)
}

/// The first of `expected` not in `logged` (both sorted).
fn first_missing<'a>(
    expected: &[(u64, &'a str, &'a str)],
    logged: &[(u64, &str, &str)],
) -> Option<(u64, &'a str, &'a str)> {
    let mut rest = logged;
    for e in expected {
        match rest.iter().position(|l| l == e) {
            Some(i) => rest = &rest[i + 1..],
            None => return Some(*e),
        }
    }
    None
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

/// Simulates `scenario` to `recorded`'s last sample, checking each sample's place on the grid and its values,
/// and gathering the events fired as the recording's writer logs them (after each sample, in index order).
/// Returns the last sample's time and whether the samples reach the scenario's end.
fn replay(
    scenario: &Scenario,
    recorded: &RecordedRobot,
    sample_hz: f64,
    robot: &'static str,
    prefix: &'static str,
    fired: &mut Vec<(f64, &'static str, String)>,
) -> Result<(f64, bool), CheckError> {
    let dt_s = scenario.config.dt_s;
    let hz = number(sample_hz);
    if scenario.steps > STEPS_LIMIT {
        return Err(CheckError::TooLong {
            robot,
            steps: scenario.steps,
        });
    }
    let every = steps_per_sample(sample_hz, dt_s).ok_or_else(|| CheckError::Rate {
        hz: hz.clone(),
        steps_per_s: number(1.0 / dt_s),
    })?;
    let whole = scenario.steps / every + 1;
    let mut sim = Simulation::new(scenario.config.clone())
        .map_err(|source| CheckError::Param { robot, source })?;
    let mut events_logged = 0;
    for (k, row) in recorded.rows.iter().enumerate() {
        let due = k as u64 * every;
        // The time the run's own sampling writes for this step.
        let expected_s = due as f64 * dt_s;
        if row[0].to_bits() != expected_s.to_bits() && (row[0] - expected_s).abs() > dt_s * 1e-6 {
            return Err(CheckError::Grid {
                robot,
                index: k + 1,
                t: seconds(row[0]),
                expected: seconds(expected_s),
                hz,
            });
        }
        if due > scenario.steps {
            return Err(CheckError::TooMany {
                robot,
                samples: recorded.rows.len(),
                expected: whole,
                hz,
            });
        }
        while sim.step_count() < due {
            sim.step().map_err(|_| CheckError::Diverged {
                robot,
                t: seconds(sim.time_s()),
            })?;
        }
        let simulated = csv::row_values(&sim.snapshot());
        if let Some(i) = first_difference(&simulated, row) {
            return Err(CheckError::Differs {
                robot,
                t: seconds(row[0]),
                column: csv::column_names().nth(i).unwrap_or("?"),
                recorded: number(row[i]),
                simulated: number(simulated[i]),
            });
        }
        if let Some(last) = sim.last_event() {
            let events = sim.events();
            while events_logged <= last && events_logged < events.len() {
                let t_s = events[events_logged].step as f64 * dt_s;
                // As a reader keeps it: cut when long.
                fired.push((
                    t_s,
                    prefix,
                    clip(&events[events_logged].name(events_logged)),
                ));
                events_logged += 1;
            }
        }
    }
    let end_s = recorded.rows.last().map_or(0.0, |r| r[0]);
    if (recorded.rows.len() as u64) < whole {
        return Ok((end_s, false));
    }
    // The steps after the last sample (fewer than a sample's): a run may diverge there, and log it.
    while sim.step_count() < scenario.steps {
        if sim.step().is_err() {
            return Ok((end_s, false));
        }
    }
    Ok((end_s, true))
}

/// Steps of `dt_s` between samples at `sample_hz`, when it is a whole number (to a millionth of a step: a
/// CSV's rate is read back from its times).
fn steps_per_sample(sample_hz: f64, dt_s: f64) -> Option<u64> {
    let ratio = 1.0 / (dt_s * sample_hz);
    let rounded = ratio.round();
    (ratio.is_finite() && rounded >= 1.0 && (ratio - rounded).abs() <= 1e-6 * ratio)
        .then_some(rounded as u64)
}
