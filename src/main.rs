//! The `mecanum-mrac` command line: argument parsing, error context and exit codes; nothing else.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use mecanum_mrac::figures::{self, FigureInput, Series};
use mecanum_mrac::headless::RenderError;
use mecanum_mrac::interrupt::{self, Interrupted};
use mecanum_mrac::output::atomic::{self, AtomicFile};
use mecanum_mrac::output::dir::{Contents, OutputDir};
use mecanum_mrac::output::target::{self, Target};
use mecanum_mrac::output::{OutputError, csv};
use mecanum_mrac::run::{self, RunSummary, Sampling};
use mecanum_mrac::scenario::compare::Comparison;
use mecanum_mrac::scenario::{Scenario, ScenarioError, builtin};
use mecanum_mrac::sim::ParamError;
use mecanum_mrac::sim::params::{format_list, seconds};
use mecanum_mrac::sweep::plan::Plan;
use mecanum_mrac::sweep::runner::{
    RunError, SweepOptions, max_jobs, merge as sweep_merge, run_sweep,
};
use mecanum_mrac::sweep::spec::Vary;
use mecanum_mrac::viewer::window::ViewerError;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit status for input the user can correct: an option, a scenario field, or an output path of the wrong
/// kind (as clap uses for usage errors). Always found before any work.
const EXIT_INVALID_INPUT: u8 = 2;
/// Exit status when the simulation diverged (outputs up to the divergence were written).
const EXIT_DIVERGED: u8 = 3;
/// Exit status when a file-system operation failed while working (disk full, permission denied, read-only).
const EXIT_FAILURE: u8 = 1;
/// Exit status when standard output was closed by its reader (`| head`), as a shell reports SIGPIPE.
const EXIT_BROKEN_PIPE: u8 = 141;

#[derive(Parser, Debug)]
#[command(
    name = "mecanum-mrac",
    version,
    about = "A four-Mecanum-wheel robot on a slope under Model Reference Adaptive Control: simulate, plot, render.",
    long_about = None,
    after_help = concat!(
        "Scenarios are TOML files or built-in names (see `mecanum-mrac scenarios`).\n\n",
        "Exit status: 0 ok; 1 a file-system operation failed while working (disk full, permission denied, ",
        "read-only file system); 2 invalid input: an option, a scenario field, or an output path that cannot be ",
        "used (a directory for a file, a file for a directory, a directory another run holds), found before any ",
        "work, the message naming it and what is allowed; 3 the simulation diverged (what was computed up to then ",
        "is written); 130, 143, 129 interrupted by Ctrl-C, SIGTERM, SIGHUP (temporary files removed). Every ",
        "output appears whole or not at all."
    )
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario and write its time series (CSV) and metrics (JSON).
    Simulate(SimulateArgs),
    /// Draw the paper's six panels for a scenario as PNG and SVG.
    Figures(FiguresArgs),
    /// List the built-in scenarios, or print one as TOML.
    Scenarios(ScenariosArgs),
    /// Render the 3D scene as a PNG frame sequence without a window (software adapters work).
    Render(RenderArgs),
    /// Open the interactive viewer (the default when no subcommand is given).
    View(ViewArgs),
    /// Run the scenario over a grid (or random samples) of values: one row of metrics per point, a heat map.
    Sweep(SweepArgs),
    /// Merge the shards of one sweep in DIR into sweep.csv and the heat map.
    SweepMerge(SweepMergeArgs),
}

#[derive(Args, Debug)]
struct ViewArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// After --exit-after-frames frames, write what the window showed (scene and UI) to this PNG.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Run this many frames, then exit 0 (with --screenshot: for tests under Xvfb); prints the median frame time.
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
    /// Simulate to this time (s) before the first frame, so the plots' 30 s window is already full.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    start_at: f64,
}

