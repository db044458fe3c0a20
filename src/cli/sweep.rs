//! `mecanum-mrac sweep`: many runs over a grid (or random samples) of values, in parallel or as one shard.

use super::{Outcome, ScenarioArgs, display};
use clap::Args;
use mecanum_mrac::exit::UsageError;
use mecanum_mrac::sweep::plan::Plan;
use mecanum_mrac::sweep::runner::{SweepOptions, max_jobs, run_sweep};
use mecanum_mrac::sweep::spec::Vary;
use std::path::PathBuf;

/// `sweep`'s arguments.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// KEY=SPEC with SPEC lin:START:STOP:COUNT, log:START:STOP:COUNT or list:V1,V2,... (TOML values); KEY may
    /// be `controller.k[0]` or `controller.k[*]`. Several form the full grid, the first outermost.
    #[arg(long, value_name = "KEY=SPEC", allow_hyphen_values = true)]
    vary: Vec<String>,
    /// The metric of the heat map (a column of sweep.csv, e.g. `settle_time_s.y_5cm`, the default); repeatable.
    #[arg(long)]
    metric: Vec<String>,
    /// Directory for sweep.csv, manifest.json and heatmap.png/.svg (created if missing).
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// I/N: compute only the points with index ≡ I (mod N), 0 ≤ I < N, into sweep.shard-I-of-N.csv.
    #[arg(long)]
    shard: Option<String>,
    /// Sample N points uniformly (log-uniformly for log:) in the --vary ranges instead of the grid.
    #[arg(long)]
    random: Option<u64>,
    /// Seed of --random.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Continue an interrupted sweep: points already in the partial file are not recomputed.
    #[arg(long)]
    resume: bool,
    /// Write a point that is not a valid scenario as a row with its reason, instead of refusing the sweep.
    #[arg(long)]
    skip_invalid: bool,
    /// Allow more than 1,000,000 points.
    #[arg(long)]
    yes: bool,
}

fn parse_shard(text: &str) -> Result<(u64, u64), UsageError> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse::<u64>().ok()?, n.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((i, n)) if n >= 1 && i < n => Ok((i, n)),
        _ => Err(UsageError(format!(
            "--shard {text}: must be I/N with whole numbers 0 ≤ I < N (for example 0/4 … 3/4)"
        ))),
    }
}

/// Runs `sweep`.
///
/// # Errors
/// Bad input (before any point is computed), a file error, a signal (the points done are kept).
pub fn exec(args: &SweepArgs) -> Outcome {
    let varies = args
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if let Some(jobs) = args.jobs
        && !(1..=max_jobs()).contains(&jobs)
    {
        return Err(UsageError(format!(
            "--jobs {jobs}: must be between 1 and {} (4 × the cores this process may use; leave it out for one \
             per core)",
            max_jobs()
        ))
        .into());
    }
    let random = args.random.map(|n| (n, args.seed));
    let plan = Plan::new(
        &args.scenario.scenario,
        &args.scenario.overrides,
        varies,
        random,
        args.yes,
    )?;
    let bar = super::progress_bar("points", 30);
    let options = SweepOptions {
        plan,
        metrics: args.metric.clone(),
        out: args.out.clone(),
        jobs: args.jobs.unwrap_or(0),
        shard,
        resume: args.resume,
        skip_invalid: args.skip_invalid,
    };
    let result = run_sweep(&options, |done, total| {
        if let Some(bar) = &bar {
            if bar.length() != Some(total) {
                bar.set_length(total);
            }
            bar.set_position(done);
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let summary = result?;
    let rate = summary.computed as f64 / summary.wall_s.max(1e-9);
    eprintln!(
        "swept {} points ({} computed, {} resumed) in {:.2} s ({rate:.1} points/s) into {}",
        summary.computed + summary.resumed,
        summary.computed,
        summary.resumed,
        summary.wall_s,
        display(&summary.table)
    );
    Ok(())
}
