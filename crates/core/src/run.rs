//! Drives a [`Simulation`] over a scenario: samples at a fixed rate for output and accumulates metrics at every
//! step.

use crate::metrics::MetricsAccumulator;
use crate::scenario::Scenario;
use crate::sim::{Divergence, ParamError, Simulation, Snapshot};
use serde::{Deserialize, Serialize};

/// The metrics of a finished (or diverged) run.
pub use crate::metrics::Metrics;

/// How often to hand samples to the caller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sampling {
    /// Integration steps between two samples.
    pub steps_per_sample: u64,
}

impl Sampling {
    /// Sampling at `sample_hz` for a step of `dt_s`.
    ///
    /// # Errors
    /// `--sample-hz` that is not positive or does not divide 1/dt evenly.
    pub fn from_hz(sample_hz: f64, dt_s: f64) -> Result<Self, ParamError> {
        let steps_per_second = 1.0 / dt_s;
        let allowed = format!(
            "must be positive and divide 1/sim.dt = {steps_per_second} Hz evenly (for example 1, 10, 100 or \
             {steps_per_second})"
        );
        if !(sample_hz.is_finite() && sample_hz > 0.0) {
            return Err(ParamError::new("--sample-hz", sample_hz, allowed));
        }
        let ratio = steps_per_second / sample_hz;
        let rounded = ratio.round();
        if rounded < 1.0 || (ratio - rounded).abs() > 1e-9 * ratio.max(1.0) {
            return Err(ParamError::new("--sample-hz", sample_hz, allowed));
        }
        Ok(Self {
            steps_per_sample: rounded as u64,
        })
    }
}

/// What a run produced besides the samples it handed out.
#[derive(Debug, Clone)]
pub struct RunOutcome<M> {
    /// What the run accumulated from its steps: [`Metrics`] over every step computed, or `()`.
    pub metrics: M,
    /// The time of the last finite state, s (the duration, unless the run diverged).
    pub end_time_s: f64,
    /// Why the run stopped early, if it did.
    pub divergence: Option<Divergence>,
}

/// A run's outcome with its metrics over every step.
pub type RunSummary = RunOutcome<Metrics>;

impl<M> RunOutcome<M> {
    /// The outcome without what was accumulated.
    pub fn without_metrics(self) -> RunOutcome<()> {
        RunOutcome {
            metrics: (),
            end_time_s: self.end_time_s,
            divergence: self.divergence,
        }
    }
}

/// What a run accumulates from its steps besides the samples it hands out.
pub trait StepMetrics {
    /// What it gives at the end.
    type Output;
    /// Whether it reads every step (else a run takes snapshots for its samples only: what no output reads
    /// is not computed).
    const EVERY_STEP: bool;
    /// An empty one for `sim`, at t = 0.
    fn start(sim: &Simulation) -> Self;
    /// Adds the state after the next step.
    fn add(&mut self, snapshot: &Snapshot);
    /// What was accumulated.
    fn finish(&self) -> Self::Output;
}

impl StepMetrics for MetricsAccumulator {
    type Output = Metrics;
    const EVERY_STEP: bool = true;
    fn start(sim: &Simulation) -> Self {
        let metrics = MetricsAccumulator::new(sim.dt_s(), sim.events());
        match sim.integrator() {
            crate::sim::Integrator::Rk4 => metrics,
            crate::sim::Integrator::Dopri5 { .. } => metrics.located(),
        }
    }
    fn add(&mut self, snapshot: &Snapshot) {
        MetricsAccumulator::add(self, snapshot);
    }
    fn finish(&self) -> Metrics {
        MetricsAccumulator::finish(self)
    }
}

/// No metrics: for a run whose outputs read only its samples (`simulate` without `--metrics`).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoMetrics;

impl StepMetrics for NoMetrics {
    type Output = ();
    const EVERY_STEP: bool = false;
    fn start(_: &Simulation) -> Self {
        NoMetrics
    }
    fn add(&mut self, _: &Snapshot) {}
    fn finish(&self) {}
}

/// Runs `scenario` from t = 0 to its duration, calling `on_sample` at t = 0 and every `sampling` steps
/// (including the last step when the duration is a multiple of the sample period), with metrics at every
/// step.
///
/// # Errors
/// Whatever `on_sample` returns (an output error), or an invalid configuration; divergence is not an error here but part of the summary,
/// after the samples up to the last finite state were handed out.
pub fn run<E: From<ParamError>>(
    scenario: &Scenario,
    sampling: Sampling,
    on_sample: impl FnMut(&Snapshot) -> Result<(), E>,
) -> Result<RunSummary, E> {
    run_with::<MetricsAccumulator, E>(scenario, sampling, on_sample)
}

