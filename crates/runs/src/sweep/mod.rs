//! Running a sweep: [`runner`] (the parallel run into a directory, resuming, shards and merging),
//! [`partial`] (the file of points done so far, which `--resume` trusts row by row) and [`heatmap`] (the
//! picture of one metric over the first two keys). The plan of a sweep is `mecanum_core::sweep`.

pub mod heatmap;
pub mod partial;
pub mod runner;
