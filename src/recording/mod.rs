//! Runs as MCAP recordings, the log format Foxglove and Rerun open: frames, a 3D scene and every CSV column
//! as typed messages in Foxglove's well-known schemas, with the scenario and metrics attached, written with
//! the Foxglove SDK. docs/RECORDINGS.md lists the channels.

pub mod reader;
pub mod sample;
pub mod scene;
pub mod size;
mod writer;

pub use crate::recorded::topics;

pub use reader::{ReadError, RecordedRobot, Recording, open};
pub use writer::{Recorder, RecordingError, Track};

/// Whether a path names a recording (its file name ends in `.mcap`, any case, `.mcap` itself included)
/// rather than a CSV.
pub fn is_recording(path: &std::path::Path) -> bool {
    path.file_name().is_some_and(|name| {
        let name = name.as_encoded_bytes();
        name.len() >= 5 && name[name.len() - 5..].eq_ignore_ascii_case(b".mcap")
    })
}
