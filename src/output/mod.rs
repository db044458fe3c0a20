//! Writing results: what an output path names, atomic files, output directories, CSV, PNG and video.

#[cfg(not(target_arch = "wasm32"))]
pub mod atomic;
pub mod csv;
#[cfg(not(target_arch = "wasm32"))]
pub mod dir;
pub mod error;
pub mod png;
#[cfg(not(target_arch = "wasm32"))]
pub mod target;
#[cfg(not(target_arch = "wasm32"))]
pub mod video;

pub use error::OutputError;
