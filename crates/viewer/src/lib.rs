//! The interactive viewer's core, the same on every platform: it never names one. The desktop host is
//! `crate::native`, the browser's `crate::web`; both implement [`host::Host`] for what differs.
//!
//! - [`state`]: what the viewer shows and edits, no window: [`session`] (scenario, simulation, world, plots),
//!   [`playback`] (the clock), [`timeline`] (every state recorded, for scrubbing), [`ui`] and [`scene_view`]
//!   (the UI, returning [`action`]s), [`style`], [`platform`] (what the UI must know of the host).
//! - [`plots`] (rolling buffers), [`plot_ui`] (egui_plot) and [`plot_key`] (the key under each plot).
//! - [`compositor`]: the persistent window image (egui where damaged, the scene through an egui-wgpu
//!   callback; no winit).
//! - [`app`]: the event loop on any [`host`]; [`gpu`] (surface, present), [`pacing`] (when frames are due),
//!   [`error`].
//! - [`link`]: a link's query as a scenario, and back; [`sweep_panel`]: "Open sweep…".

pub mod action;
pub mod app;
pub mod compositor;
pub mod error;
pub mod gpu;
pub mod host;
pub mod link;
pub mod notice;
pub mod pacing;
pub mod platform;
pub mod playback;
pub mod plot_key;
pub mod plot_ui;
pub mod plots;
pub mod replay;
pub mod scene_view;
pub mod session;
pub mod state;
pub mod style;
pub mod sweep_panel;
pub mod timeline;
pub mod ui;

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;
