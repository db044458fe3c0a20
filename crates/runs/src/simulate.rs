//! `simulate`'s work: the outputs checked and planned before anything runs (none may be the same file, each
//! must be able to take a file), both robots run into temporary files, the metrics JSON, and every output
//! renamed into place together.

use crate::recording::scene::{self as recorded, RobotFrames};
use crate::recording::{Recorder, RecordingError, size, topics};
use mecanum_core::csv;
use mecanum_core::failures::UsageError;
use mecanum_core::metrics::MetricsAccumulator;
use mecanum_core::recording::limits::{SAMPLES_LIMIT, STEPS_LIMIT, WRITE_LIMIT_BYTES};
use mecanum_core::run::{self, NoMetrics, RunOutcome, RunSummary, Sampling, StepMetrics};
use mecanum_core::scenario::Scenario;
use mecanum_core::scenario::compare::Comparison;
use mecanum_core::sim::ParamError;
use mecanum_io::interrupt::{self, Interrupted};
use mecanum_io::output::OutputError;
use mecanum_io::output::atomic::{self, AtomicFile};
use mecanum_io::output::lock::OutputLocks;
use mecanum_io::output::target::{self, Target};
use mecanum_scene::scene::{DEFAULT_FORCE_SCALE_N_PER_M, SceneOptions};
use mecanum_scene::world::{Horizon, World};
use std::path::{Path, PathBuf};

/// Where `simulate` writes and how it samples.
#[derive(Debug, Clone)]
pub struct SimulateOptions {
    /// The CSV (`-` for standard output).
    pub out: PathBuf,
    /// The metrics JSON, if asked for.
    pub metrics: Option<PathBuf>,
    /// The second robot and its CSV, if asked for.
    pub compare: Option<(Comparison, PathBuf)>,
    /// Rows per simulated second.
    pub sample_hz: f64,
}

/// What a finished `simulate` ran (its metrics went into `--metrics` or the recording).
#[derive(Debug, Clone)]
pub struct SimulateSummary {
    /// The first robot's run.
    pub robot: RunOutcome<()>,
    /// The second robot's, with its label.
    pub compare: Option<(String, RunOutcome<()>)>,
}