/// [`run`], accumulating `M` from the steps ([`NoMetrics`]: nothing).
///
/// # Errors
/// As [`run`].
pub fn run_with<M: StepMetrics, E: From<ParamError>>(
    scenario: &Scenario,
    sampling: Sampling,
    mut on_sample: impl FnMut(&Snapshot) -> Result<(), E>,
) -> Result<RunOutcome<M::Output>, E> {
    let mut runner = Runner::<M>::new(scenario, sampling)?;
    while let Some(snapshot) = runner.next_sample() {
        on_sample(&snapshot)?;
    }
    Ok(runner.finish())
}

/// A run handed out one sample at a time, so that two runs can go in step (a recording of two robots
/// writes their samples in time order).
pub struct Runner<M: StepMetrics = MetricsAccumulator> {
    sim: Simulation,
    metrics: M,
    end_time_s: f64,
    divergence: Option<Divergence>,
    steps: u64,
    steps_per_sample: u64,
    /// The sample at t = 0, until it is handed out.
    first: Option<Snapshot>,
}

impl<M: StepMetrics> Runner<M> {
    /// A run of `scenario` at t = 0.
    ///
    /// # Errors
    /// An invalid configuration.
    pub fn new(scenario: &Scenario, sampling: Sampling) -> Result<Self, ParamError> {
        let sim = Simulation::new(scenario.config.clone())?;
        let mut metrics = M::start(&sim);
        let divergence = sim.divergence().cloned();
        let first = sim.snapshot();
        metrics.add(&first);
        Ok(Self {
            first: divergence.is_none().then_some(first),
            end_time_s: sim.time_s(),
            sim,
            metrics,
            divergence,
            steps: scenario.steps,
            steps_per_sample: sampling.steps_per_sample,
        })
    }

    /// The next sample: t = 0, then every `sampling` steps (the last step included when the duration is a
    /// multiple of the sample period); `None` at the end or once the state diverged.
    pub fn next_sample(&mut self) -> Option<Snapshot> {
        if let Some(first) = self.first.take() {
            return Some(first);
        }
        while self.divergence.is_none() && self.sim.step_count() < self.steps {
            if let Err(d) = self.sim.step() {
                self.divergence = Some(d);
                return None;
            }
            self.end_time_s = self.sim.time_s();
            let due = self.sim.step_count().is_multiple_of(self.steps_per_sample);
            if M::EVERY_STEP || due {
                let snapshot = self.sim.snapshot();
                self.metrics.add(&snapshot);
                if due {
                    return Some(snapshot);
                }
            }
        }
        None
    }

    /// The simulation, at the sample last handed out.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// What was accumulated over every step computed, and the divergence if there was one.
    pub fn finish(self) -> RunOutcome<M::Output> {
        RunOutcome {
            metrics: self.metrics.finish(),
            end_time_s: self.end_time_s,
            divergence: self.divergence,
        }
    }
}

/// The version of the metrics JSON's schema, its first field: CHANGELOG.md names every change of it.
pub const METRICS_SCHEMA_VERSION: u32 = 1;

/// Why a run stopped early, as the metrics JSON says it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DivergenceReport {
    /// Simulated time of the first bad state, s.
    pub t_s: f64,
    /// The first bad quantity, as in the CSV header.
    pub quantity: String,
    /// Its value, as text (it may be infinite or NaN).
    pub value: String,
    /// The bound it crossed.
    pub limit: f64,
}

/// One robot's run as `simulate --metrics` writes it: the scenario, its timing, whether it completed, the
/// divergence if any, and the metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// The scenario's short name.
    pub scenario: String,
    /// Its title.
    pub name: String,
    /// Its duration, s.
    pub duration_s: f64,
    /// Its step, s.
    pub dt_s: f64,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Why it stopped early.
    pub divergence: Option<DivergenceReport>,
    /// What it did.
    pub metrics: crate::metrics::Metrics,
}

impl RunReport {
    /// The report of `summary`, a run of `scenario`.
    pub fn new(scenario: &Scenario, summary: &RunSummary) -> Self {
        Self {
            scenario: scenario.slug.clone(),
            name: scenario.file.name.clone(),
            duration_s: scenario.duration_s,
            dt_s: scenario.config.dt_s,
            completed: summary.divergence.is_none(),
            divergence: summary.divergence.as_ref().map(|d| DivergenceReport {
                t_s: d.t_s,
                quantity: d.quantity.to_string(),
                value: d.value.to_string(),
                limit: d.limit,
            }),
            metrics: summary.metrics.clone(),
        }
    }
}

/// The second robot's report: its run and its label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompareReport {
    /// Its run.
    #[serde(flatten)]
    pub run: RunReport,
    /// What the second robot is ("adaptation off").
    pub label: String,
}