#[derive(Args, Debug)]
struct RenderArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// Directory for frame_000000.png, … and manifest.json (created with its parents if missing; must be empty
    /// unless --overwrite; locked while the render runs). Optional with --video.
    #[arg(long, short = 'o', required_unless_present = "video")]
    out: Option<PathBuf>,
    /// Also (or only) write the frames as a video: .mp4 (H.264), .webm (VP9) or .gif, through ffmpeg.
    #[arg(long)]
    video: Option<PathBuf>,
    /// Frame size WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x720", allow_hyphen_values = true)]
    size: String,
    /// Frames per simulated second: frame k shows t = start + k/fps (at most 1,000,000 frames).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    fps: f64,
    /// Time of the first frame, s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    start: f64,
    /// Time of the last frame at most, s (default: the scenario's duration).
    #[arg(long, allow_negative_numbers = true)]
    end: Option<f64>,
    /// Camera: default, chase, top, side, or AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M.
    #[arg(long, default_value = "default", allow_hyphen_values = true)]
    camera: String,
    /// Multisample anti-aliasing: 1 or 4.
    #[arg(long, default_value = "4", allow_hyphen_values = true)]
    msaa: String,
    /// Draw the HUD (time, slope, CoG true and estimated, errors, arrow legend).
    #[arg(long)]
    hud: bool,
    /// Graphics backend: auto (WGPU_BACKEND, else Vulkan, then GL), vulkan or gl.
    #[arg(long, default_value = "auto")]
    backend: String,
    /// Write into a non-empty output directory (frames of an earlier render beyond this one's are removed).
    #[arg(long)]
    overwrite: bool,
    /// Force arrow scale, newtons per metre of arrow (27: paper-slope's largest steady force is 0.5 m).
    #[arg(long, default_value_t = f64::from(mecanum_mrac::render::scene::DEFAULT_FORCE_SCALE_N_PER_M), allow_negative_numbers = true)]
    force_scale: f64,
    /// Also draw the downhill gravity component m·g·sin α at the CoG.
    #[arg(long)]
    gravity_arrow: bool,
}

#[derive(Args, Debug)]
struct ScenarioArgs {
    /// A built-in scenario name (see `scenarios`) or a path to a TOML file.
    #[arg(long, short = 's', default_value = "paper-slope")]
    scenario: String,
    /// Override a field by its dotted path with a TOML value, e.g. `--set terrain.slope=0.2`
    /// or `--set controller.k=[100,100,100]`; repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    overrides: Vec<String>,
}

#[derive(Args, Debug, Clone, Default)]
struct CompareArgs {
    /// Also run a second robot: the scenario's `[compare]`, or adaptation off when it has none.
    #[arg(long)]
    compare: bool,
    /// Override a field of the second robot (KEY=VALUE, like --set); repeatable; implies --compare.
    #[arg(
        long = "compare-set",
        value_name = "KEY=VALUE",
        allow_hyphen_values = true
    )]
    compare_set: Vec<String>,
}

impl CompareArgs {
    /// The second robot asked for, if any.
    fn resolve(&self, scenario: &Scenario) -> Result<Option<Comparison>, ScenarioError> {
        if !self.compare && self.compare_set.is_empty() {
            return Ok(None);
        }
        scenario.comparison(&self.compare_set).map(Some)
    }
}

#[derive(Args, Debug)]
struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// The second robot's CSV (same columns); required with --compare.
    #[arg(long)]
    compare_out: Option<PathBuf>,
    /// Output CSV path (missing directories are created), or `-` for standard output.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Rows per simulated second; must divide 1/sim.dt evenly.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    sample_hz: f64,
    /// Also write the metrics (settling times, peaks, saturation, final errors and estimates) as JSON here.
    #[arg(long)]
    metrics: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct FiguresArgs {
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
fn extra_panels(words: &[String]) -> Result<figures::ExtraPanels, Failure> {
    let mut extra = figures::ExtraPanels::default();
    for word in words {
        match word.trim() {
            "rho" => extra.feasibility = true,
            "info" => extra.information = true,
            "all" => {
                extra.feasibility = true;
                extra.information = true;
            }
            other => {
                return Err(invalid(format!(
                    "--panels {other}: no such panel (valid: rho, info, all; the paper's six are always drawn)"
                )));
            }
        }
    }
    Ok(extra)
}

#[derive(Args, Debug)]
struct SweepArgs {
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

#[derive(Args, Debug)]
struct SweepMergeArgs {
    /// The directory holding every sweep.shard-I-of-N.csv and manifest.shard-I-of-N.json of one sweep.
    dir: PathBuf,
}

#[derive(Args, Debug)]
struct ScenariosArgs {
    /// Print this built-in scenario's TOML instead of the list.
    #[arg(long)]
    show: Option<String>,
}

/// An error with the exit status it deserves.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(error: E) -> Self {
        let error = error.into();
        Self {
            code: exit_code(&error),
            error,
        }
    }
}