/// Why `simulate` stopped.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// `--sample-hz` or another parameter.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A combination of options that cannot work.
    #[error(transparent)]
    Usage(#[from] UsageError),
    /// An output that cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A signal.
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The metrics could not be serialised.
    #[error("serialising the metrics failed")]
    Json(#[source] serde_json::Error),
    /// The recording's writer failed.
    #[error(transparent)]
    Recording(#[from] RecordingError),
    /// The scenario could not be written back as TOML (not expected).
    #[error("writing the scenario as TOML failed")]
    Toml(#[source] toml::ser::Error),
}

impl mecanum_core::exit::Classify for SimulateError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        use mecanum_core::exit::ExitClass;
        match self {
            Self::Param(_) | Self::Usage(_) => ExitClass::Invalid,
            Self::Output(o) => o.exit_class(),
            Self::Interrupted(i) => i.exit_class(),
            Self::Json(_) | Self::Recording(_) | Self::Toml(_) => ExitClass::Failure,
        }
    }
}

pub use mecanum_core::recording::is_recording;

/// The sampling of the second robot, which may have its own sim.dt.
///
/// # Errors
/// [`UsageError`] naming `--sample-hz` and the second robot's step.
pub fn compare_sampling(sample_hz: f64, comparison: &Comparison) -> Result<Sampling, UsageError> {
    Sampling::from_hz(sample_hz, comparison.scenario.config.dt_s).map_err(|e| {
        UsageError(format!(
            "{e} (the second robot's sim.dt = {} s, set by --compare-set or the scenario's [compare])",
            comparison.scenario.config.dt_s
        ))
    })
}

/// The metrics JSON of a run (and its second robot's), as `simulate --metrics` writes it.
///
/// # Errors
/// Serialisation (not expected).
pub fn metrics_json(
    scenario: &Scenario,
    summary: &RunSummary,
    compare: Option<(&Comparison, &RunSummary)>,
) -> Result<Vec<u8>, serde_json::Error> {
    run::MetricsFile {
        schema_version: run::METRICS_SCHEMA_VERSION,
        run: run::RunReport::new(scenario, summary),
        compare: compare.map(|(comparison, compare_summary)| {
            Box::new(run::CompareReport {
                run: run::RunReport::new(&comparison.scenario, compare_summary),
                label: comparison.label.clone(),
            })
        }),
    }
    .to_bytes()
}

/// Removes what killed runs left beside an output file.
fn clean_beside(target: &Target) -> Result<(), OutputError> {
    if let Target::Replace(path) = target {
        atomic::remove_stale_temporaries(&target::parent_dir(path))?;
    }
    Ok(())
}

/// Checks every output before anything runs: each can take a file, no two are the same file, and no other
/// process is writing one of them (they are held until the returned locks are dropped, after the commit).
fn check_outputs(outputs: &[(&str, &Path)]) -> Result<OutputLocks, OutputError> {
    let mut targets: Vec<(&str, Target)> = Vec::new();
    for (label, path) in outputs {
        let resolved = atomic::check_target(label, path)?;
        if let Some((first, _)) = targets
            .iter()
            .find(|(_, t)| target::same_file(t, &resolved))
        {
            return Err(OutputError::SameFile {
                first: (*first).into(),
                second: (*label).into(),
                path: path.to_path_buf(),
            });
        }
        targets.push((label, resolved));
    }
    let locks = OutputLocks::take(outputs)?;
    for (_, target) in &targets {
        clean_beside(target)?;
    }
    Ok(locks)
}

/// Rows handed to the CSV thread at a time.
const ROW_BATCH: usize = 256;

/// Why the simulating side of [`simulate_into`] stopped early.
enum Stop {
    /// An error of its own.
    Failed(SimulateError),
    /// The CSV thread has stopped (its error is the one to report).
    WriterGone,
}

impl From<ParamError> for Stop {
    fn from(e: ParamError) -> Self {
        Self::Failed(e.into())
    }
}

/// Runs `scenario` writing its CSV into `file`. The rows are formatted and written on a second thread while
/// the simulation goes on, in batches through a bounded channel, so that neither waits for the other.
/// `M`: the metrics at every step, or none when no output reads them.
fn simulate_into<M: StepMetrics>(
    scenario: &Scenario,
    sampling: Sampling,
    file: &mut AtomicFile,
) -> Result<RunOutcome<M::Output>, SimulateError> {
    csv::write_header(file.writer()).map_err(|e| file.io_error(e))?;
    std::thread::scope(|scope| {
        let (batches, received) = std::sync::mpsc::sync_channel::<Vec<[f64; csv::COLUMNS]>>(4);
        let writer = scope.spawn(move || -> Result<(), OutputError> {
            let mut rows = csv::RowWriter::new();
            for batch in received {
                for values in &batch {
                    rows.write_values(file.writer(), values)
                        .map_err(|e| file.io_error(e))?;
                }
            }
            Ok(())
        });
        let mut batch = Vec::with_capacity(ROW_BATCH);
        let mut summary = run::run_with::<M, Stop>(scenario, sampling, |s| {
            interrupt::check().map_err(|e| Stop::Failed(e.into()))?;
            batch.push(csv::row_values(s));
            if batch.len() == ROW_BATCH {
                let full = std::mem::replace(&mut batch, Vec::with_capacity(ROW_BATCH));
                batches.send(full).map_err(|_| Stop::WriterGone)?;
            }
            Ok(())
        });
        if summary.is_ok() && !batch.is_empty() && batches.send(batch).is_err() {
            summary = Err(Stop::WriterGone);
        }
        drop(batches);
        let written = match writer.join() {
            Ok(written) => written,
            Err(panic) => std::panic::resume_unwind(panic),
        };
        match (summary, written) {
            (_, Err(e)) => Err(e.into()),
            (Ok(summary), Ok(())) => Ok(summary),
            (Err(Stop::Failed(e)), Ok(())) => Err(e),
            // The writer ended without an error only after every batch was sent.
            (Err(Stop::WriterGone), Ok(())) => Err(OutputError::io(
                Path::new("--out"),
                std::io::Error::other("the CSV writer stopped"),
            )
            .into()),
        }
    })
}

/// Runs `scenario` (and its second robot) into the outputs of `options`, all of them put in place together
/// at the end. A robot that diverges is reported in the summary, with what was computed up to then written.
///
/// # Errors
/// A bad `--sample-hz`, outputs that cannot be written or that name one file twice (before any work), a
/// file error while working, a signal.
pub fn simulate(
    scenario: &Scenario,
    options: &SimulateOptions,
) -> Result<SimulateSummary, SimulateError> {
    let sampling = Sampling::from_hz(options.sample_hz, scenario.config.dt_s)?;
    let compare_sampling = options
        .compare
        .as_ref()
        .map(|(c, _)| compare_sampling(options.sample_hz, c))
        .transpose()?;
    let mut outputs: Vec<(&str, &Path)> = vec![("--out", &options.out)];
    outputs.extend(options.metrics.iter().map(|p| ("--metrics", p.as_path())));
    // A recording holds the second robot itself.
    let recording = is_recording(&options.out);
    outputs.extend(
        options
            .compare
            .iter()
            .filter(|_| !recording)
            .map(|(_, p)| ("--compare-out", p.as_path())),
    );
    if recording {
        check_recording_size(scenario, options, sampling, compare_sampling)?;
    }
    let _held = check_outputs(&outputs)?;
    if recording {
        return simulate_recording(scenario, options, sampling, compare_sampling);
    }
    // All outputs exist as temporary files before the run, and are renamed into place together after it.
    let mut csv_file = AtomicFile::create("--out", &options.out)?;
    let mut metrics_file = options
        .metrics
        .as_deref()
        .map(|path| AtomicFile::create("--metrics", path))
        .transpose()?;
    let mut compare_file = options
        .compare
        .as_ref()
        .map(|(_, path)| AtomicFile::create("--compare-out", path))
        .transpose()?;
    let (robot, compared) = match metrics_file.as_mut() {
        // Metrics at every step only when `--metrics` reads them.
        Some(file) => {
            let robot = simulate_into::<MetricsAccumulator>(scenario, sampling, &mut csv_file)?;
            let compared = simulate_compare::<MetricsAccumulator>(
                options,
                compare_file.as_mut(),
                compare_sampling,
            )?;
            let compare = compared.as_ref().map(|(c, s)| (*c, s));
            file.write_all(&metrics_json(scenario, &robot, compare).map_err(SimulateError::Json)?)?;
            (
                robot.without_metrics(),
                compared.map(|(c, s)| (c, s.without_metrics())),
            )
        }
        None => (
            simulate_into::<NoMetrics>(scenario, sampling, &mut csv_file)?,
            simulate_compare::<NoMetrics>(options, compare_file.as_mut(), compare_sampling)?,
        ),
    };
    let mut files = vec![csv_file];
    files.extend(metrics_file);
    files.extend(compare_file);
    interrupt::check()?;
    atomic::commit_all(files)?;
    Ok(SimulateSummary {
        robot,
        compare: compared.map(|(c, s)| (c.label.clone(), s)),
    })
}

/// Refuses a recording that its readers would not open (more bytes of records than
/// [`WRITE_LIMIT_BYTES`], predicted before the run), naming how long a run at this rate may be.
fn check_recording_size(
    scenario: &Scenario,
    options: &SimulateOptions,
    sampling: Sampling,
    compare_sampling: Option<Sampling>,
) -> Result<(), SimulateError> {
    let compare = options
        .compare
        .as_ref()
        .zip(compare_sampling)
        .map(|((c, _), s)| (&*c.scenario, s));
    // Every reader simulates a recording's scenario again: its steps are bounded too.
    for (label, s) in
        std::iter::once(("", scenario)).chain(compare.map(|(c, _)| ("the second robot's ", c)))
    {
        if s.steps > STEPS_LIMIT {
            return Err(UsageError(format!(
                "--out {}: {label}sim.duration = {} s takes {} steps of {} s; a recording may take at most \
                 {STEPS_LIMIT} (every reader simulates them again): shorten the run, or write a CSV",
                options.out.display(),
                mecanum_core::text::number(s.duration_s),
                s.steps,
                mecanum_core::text::number(s.config.dt_s),
            ))
            .into());
        }
    }
    let predicted = size::predicted_bytes(scenario, sampling, compare)?;
    let samples = scenario.steps / sampling.steps_per_sample + 1;
    log::debug!(
        "a recording of {samples} samples a robot, predicted to hold up to {predicted} bytes of records"
    );
    if predicted <= WRITE_LIMIT_BYTES && samples <= SAMPLES_LIMIT as u64 {
        return Ok(());
    }
    let mib = |b: u64| b.div_ceil(1 << 20);
    let within =
        (WRITE_LIMIT_BYTES as f64 / predicted as f64).min(SAMPLES_LIMIT as f64 / samples as f64);
    let robots = if compare.is_some() {
        "each of 2 robots"
    } else {
        "1 robot"
    };
    Err(UsageError(format!(
        "--out {}: a recording of this run would hold up to {} MiB of records ({samples} samples of {robots} \
         at {} Hz over {} s), more than the {} MiB (and {SAMPLES_LIMIT} samples a robot) that every reader of \
         a recording opens; set sim.duration to at most about {} s at this rate, or lower --sample-hz",
        options.out.display(),
        mib(predicted),
        mecanum_core::text::number(options.sample_hz),
        mecanum_core::text::number(scenario.duration_s),
        mib(WRITE_LIMIT_BYTES),
        (scenario.duration_s * within * 0.99).floor(),
    ))
    .into())
}

/// The second robot and its run.
type Compared<'a, O> = Option<(&'a Comparison, RunOutcome<O>)>;

