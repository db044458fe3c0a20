//! Writing results: what an output path names, atomic files, locked outputs and directories, PNG and video (the
//! CSV row's format is `mecanum_core::csv`).

#[cfg(not(target_arch = "wasm32"))]
pub mod atomic;
#[cfg(not(target_arch = "wasm32"))]
pub mod dir;
pub mod error;
#[cfg(not(target_arch = "wasm32"))]
pub mod lock;
pub mod png;
#[cfg(not(target_arch = "wasm32"))]
mod registry;
#[cfg(not(target_arch = "wasm32"))]
pub mod target;
#[cfg(not(target_arch = "wasm32"))]
pub mod video;

pub use error::OutputError;
