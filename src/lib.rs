//! mecanum-mrac: a four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive Control.
//!
//! Data flows one way: scenario → sim → snapshot → world → render → window or offscreen.
//!
//! - [`scenario`]: scenario files (TOML), defaults, `--set` overrides, validation.
//! - [`sim`]: the simulation core (plant, regressor, controller, reference, RK4, stepping API); no graphics.
//! - [`run`]: drives a simulation over a scenario, sampling for output; [`metrics`] summarises it;
//!   [`simulate`]: the `simulate` command's outputs.
//! - [`world`]: the world around the robot (path, plane, trail, camera target) that `render` and the viewer
//!   both draw.
//! - [`render`]: the wgpu renderer, into any texture view; [`headless`]: `render`'s frame loop.
//! - [`viewer`]: the interactive viewer's core, the same on every platform; [`native`] runs it in a desktop
//!   window, [`web`] in a browser page.
//! - [`exit`]: one exit status per class of error.
//! - [`output`]: what output paths name, atomic files, locked directories, CSV and PNG; [`figures`]: the
//!   paper's six panels.
//! - [`axis`]: round ticks and short labels for every plot's axes.
//! - [`palette`]: the colours of axes, wheels and parameters in every plot; [`plot_spec`]: what each plot
//!   shows, for the live plots and the figures alike.
//! - [`polyline`]: line simplification for the 3D ribbons and the live plots.
//! - [`recording`]: runs as MCAP recordings (Foxglove's schemas); [`recorded`]: a run read back.
//! - [`sweep`]: many runs over a grid of parameter values, in parallel or in shards.
//! - [`input`]: input files read with a bound (scenarios, manifests, sweep tables).
//! - [`text`]: numbers and values as messages and files show them.
//! - [`interrupt`]: Ctrl-C, SIGTERM and SIGHUP end a run cleanly.

pub mod axis;
#[cfg(not(target_arch = "wasm32"))]
pub mod exit;
pub mod failures;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod fonts;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
pub mod input;
#[cfg(not(target_arch = "wasm32"))]
pub mod interrupt;
pub mod metrics;
#[cfg(not(target_arch = "wasm32"))]
pub mod native;
pub mod output;
pub mod palette;
pub mod plot_spec;
pub mod polyline;
pub mod recorded;
#[cfg(not(target_arch = "wasm32"))]
pub mod recording;
pub mod render;
pub mod run;
pub mod scenario;
pub mod sim;
#[cfg(not(target_arch = "wasm32"))]
pub mod simulate;
pub mod sweep;
pub mod text;
pub mod viewer;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod world;

/// An error and its causes, each once (a cause whose text its parent already includes is not repeated),
/// joined by `: `: the text the command line prints after `error: `, and the page shows.
pub fn error_text(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause = Some(error);
    while let Some(e) = cause {
        let part = e.to_string();
        if !text.contains(&part) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&part);
        }
        cause = e.source();
    }
    text
}