/// The second robot into its CSV, if there is one.
fn simulate_compare<'a, M: StepMetrics>(
    options: &'a SimulateOptions,
    file: Option<&mut AtomicFile>,
    sampling: Option<Sampling>,
) -> Result<Compared<'a, M::Output>, SimulateError> {
    match (&options.compare, file, sampling) {
        (Some((c, _)), Some(file), Some(sampling)) => {
            Ok(Some((c, simulate_into::<M>(&c.scenario, sampling, file)?)))
        }
        _ => Ok(None),
    }
}

/// A recording's write error as the output error of its file (exit 1, naming `--out`), or the writer's own.
fn recording_failed(file: &AtomicFile, e: RecordingError) -> SimulateError {
    match e {
        RecordingError::Io(io) => file.io_error(io).into(),
        other => other.into(),
    }
}

/// One robot being recorded: its run and its channels.
struct Recorded {
    runner: run::Runner,
    track: crate::recording::Track,
    frames: RobotFrames,
    done: bool,
}

impl Recorded {
    fn new(
        recorder: &Recorder,
        frames: RobotFrames,
        scenario: &Scenario,
        sampling: Sampling,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            runner: run::Runner::new(scenario, sampling)?,
            track: recorder.track(frames, f64::from(DEFAULT_FORCE_SCALE_N_PER_M)),
            frames,
            done: false,
        })
    }

    /// Records its next sample; false once it has none left.
    fn advance(&mut self) -> bool {
        if self.done {
            return false;
        }
        match self.runner.next_sample() {
            Some(s) => self.track.sample(self.runner.simulation(), &s),
            None => self.done = true,
        }
        !self.done
    }

    /// Ends its channels; a divergence is logged at the last finite state.
    fn finish(mut self, recorder: &Recorder) -> RunSummary {
        self.track.finish();
        let summary = self.runner.finish();
        if let Some(d) = &summary.divergence {
            recorder.log(
                summary.end_time_s,
                foxglove::schemas::log::Level::Error,
                self.frames.prefix,
                d.to_string(),
            );
        }
        summary
    }
}

