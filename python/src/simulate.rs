//! `simulate`: a scenario's time series as arrays, the metrics as `simulate --metrics` writes them, and the
//! second robot's, by the same `run::run` and row values as the command line's CSV.

use crate::detach::detached;
use crate::errors;
use crate::scenario::PyScenario;
use mecanum_core::csv;
use mecanum_core::run::{self, RunSummary, Sampling};
use mecanum_core::scenario::Scenario;
use mecanum_io::interrupt;
use mecanum_runs::simulate::{SimulateError, compare_sampling, metrics_json};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One robot's samples, column by column, and its summary.
struct Series {
    columns: Vec<Vec<f64>>,
    summary: RunSummary,
}

/// Runs `scenario`, keeping every sample's row values (what the CSV row says).
fn series(scenario: &Scenario, sampling: Sampling) -> Result<Series, SimulateError> {
    let rows = scenario.steps / sampling.steps_per_sample + 1;
    let mut columns: Vec<Vec<f64>> = (0..csv::COLUMNS)
        .map(|_| Vec::with_capacity(usize::try_from(rows).unwrap_or(0)))
        .collect();
    let summary = run::run(scenario, sampling, |s| -> Result<(), SimulateError> {
        interrupt::check()?;
        for (column, value) in columns.iter_mut().zip(csv::row_values(s)) {
            column.push(value);
        }
        Ok(())
    })?;
    Ok(Series { columns, summary })
}

/// The column names of a run, in the CSV's order.
#[pyfunction]
pub fn columns() -> Vec<&'static str> {
    csv::column_names().collect()
}

fn divergence_text(summary: &RunSummary) -> Option<String> {
    summary.divergence.as_ref().map(ToString::to_string)
}

fn arrays<'py>(py: Python<'py>, columns: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, column) in csv::column_names().zip(columns) {
        // The vector becomes the array's buffer: no copy.
        out.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(out)
}

/// Runs `scenario` sampled at `sample_hz`, and a second robot when `compare` is given (its `--compare-set`
/// arguments; empty for the scenario's own `[compare]`, or adaptation off). Returns a dict: `columns`
/// (name → float64 array), `metrics` (the metrics JSON text), `divergence` (text or None), and `compare` (the
/// same for the second robot, with its `label`) or None.
#[pyfunction]
#[pyo3(signature = (scenario, sample_hz = 100.0, compare = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    sample_hz: f64,
    compare: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = &scenario.scenario;
    let comparison = compare
        .map(|sets| {
            let settings = sets
                .iter()
                .map(|s| mecanum_core::scenario::Setting::parse("compare", s))
                .collect::<Result<Vec<_>, _>>()?;
            scenario.comparison(&settings)
        })
        .transpose()
        .map_err(|e| errors::scenario(&e))?;
    let sampling =
        Sampling::from_hz(sample_hz, scenario.config.dt_s).map_err(|e| errors::param(&e))?;
    let second_sampling = comparison
        .as_ref()
        .map(|c| compare_sampling(sample_hz, c))
        .transpose()
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    let outcome = detached(py, || -> Result<_, SimulateError> {
        let robot = series(scenario, sampling)?;
        let second = match (&comparison, second_sampling) {
            (Some(c), Some(s)) => Some(series(&c.scenario, s)?),
            _ => None,
        };
        let metrics = metrics_json(
            scenario,
            &robot.summary,
            comparison.as_ref().zip(second.as_ref().map(|s| &s.summary)),
        )
        .map_err(SimulateError::Json)?;
        Ok((robot, second, metrics))
    })?;
    let (robot, second, metrics) = outcome.map_err(|e| errors::simulate(&e))?;
    let out = PyDict::new(py);
    out.set_item("divergence", divergence_text(&robot.summary))?;
    out.set_item("columns", arrays(py, robot.columns)?)?;
    out.set_item("metrics", String::from_utf8_lossy(&metrics).into_owned())?;
    match (second, comparison) {
        (Some(series), Some(c)) => {
            let second = PyDict::new(py);
            second.set_item("label", c.label)?;
            second.set_item("divergence", divergence_text(&series.summary))?;
            second.set_item("columns", arrays(py, series.columns)?)?;
            out.set_item("compare", second)?;
        }
        _ => out.set_item("compare", py.None())?,
    }
    Ok(out)
}

/// For the benchmarks: seconds the library's `run::run` takes over `scenario` at `sample_hz` with samples
/// dropped (what the Python call costs beyond it is the binding's overhead).
#[pyfunction]
#[pyo3(signature = (scenario, sample_hz = 100.0))]
pub fn time_rust_run(py: Python<'_>, scenario: &PyScenario, sample_hz: f64) -> PyResult<f64> {
    let scenario = &scenario.scenario;
    let sampling =
        Sampling::from_hz(sample_hz, scenario.config.dt_s).map_err(|e| errors::param(&e))?;
    detached(py, || {
        let start = std::time::Instant::now();
        let mut kept = 0_u64;
        run::run(scenario, sampling, |s| -> Result<(), SimulateError> {
            kept += u64::from(s.t_s >= 0.0);
            Ok(())
        })
        .map(|_| (start.elapsed().as_secs_f64(), kept))
    })?
    .map(|(seconds, _)| seconds)
    .map_err(|e| errors::simulate(&e))
}
