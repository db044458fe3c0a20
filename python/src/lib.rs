//! The native half of the `mecanum_mrac` Python package: thin PyO3 wrappers over the crates the command line
//! uses, so that a Python result and the command line's are the same numbers. Simulating and sweeping link
//! no graphics crate; `render` (frames as arrays) is the `render` feature, on by default. The Python half
//! (`mecanum_mrac/__init__.py`) shapes them into `Run`, `Snapshot` and tables.

mod detach;
mod errors;
#[cfg(feature = "render")]
mod render;
mod scenario;
mod simulate;
mod simulation;
mod sweep;

use pyo3::prelude::*;

/// The module `mecanum_mrac._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("ParamError", py.get_type::<errors::ParamError>())?;
    m.add("RenderError", py.get_type::<errors::RenderError>())?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<simulation::PyCheckpoint>()?;
    m.add_function(wrap_pyfunction!(scenario::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::columns, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::time_rust_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    #[cfg(feature = "render")]
    {
        m.add_function(wrap_pyfunction!(render::render, m)?)?;
        m.add_function(wrap_pyfunction!(render::video, m)?)?;
    }
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
