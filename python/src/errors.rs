//! The package's exceptions and how the library's errors become them: each carries exactly the message the
//! command line prints for the same mistake.

use mecanum_core::error_text;
use pyo3::PyErr;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};

pyo3::create_exception!(
    mecanum_mrac,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be loaded or a setting it refuses (the command line's message)."
);
pyo3::create_exception!(
    mecanum_mrac,
    ParamError,
    PyValueError,
    "A value out of its range: the field, the value and the valid range, as the command line says it."
);
pyo3::create_exception!(
    mecanum_mrac,
    RenderError,
    PyRuntimeError,
    "No graphics adapter, a size beyond it, a device error, or ffmpeg failing."
);

/// The full message of `error` and its causes, as `main` prints it.
fn text(error: &(dyn std::error::Error + 'static)) -> String {
    error_text(error)
}

/// A scenario's refusal.
pub fn scenario(error: &mecanum_core::scenario::ScenarioError) -> PyErr {
    ScenarioError::new_err(text(error))
}

/// A parameter's refusal.
pub fn param(error: &mecanum_core::sim::ParamError) -> PyErr {
    ParamError::new_err(text(error))
}

/// An output file that could not be written.
pub fn output(error: &mecanum_io::output::OutputError) -> PyErr {
    PyOSError::new_err(text(error))
}

/// The run was stopped by Ctrl-C.
pub fn interrupted() -> PyErr {
    PyKeyboardInterrupt::new_err("interrupted; nothing was left half-written")
}

/// `simulate`'s errors.
pub fn simulate(error: &mecanum_runs::simulate::SimulateError) -> PyErr {
    use mecanum_runs::simulate::SimulateError as E;
    match error {
        E::Param(e) => param(e),
        E::Usage(e) => PyValueError::new_err(text(e)),
        E::Output(e) => output(e),
        E::Interrupted(_) => interrupted(),
        E::Json(e) => PyRuntimeError::new_err(text(e)),
        E::Recording(_) | E::Toml(_) => PyRuntimeError::new_err(text(error)),
    }
}

/// `sweep`'s errors.
pub fn sweep(error: &mecanum_runs::sweep::runner::RunError) -> PyErr {
    use mecanum_core::sweep::SweepError;
    use mecanum_runs::sweep::runner::RunError;
    match error {
        RunError::Interrupted(_) => interrupted(),
        RunError::Sweep(SweepError::Scenario(e)) => scenario(e),
        RunError::Output(e) => output(e),
        other => PyValueError::new_err(text(other)),
    }
}

/// `render`'s errors.
#[cfg(feature = "render")]
pub fn render(error: &mecanum_render::headless::RenderError) -> PyErr {
    use mecanum_render::headless::RenderError as E;
    match error {
        E::Param(e) => param(e),
        E::Interrupted(_) => interrupted(),
        E::Output(e) => output(e),
        other => RenderError::new_err(text(other)),
    }
}
