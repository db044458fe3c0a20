//! The interactive viewer: winit window, the wgpu renderer into its surface, egui controls and live plots.

pub mod compositor;
pub mod damage;
pub mod plot_ui;
pub mod plots;
pub mod state;
pub mod window;
