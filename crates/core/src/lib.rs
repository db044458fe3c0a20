//! The core of mecanum-mrac: a four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive
//! Control, as numbers. No graphics and no output files: it reads what it is given (scenario files, a
//! recording's bytes) and hands back typed values. It builds for the browser too.
//!
//! - [`scenario`]: scenario files (TOML), defaults, `--set` overrides, validation.
//! - [`sim`]: the simulation core (plant, regressor, controller, reference, RK4, stepping API).
//! - [`run`]: drives a simulation over a scenario, sampling for output; [`metrics`] summarises it.
//! - [`csv`]: a sample as the CSV row every output writes.
//! - [`sweep`]: the plan of a sweep (its keys, points, rows and manifest), without running it.
//! - [`recording`]: a run read back from a recording or a CSV ([`recording::read`], [`recording::file`]), and
//!   the check every reader runs.
//! - [`exit`]: the class of every error, which the command line maps to its exit status.
//! - [`failures`], [`input`], [`text`]: errors no one module owns, input files read with a bound, numbers and
//!   values as messages show them.

pub mod csv;
pub mod exit;
pub mod failures;
pub mod input;
pub mod json;
pub mod metrics;
pub mod recording;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod sweep;
pub mod text;

/// An error and its causes, each once (a cause whose text its parent already includes is not repeated),
/// joined by `: `: the text the command line prints after `error: `, and the page shows.
pub fn error_text(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause = Some(error);
    while let Some(e) = cause {
        let part = e.to_string();
        if !text.contains(&part) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&part);
        }
        cause = e.source();
    }
    text
}
