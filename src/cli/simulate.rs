//! `mecanum-mrac simulate`: a scenario's time series (CSV) and metrics (JSON), and its second robot's.

use super::{CompareArgs, Outcome, ScenarioArgs};
use clap::Args;
use mecanum_mrac::exit::{Diverged, UsageError};
use mecanum_mrac::run::RunOutcome;
use mecanum_mrac::simulate::{SimulateOptions, is_recording, simulate};
use mecanum_mrac::text::seconds;
use std::path::PathBuf;

/// `simulate`'s arguments.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// The second robot's CSV (same columns); required with --compare unless --out is a recording.
    #[arg(long)]
    compare_out: Option<PathBuf>,
    /// Output path (missing directories are created): a CSV, `-` for standard output, or a `.mcap` recording
    /// (Foxglove and Rerun open it; it holds both robots with --compare).
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Rows per simulated second; must divide 1/sim.dt evenly.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    sample_hz: f64,
    /// Also write the metrics (settling times, peaks, saturation, final errors and estimates) as JSON here.
    #[arg(long)]
    metrics: Option<PathBuf>,
}

/// Exit 3 when either robot diverged (the first robot's divergence is named when both did): what was
/// computed up to then is written.
pub fn diverged<M>(
    robot: &RunOutcome<M>,
    compare: Option<(&str, &RunOutcome<M>)>,
    what: &str,
) -> Result<(), Diverged> {
    if let Some(d) = &robot.divergence {
        return Err(Diverged(format!(
            "{d}; {what} up to t = {} s were written",
            seconds(robot.end_time_s)
        )));
    }
    if let Some((label, s)) = compare
        && let Some(d) = &s.divergence
    {
        return Err(Diverged(format!(
            "the second robot ({label}): {d}; its {what} up to t = {} s were written",
            seconds(s.end_time_s)
        )));
    }
    Ok(())
}

/// Runs `simulate`.
///
/// # Errors
/// Bad input, a file error, a signal, a divergence.
pub fn exec(args: &SimulateArgs) -> Outcome {
    let scenario = args.scenario.load()?;
    let comparison = args.compare.resolve(&scenario)?;
    let recording = is_recording(&args.out);
    let compare = match (comparison, &args.compare_out) {
        (Some(_), Some(path)) if recording => {
            return Err(UsageError(format!(
                "--compare-out {}: the second robot is recorded in --out {} itself; leave --compare-out out",
                path.display(),
                args.out.display()
            ))
            .into());
        }
        // A recording holds both robots; the path is not used.
        (Some(c), None) if recording => Some((c, args.out.clone())),
        (Some(c), Some(path)) => Some((c, path.clone())),
        (Some(_), None) => {
            return Err(UsageError(
                "--compare: also give --compare-out FILE for the second robot's CSV".to_string(),
            )
            .into());
        }
        (None, Some(path)) => {
            return Err(UsageError(format!(
                "--compare-out {}: only with --compare or --compare-set",
                path.display()
            ))
            .into());
        }
        (None, None) => None,
    };
    let summary = simulate(
        &scenario,
        &SimulateOptions {
            out: args.out.clone(),
            metrics: args.metrics.clone(),
            compare,
            sample_hz: args.sample_hz,
        },
    )?;
    let compare = summary.compare.as_ref().map(|(l, s)| (l.as_str(), s));
    let written = if args.metrics.is_some() {
        "samples and metrics"
    } else {
        "samples"
    };
    diverged(&summary.robot, compare, written)?;
    Ok(())
}