/// One rule for every command: the first cause in the chain that knows its class decides.
fn exit_code(error: &anyhow::Error) -> u8 {
    let code = |code: i32| u8::try_from(code).unwrap_or(EXIT_FAILURE);
    for cause in error.chain() {
        if let Some(e) = cause.downcast_ref::<RenderError>() {
            return code(e.exit_code());
        }
        if let Some(e) = cause.downcast_ref::<ViewerError>() {
            return code(e.exit_code());
        }
        if let Some(e) = cause.downcast_ref::<Interrupted>() {
            return code(e.exit_code());
        }
        if let Some(e) = cause.downcast_ref::<OutputError>() {
            return if e.is_usage() {
                EXIT_INVALID_INPUT
            } else {
                EXIT_FAILURE
            };
        }
        if cause.is::<ScenarioError>() || cause.is::<ParamError>() {
            return EXIT_INVALID_INPUT;
        }
    }
    EXIT_FAILURE
}

/// The message: each cause once (see [`mecanum_mrac::error_text`]).
fn message(error: &anyhow::Error) -> String {
    mecanum_mrac::error_text(error.as_ref())
}

/// True when the error is standard output's reader going away (`simulate --out - | head`); a pipe to another
/// program (ffmpeg) breaking is an error with a message.
fn broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<OutputError>()
            .is_some_and(OutputError::is_closed_stdout)
    })
}

fn init_logging() {
    env_logger::Builder::from_env(
        env_logger::Env::default()
            // wgpu-hal logs every backend it probes and fails as an error; egui-wgpu warns that the HUD's
            // frames are sRGB, which they are by design.
            .default_filter_or(
                "warn,mecanum_mrac=info,wgpu_core=error,wgpu_hal=off,naga=error,egui_wgpu=error",
            ),
    )
    .format(|out, record| {
        let level = match record.level() {
            log::Level::Warn => "warning".to_string(),
            other => other.as_str().to_lowercase(),
        };
        writeln!(out, "{level}: {}", record.args())
    })
    .init();
}

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    let draws = matches!(
        cli.command,
        None | Some(Command::Render(_)) | Some(Command::View(_))
    );
    // SAFETY: first thing in main, before the signal thread or any other is started.
    let runtime_dir = draws
        .then(|| unsafe { mecanum_mrac::render::context::ensure_runtime_dir() })
        .transpose();
    let runtime_dir = match runtime_dir {
        Ok(dir) => dir,
        Err(e) => {
            log::warn!("cannot make a private XDG_RUNTIME_DIR: {e}");
            None
        }
    };
    if let Err(e) = interrupt::install() {
        eprintln!("error: cannot install the signal handlers: {e}");
        return ExitCode::from(EXIT_FAILURE);
    }
    let result = match cli.command {
        None => view_command(&ViewArgs {
            scenario: ScenarioArgs {
                scenario: "paper-slope".to_string(),
                overrides: Vec::new(),
            },
            compare: CompareArgs::default(),
            screenshot: None,
            exit_after_frames: None,
            backend: "auto".to_string(),
            size: "1280x800".to_string(),
            paused: false,
            msaa: "auto".to_string(),
            start_at: 0.0,
        }),
        Some(Command::Simulate(args)) => simulate(&args),
        Some(Command::Figures(args)) => figures_command(&args),
        Some(Command::Scenarios(args)) => scenarios(&args),
        Some(Command::Render(args)) => render_command(&args),
        Some(Command::View(args)) => view_command(&args),
        Some(Command::Sweep(args)) => sweep_command(&args),
        Some(Command::SweepMerge(args)) => sweep_merge_command(&args),
    };
    drop(runtime_dir);
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) if broken_pipe(&failure.error) => ExitCode::from(EXIT_BROKEN_PIPE),
        Err(failure) => {
            eprintln!("error: {}", message(&failure.error));
            ExitCode::from(failure.code)
        }
    }
}

