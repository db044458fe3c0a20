//! A recording's bytes read back, on every platform: the summary's attachments and metadata, then every
//! record in file order, each zstd chunk decompressed by `ruzstd` (pure Rust, so the page reads the same
//! files as the desktop) and checked against its CRC.

use super::{RecordedRobot, Recording, rate_of, topics, wire};
use crate::output::csv;
use crate::scenario::{Scenario, ScenarioError};
use mcap::records::Record;
use std::collections::BTreeMap;

/// MCAP's magic, at both ends of a finished file.
pub const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// Most bytes a chunk may declare it holds once decompressed (a damaged size is refused, not allocated).
const CHUNK_LIMIT_BYTES: u64 = 1 << 30;

/// Why a recording's bytes could not be read (the caller names the file).
#[derive(Debug, thiserror::Error)]
pub enum McapError {
    /// Not an MCAP file (another format, perhaps renamed).
    #[error("it is not an MCAP recording (it does not start with MCAP's magic bytes)")]
    NotMcap,
    /// An MCAP file that was never finished, was cut short or is damaged.
    #[error(
        "it is damaged or cut short ({0}); it was not finished by `simulate`, or was truncated since"
    )]
    Damaged(String),
    /// An attachment every recording of this program has is missing.
    #[error(
        "it has no attachment `{0}`: it was not written by `mecanum-mrac simulate`, or was edited since"
    )]
    MissingAttachment(&'static str),
    /// A message that does not decode against its schema.
    #[error("a message on `{topic}` does not decode: {reason}")]
    Message {
        /// Its topic.
        topic: String,
        /// What the decoder said.
        reason: String,
    },
    /// No samples of the first robot.
    #[error("it holds no samples on `/robot/sample`")]
    NoSamples,
    /// The attached scenario does not load.
    #[error("its scenario does not load")]
    Scenario(#[source] Box<ScenarioError>),
    /// The attached metrics are not JSON.
    #[error("its attachment `metrics.json` is not JSON: {0}")]
    Metrics(String),
}

/// Reads a recording written by `simulate --out run.mcap` from its bytes.
///
/// # Errors
/// [`McapError`]: what is wrong with the bytes.
pub fn parse(bytes: &[u8]) -> Result<Recording, McapError> {
    if !bytes.starts_with(MAGIC) {
        return Err(McapError::NotMcap);
    }
    let damaged = |e: mcap::McapError| McapError::Damaged(e.to_string());
    if !bytes.ends_with(MAGIC) {
        return Err(McapError::Damaged(format!(
            "{} bytes, without the closing magic bytes",
            bytes.len()
        )));
    }
    let summary = mcap::Summary::read(bytes)
        .map_err(damaged)?
        .ok_or_else(|| McapError::Damaged("no summary section".into()))?;
    let mut attachments = BTreeMap::new();
    for index in &summary.attachment_indexes {
        let a = mcap::read::attachment(bytes, index).map_err(damaged)?;
        attachments.insert(a.name.clone(), a.data.into_owned());
    }
    let mut metadata = BTreeMap::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(bytes, index).map_err(damaged)?;
        metadata.insert(m.name, m.metadata);
    }
    let attachment = |name: &'static str| {
        attachments
            .get(name)
            .ok_or(McapError::MissingAttachment(name))
    };
    let scenario_of = |name: &'static str, text: &[u8]| {
        let text = String::from_utf8_lossy(text);
        Scenario::from_toml("recording", name, &text, &[])
            .map_err(|e| McapError::Scenario(Box::new(e)))
    };
    let mut scenario = scenario_of(
        topics::SCENARIO_ATTACHMENT,
        attachment(topics::SCENARIO_ATTACHMENT)?,
    )?;
    let metrics: serde_json::Value =
        serde_json::from_slice(attachment(topics::METRICS_ATTACHMENT)?)
            .map_err(|e| McapError::Metrics(e.to_string()))?;
    if let Some(slug) = metrics.get("scenario").and_then(|s| s.as_str()) {
        scenario.slug = slug.to_string();
    }
    let compare_scenario = attachments
        .get(topics::COMPARE_SCENARIO_ATTACHMENT)
        .map(|text| scenario_of(topics::COMPARE_SCENARIO_ATTACHMENT, text))
        .transpose()?;
    let mut messages = Messages::new();
    for record in mcap::read::LinearReader::new(bytes).map_err(damaged)? {
        match record.map_err(damaged)? {
            Record::Chunk { header, data } => {
                let records = decompress(&header, &data)?;
                for inner in mcap::read::LinearReader::sans_magic(&records) {
                    messages.take(inner.map_err(damaged)?)?;
                }
            }
            other => messages.take(other)?,
        }
    }
    let Messages {
        mut robot,
        mut compare,
        mut events,
        topic_counts,
        ..
    } = messages;
    if robot.rows.is_empty() {
        return Err(McapError::NoSamples);
    }
    let by_time = |a: &[f64; csv::COLUMNS], b: &[f64; csv::COLUMNS]| a[0].total_cmp(&b[0]);
    robot.rows.sort_by(by_time);
    compare.rows.sort_by(by_time);
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let sample_hz = metadata
        .get(topics::METADATA)
        .and_then(|m| m.get("sample_hz"))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| rate_of(&robot.rows));
    Ok(Recording {
        scenario,
        compare_scenario,
        metrics,
        robot,
        compare: (!compare.rows.is_empty()).then_some(compare),
        events,
        topics: topic_counts,
        sample_hz,
    })
}