/// `simulate --out run.mcap`: both robots into one recording, with the scenarios and metrics attached; the
/// recording (and `--metrics`, if asked for) are put in place together at the end.
fn simulate_recording(
    scenario: &Scenario,
    options: &SimulateOptions,
    sampling: Sampling,
    compare_sampling: Option<Sampling>,
) -> Result<SimulateSummary, SimulateError> {
    let recording_file = AtomicFile::create("--out", &options.out)?;
    let mut metrics_file = options
        .metrics
        .as_deref()
        .map(|path| AtomicFile::create("--metrics", path))
        .transpose()?;
    let recorder = Recorder::new(recording_file.file_handle()?)
        .map_err(|e| recording_failed(&recording_file, e))?;
    let world = World::new(scenario, SceneOptions::default(), Horizon::Scenario);
    let (path, extent) = world.whole_path();
    recorder.static_scene(&recorded::static_scene(
        &scenario.config.plant,
        extent,
        &path,
    ));
    // Both robots sample at the same rate: taking a sample of each in turn writes the messages in time order.
    let mut first = Recorded::new(&recorder, recorded::ROBOT, scenario, sampling)?;
    let mut second = match (&options.compare, compare_sampling) {
        (Some((c, _)), Some(sampling)) => Some((
            c,
            Recorded::new(&recorder, recorded::COMPARE, &c.scenario, sampling)?,
        )),
        _ => None,
    };
    for sample in 0_u64.. {
        interrupt::check()?;
        // A write that failed (a full disk) ends the run now, not at the end.
        if sample % 256 == 0 {
            recorder
                .check()
                .map_err(|e| recording_failed(&recording_file, e))?;
        }
        let more = first.advance();
        let more_second = second.as_mut().is_some_and(|(_, r)| r.advance());
        if !more && !more_second {
            break;
        }
    }
    let robot = first.finish(&recorder);
    let compared = second.map(|(c, r)| (c, r.finish(&recorder)));
    let metrics = metrics_json(scenario, &robot, compared.as_ref().map(|(c, s)| (*c, s)))
        .map_err(SimulateError::Json)?;
    recorder
        .attach(
            topics::SCENARIO_ATTACHMENT,
            "application/toml",
            scenario.to_toml().map_err(SimulateError::Toml)?.as_bytes(),
        )
        .map_err(|e| recording_failed(&recording_file, e))?;
    if let Some((c, _)) = &compared {
        recorder
            .attach(
                topics::COMPARE_SCENARIO_ATTACHMENT,
                "application/toml",
                c.scenario
                    .to_toml()
                    .map_err(SimulateError::Toml)?
                    .as_bytes(),
            )
            .map_err(|e| recording_failed(&recording_file, e))?;
    }
    recorder
        .attach(topics::METRICS_ATTACHMENT, "application/json", &metrics)
        .map_err(|e| recording_failed(&recording_file, e))?;
    let mut metadata = std::collections::BTreeMap::new();
    metadata.insert("scenario".to_string(), scenario.slug.clone());
    metadata.insert("name".to_string(), scenario.file.name.clone());
    metadata.insert("sample_hz".to_string(), options.sample_hz.to_string());
    metadata.insert("version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    metadata.insert(
        "schema_version".to_string(),
        mecanum_core::recording::RECORDING_SCHEMA_VERSION.to_string(),
    );
    if let Some((c, _)) = &compared {
        metadata.insert("compare".to_string(), c.label.clone());
    }
    recorder
        .metadata(topics::METADATA, metadata)
        .map_err(|e| recording_failed(&recording_file, e))?;
    recorder
        .finish()
        .map_err(|e| recording_failed(&recording_file, e))?;
    let mut files = vec![recording_file];
    if let Some(mut file) = metrics_file.take() {
        file.write_all(&metrics)?;
        files.push(file);
    }
    interrupt::check()?;
    atomic::commit_all(files)?;
    Ok(SimulateSummary {
        robot: robot.without_metrics(),
        compare: compared.map(|(c, s)| (c.label.clone(), s.without_metrics())),
    })
}
