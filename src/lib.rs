//! mecanum-mrac: a four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive Control.
//!
//! Data flows one way: scenario → sim → snapshot → world → render → window or offscreen. The work lives in
//! the workspace's crates, lowest first (docs/ARCHITECTURE.md draws the graph):
//!
//! - `mecanum-core`: [`scenario`], [`sim`], [`run`], [`metrics`], the CSV row, sweep plans, runs read back
//!   ([`recording`]), exit classes; no graphics, and it builds for the browser.
//! - `mecanum-scene`: the [`world`] around the robot and each frame's scene as data, what every plot shows.
//! - `mecanum-io`: output files that appear whole or not at all, signals ([`interrupt`]).
//! - `mecanum-render`: wgpu, the HUD, `render`'s [`headless`] frames.
//! - `mecanum-runs`: [`simulate`], [`figures`] and running sweeps: the commands' work that draws no frame.
//! - `mecanum-viewer`: the [`viewer`], with its desktop ([`native`]) and browser hosts.
//!
//! This package is the command line (`src/main.rs`, `src/cli/`, and [`exit`], which maps every error's class
//! to its status). Its library puts the crates' modules under the paths the tests and docs use, so that
//! `mecanum_mrac::sim::Simulation` is `mecanum_core::sim::Simulation`.

#[cfg(not(target_arch = "wasm32"))]
pub mod exit;

pub use mecanum_core::{error_text, failures, input, metrics, run, scenario, sim, text};
#[cfg(not(target_arch = "wasm32"))]
pub use mecanum_io::interrupt;
pub use mecanum_render::fonts;
#[cfg(not(target_arch = "wasm32"))]
pub use mecanum_render::headless;
#[cfg(not(target_arch = "wasm32"))]
pub use mecanum_runs::{figures, simulate};
pub use mecanum_scene::{axis, palette, plot_spec, polyline, world};
#[cfg(not(target_arch = "wasm32"))]
pub use mecanum_viewer::native;
#[cfg(target_arch = "wasm32")]
pub use mecanum_viewer::web;

/// The viewer's core (`mecanum-viewer`).
pub mod viewer {
    pub use mecanum_viewer::*;
}

/// What a run writes: the CSV row (`mecanum-core`), output files, PNG and video (`mecanum-io`).
pub mod output {
    pub use mecanum_core::csv;
    pub use mecanum_io::output::*;
}

/// The scene as data (`mecanum-scene`) and the wgpu renderer that draws it (`mecanum-render`).
pub mod render {
    pub use mecanum_render::{context, egui_pass, hud, limits, offscreen, renderer};
    pub use mecanum_scene::{camera, mesh, picking, scene};
}

/// Recordings: read back and checked (`mecanum-core`: [`recording::read`], [`recording::check`],
/// [`recording::file`]), written by `simulate` (`mecanum-runs`: [`recording::write`], its messages and its
/// predicted size).
pub mod recording {
    #[cfg(not(target_arch = "wasm32"))]
    pub use mecanum_core::recording::file::{ReadError, open, read_mcap};
    pub use mecanum_core::recording::*;
    #[cfg(not(target_arch = "wasm32"))]
    pub use mecanum_runs::recording::{
        Recorder, RecordingError, Track, sample, scene, size, write,
    };
}

/// Sweeps: their plans (`mecanum-core`), their words (`mecanum-scene`), running them (`mecanum-runs`).
pub mod sweep {
    pub use mecanum_core::sweep::*;
    #[cfg(not(target_arch = "wasm32"))]
    pub use mecanum_runs::sweep::{heatmap, partial, runner};
    pub use mecanum_scene::labels;
}
