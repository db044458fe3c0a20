//! A recording's bytes read back, on every platform, front to back in one pass: the attachments and metadata,
//! then every message, each chunk decompressed (zstd by `ruzstd`, lz4 by `lz4_flex`, both pure Rust, so the
//! page reads the same files as the desktop) and checked against its CRC.
//!
//! The records are decoded here, not by the `mcap` crate's reader: that reader panics on some crafted summary
//! indexes (docs/upstream/mcap-index-overflow.md) and reserves what a length field claims (up to 4 GiB for a
//! string) before it knows the bytes are there. Here every length is checked against what its record holds
//! and against [`super::limits`] before anything is allocated, so that any input is read in bounded time and
//! memory, and the summary section (indexes of what the data section already holds) is skipped.

use super::check::{self, CheckError};
use super::limits::{
    ATTACHMENT_LIMIT_BYTES, CHUNK_LIMIT_BYTES, DECOMPRESSED_LIMIT_BYTES, EVENT_MESSAGES_LIMIT,
    FILE_LIMIT_BYTES, SAMPLES_LIMIT,
};
use super::{RecordedRobot, Recording, topics, wire};
use crate::scenario::{Scenario, ScenarioError};
use std::collections::BTreeMap;
use std::io::Read;

/// MCAP's magic, at both ends of a finished file.
pub const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// Most bytes of one record outside a chunk: a chunk's compressed records (which may exceed what they
/// decompress to by zstd's or lz4's frame overhead) and its header.
const RECORD_LIMIT_BYTES: u64 = CHUNK_LIMIT_BYTES + (1 << 20);

/// The MCAP opcodes this reader looks into; every other record is skipped by its length.
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const ATTACHMENT: u8 = 0x09;
    pub const METADATA: u8 = 0x0C;
}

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
    /// More than any recording of this program holds (a crafted or foreign file).
    #[error("it holds {0}, more than any recording of `simulate` (docs/RECORDINGS.md, \"Limits\")")]
    TooLarge(String),
    /// Chunks compressed in a way this reader does not decode.
    #[error(
        "its chunks are compressed with `{0}`, which this reader does not read (it reads zstd, lz4 and \
         uncompressed chunks)"
    )]
    Compression(String),
    /// An attachment every recording of this program has is missing.
    #[error(
        "it has no attachment `{0}`: it was not written by `mecanum-mrac simulate`, or was edited since"
    )]
    MissingAttachment(&'static str),
    /// Written by a newer version of this program.
    #[error(
        "its metadata gives schema_version {found}, newer than the {} this build reads: it was written by a \
         newer mecanum-mrac",
        super::RECORDING_SCHEMA_VERSION
    )]
    Newer {
        /// The version the file gives.
        found: String,
    },
    /// Samples of a second robot without its scenario, or the reverse.
    #[error("{0}: it was not written by `mecanum-mrac simulate`, or was edited since")]
    Inconsistent(String),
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
    /// The attached metrics are not this tool's metrics JSON (or a newer version's).
    #[error("its attachment `metrics.json` {0}")]
    Metrics(String),
    /// It does not replay here (the check every reader runs).
    #[error("it {0}")]
    Replay(Box<CheckError>),
}

impl From<CheckError> for McapError {
    fn from(e: CheckError) -> Self {
        Self::Replay(Box::new(e))
    }
}

/// Reads a recording written by `simulate --out run.mcap` from its bytes.
///
/// # Errors
/// [`McapError`]: what is wrong with the bytes.
pub fn parse(bytes: &[u8]) -> Result<Recording, McapError> {
    from_reader(bytes)
}

