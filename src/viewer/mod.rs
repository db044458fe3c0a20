//! The interactive viewer: winit window, the wgpu renderer into its surface, egui controls and live plots.
//!
//! - [`state`]: what the viewer shows and edits, no window: [`session`] (scenario, simulation, world, plots),
//!   [`playback`] (the clock), [`timeline`] (every state recorded, for scrubbing), [`panels`] and
//!   [`scene_view`] (the UI, returning [`action`]s), [`style`].
//! - [`plots`] (rolling buffers) and [`plot_ui`] (egui_plot).
//! - [`damage`] (what changed between two frames of egui shapes) and [`compositor`] (the persistent window
//!   image: egui where damaged, the scene through an egui-wgpu callback; no winit).
//! - [`window`]: winit, the wgpu surface, frame pacing, present, screenshots.

pub mod action;
pub mod compositor;
pub mod damage;
pub mod link;
pub mod panels;
pub mod playback;
pub mod plot_ui;
pub mod plots;
pub mod scene_view;
pub mod session;
pub mod state;
pub mod style;
pub mod sweep_panel;
pub mod timeline;
pub mod window;
