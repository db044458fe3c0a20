//! mecanum-mrac: a four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive Control.
//!
//! - [`sim`]: the simulation core (plant, regressor, controller, reference, RK4, stepping API); no graphics.
//! - [`scenario`]: scenario files (TOML), defaults, `--set` overrides, validation.
//! - [`run`]: drives a simulation over a scenario, sampling for output; [`metrics`] summarises it.
//! - [`output`]: atomic files and the CSV format; [`figures`]: the paper's six panels.
//! - [`polyline`]: line simplification for the 3D ribbons and the live plots.
//! - [`interrupt`]: Ctrl-C, SIGTERM and SIGHUP end a run cleanly.

pub mod figures;
pub mod headless;
pub mod interrupt;
pub mod metrics;
pub mod output;
pub mod polyline;
pub mod render;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod viewer;
