//! Runs as MCAP recordings, the log format Foxglove and Rerun open: frames, a 3D scene and every CSV column
//! as typed messages in Foxglove's well-known schemas, with the scenario and metrics attached, written with
//! the Foxglove SDK. docs/RECORDINGS.md lists the channels.

pub mod reader;
pub mod sample;
pub mod scene;
mod writer;

pub use crate::recorded::topics;

pub use reader::{ReadError, RecordedRobot, Recording, open};
pub use writer::{Recorder, RecordingError, Track};

/// Whether a path names a recording (`.mcap`, any case) rather than a CSV.
pub fn is_recording(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}