/// Reads a recording written by `simulate --out run.mcap` from `source`, front to back, never more than
/// [`FILE_LIMIT_BYTES`] of it.
///
/// # Errors
/// [`McapError`]: what is wrong with the bytes; a read error is reported as damage (the caller checks the
/// file before).
pub fn from_reader(source: impl Read) -> Result<Recording, McapError> {
    let mut input = Input {
        source: source.take(FILE_LIMIT_BYTES + 1),
        offset: 0,
    };
    let mut magic = [0_u8; 8];
    if input.fill(&mut magic)? < magic.len() || magic != MAGIC {
        return Err(McapError::NotMcap);
    }
    let mut contents = Contents::default();
    loop {
        let Some((opcode, body)) = input.record()? else {
            return Err(input.cut_short());
        };
        // What counts is what is decoded: a chunk's records once decompressed, every other record as stored.
        if opcode != op::CHUNK {
            contents.count(body.len() as u64)?;
        }
        match opcode {
            op::FOOTER => break,
            op::CHUNK => {
                let records = decompress(&body)?;
                contents.count(records.len() as u64)?;
                let mut inner = Body::new(&records);
                while !inner.is_empty() {
                    let opcode = inner.u8()?;
                    let len = inner.u64()?;
                    let record = inner.bytes(len)?;
                    contents.take(opcode, record, true)?;
                }
            }
            _ => contents.take(opcode, &body, false)?,
        }
    }
    let mut end = [0_u8; 8];
    if input.fill(&mut end)? < end.len() || end != MAGIC {
        return Err(input.cut_short());
    }
    let mut rest = [0_u8; 1];
    if input.fill(&mut rest)? > 0 {
        return Err(if input.offset > FILE_LIMIT_BYTES {
            McapError::TooLarge(format!("more than {FILE_LIMIT_BYTES} bytes"))
        } else {
            McapError::Damaged("bytes after the closing magic".into())
        });
    }
    contents.finish()
}

/// The file being read, and how far.
struct Input<R> {
    source: R,
    offset: u64,
}

impl<R: Read> Input<R> {
    /// Reads into `buf` until it is full or the file ends; how many bytes came.
    fn fill(&mut self, buf: &mut [u8]) -> Result<usize, McapError> {
        let mut filled = 0;
        while filled < buf.len() {
            match self.source.read(&mut buf[filled..]) {
                Ok(0) => break,
                Ok(n) => filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(McapError::Damaged(format!("reading failed: {e}"))),
            }
        }
        self.offset += filled as u64;
        Ok(filled)
    }

    fn cut_short(&self) -> McapError {
        if self.offset > FILE_LIMIT_BYTES {
            return McapError::TooLarge(format!("more than {FILE_LIMIT_BYTES} bytes"));
        }
        McapError::Damaged(format!(
            "{} bytes, without the closing magic bytes",
            self.offset
        ))
    }

    /// The next record's opcode and body, or `None` where the file ends within the record's frame or body.
    /// The body's memory grows with the bytes read, never with what its length claims.
    fn record(&mut self) -> Result<Option<(u8, Vec<u8>)>, McapError> {
        let mut frame = [0_u8; 9];
        if self.fill(&mut frame)? < frame.len() {
            return Ok(None);
        }
        let opcode = frame[0];
        let mut len = [0_u8; 8];
        len.copy_from_slice(&frame[1..]);
        let len = u64::from_le_bytes(len);
        if len > RECORD_LIMIT_BYTES {
            return Err(McapError::TooLarge(format!(
                "a record of {len} bytes at byte {} (at most {RECORD_LIMIT_BYTES} are read)",
                self.offset - 9
            )));
        }
        let mut body = Vec::new();
        let read = (&mut self.source)
            .take(len)
            .read_to_end(&mut body)
            .map_err(|e| McapError::Damaged(format!("reading failed: {e}")))?;
        self.offset += read as u64;
        Ok((read as u64 == len).then_some((opcode, body)))
    }
}

/// A record's body, read field by field, every length checked against what is left.
struct Body<'a> {
    bytes: &'a [u8],
}

impl<'a> Body<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    fn bytes(&mut self, len: u64) -> Result<&'a [u8], McapError> {
        let n = usize::try_from(len)
            .ok()
            .filter(|&n| n <= self.bytes.len())
            .ok_or_else(|| {
                McapError::Damaged(format!(
                    "a field claims {len} bytes where {} are left in its record",
                    self.bytes.len()
                ))
            })?;
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], McapError> {
        let mut out = [0_u8; N];
        out.copy_from_slice(self.bytes(N as u64)?);
        Ok(out)
    }

    fn u8(&mut self) -> Result<u8, McapError> {
        Ok(self.array::<1>()?[0])
    }

    fn u16(&mut self) -> Result<u16, McapError> {
        Ok(u16::from_le_bytes(self.array()?))
    }

    fn u32(&mut self) -> Result<u32, McapError> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    fn u64(&mut self) -> Result<u64, McapError> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    fn string(&mut self) -> Result<String, McapError> {
        let len = self.u32()?;
        let bytes = self.bytes(u64::from(len))?;
        String::from_utf8(bytes.to_vec())
            .map_err(|_| McapError::Damaged("a name that is not UTF-8".into()))
    }

    fn string_map(&mut self) -> Result<BTreeMap<String, String>, McapError> {
        let len = self.u32()?;
        let mut entries = Body::new(self.bytes(u64::from(len))?);
        let mut map = BTreeMap::new();
        while !entries.is_empty() {
            let key = entries.string()?;
            let value = entries.string()?;
            map.insert(key, value);
        }
        Ok(map)
    }
}