fn load(args: &ScenarioArgs) -> Result<Scenario, Failure> {
    let scenario = Scenario::load(&args.scenario, &args.overrides)?;
    for warning in scenario.warnings() {
        log::warn!("{warning}");
    }
    Ok(scenario)
}

/// Exit 3 when either robot diverged (the first robot's divergence is named when both did): what was
/// computed up to then is written.
fn diverged(
    summary: &RunSummary,
    compared: Option<(&Comparison, &RunSummary)>,
    what: &str,
) -> Result<(), Failure> {
    let failure = |text: String| Failure {
        code: EXIT_DIVERGED,
        error: anyhow::anyhow!(text),
    };
    if let Some(d) = &summary.divergence {
        return Err(failure(format!(
            "{d}; {what} up to t = {} s were written",
            seconds(summary.metrics.end_time_s)
        )));
    }
    if let Some((c, s)) = compared
        && let Some(d) = &s.divergence
    {
        return Err(failure(format!(
            "the second robot ({}): {d}; its {what} up to t = {} s were written",
            c.label,
            seconds(s.metrics.end_time_s)
        )));
    }
    Ok(())
}

/// The sampling of the second robot, which may have its own sim.dt.
fn compare_sampling(sample_hz: f64, comparison: &Comparison) -> Result<Sampling, Failure> {
    Sampling::from_hz(sample_hz, comparison.scenario.config.dt_s).map_err(|e| {
        invalid(format!(
            "{e} (the second robot's sim.dt = {} s, set by --compare-set or the scenario's [compare])",
            comparison.scenario.config.dt_s
        ))
    })
}

