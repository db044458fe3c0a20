//! The 3D renderer: builds a [`scene::FrameScene`] from a simulation snapshot and draws it with wgpu into any
//! texture view (a window surface or an offscreen texture). It knows nothing of control.

pub mod camera;
pub mod context;
pub mod egui_pass;
pub mod hud;
pub mod limits;
pub mod mesh;
pub mod offscreen;
pub mod picking;
pub mod renderer;
pub mod scene;
