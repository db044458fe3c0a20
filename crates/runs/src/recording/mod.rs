//! Runs written as MCAP recordings, the log format Foxglove and Rerun open: frames, a 3D scene and every CSV
//! column as typed messages in Foxglove's well-known schemas, with the scenario and metrics attached, written
//! with the Foxglove SDK. docs/RECORDINGS.md lists the channels; reading them back is `mecanum_core::recording`.

pub mod sample;
pub mod scene;
pub mod size;
pub mod write;

pub use mecanum_core::recording::{is_recording, topics};
pub use write::{Recorder, RecordingError, Track};
