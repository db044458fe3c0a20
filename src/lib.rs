//! mecanum-mrac: a four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive Control.
//!
//! Data flows one way: scenario → sim → snapshot → world → render → window or offscreen.
//!
//! - [`scenario`]: scenario files (TOML), defaults, `--set` overrides, validation.
//! - [`sim`]: the simulation core (plant, regressor, controller, reference, RK4, stepping API); no graphics.
//! - [`run`]: drives a simulation over a scenario, sampling for output; [`metrics`] summarises it.
//! - [`world`]: the world around the robot (path, plane, trail, camera target) that `render` and the viewer
//!   both draw.
//! - [`render`]: the wgpu renderer, into any texture view; [`headless`]: `render`'s frame loop.
//! - [`viewer`]: the interactive window.
//! - [`output`]: what output paths name, atomic files, locked directories, CSV and PNG; [`figures`]: the
//!   paper's six panels.
//! - [`palette`]: the colours of axes, wheels and parameters in every plot.
//! - [`polyline`]: line simplification for the 3D ribbons and the live plots.
//! - [`sweep`]: many runs over a grid of parameter values, in parallel or in shards.
//! - [`interrupt`]: Ctrl-C, SIGTERM and SIGHUP end a run cleanly.

pub mod figures;
pub mod headless;
pub mod interrupt;
pub mod metrics;
pub mod output;
pub mod palette;
pub mod polyline;
pub mod render;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod sweep;
pub mod viewer;
pub mod world;
