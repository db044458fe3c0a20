//! The commands' work that draws no frames: `simulate` (CSV, metrics and MCAP recordings), `figures` (the
//! paper's panels with plotters) and `sweep` (many runs in parallel, resumed, sharded and merged, with its heat
//! map). The Python package's `simulate` and `sweep` come from here, so they link no graphics crate.

pub mod figures;
pub mod recording;
pub mod simulate;
pub mod sweep;