/// A chunk's records: as stored, or decompressed (zstd) and checked against the chunk's CRC.
fn decompress(header: &mcap::records::ChunkHeader, data: &[u8]) -> Result<Vec<u8>, McapError> {
    let damaged = |what: String| McapError::Damaged(format!("a chunk {what}"));
    if header.uncompressed_size > CHUNK_LIMIT_BYTES {
        return Err(damaged(format!(
            "claims {} bytes uncompressed, more than the {CHUNK_LIMIT_BYTES} read",
            header.uncompressed_size
        )));
    }
    let records = match header.compression.as_str() {
        "" => data.to_vec(),
        "zstd" => {
            let mut out = vec![0_u8; header.uncompressed_size as usize];
            let written = ruzstd::decoding::FrameDecoder::new()
                .decode_all(data, &mut out)
                .map_err(|e| damaged(format!("does not decompress: {e}")))?;
            if written != out.len() {
                return Err(damaged(format!(
                    "decompresses to {written} bytes, not the {} it declares",
                    out.len()
                )));
            }
            out
        }
        other => {
            return Err(damaged(format!(
                "is compressed with `{other}`, which this reader does not read"
            )));
        }
    };
    if header.uncompressed_crc != 0 && crc32fast::hash(&records) != header.uncompressed_crc {
        return Err(damaged("does not match its CRC".into()));
    }
    Ok(records)
}

/// What the messages hold, gathered record by record.
struct Messages {
    robot_topic: String,
    compare_topic: String,
    channels: BTreeMap<u16, String>,
    robot: RecordedRobot,
    compare: RecordedRobot,
    events: Vec<(f64, String, String)>,
    topic_counts: BTreeMap<String, u64>,
}

impl Messages {
    fn new() -> Self {
        Self {
            robot_topic: format!("/{}/{}", topics::ROBOT_PREFIX, topics::SAMPLE),
            compare_topic: format!("/{}/{}", topics::COMPARE_PREFIX, topics::SAMPLE),
            channels: BTreeMap::new(),
            robot: RecordedRobot::default(),
            compare: RecordedRobot::default(),
            events: Vec::new(),
            topic_counts: BTreeMap::new(),
        }
    }

    fn take(&mut self, record: Record<'_>) -> Result<(), McapError> {
        match record {
            Record::Channel(channel) => {
                self.channels.insert(channel.id, channel.topic);
            }
            Record::Message { header, data } => {
                let topic = self.channels.get(&header.channel_id).ok_or_else(|| {
                    McapError::Damaged(format!(
                        "a message on channel {} before that channel",
                        header.channel_id
                    ))
                })?;
                *self.topic_counts.entry(topic.clone()).or_insert(0) += 1;
                let undecodable = |reason: String| McapError::Message {
                    topic: topic.clone(),
                    reason,
                };
                if *topic == self.robot_topic || *topic == self.compare_topic {
                    let row =
                        wire::decode_row(data.as_ref()).map_err(|e| undecodable(e.to_string()))?;
                    if *topic == self.robot_topic {
                        self.robot.rows.push(row);
                    } else {
                        self.compare.rows.push(row);
                    }
                } else if topic == topics::EVENTS {
                    let log = wire::decode_log(&data).map_err(|e| undecodable(e.to_string()))?;
                    self.events
                        .push((header.log_time as f64 / 1e9, log.name, log.message));
                }
            }
            _ => {}
        }
        Ok(())
    }
}