/// The metrics JSON (`simulate --metrics`, and inside a recording): the schema's version, the robot's run
/// and, with `--compare`, the second robot's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricsFile {
    /// [`METRICS_SCHEMA_VERSION`] when written; 0 for a file written before the field existed.
    #[serde(default)]
    pub schema_version: u32,
    /// The robot's run.
    #[serde(flatten)]
    pub run: RunReport,
    /// The second robot's, with `--compare`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<Box<CompareReport>>,
}

/// Why bytes are not a metrics JSON this build reads.
#[derive(Debug, thiserror::Error)]
pub enum MetricsFileError {
    /// Not JSON, or not this tool's fields.
    #[error("is not a metrics JSON of `simulate --metrics`: {0}")]
    Json(#[from] serde_json::Error),
    /// Written by a newer version.
    #[error(
        "has schema_version {found}, newer than the {METRICS_SCHEMA_VERSION} this build reads: it was \
         written by a newer mecanum-mrac"
    )]
    Newer {
        /// The file's version.
        found: u32,
    },
}

impl MetricsFile {
    /// Reads a metrics JSON of this or an earlier version.
    ///
    /// # Errors
    /// [`MetricsFileError`]: not such a file, or a newer one.
    pub fn from_slice(bytes: &[u8]) -> Result<Self, MetricsFileError> {
        let file: Self = serde_json::from_slice(bytes)?;
        if file.schema_version > METRICS_SCHEMA_VERSION {
            return Err(MetricsFileError::Newer {
                found: file.schema_version,
            });
        }
        Ok(file)
    }

    /// The second robot's label, when there is one.
    pub fn compare_label(&self) -> Option<&str> {
        self.compare.as_ref().map(|c| c.label.as_str())
    }

    /// The file's bytes: pretty JSON and a line break.
    ///
    /// # Errors
    /// Serialisation (not expected).
    pub fn to_bytes(&self) -> Result<Vec<u8>, serde_json::Error> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        Ok(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The metrics file of `scenario` with `overrides`, and with a second robot of adaptation off.
    fn file_of(scenario: &str, overrides: &[&str]) -> MetricsFile {
        let overrides: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
        let scenario = Scenario::load(scenario, &overrides).expect("loads");
        let sampling = Sampling::from_hz(100.0, scenario.config.dt_s).expect("rate");
        let summary = run(&scenario, sampling, |_| -> Result<(), ParamError> {
            Ok(())
        })
        .expect("runs");
        MetricsFile {
            schema_version: METRICS_SCHEMA_VERSION,
            run: RunReport::new(&scenario, &summary),
            compare: Some(Box::new(CompareReport {
                run: RunReport::new(&scenario, &summary),
                label: "adaptation off".into(),
            })),
        }
    }

    #[test]
    fn the_metrics_file_reads_back_typed_to_the_same_bytes() {
        // A run with events, and one that diverges at once (NaN and infinite metrics, written as null).
        for (name, overrides) in [
            ("payload-shift", &["sim.duration=16"][..]),
            (
                "paper-slope",
                &[
                    "controller.k=[90000, 90000, 90000]",
                    "terrain.friction=1e9",
                    "sim.duration=1",
                ][..],
            ),
        ] {
            let file = file_of(name, overrides);
            let bytes = file.to_bytes().expect("writes");
            let text = String::from_utf8(bytes.clone()).expect("UTF-8");
            assert!(
                text.starts_with("{\n  \"schema_version\": 1,\n  \"scenario\""),
                "{text}"
            );
            let back = MetricsFile::from_slice(&bytes).expect("reads");
            assert!(
                back.to_bytes().expect("writes") == bytes,
                "{name}: the bytes differ"
            );
            assert_eq!(back.compare_label(), Some("adaptation off"));
        }
        let diverged = file_of(
            "paper-slope",
            &[
                "controller.k=[90000, 90000, 90000]",
                "terrain.friction=1e9",
                "sim.duration=1",
            ],
        );
        assert!(
            diverged
                .to_bytes()
                .expect("writes")
                .windows(4)
                .any(|w| w == b"null")
        );
        // A newer file is refused by name, an older one (no version) read.
        let newer = String::from_utf8(diverged.to_bytes().expect("writes"))
            .expect("UTF-8")
            .replacen("\"schema_version\": 1", "\"schema_version\": 7", 1);
        let err = MetricsFile::from_slice(newer.as_bytes()).expect_err("newer");
        assert!(
            err.to_string()
                .contains("schema_version 7, newer than the 1"),
            "{err}"
        );
        let older = newer.replacen("\"schema_version\": 7,", "", 1);
        assert_eq!(
            MetricsFile::from_slice(older.as_bytes())
                .expect("older")
                .schema_version,
            0
        );
    }
}
