//! `mecanum-mrac view` (and no command at all): the interactive viewer in a desktop window.

use super::{CompareArgs, Outcome, ScenarioArgs, parse_msaa, parse_size};
use clap::Args;
use mecanum_mrac::exit::{Diverged, UsageError};
use mecanum_mrac::native::{self, NativeOptions};
use mecanum_mrac::recording;
use mecanum_mrac::render::context::BackendChoice;
use mecanum_mrac::viewer::app::ViewerOptions;
use mecanum_mrac::viewer::features::Action;
use mecanum_mrac::viewer::state::ViewerState;
use std::path::PathBuf;

/// The latest `--start-at` accepted, s (an hour of simulated time takes under a second to reach).
const MAX_START_AT_S: f64 = 3600.0;

/// `view`'s arguments; their defaults are what a bare `mecanum-mrac` opens.
#[derive(Args, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// After --exit-after-frames frames, write what the window showed (scene and UI) to this PNG.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Run this many frames, then exit 0 (with --screenshot: for tests under Xvfb), without UI animations;
    /// prints the median frame time.
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u64).range(1..))]
    exit_after_frames: Option<u64>,
    /// Graphics backend: auto (WGPU_BACKEND, else Vulkan, then GL), vulkan or gl.
    #[arg(long, default_value = "auto")]
    backend: String,
    /// Window size WIDTHxHEIGHT in logical pixels.
    #[arg(long, default_value = "1280x800", allow_hyphen_values = true)]
    size: String,
    /// Start paused.
    #[arg(long)]
    paused: bool,
    /// Multisample anti-aliasing of the 3D scene: 1, 4, or auto (4 on a GPU, 1 on a software rasteriser such as
    /// llvmpipe, where multisampling costs a large share of the frame).
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    msaa: String,
    /// Simulate to this time (s) before the first frame, so the plots' 30 s window is already full (with --run:
    /// show the recorded moment at this time).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    start_at: f64,
    /// Open this recorded run (`run.mcap`, or `run.csv` with its `run.json` beside it) instead of -s.
    #[arg(long, value_name = "FILE")]
    run: Option<PathBuf>,
    /// Compare with this recorded run of the same scenario: it becomes the second robot.
    #[arg(long, value_name = "FILE")]
    compare_run: Option<PathBuf>,
}

/// A file's name, for messages.
fn file_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Runs `view`.
///
/// # Errors
/// Bad input, no display or adapter, a signal, a screenshot that cannot be written.
pub fn exec(args: &ViewArgs) -> Outcome {
    let scenario = args.scenario.load()?;
    let size = parse_size(&args.size)?;
    if size.0 == 0 || size.1 == 0 {
        return Err(UsageError(format!(
            "--size {}: width and height must be positive",
            args.size
        ))
        .into());
    }
    let backend = BackendChoice::parse(&args.backend)?;
    let msaa = parse_msaa(&args.msaa, true)?;
    if !(args.start_at.is_finite() && (0.0..=MAX_START_AT_S).contains(&args.start_at)) {
        return Err(UsageError(format!(
            "--start-at {}: must be between 0 and {MAX_START_AT_S} s",
            args.start_at
        ))
        .into());
    }
    if let Some(path) = &args.screenshot {
        if args.exit_after_frames.is_none() {
            return Err(UsageError(
                "--screenshot needs --exit-after-frames N (the frame to capture)".to_string(),
            )
            .into());
        }
        mecanum_mrac::output::atomic::check_target("--screenshot", path)?;
    }
    // The second robot is checked before the window opens.
    let compare = args.compare.resolve(&scenario)?.is_some();
    let mut state = ViewerState::new(scenario, !args.paused)?;
    if compare {
        state.session.compare_overrides = args.compare.settings()?;
        state.session.set_compare(true);
    }
    let recorded = args.run.is_some() || args.compare_run.is_some();
    if let Some(path) = &args.run {
        let run = recording::open(path)?;
        state.show_run(&run, &file_name(path), false)?;
    }
    if let Some(path) = &args.compare_run {
        let run = recording::open(path)?;
        state.show_run(&run, &file_name(path), true)?;
    }
    if recorded {
        state.apply(Action::ScrubTo(Some(args.start_at)));
    } else {
        state
            .run_to(args.start_at)
            .map_err(|e| Diverged(format!("--start-at {}: {e}", args.start_at)))?;
    }
    let summary = native::run(
        state,
        NativeOptions {
            viewer: ViewerOptions {
                exit_after_frames: args.exit_after_frames,
                msaa,
            },
            screenshot: args.screenshot.clone(),
            backend,
            size,
        },
    )?;
    if let (Some(median), Some(p90)) = (summary.median_frame, summary.p90_frame) {
        println!(
            "{} frames, median frame time {:.2} ms, 90th percentile {:.2} ms (scene, UI and plots; the interval \
             between successive presents)",
            summary.frames,
            median.as_secs_f64() * 1e3,
            p90.as_secs_f64() * 1e3
        );
    }
    Ok(())
}
