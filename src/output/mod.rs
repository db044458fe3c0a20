//! Writing results: what an output path names, atomic files, output directories, CSV, PNG and video.

pub mod atomic;
pub mod csv;
pub mod dir;
pub mod error;
pub mod png;
pub mod target;
pub mod video;

pub use error::OutputError;
