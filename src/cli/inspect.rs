//! `mecanum-mrac inspect`: what a recording holds (scenario, robots, samples, events, topics), read back the
//! way the viewer reads it, so that a damaged or foreign file is named before anyone opens it.

use super::Outcome;
use clap::Args;
use mecanum_mrac::output::OutputError;
use mecanum_mrac::recording;
use mecanum_mrac::text::seconds;
use std::io::Write;
use std::path::PathBuf;

/// `inspect`'s arguments.
#[derive(Args, Debug)]
pub struct InspectArgs {
    /// A recording (`.mcap`), or a CSV whose metrics JSON (same name, `.json`) lies beside it.
    path: PathBuf,
}

/// Runs `inspect`.
///
/// # Errors
/// A file that does not read back, standard output closed.
pub fn exec(args: &InspectArgs) -> Outcome {
    let run = recording::open(&args.path)?;
    let rows = &run.robot.rows;
    let (first, last) = (rows[0][0], rows[rows.len() - 1][0]);
    let mut text = format!(
        "{}\n  scenario    {} ({})\n  samples     {} from t = {} s to {} s at {} Hz\n",
        args.path.display(),
        run.scenario.slug,
        run.scenario.file.name,
        rows.len(),
        seconds(first),
        seconds(last),
        run.sample_hz,
    );
    if let Some(compare) = &run.compare {
        let label = run
            .metrics
            .pointer("/compare/label")
            .and_then(|l| l.as_str())
            .unwrap_or("second robot");
        text.push_str(&format!(
            "  compare     {label}: {} samples\n",
            compare.rows.len()
        ));
    }
    let completed = run.metrics.get("completed").and_then(|c| c.as_bool());
    text.push_str(&format!(
        "  completed   {}\n",
        match completed {
            Some(true) => "yes",
            Some(false) => "no (diverged)",
            None => "not said",
        }
    ));
    for (t_s, robot, message) in &run.events {
        text.push_str(&format!(
            "  event       t = {} s  {robot}: {message}\n",
            seconds(*t_s)
        ));
    }
    for (topic, count) in &run.topics {
        text.push_str(&format!("  topic       {topic:<20} {count} messages\n"));
    }
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(|e| OutputError::io(std::path::Path::new("-"), e))?;
    Ok(())
}