fn metrics_json(
    scenario: &Scenario,
    summary: &RunSummary,
    compare: Option<(&Comparison, &RunSummary)>,
) -> Result<Vec<u8>> {
    let mut value = run::summary_json(scenario, summary);
    if let (Some((comparison, compare_summary)), Some(object)) = (compare, value.as_object_mut()) {
        let mut second = run::summary_json(&comparison.scenario, compare_summary);
        if let Some(o) = second.as_object_mut() {
            o.insert("label".into(), comparison.label.clone().into());
        }
        object.insert("compare".into(), second);
    }
    let mut bytes = serde_json::to_vec_pretty(&value).context("serializing metrics")?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Removes what killed runs left beside an output file.
fn clean_beside(target: &Target) -> Result<(), OutputError> {
    if let Target::Replace(path) = target {
        atomic::remove_stale_temporaries(&target::parent_dir(path))?;
    }
    Ok(())
}

/// Runs `scenario` writing its CSV into `file`.
fn simulate_into(
    scenario: &Scenario,
    sampling: Sampling,
    file: &mut AtomicFile,
) -> Result<RunSummary, Failure> {
    csv::write_header(file.writer()).map_err(|e| file.io_error(e))?;
    let mut rows = csv::RowWriter::new();
    let summary = run::run(scenario, sampling, |s| -> Result<(), anyhow::Error> {
        interrupt::check()?;
        rows.write(file.writer(), s).map_err(|e| file.io_error(e))?;
        Ok(())
    })?;
    Ok(summary)
}

fn simulate(args: &SimulateArgs) -> Result<(), Failure> {
    let scenario = load(&args.scenario)?;
    let sampling = Sampling::from_hz(args.sample_hz, scenario.config.dt_s)?;
    let comparison = args.compare.resolve(&scenario)?;
    let compare_sampling = comparison
        .as_ref()
        .map(|c| compare_sampling(args.sample_hz, c))
        .transpose()?;
    let compare_out = match (&comparison, &args.compare_out) {
        (Some(_), Some(path)) => Some(path),
        (Some(_), None) => {
            return Err(invalid(
                "--compare: also give --compare-out FILE for the second robot's CSV".to_string(),
            ));
        }
        (None, Some(path)) => {
            return Err(invalid(format!(
                "--compare-out {}: only with --compare or --compare-set",
                path.display()
            )));
        }
        (None, None) => None,
    };
    // Every output is checked, and no two may be the same file, before anything runs.
    let mut outputs = vec![("--out", args.out.clone())];
    outputs.extend(args.metrics.iter().map(|p| ("--metrics", p.clone())));
    outputs.extend(compare_out.map(|p| ("--compare-out", p.clone())));
    let mut targets: Vec<(&str, Target)> = Vec::new();
    for (label, path) in &outputs {
        let resolved = atomic::check_target(label, path)?;
        if let Some((first, _)) = targets
            .iter()
            .find(|(_, t)| target::same_file(t, &resolved))
        {
            return Err(OutputError::SameFile {
                first: (*first).into(),
                second: (*label).into(),
                path: path.clone(),
            }
            .into());
        }
        clean_beside(&resolved)?;
        targets.push((label, resolved));
    }
    // All outputs exist as temporary files before the run, and are renamed into place together after it.
    let mut csv_file = AtomicFile::create("--out", &args.out)?;
    let mut metrics_file = args
        .metrics
        .as_deref()
        .map(|path| AtomicFile::create("--metrics", path))
        .transpose()?;
    let mut compare_file = compare_out
        .map(|path| AtomicFile::create("--compare-out", path))
        .transpose()?;
    let summary = simulate_into(&scenario, sampling, &mut csv_file)?;
    let compared = match (&comparison, compare_file.as_mut(), compare_sampling) {
        (Some(c), Some(file), Some(sampling)) => {
            Some((c, simulate_into(&c.scenario, sampling, file)?))
        }
        _ => None,
    };
    let mut files = vec![csv_file];
    if let Some(mut file) = metrics_file.take() {
        let compare = compared.as_ref().map(|(c, s)| (*c, s));
        file.write_all(&metrics_json(&scenario, &summary, compare)?)?;
        files.push(file);
    }
    files.extend(compare_file);
    interrupt::check()?;
    atomic::commit_all(files)?;
    let compared = compared.as_ref().map(|(c, s)| (*c, s));
    diverged(&summary, compared, "samples and metrics")
}

fn collect(scenario: &Scenario, sampling: Sampling) -> Result<(Series, RunSummary), Failure> {
    let mut series = Series::default();
    let summary = run::run(scenario, sampling, |s| -> Result<(), anyhow::Error> {
        interrupt::check()?;
        series.push(s);
        Ok(())
    })?;
    Ok((series, summary))
}

fn figures_command(args: &FiguresArgs) -> Result<(), Failure> {
    let scenario = load(&args.scenario)?;
    let sampling = Sampling::from_hz(args.sample_hz, scenario.config.dt_s)?;
    let comparison = args.compare.resolve(&scenario)?;
    let extra = extra_panels(&args.panels)?;
    let compare_sampling = comparison
        .as_ref()
        .map(|c| compare_sampling(args.sample_hz, c))
        .transpose()?;
    let dir = OutputDir::claim("--out", &args.out, Contents::Any)?;
    let (mrac, summary) = collect(&scenario, sampling)?;
    let baseline = match (&comparison, compare_sampling) {
        (Some(c), Some(sampling)) => Some((c, collect(&c.scenario, sampling)?)),
        _ => None,
    };
    let png = dir.join(&format!("{}.png", scenario.slug));
    let svg = dir.join(&format!("{}.svg", scenario.slug));
    interrupt::check()?;
    figures::write_figure(
        &FigureInput {
            title: &scenario.file.name,
            mrac: &mrac,
            baseline: baseline
                .as_ref()
                .map(|(c, (series, _))| (series, c.label.as_str())),
            extra,
        },
        &png,
        &svg,
    )?;
    eprintln!("wrote {} and {}", display(&png), display(&svg));
    let compared = baseline.as_ref().map(|(c, (_, s))| (*c, s));
    diverged(&summary, compared, "figures")
}

fn sweep_failure(error: RunError) -> Failure {
    Failure {
        code: u8::try_from(error.exit_code()).unwrap_or(EXIT_FAILURE),
        error: error.into(),
    }
}

fn parse_shard(text: &str) -> Result<(u64, u64), Failure> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse::<u64>().ok()?, n.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((i, n)) if n >= 1 && i < n => Ok((i, n)),
        _ => Err(invalid(format!(
            "--shard {text}: must be I/N with whole numbers 0 ≤ I < N (for example 0/4 … 3/4)"
        ))),
    }
}

