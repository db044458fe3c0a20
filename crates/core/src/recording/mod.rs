//! A run read back from a recording or a CSV: what the viewer replays and compares against. A recording's
//! bytes are read here ([`mcap`], on every platform, within [`limits`]); files are opened by
//! `recording::reader` (desktop) and the page's host (browser); [`check`] is the one check every front end
//! runs before it shows a run.

pub mod check;
#[cfg(not(target_arch = "wasm32"))]
pub mod file;
pub mod limits;
pub mod read;
pub mod topics;
pub mod wire;

use crate::csv;
use crate::scenario::Scenario;
use std::collections::BTreeMap;

/// One robot's samples: the CSV rows, in time order.
#[derive(Debug, Clone, PartialEq, Default)]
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
    pub metrics: crate::run::MetricsFile,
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
    /// Bytes of records once decompressed, as counted against `limits::DECOMPRESSED_LIMIT_BYTES` (0 for a
    /// CSV).
    pub record_bytes: u64,
    /// What [`check::check`] found: every reader runs it, so a `Recording` read from a file replays here.
    pub checked: check::Checked,
}

/// The version of a recording's layout (its topics, messages, attachments and metadata), in its metadata
/// record's `schema_version`: CHANGELOG.md names every change of it. A reader refuses a newer one.
pub const RECORDING_SCHEMA_VERSION: u32 = 1;

/// A simulated time in nanoseconds, as every message of a recording is logged at.
pub fn time_ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// Samples per second from the first two rows' times (1 for a single row).
pub fn rate_of(rows: &[[f64; csv::COLUMNS]]) -> f64 {
    match rows {
        [a, b, ..] if b[0] > a[0] => (1.0 / (b[0] - a[0]) * 1e6).round() / 1e6,
        _ => 1.0,
    }
}

/// Whether a path names a recording (its file name ends in `.mcap`, any case, `.mcap` itself included)
/// rather than a CSV.
pub fn is_recording(path: &std::path::Path) -> bool {
    path.file_name().is_some_and(|name| {
        let name = name.as_encoded_bytes();
        name.len() >= 5 && name[name.len() - 5..].eq_ignore_ascii_case(b".mcap")
    })
}
