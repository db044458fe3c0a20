//! Recordings read back: the scenario and metrics from the attachments, every sample of each robot, the
//! events; and the same from a `simulate --out run.csv --metrics run.json` pair. Damaged, foreign and huge
//! files are refused with the reason, never half-read.

use super::topics;
use crate::csv;
use crate::input::{self, InputError};
use crate::recording::check::{self, CheckError};
use crate::recording::rate_of;
use crate::recording::read::{self, McapError};
pub use crate::recording::{RecordedRobot, Recording};
use crate::scenario::{Scenario, ScenarioError};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Most bytes of a recording read (the limit every reader shares, docs/RECORDINGS.md).
pub const RECORDING_LIMIT_BYTES: u64 = crate::recording::limits::FILE_LIMIT_BYTES;

/// Why a recording (or a CSV + metrics pair) could not be read. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be read at all.
    #[error("cannot read {}: {source}", path.display())]
    Input {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: InputError,
    },
    /// Not an MCAP file (another format, perhaps renamed).
    #[error("{} is not an MCAP recording (it does not start with MCAP's magic bytes)", path.display())]
    NotMcap {
        /// The file.
        path: PathBuf,
    },
    /// An MCAP file that was never finished or was cut short.
    #[error("{} is damaged or cut short ({reason}); it was not finished by `simulate`, or was truncated since", path.display())]
    Damaged {
        /// The file.
        path: PathBuf,
        /// What the MCAP reader said.
        reason: String,
    },
    /// It does not replay here (the check every reader runs).
    #[error("{} {source}", path.display())]
    Replay {
        /// The file.
        path: PathBuf,
        /// What does not hold.
        #[source]
        source: Box<CheckError>,
    },
    /// More than any recording of this program holds.
    #[error("{} holds {what}, more than any recording of `simulate` (docs/RECORDINGS.md, \"Limits\")", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What it holds too much of.
        what: String,
    },
    /// Chunks compressed in a way this reader does not decode.
    #[error("{}: its chunks are compressed with `{compression}`, which this reader does not read (it reads zstd, lz4 and uncompressed chunks)", path.display())]
    Compression {
        /// The file.
        path: PathBuf,
        /// The compression named by a chunk.
        compression: String,
    },
    /// Parts that contradict each other (samples of a second robot without its scenario, …).
    #[error("{}: {reason}: it was not written by `mecanum-mrac simulate`, or was edited since", path.display())]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What contradicts what.
        reason: String,
    },
    /// An attachment every recording of this program has is missing.
    #[error("{} has no attachment `{name}`: it was not written by `mecanum-mrac simulate`, or was edited since", path.display())]
    MissingAttachment {
        /// The file.
        path: PathBuf,
        /// The attachment's name.
        name: &'static str,
    },
    /// A message that does not decode against its schema.
    #[error("{}: a message on `{topic}` does not decode: {reason}", path.display())]
    Message {
        /// The file.
        path: PathBuf,
        /// Its topic.
        topic: String,
        /// What the decoder said.
        reason: String,
    },
    /// No samples of the first robot.
    #[error("{} holds no samples on `/robot/sample`", path.display())]
    NoSamples {
        /// The file.
        path: PathBuf,
    },
    /// The attached or named scenario does not load.
    #[error("{}: its scenario does not load", path.display())]
    Scenario {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<ScenarioError>,
    },
    /// The metrics JSON is not this tool's (or a newer version's).
    #[error("{}: {reason}", path.display())]
    Metrics {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A CSV opened without the metrics JSON that names its scenario.
    #[error("{} opens with its metrics JSON beside it ({}, written by `simulate --metrics`), and there is none", csv.display(), metrics.display())]
    MissingMetrics {
        /// The CSV.
        csv: PathBuf,
        /// Where its JSON was looked for.
        metrics: PathBuf,
    },
    /// A CSV whose header or rows are not `simulate`'s.
    #[error("{} line {line}: {reason}", path.display())]
    Csv {
        /// The CSV.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

/// Opens a recording (`.mcap`) or a CSV with its metrics JSON beside it (`run.csv` + `run.json`).
///
/// # Errors
/// [`ReadError`] naming the file and what is wrong with it.
pub fn open(path: &Path) -> Result<Recording, ReadError> {
    if super::is_recording(path) {
        read_mcap(path)
    } else {
        let metrics = path.with_extension("json");
        read_csv_pair(path, &metrics)
    }
}

/// Opens `path` for reading: a regular file of at most `limit_bytes` (devices, FIFOs and directories are
/// refused before a byte is read, and a larger file by its size).
fn open_bounded(
    path: &Path,
    limit_bytes: u64,
    what: &'static str,
) -> Result<std::fs::File, ReadError> {
    let fail = |source| ReadError::Input {
        path: path.to_path_buf(),
        source,
    };
    let file = input::open_regular(path).map_err(fail)?;
    let len = file.metadata().map_err(|e| fail(InputError::Io(e)))?.len();
    if len > limit_bytes {
        return Err(fail(InputError::TooLarge { limit_bytes, what }));
    }
    Ok(file)
}

fn read_bounded(path: &Path, limit_bytes: u64, what: &'static str) -> Result<Vec<u8>, ReadError> {
    let file = open_bounded(path, limit_bytes, what)?;
    let mut bytes = Vec::new();
    file.take(limit_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError::Input {
            path: path.to_path_buf(),
            source: InputError::Io(e),
        })?;
    if bytes.len() as u64 > limit_bytes {
        return Err(ReadError::Input {
            path: path.to_path_buf(),
            source: InputError::TooLarge { limit_bytes, what },
        });
    }
    Ok(bytes)
}

/// Reads a recording written by `simulate --out run.mcap`.
///
/// # Errors
/// [`ReadError`] naming the file and what is wrong with it.
pub fn read_mcap(path: &Path) -> Result<Recording, ReadError> {
    let file = open_bounded(path, RECORDING_LIMIT_BYTES, "recording")?;
    let path = path.to_path_buf();
    read::from_reader(std::io::BufReader::with_capacity(1 << 20, file)).map_err(|e| match e {
        McapError::NotMcap => ReadError::NotMcap { path },
        McapError::Replay(source) => ReadError::Replay { path, source },
        McapError::TooLarge(what) => ReadError::TooLarge { path, what },
        McapError::Compression(compression) => ReadError::Compression { path, compression },
        McapError::Inconsistent(reason) => ReadError::Inconsistent { path, reason },
        e @ McapError::Newer { .. } => ReadError::Metrics {
            path,
            reason: e.to_string(),
        },
        McapError::Damaged(reason) => ReadError::Damaged { path, reason },
        McapError::MissingAttachment(name) => ReadError::MissingAttachment { path, name },
        McapError::Message { topic, reason } => ReadError::Message {
            path,
            topic,
            reason,
        },
        McapError::NoSamples => ReadError::NoSamples { path },
        McapError::Scenario(source) => ReadError::Scenario { path, source },
        McapError::Metrics(e) => ReadError::Metrics {
            path,
            reason: format!("its attachment `{}` {e}", topics::METRICS_ATTACHMENT),
        },
    })
}

/// Most bytes of a CSV read (a day at 100 Hz is about 2.5 GB; this is 40 minutes).
const CSV_LIMIT_BYTES: u64 = 1 << 30;

/// Reads `simulate --out run.csv --metrics run.json`: the JSON names the scenario (a built-in, or a file
/// beside the JSON) and its duration and step; other `--set`s of the run are not in it.
///
/// # Errors
/// [`ReadError`] naming the file and what is wrong with it.
pub fn read_csv_pair(csv_path: &Path, metrics_path: &Path) -> Result<Recording, ReadError> {
    let text = read_bounded(csv_path, CSV_LIMIT_BYTES, "CSV of samples")?;
    if !metrics_path.exists() {
        return Err(ReadError::MissingMetrics {
            csv: csv_path.to_path_buf(),
            metrics: metrics_path.to_path_buf(),
        });
    }
    let json = read_bounded(metrics_path, input::MANIFEST_LIMIT_BYTES, "metrics JSON")?;
    let metrics_error = |reason: String| ReadError::Metrics {
        path: metrics_path.to_path_buf(),
        reason,
    };
    let metrics = crate::run::MetricsFile::from_slice(&json)
        .map_err(|e| metrics_error(crate::text::clip_message(&e.to_string())))?;
    let slug = metrics.run.scenario.as_str();
    let beside = metrics_path
        .parent()
        .map(|d| d.join(format!("{slug}.toml")))
        .filter(|p| p.is_file());
    let spec = beside
        .as_deref()
        .map_or_else(|| slug.to_string(), |p| p.display().to_string());
    // The JSON keeps the run's timing (a `--set sim.duration=…` run is that long), not its other settings.
    let timing = vec![
        format!("sim.duration={}", metrics.run.duration_s),
        format!("sim.dt={}", metrics.run.dt_s),
    ];
    let scenario = Scenario::load(&spec, &timing).map_err(|e| ReadError::Scenario {
        path: metrics_path.to_path_buf(),
        source: Box::new(e),
    })?;
    let csv_error = |line: usize, reason: String| ReadError::Csv {
        path: csv_path.to_path_buf(),
        line,
        reason,
    };
    let text = std::str::from_utf8(&text).map_err(|_| csv_error(1, "not UTF-8 text".into()))?;
    let mut lines = text.lines();
    if lines.next() != Some(csv::HEADER) {
        return Err(csv_error(
            1,
            "the header is not `simulate`'s (t,x,y,phi,…,rho,info_min)".into(),
        ));
    }
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let mut row = [0.0; csv::COLUMNS];
        let mut fields = line.split(',');
        for (i, value) in row.iter_mut().enumerate() {
            let field = fields.next().ok_or_else(|| {
                csv_error(k + 2, format!("{} columns, expected {}", i, csv::COLUMNS))
            })?;
            *value = field.parse().map_err(|_| {
                csv_error(
                    k + 2,
                    format!("column {} is `{field}`, not a number", i + 1),
                )
            })?;
        }
        if fields.next().is_some() {
            return Err(csv_error(
                k + 2,
                format!("more than {} columns", csv::COLUMNS),
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(csv_error(2, "no samples".into()));
    }
    let sample_hz = rate_of(&rows);
    let mut run = Recording {
        scenario,
        compare_scenario: None,
        metrics,
        robot: RecordedRobot { rows },
        compare: None,
        events: Vec::new(),
        topics: BTreeMap::new(),
        sample_hz,
        record_bytes: 0,
        checked: check::Checked::default(),
    };
    run.checked = check::check(&run).map_err(|source| ReadError::Replay {
        path: csv_path.to_path_buf(),
        source: Box::new(source),
    })?;
    Ok(run)
}