fn sweep_command(args: &SweepArgs) -> Result<(), Failure> {
    let varies = args
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| sweep_failure(e.into()))?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if let Some(jobs) = args.jobs
        && !(1..=max_jobs()).contains(&jobs)
    {
        return Err(invalid(format!(
            "--jobs {jobs}: must be between 1 and {} (4 × the cores this process may use; leave it out for one \
             per core)",
            max_jobs()
        )));
    }
    let random = args.random.map(|n| (n, args.seed));
    let plan = Plan::new(
        &args.scenario.scenario,
        &args.scenario.overrides,
        varies,
        random,
        args.yes,
    )
    .map_err(|e| sweep_failure(e.into()))?;
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} points  {per_sec}  ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let options = SweepOptions {
        plan,
        metrics: args.metric.clone(),
        out: args.out.clone(),
        jobs: args.jobs.unwrap_or(0),
        shard,
        resume: args.resume,
        skip_invalid: args.skip_invalid,
    };
    let summary = run_sweep(&options, |done, total| {
        if bar.length() != Some(total) {
            bar.set_length(total);
        }
        bar.set_position(done);
    })
    .map_err(sweep_failure)?;
    bar.finish_and_clear();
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

fn sweep_merge_command(args: &SweepMergeArgs) -> Result<(), Failure> {
    let (shards, points) = sweep_merge(&args.dir).map_err(sweep_failure)?;
    eprintln!(
        "merged {shards} shards, {points} points into {}",
        display(&args.dir.join("sweep.csv"))
    );
    Ok(())
}

fn invalid(message: String) -> Failure {
    Failure {
        code: EXIT_INVALID_INPUT,
        error: anyhow::anyhow!(message),
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), Failure> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    parsed.ok_or_else(|| {
        invalid(format!(
            "--size {text}: expected WIDTHxHEIGHT in pixels, e.g. 1280x720"
        ))
    })
}

