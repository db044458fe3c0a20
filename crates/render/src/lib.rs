//! The 3D renderer: draws a `mecanum_scene::scene::FrameScene` with wgpu into any texture view (a window
//! surface or an offscreen texture), with the HUD through egui-wgpu; and `render`'s headless frame loop.
//!
//! - [`context`]: adapter choice, device, uncaptured errors; [`limits`]: does a frame fit the device.
//! - [`renderer`]: shadow and MSAA scene passes; [`offscreen`]: target and readback.
//! - [`egui_pass`], [`hud`], [`fonts`]: egui over a frame.
//! - [`headless`]: `render`'s frames, PNG workers and video.

pub mod context;
pub mod egui_pass;
pub mod fonts;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
pub mod hud;
pub mod limits;
pub mod offscreen;
pub mod renderer;