/// A chunk's records: as stored, or decompressed (zstd, lz4) and checked against the chunk's CRC.
fn decompress(body: &[u8]) -> Result<Vec<u8>, McapError> {
    let damaged = |what: String| McapError::Damaged(format!("a chunk {what}"));
    let mut chunk = Body::new(body);
    let _start_ns = chunk.u64()?;
    let _end_ns = chunk.u64()?;
    let uncompressed_size = chunk.u64()?;
    let uncompressed_crc = chunk.u32()?;
    let compression = chunk.string()?;
    let compressed_size = chunk.u64()?;
    let data = chunk.bytes(compressed_size)?;
    if uncompressed_size > CHUNK_LIMIT_BYTES {
        return Err(McapError::TooLarge(format!(
            "a chunk of {uncompressed_size} bytes uncompressed (at most {CHUNK_LIMIT_BYTES} are read)"
        )));
    }
    // At most the declared size, plus one byte to tell a chunk that holds more.
    let bound = uncompressed_size + 1;
    let mut records = Vec::new();
    let decoded = match compression.as_str() {
        "" => {
            records.extend_from_slice(data);
            Ok::<(), ()>(())
        }
        "zstd" => {
            ruzstd::decoding::StreamingDecoder::new_with_max_window_size(data, CHUNK_LIMIT_BYTES)
                .map_err(drop)
                .and_then(|d| {
                    d.take(bound)
                        .read_to_end(&mut records)
                        .map(drop)
                        .map_err(drop)
                })
        }
        "lz4" => lz4_flex::frame::FrameDecoder::new(data)
            .take(bound)
            .read_to_end(&mut records)
            .map(drop)
            .map_err(drop),
        other => return Err(McapError::Compression(crate::text::clip(other))),
    };
    // The decoders' own errors are their internals (zstd's are Debug output): what matters is that it fails.
    decoded.map_err(|_| {
        damaged(format!(
            "does not decompress (its {compression} data is damaged)"
        ))
    })?;
    if records.len() as u64 != uncompressed_size {
        return Err(damaged(format!(
            "decompresses to {}{} bytes, not the {uncompressed_size} it declares",
            records.len(),
            if records.len() as u64 == bound {
                " or more"
            } else {
                ""
            }
        )));
    }
    if uncompressed_crc != 0 && crc32fast::hash(&records) != uncompressed_crc {
        return Err(damaged("does not match its CRC".into()));
    }
    Ok(records)
}

/// What the records hold, gathered one by one.
#[derive(Default)]
struct Contents {
    bytes: u64,
    header_seen: bool,
    channels: BTreeMap<u16, (String, Kind)>,
    channel_counts: BTreeMap<u16, u64>,
    attachments: BTreeMap<String, Vec<u8>>,
    metadata: BTreeMap<String, BTreeMap<String, String>>,
    robot: RecordedRobot,
    compare: RecordedRobot,
    events: Vec<(f64, String, String)>,
}

/// What a channel's messages are to this reader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum Kind {
    /// `/robot/sample`.
    RobotSample,
    /// `/compare/sample`.
    CompareSample,
    /// `/events`.
    Events,
    /// Anything else (counted, not decoded).
    #[default]
    Other,
}

impl Kind {
    fn of(topic: &str) -> Self {
        let sample = |prefix: &str| {
            topic
                .strip_prefix('/')
                .and_then(|t| t.strip_prefix(prefix))
                .and_then(|t| t.strip_prefix('/'))
                == Some(topics::SAMPLE)
        };
        if sample(topics::ROBOT_PREFIX) {
            Self::RobotSample
        } else if sample(topics::COMPARE_PREFIX) {
            Self::CompareSample
        } else if topic == topics::EVENTS {
            Self::Events
        } else {
            Self::Other
        }
    }
}

