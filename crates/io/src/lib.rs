//! What a desktop run writes and how it ends: output files that appear whole or not at all, held by one run
//! ([`output`]), PNG and video, and Ctrl-C, SIGTERM and SIGHUP ending a run cleanly ([`interrupt`]).

#[cfg(not(target_arch = "wasm32"))]
pub mod interrupt;
pub mod output;
