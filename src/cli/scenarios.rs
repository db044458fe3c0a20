//! `mecanum-mrac scenarios`: the built-ins with their titles, or one of them as TOML.

use super::Outcome;
use clap::Args;
use mecanum_mrac::exit::UsageError;
use mecanum_mrac::output::OutputError;
use mecanum_mrac::scenario::{Scenario, builtin};
use mecanum_mrac::text::format_list;
use std::io::Write;

/// `scenarios`' arguments.
#[derive(Args, Debug)]
pub struct ScenariosArgs {
    /// Print this built-in scenario's TOML instead of the list.
    #[arg(long)]
    show: Option<String>,
}

/// A write to standard output that failed (`| head` closing it ends the run quietly with 141).
fn stdout_error(e: std::io::Error) -> OutputError {
    OutputError::io(std::path::Path::new("-"), e)
}

/// Runs `scenarios`.
///
/// # Errors
/// An unknown name, standard output closed.
pub fn exec(args: &ScenariosArgs) -> Outcome {
    if let Some(key) = &args.show {
        let Some(found) = builtin::find(key) else {
            let names: Vec<&str> = builtin::BUILTIN.iter().map(|b| b.key).collect();
            return Err(UsageError(format!(
                "--show {key}: no such built-in scenario (valid: {})",
                names.join(", ")
            ))
            .into());
        };
        let scenario = Scenario::load(key, &[])?;
        let c = &scenario.config.controller;
        let mut out = std::io::stdout().lock();
        write!(
            out,
            "{}\n# As loaded: the projection box for controller.adaptation = \"projection\" (from the robot's \
             geometry unless the file sets it)\n# theta_min = {}\n# theta_max = {}\n",
            found.toml,
            format_list(c.theta_min.as_slice()),
            format_list(c.theta_max.as_slice()),
        )
        .map_err(stdout_error)?;
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    for b in builtin::BUILTIN {
        let scenario = Scenario::load(b.key, &[])?;
        writeln!(out, "{:<14} {}", b.key, scenario.file.name).map_err(stdout_error)?;
        if let Some(description) = &scenario.file.description {
            writeln!(out, "{:<14} {}", "", description).map_err(stdout_error)?;
        }
    }
    Ok(())
}
