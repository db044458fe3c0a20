//! Writing results: atomic files, the CSV time series, the metrics JSON.

pub mod atomic;
pub mod csv;