fn render_command(args: &RenderArgs) -> Result<(), Failure> {
    use mecanum_mrac::headless::{self, RenderOptions};
    use mecanum_mrac::render::camera::CameraPreset;
    use mecanum_mrac::render::context::BackendChoice;
    use mecanum_mrac::render::scene::SceneOptions;
    let scenario = load(&args.scenario)?;
    let compare = args.compare.resolve(&scenario)?;
    let size = parse_size(&args.size)?;
    let camera = CameraPreset::parse(&args.camera)?;
    let backend = BackendChoice::parse(&args.backend)?;
    let msaa = match args.msaa.as_str() {
        "1" => 1,
        "4" => 4,
        other => return Err(ParamError::new("--msaa", other, "must be 1 or 4").into()),
    };
    // Checked as typed (f64), before the renderer's f32 could turn 1e-300 into 0 or 1e300 into inf.
    if !(FORCE_SCALE_RANGE.contains(&args.force_scale)) {
        return Err(ParamError::new(
            "--force-scale",
            args.force_scale,
            format!(
                "must be between {} and {} N per m of arrow",
                FORCE_SCALE_RANGE.start(),
                FORCE_SCALE_RANGE.end()
            ),
        )
        .into());
    }
    let options = RenderOptions {
        out_dir: args.out.clone(),
        video: args.video.clone(),
        size,
        fps: args.fps,
        start_s: args.start,
        end_s: args.end,
        camera,
        msaa,
        hud: args.hud,
        backend,
        overwrite: args.overwrite,
        scene: SceneOptions {
            force_scale_n_per_m: args.force_scale as f32,
            show_gravity: args.gravity_arrow,
            ..SceneOptions::default()
        },
        compare,
    };
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = terminal.then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let result = headless::render(&scenario, &options, |done, total| {
        if let Some(bar) = &bar {
            bar.set_length(total);
            bar.set_position(done);
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    match result {
        Ok(summary) => {
            let wrote: Vec<String> = args
                .out
                .iter()
                .chain(&args.video)
                .map(|p| display(p))
                .collect();
            eprintln!(
                "wrote {} frames to {} in {:.2} s ({:.1} frames/s) on {}",
                summary.frames,
                wrote.join(" and "),
                summary.wall_s,
                summary.frames as f64 / summary.wall_s.max(1e-9),
                summary.adapter
            );
            Ok(())
        }
        Err(e) => Err(Failure {
            code: u8::try_from(e.exit_code()).unwrap_or(EXIT_FAILURE),
            error: e.into(),
        }),
    }
}

/// `--force-scale`, N per m of arrow: from a 1 cm arrow per 10 kN … to 1 m per 0.01 N.
const FORCE_SCALE_RANGE: std::ops::RangeInclusive<f64> = 0.01..=1e6;

/// The latest `--start-at` accepted, s (an hour of simulated time takes under a second to reach).
const MAX_START_AT_S: f64 = 3600.0;

fn view_command(args: &ViewArgs) -> Result<(), Failure> {
    use mecanum_mrac::render::context::BackendChoice;
    use mecanum_mrac::viewer::state::ViewerState;
    use mecanum_mrac::viewer::window::{self, ViewerOptions};
    let scenario = load(&args.scenario)?;
    let size = parse_size(&args.size)?;
    if size.0 == 0 || size.1 == 0 {
        return Err(invalid(format!(
            "--size {}: width and height must be positive",
            args.size
        )));
    }
    let backend = BackendChoice::parse(&args.backend)?;
    let msaa = match args.msaa.as_str() {
        "auto" => None,
        "1" => Some(1),
        "4" => Some(4),
        other => {
            return Err(invalid(format!("--msaa {other}: must be 1, 4 or auto")));
        }
    };
    if !(args.start_at.is_finite() && (0.0..=MAX_START_AT_S).contains(&args.start_at)) {
        return Err(invalid(format!(
            "--start-at {}: must be between 0 and {MAX_START_AT_S} s",
            args.start_at
        )));
    }
    if let Some(path) = &args.screenshot {
        if args.exit_after_frames.is_none() {
            return Err(invalid(
                "--screenshot needs --exit-after-frames N (the frame to capture)".to_string(),
            ));
        }
        atomic::check_target("--screenshot", path)?;
    }
    // The second robot is checked before the window opens.
    let compare = args.compare.resolve(&scenario)?.is_some();
    let mut state = ViewerState::new(scenario, !args.paused)?;
    if compare {
        state.session.compare_overrides = args.compare.compare_set.clone();
        state.session.set_compare(true);
    }
    state.run_to(args.start_at).map_err(|e| Failure {
        code: EXIT_DIVERGED,
        error: anyhow::anyhow!("--start-at {}: {e}", args.start_at),
    })?;
    let summary = window::run(
        state,
        ViewerOptions {
            screenshot: args.screenshot.clone(),
            exit_after_frames: args.exit_after_frames,
            backend,
            size,
            msaa,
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

fn display(path: &Path) -> String {
    path.display().to_string()
}

fn scenarios(args: &ScenariosArgs) -> Result<(), Failure> {
    if let Some(key) = &args.show {
        let Some(found) = builtin::find(key) else {
            let names: Vec<&str> = builtin::BUILTIN.iter().map(|b| b.key).collect();
            return Err(Failure {
                code: EXIT_INVALID_INPUT,
                error: anyhow::anyhow!(
                    "--show {key}: no such built-in scenario (valid: {})",
                    names.join(", ")
                ),
            });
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
        .context("writing to standard output")?;
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    for b in builtin::BUILTIN {
        let scenario = Scenario::load(b.key, &[])?;
        writeln!(out, "{:<14} {}", b.key, scenario.file.name)
            .context("writing to standard output")?;
        if let Some(description) = &scenario.file.description {
            writeln!(out, "{:<14} {}", "", description).context("writing to standard output")?;
        }
    }
    Ok(())
}
