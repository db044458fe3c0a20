//! The interactive viewer's core, the same on every platform: it never names one. The desktop host is
//! `crate::native`, the browser's `crate::web`; both implement [`host::Host`] for what differs.
//!
//! - [`state`]: what the viewer shows and edits, no window: [`session`] (scenario, simulation, world, plots,
//!   and the [`notices`] said), [`playback`] (the clock), [`timeline`] (every state recorded) and the
//!   [`moment`] shown from it, [`last_scene`] (what the UI draws over the scene), [`notice`] (what the run
//!   calls for).
//! - [`features`]: each feature's state, actions and section of the panel (the world and controller edits,
//!   the second robot, live events, files and recorded runs, the sweep panel, the view, capture, lecture
//!   mode), and the [`features::Action`]s the UI returns.
//! - [`ui`]: the layout (desktop, phone drawer, scene), the [`ui::plots`] (egui_plot, over [`plots`]'
//!   rolling buffers), the timeline bar, shortcuts, legend and corner messages; [`scene_view`], [`style`],
//!   [`platform`] (what the UI must know of the host).
//! - [`compositor`]: the persistent window image (egui where damaged, the scene through an egui-wgpu
//!   callback; no winit).
//! - [`app`]: the event loop on any [`host`]; [`gpu`] (surface, present), [`pacing`] (when frames are due),
//!   [`error`].
//! - [`link`]: a link's query as a scenario, and back; [`replay`]: a recorded run as a session.

pub mod app;
pub mod compositor;
pub mod error;
pub mod features;
pub mod gpu;
pub mod host;
pub mod last_scene;
pub mod link;
pub mod moment;
pub mod notice;
pub mod notices;
pub mod pacing;
pub mod platform;
pub mod playback;
pub mod plots;
pub mod replay;
pub mod scene_view;
pub mod session;
pub mod state;
pub mod style;
pub mod timeline;
pub mod ui;

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;
