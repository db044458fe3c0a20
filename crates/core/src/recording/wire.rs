//! The two message kinds a reader decodes, from their Protobuf bytes: a sample (`robotsample.RobotSample`,
//! the CSV row under tags 1..32 in the header's order) and an event (`foxglove.Log`, its name and text).

use crate::csv;
use prost::bytes::Buf;

/// The CSV row a `robotsample.RobotSample` message holds, read with prost's wire-format functions (those
/// prost's own derive expands to); a missing field is 0, as in proto3, and unknown fields are skipped.
///
/// # Errors
/// A message cut short or not Protobuf.
pub fn decode_row(mut buf: impl Buf) -> Result<[f64; csv::COLUMNS], prost::DecodeError> {
    use prost::encoding::{DecodeContext, decode_key, double, skip_field};
    let mut values = [0.0_f64; csv::COLUMNS];
    while buf.has_remaining() {
        let (tag, wire_type) = decode_key(&mut buf)?;
        match usize::try_from(tag)
            .ok()
            .and_then(|t| values.get_mut(t.wrapping_sub(1)))
        {
            Some(value) => double::merge(wire_type, value, &mut buf, DecodeContext::default())?,
            None => skip_field(wire_type, tag, &mut buf, DecodeContext::default())?,
        }
    }
    Ok(values)
}

/// The fields of a `foxglove.Log` a reader keeps (the schema's tags 3 and 4; the others are skipped).
#[derive(Clone, PartialEq, prost::Message)]
pub struct LogEntry {
    /// The text.
    #[prost(string, tag = "3")]
    pub message: String,
    /// Who logged it (the robot's label).
    #[prost(string, tag = "4")]
    pub name: String,
}

/// A `foxglove.Log` message's name and text.
///
/// # Errors
/// A message cut short or not Protobuf.
pub fn decode_log(bytes: &[u8]) -> Result<LogEntry, prost::DecodeError> {
    <LogEntry as prost::Message>::decode(bytes)
}
