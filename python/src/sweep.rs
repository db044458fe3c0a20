//! `sweep`: the command line's sweep (the same plan, runner and rows), run into a temporary directory; its
//! typed rows become the columns Python gets.

use crate::detach::detached;
use crate::errors;
use crate::scenario::PyScenario;
use mecanum_core::sweep::plan::Plan;
use mecanum_core::sweep::rows::Cell;
use mecanum_core::sweep::spec::Vary;
use mecanum_runs::sweep::runner::{SweepOptions, run_sweep};
use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Runs a sweep of `scenario` over `vary` (`key → spec`, the `--vary KEY=SPEC` grammar, in order), on `jobs`
/// threads (None: one per core), the grid or `random` samples with `seed`. Returns the sweep's rows as
/// a dict: column name → float64 array where every cell is a number or empty (NaN: a metric never reached),
/// a bool array where every cell is true or false, else a list of str.
#[pyfunction]
#[pyo3(signature = (scenario, vary, jobs = None, random = None, seed = 0, yes = false))]
pub fn sweep<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    vary: Vec<(String, String)>,
    jobs: Option<usize>,
    random: Option<u64>,
    seed: u64,
    yes: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let varies = vary
        .iter()
        .map(|(key, spec)| Vary::parse(&format!("{key}={spec}")))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| PyValueError::new_err(mecanum_core::error_text(&e)))?;
    let plan = Plan::with_source(
        &scenario.spec,
        scenario.source(),
        &scenario.overrides,
        varies,
        random.map(|n| (n, seed)),
        yes,
    )
    .map_err(|e| match e {
        mecanum_core::sweep::SweepError::Scenario(e) => errors::scenario(&e),
        other => PyValueError::new_err(mecanum_core::error_text(&other)),
    })?;
    if jobs == Some(0) {
        return Err(PyValueError::new_err(
            "jobs = 0: must be at least 1 (None for one per core)",
        ));
    }
    let dir = tempfile::tempdir()
        .map_err(|e| PyOSError::new_err(format!("a temporary directory for the sweep: {e}")))?;
    let options = SweepOptions {
        plan,
        metrics: Vec::new(),
        out: dir.path().join("sweep"),
        jobs: jobs.unwrap_or(0),
        shard: None,
        resume: false,
        skip_invalid: false,
    };
    let summary =
        detached(py, || run_sweep(&options, |_, _| {}))?.map_err(|e| errors::sweep(&e))?;
    // The rows in memory, typed, as the command line's table holds them.
    let table = summary.rows;
    let texts: Vec<Vec<String>> = table.rows.iter().map(|r| r.cells()).collect();
    let out = PyDict::new(py);
    for (i, name) in table.columns.header().iter().enumerate() {
        let cells: Vec<Cell> = table
            .rows
            .iter()
            .map(|r| r.cell(&table.columns, i))
            .collect();
        // An empty cell is a metric with no value (a settling time never reached): NaN.
        let numbers: Option<Vec<f64>> = cells
            .iter()
            .map(|c| match c {
                Cell::Empty => Some(f64::NAN),
                Cell::Number(v) => Some(*v),
                Cell::Flag(_) | Cell::Text(_) => None,
            })
            .collect();
        let flags: Option<Vec<bool>> = cells
            .iter()
            .map(|c| match c {
                Cell::Flag(b) => Some(*b),
                _ => None,
            })
            .collect();
        match (numbers, flags) {
            (Some(values), _) => out.set_item(name, PyArray1::from_vec(py, values))?,
            (None, Some(values)) => out.set_item(name, PyArray1::from_vec(py, values))?,
            (None, None) => {
                let column: Vec<&str> = texts.iter().map(|r| r[i].as_str()).collect();
                out.set_item(name, column)?;
            }
        }
    }
    Ok(out)
}
