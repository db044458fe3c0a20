//! `mecanum-mrac figures`: the paper's six panels (and ρ, λ_min) as PNG and SVG.

use super::{CompareArgs, Outcome, ScenarioArgs, display};
use clap::Args;
use mecanum_mrac::exit::UsageError;
use mecanum_mrac::figures::{ExtraPanels, FiguresOptions, run_figures};
use std::path::PathBuf;

/// `figures`' arguments.
#[derive(Args, Debug)]
pub struct FiguresArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Directory to write `<scenario>.png` and `<scenario>.svg` into (created with its parents if missing).
    #[arg(long, short = 'o')]
    out: PathBuf,
    #[command(flatten)]
    compare: CompareArgs,
    /// Samples per simulated second in the plots; must divide 1/sim.dt evenly.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    sample_hz: f64,
    /// Panels beyond the paper's six, comma-separated: `rho` (feasibility ρ with the line ρ = 1), `info`
    /// (λ_min of the information window), or `all`.
    #[arg(long, value_delimiter = ',')]
    panels: Vec<String>,
}

/// The extra panels `--panels` names.
fn extra_panels(words: &[String]) -> Result<ExtraPanels, UsageError> {
    let mut extra = ExtraPanels::default();
    for word in words {
        match word.trim() {
            "rho" => extra.feasibility = true,
            "info" => extra.information = true,
            "all" => {
                extra.feasibility = true;
                extra.information = true;
            }
            other => {
                return Err(UsageError(format!(
                    "--panels {other}: no such panel (valid: rho, info, all; the paper's six are always drawn)"
                )));
            }
        }
    }
    Ok(extra)
}

/// Runs `figures`.
///
/// # Errors
/// Bad input, a file error, a signal, a divergence.
pub fn exec(args: &FiguresArgs) -> Outcome {
    let scenario = args.scenario.load()?;
    let compare = args.compare.resolve(&scenario)?;
    let extra = extra_panels(&args.panels)?;
    let summary = run_figures(
        &scenario,
        &FiguresOptions {
            out: args.out.clone(),
            compare,
            sample_hz: args.sample_hz,
            extra,
        },
    )?;
    eprintln!(
        "wrote {} and {}",
        display(&summary.png),
        display(&summary.svg)
    );
    let compare = summary.compare.as_ref().map(|(l, s)| (l.as_str(), s));
    super::simulate::diverged(&summary.robot, compare, "figures")?;
    Ok(())
}
