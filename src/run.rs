//! Drives a [`Simulation`] over a scenario: samples at a fixed rate for output and accumulates metrics at every
//! step.

use crate::metrics::MetricsAccumulator;
use crate::scenario::Scenario;
use crate::sim::{Divergence, ParamError, Simulation, Snapshot};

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
pub struct RunSummary {
    /// Metrics over every step that was computed.
    pub metrics: Metrics,
    /// Why the run stopped early, if it did.
    pub divergence: Option<Divergence>,
}

/// Runs `scenario` from t = 0 to its duration, calling `on_sample` at t = 0 and every `sampling` steps
/// (including the last step when the duration is a multiple of the sample period).
///
/// # Errors
/// Whatever `on_sample` returns (an output error), or an invalid configuration; divergence is not an error here but part of the summary,
/// after the samples up to the last finite state were handed out.
pub fn run<E: From<ParamError>>(
    scenario: &Scenario,
    sampling: Sampling,
    mut on_sample: impl FnMut(&Snapshot) -> Result<(), E>,
) -> Result<RunSummary, E> {
    let mut sim = Simulation::new(scenario.config.clone())?;
    let mut metrics = MetricsAccumulator::new(sim.dt_s(), sim.events());
    let mut divergence = sim.divergence().cloned();
    let first = sim.snapshot();
    metrics.add(&first);
    if divergence.is_none() {
        on_sample(&first)?;
    }
    while divergence.is_none() && sim.step_count() < scenario.steps {
        if let Err(d) = sim.step() {
            divergence = Some(d);
            break;
        }
        let snapshot = sim.snapshot();
        metrics.add(&snapshot);
        if sim.step_count() % sampling.steps_per_sample == 0 {
            on_sample(&snapshot)?;
        }
    }
    Ok(RunSummary {
        metrics: metrics.finish(),
        divergence,
    })
}

/// What `simulate --metrics` writes for one run: the scenario, its timing, whether it completed, the
/// divergence if any, and the metrics.
pub fn summary_json(scenario: &Scenario, summary: &RunSummary) -> serde_json::Value {
    serde_json::json!({
        "scenario": scenario.slug,
        "name": scenario.file.name,
        "duration_s": scenario.duration_s,
        "dt_s": scenario.config.dt_s,
        "completed": summary.divergence.is_none(),
        "divergence": summary.divergence.as_ref().map(|d| serde_json::json!({
            "t_s": d.t_s, "quantity": d.quantity, "value": d.value.to_string(), "limit": d.limit,
        })),
        "metrics": summary.metrics,
    })
}
