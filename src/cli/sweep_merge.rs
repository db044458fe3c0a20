//! `mecanum-mrac sweep-merge DIR`: the shards of one sweep into its table, manifest and heat map.

use super::{Outcome, display};
use clap::Args;
use std::path::PathBuf;

/// `sweep-merge`'s arguments.
#[derive(Args, Debug)]
pub struct SweepMergeArgs {
    /// The directory holding every sweep.shard-I-of-N.csv and manifest.shard-I-of-N.json of one sweep.
    dir: PathBuf,
}

/// Runs `sweep-merge`.
///
/// # Errors
/// A missing directory or shard, a shard that cannot be trusted, a file error.
pub fn exec(args: &SweepMergeArgs) -> Outcome {
    let (shards, points) = mecanum_mrac::sweep::runner::merge(&args.dir)?;
    eprintln!(
        "merged {shards} shards, {points} points into {}",
        display(&args.dir.join("sweep.csv"))
    );
    Ok(())
}