/// Most bytes of a topic's name (this program's are under 20).
const TOPIC_LIMIT_BYTES: usize = 1024;

impl Contents {
    /// Counts `n` more bytes of records, refusing past [`DECOMPRESSED_LIMIT_BYTES`].
    fn count(&mut self, n: u64) -> Result<(), McapError> {
        self.bytes += n;
        if self.bytes > DECOMPRESSED_LIMIT_BYTES {
            return Err(McapError::TooLarge(format!(
                "more than {DECOMPRESSED_LIMIT_BYTES} bytes of records once decompressed"
            )));
        }
        Ok(())
    }

    fn take(&mut self, opcode: u8, body: &[u8], in_chunk: bool) -> Result<(), McapError> {
        let mut body = Body::new(body);
        match opcode {
            op::HEADER if !in_chunk => {
                if self.header_seen {
                    return Err(McapError::Damaged("a second header record".into()));
                }
                self.header_seen = true;
            }
            op::CHANNEL => {
                let id = body.u16()?;
                let _schema = body.u16()?;
                let topic = body.string()?;
                if topic.len() > TOPIC_LIMIT_BYTES {
                    return Err(McapError::TooLarge(format!(
                        "a topic of {} bytes (at most {TOPIC_LIMIT_BYTES} are read)",
                        topic.len()
                    )));
                }
                let kind = Kind::of(&topic);
                self.channels.insert(id, (topic, kind));
            }
            op::MESSAGE => {
                let channel = body.u16()?;
                let _sequence = body.u32()?;
                let log_time_ns = body.u64()?;
                let _publish_time_ns = body.u64()?;
                self.message(channel, log_time_ns, body.bytes)?;
            }
            op::ATTACHMENT if !in_chunk => self.attachment(body)?,
            op::METADATA if !in_chunk => {
                let name = body.string()?;
                let values = body.string_map()?;
                self.metadata.insert(name, values);
            }
            _ => {}
        }
        if !self.header_seen {
            return Err(McapError::Damaged(
                "its first record is not a header".into(),
            ));
        }
        Ok(())
    }

    fn attachment(&mut self, mut body: Body<'_>) -> Result<(), McapError> {
        let whole = body.bytes;
        let _log_time = body.u64()?;
        let _create_time = body.u64()?;
        let name = body.string()?;
        let _media_type = body.string()?;
        let len = body.u64()?;
        if len > ATTACHMENT_LIMIT_BYTES {
            return Err(McapError::TooLarge(format!(
                "an attachment `{}` of {len} bytes (at most {ATTACHMENT_LIMIT_BYTES} are read)",
                crate::text::clip(&name)
            )));
        }
        let data = body.bytes(len)?;
        let crc = body.u32()?;
        let covered = &whole[..whole.len() - body.bytes.len() - 4];
        if crc != 0 && crc32fast::hash(covered) != crc {
            return Err(McapError::Damaged(format!(
                "the attachment `{}` does not match its CRC",
                crate::text::clip(&name)
            )));
        }
        self.attachments.insert(name, data.to_vec());
        Ok(())
    }

