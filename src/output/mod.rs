//! Writing results: what an output path names, atomic files, output directories, the CSV and PNG formats.

pub mod atomic;
pub mod csv;
pub mod dir;
pub mod error;
pub mod png;
pub mod target;

pub use error::OutputError;
