//! `mecanum-mrac inspect`: what a recording holds (scenario, robots, samples, events, topics), read back and
//! checked the way the viewer reads it (the same `recording::open`, which simulates its scenario again), so
//! that a file the viewer refuses is refused here too, naming why.

use super::Outcome;
use clap::Args;
use mecanum_mrac::output::OutputError;
use mecanum_mrac::recording;
use mecanum_mrac::text::{clip, number, seconds};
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
    // What the file says is printed with its control characters escaped: a label cannot forge a line or
    // drive the terminal.
    let shown = |text: &str| printable(&clip(text));
    let mut text = format!(
        "{}\n  scenario    {} ({})\n  samples     {} from t = {} s to {} s at {} Hz, each equal to its scenario \
         simulated here\n",
        args.path.display(),
        shown(&run.scenario.slug),
        shown(&run.scenario.file.name),
        rows.len(),
        seconds(first),
        seconds(last),
        number(run.sample_hz),
    );
    if let Some(compare) = &run.compare {
        let label = run.metrics.compare_label().unwrap_or("second robot");
        text.push_str(&format!(
            "  compare     {}: {} samples\n",
            shown(label),
            compare.rows.len()
        ));
    }
    text.push_str(&format!(
        "  completed   {}\n",
        if run.checked.completed {
            "yes".to_string()
        } else {
            format!(
                "no (the samples end at t = {} s)",
                seconds(run.checked.end_s)
            )
        }
    ));
    for (t_s, robot, message) in &run.events {
        text.push_str(&format!(
            "  event       t = {} s  {}: {}\n",
            seconds(*t_s),
            shown(robot),
            shown(message)
        ));
    }
    for (topic, count) in &run.topics {
        text.push_str(&format!(
            "  topic       {:<20} {count} messages\n",
            shown(topic)
        ));
    }
    if run.record_bytes > 0 {
        text.push_str(&format!(
            "  records     {} bytes once decompressed\n",
            run.record_bytes
        ));
    }
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(|e| OutputError::io(std::path::Path::new("-"), e))?;
    Ok(())
}

/// `text` with every control character (line breaks, escape sequences, …) written as an escape (`\n`,
/// `\u{1b}`).
fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}
