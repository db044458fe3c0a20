//! `sweep`: many runs of one scenario over a grid (or random samples) of parameter values, one table row
//! each, in parallel, deterministic whatever the number of jobs, splittable into shards for a cluster.
//!
//! - [`spec`]: one `--vary KEY=SPEC`.
//! - [`plan`]: the points and the overrides that make each one a scenario.
//! - [`table`]: rows as CSV, and back; [`manifest`]: what a sweep was.
//! - [`verify`]: what a row read back must be.
//!
//! Running one (`mecanum_runs::sweep`), its heat map's words (`mecanum_scene::labels`) are above this crate.

pub mod manifest;
pub mod plan;
pub mod spec;
pub mod table;
pub mod verify;

use crate::run::{self, Sampling};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::ParamError;
use plan::Plan;

/// 64-bit FNV-1a: the spec hash, and the checks that tell a row or a table is as this tool wrote it (against
/// cuts, edits and mix-ups, not against forgery).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The metric drawn when none is named.
pub const DEFAULT_METRIC: &str = "settle_time_s.y_5cm";

/// Why a sweep cannot start.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` that does not parse.
    #[error("--vary {argument}: {why}")]
    Spec {
        /// The argument.
        argument: String,
        /// What is wrong.
        why: String,
    },
    /// A key the scenario does not have, or an element it lacks.
    #[error("--vary {key}: {why}")]
    Key {
        /// The key.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// A point that is not a valid scenario.
    #[error(
        "point {index} ({values}) is not a valid scenario (--skip-invalid writes it as a row instead)"
    )]
    Invalid {
        /// Its index in grid order.
        index: u64,
        /// Its values.
        values: String,
        /// Why.
        #[source]
        source: Box<ScenarioError>,
    },
    /// Anything else the user asked for that cannot be done.
    #[error("{0}")]
    Usage(String),
    /// The base scenario.
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(Box::new(e))
    }
}

/// The sweep's columns: `point`, the varied keys, `diverged`, `invalid`, then the metrics' scalars in the order
/// `simulate --metrics` writes them, taken from a run of the base scenario itself.
///
/// # Errors
/// The base scenario is invalid.
pub fn header(plan: &Plan) -> Result<Vec<String>, SweepError> {
    let base = Scenario::load(&plan.scenario, &plan.sets)?;
    let (_, metrics) = evaluate(&base);
    let mut header = vec![table::LEAD[0].to_string()];
    header.extend(plan.varies.iter().map(|v| v.key.clone()));
    header.extend(table::LEAD[1..].iter().map(|s| s.to_string()));
    header.extend(metrics.into_iter().map(|(k, _)| k));
    Ok(header)
}

/// Runs `scenario` to its end and returns whether it diverged and every scalar of its metrics.
pub fn evaluate(scenario: &Scenario) -> (bool, Vec<(String, String)>) {
    let sampling = Sampling {
        steps_per_sample: u64::MAX,
    };
    let summary = run::run(scenario, sampling, |_| -> Result<(), ParamError> { Ok(()) });
    match summary {
        Ok(summary) => {
            let mut out = Vec::new();
            if let Ok(metrics) = serde_json::to_value(&summary.metrics) {
                table::flatten("", &metrics, &mut out);
            }
            (summary.divergence.is_some(), out)
        }
        Err(_) => (true, Vec::new()),
    }
}

/// The row of point `index`: computed, or (with `skip_invalid`) marked invalid.
///
/// # Errors
/// The point is not a valid scenario and `skip_invalid` is off.
pub fn row(
    plan: &Plan,
    header: &[String],
    index: u64,
    skip_invalid: bool,
) -> Result<Vec<String>, SweepError> {
    let values = plan.values(index);
    let mut cells = vec![index.to_string()];
    cells.extend(values.iter().map(ToString::to_string));
    match plan.scenario(index) {
        Ok(scenario) => {
            let (diverged, metrics) = evaluate(&scenario);
            cells.push(diverged.to_string());
            cells.push(String::new());
            let lead = cells.len();
            cells.resize(header.len(), String::new());
            for (key, value) in metrics {
                if let Some(c) = header[lead..].iter().position(|h| *h == key) {
                    cells[lead + c] = value;
                }
            }
        }
        Err(source) if skip_invalid => {
            cells.push(String::new());
            cells.push(source.to_string());
            cells.resize(header.len(), String::new());
        }
        Err(source) => {
            return Err(SweepError::Invalid {
                index,
                values: plan.describe(index),
                source: Box::new(source),
            });
        }
    }
    Ok(cells)
}