    fn message(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> Result<(), McapError> {
        let (topic, kind) = self.channels.get(&channel).ok_or_else(|| {
            McapError::Damaged(format!(
                "a message on channel {channel} before that channel"
            ))
        })?;
        // Counted by channel (its topic is named once, at the end): a message costs the same whatever its topic.
        *self.channel_counts.entry(channel).or_insert(0) += 1;
        let undecodable = |reason: String| McapError::Message {
            topic: topic.clone(),
            reason,
        };
        let robot = match kind {
            Kind::RobotSample => Some(&mut self.robot),
            Kind::CompareSample => Some(&mut self.compare),
            Kind::Events | Kind::Other => None,
        };
        if let Some(robot) = robot {
            if robot.rows.len() >= SAMPLES_LIMIT {
                return Err(McapError::TooLarge(format!(
                    "more than {SAMPLES_LIMIT} samples on `{topic}`"
                )));
            }
            let row = wire::decode_row(data).map_err(|e| undecodable(e.to_string()))?;
            robot.rows.push(row);
        } else if *kind == Kind::Events {
            if self.events.len() >= EVENT_MESSAGES_LIMIT {
                return Err(McapError::TooLarge(format!(
                    "more than {EVENT_MESSAGES_LIMIT} messages on `{topic}`"
                )));
            }
            let log = wire::decode_log(data).map_err(|e| undecodable(e.to_string()))?;
            self.events.push((
                log_time_ns as f64 / 1e9,
                crate::text::clip(&log.name),
                crate::text::clip(&log.message),
            ));
        }
        Ok(())
    }

    /// The recording these records make: its scenarios and metrics from the attachments, the samples in
    /// time order, the sample rate from the metadata.
    fn finish(self) -> Result<Recording, McapError> {
        let Self {
            bytes,
            channels,
            channel_counts,
            attachments,
            metadata,
            robot,
            compare,
            mut events,
            ..
        } = self;
        let mut topic_counts = BTreeMap::new();
        for (channel, count) in channel_counts {
            if let Some((topic, _)) = channels.get(&channel) {
                *topic_counts.entry(topic.clone()).or_insert(0) += count;
            }
        }
        let attachment = |name: &'static str| {
            attachments
                .get(name)
                .ok_or(McapError::MissingAttachment(name))
        };
        let scenario_of = |name: &'static str, text: &[u8]| {
            let text = std::str::from_utf8(text).map_err(|_| {
                McapError::Damaged(format!("the attachment `{name}` is not UTF-8 text"))
            })?;
            Scenario::from_toml("recording", name, text, &[])
                .map_err(|e| McapError::Scenario(Box::new(e)))
        };
        let mut scenario = scenario_of(
            topics::SCENARIO_ATTACHMENT,
            attachment(topics::SCENARIO_ATTACHMENT)?,
        )?;
        let metrics = crate::run::MetricsFile::from_slice(attachment(topics::METRICS_ATTACHMENT)?)
            .map_err(|e| McapError::Metrics(crate::text::clip_message(&e.to_string())))?;
        scenario.slug = crate::text::clip(&metrics.run.scenario);
        let compare_scenario = attachments
            .get(topics::COMPARE_SCENARIO_ATTACHMENT)
            .map(|text| scenario_of(topics::COMPARE_SCENARIO_ATTACHMENT, text))
            .transpose()?;
        if robot.rows.is_empty() {
            return Err(McapError::NoSamples);
        }
        let compare_topic = format!("/{}/{}", topics::COMPARE_PREFIX, topics::SAMPLE);
        match (&compare_scenario, compare.rows.len()) {
            (None, n) if n > 0 => {
                return Err(McapError::Inconsistent(format!(
                    "it holds {n} samples of a second robot on `{compare_topic}` and no attachment `{}` \
                     saying what that robot was",
                    topics::COMPARE_SCENARIO_ATTACHMENT
                )));
            }
            (Some(_), 0) => {
                return Err(McapError::Inconsistent(format!(
                    "it has a second robot's scenario (`{}`) and no samples of it on `{compare_topic}`",
                    topics::COMPARE_SCENARIO_ATTACHMENT
                )));
            }
            _ => {}
        }
        let version = metadata
            .get(topics::METADATA)
            .and_then(|m| m.get("schema_version"))
            .map(|v| v.parse::<u32>().unwrap_or(u32::MAX));
        if let Some(found) = version.filter(|v| *v > super::RECORDING_SCHEMA_VERSION) {
            return Err(McapError::Newer {
                found: if found == u32::MAX {
                    "not a number".to_string()
                } else {
                    found.to_string()
                },
            });
        }
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        let sample_hz = match metadata
            .get(topics::METADATA)
            .and_then(|m| m.get("sample_hz"))
        {
            Some(text) => text
                .parse::<f64>()
                .ok()
                .filter(|hz| hz.is_finite() && *hz > 0.0)
                .ok_or_else(|| {
                    McapError::Inconsistent(format!(
                        "its metadata gives sample_hz = `{}`, not a positive number",
                        crate::text::clip(text)
                    ))
                })?,
            None => super::rate_of(&robot.rows),
        };
        let mut run = Recording {
            scenario,
            compare_scenario,
            metrics,
            robot,
            compare: (!compare.rows.is_empty()).then_some(compare),
            events,
            topics: topic_counts,
            sample_hz,
            record_bytes: bytes,
            checked: check::Checked::default(),
        };
        run.checked = check::check(&run)?;
        Ok(run)
    }
}
