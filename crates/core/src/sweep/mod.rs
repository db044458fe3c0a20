//! `sweep`: many runs of one scenario over a grid (or random samples) of parameter values, one table row
//! each, in parallel, deterministic whatever the number of jobs, splittable into shards for a cluster.
//!
//! - [`spec`]: one `--vary KEY=SPEC`.
//! - [`plan`]: the points and the overrides that make each one a scenario.
//! - [`rows`]: the rows in memory, typed; [`table`]: CSV cells and lines; [`manifest`]: what a sweep was.
//! - [`verify`]: what a row read back must be.
//!
//! Running one (`mecanum_runs::sweep`), its heat map's words (`mecanum_scene::labels`) are above this crate.

pub mod manifest;
pub mod plan;
pub mod rows;
pub mod spec;
pub mod table;
pub mod verify;

use crate::run::{self, Sampling};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::ParamError;
use plan::Plan;
use rows::{Columns, Outcome, Scalar, SweepRow};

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

/// The sweep's columns: the varied keys, then the metrics' scalars in the order `simulate --metrics` writes
/// them, taken from a run of the base scenario itself.
///
/// # Errors
/// The base scenario is invalid.
pub fn columns(plan: &Plan) -> Result<Columns, SweepError> {
    let base = Scenario::load(&plan.scenario, &plan.sets)?;
    let (_, metrics) = evaluate(&base);
    Ok(Columns {
        keys: plan.varies.iter().map(|v| v.key.clone()).collect(),
        metrics: metrics.into_iter().map(|(k, _)| k).collect(),
    })
}

/// Runs `scenario` to its end and returns whether it diverged and every scalar of its metrics.
pub fn evaluate(scenario: &Scenario) -> (bool, Vec<(String, Option<Scalar>)>) {
    let sampling = Sampling {
        steps_per_sample: u64::MAX,
    };
    let summary = run::run(scenario, sampling, |_| -> Result<(), ParamError> { Ok(()) });
    match summary {
        Ok(summary) => {
            let mut out = Vec::new();
            if let Ok(metrics) = serde_json::to_value(&summary.metrics) {
                rows::scalars("", &metrics, &mut out);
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
    columns: &Columns,
    index: u64,
    skip_invalid: bool,
) -> Result<SweepRow, SweepError> {
    let values = plan.values(index);
    let mut metrics = vec![None; columns.metrics.len()];
    let outcome = match plan.scenario(index) {
        Ok(scenario) => {
            let (diverged, computed) = evaluate(&scenario);
            for (key, value) in computed {
                if let Some(c) = columns.metric(&key) {
                    metrics[c] = value;
                }
            }
            Outcome::Computed { diverged }
        }
        Err(source) if skip_invalid => Outcome::Invalid(source.to_string()),
        Err(source) => {
            return Err(SweepError::Invalid {
                index,
                values: plan.describe(index),
                source: Box::new(source),
            });
        }
    };
    Ok(SweepRow {
        point: index,
        values,
        outcome,
        metrics,
    })
}
