//! A run read back from a recording or a CSV (the reading itself is `recording::reader`'s, on the desktop):
//! what the viewer replays and compares against.

use crate::output::csv;
use crate::scenario::Scenario;
use std::collections::BTreeMap;

/// One robot's samples: the CSV rows, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedRobot {
    /// Rows in [`csv::HEADER`]'s order.
    pub rows: Vec<[f64; csv::COLUMNS]>,
}

/// A run read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The scenario as run.
    pub scenario: Scenario,
    /// The comparison robot's scenario, when the run had one.
    pub compare_scenario: Option<Scenario>,
    /// The metrics JSON.
    pub metrics: serde_json::Value,
    /// The first robot.
    pub robot: RecordedRobot,
    /// The second robot, when the run had one (recordings only).
    pub compare: Option<RecordedRobot>,
    /// Events logged, as (time s, robot, text), in time order.
    pub events: Vec<(f64, String, String)>,
    /// Message counts per topic (empty for a CSV).
    pub topics: BTreeMap<String, u64>,
    /// Samples per simulated second.
    pub sample_hz: f64,
}
