//! The viewer's UI pieces, one job each: the control panel ([`controls`] and its sections), the keyboard
//! [`shortcuts`], the [`timeline_bar`], [`toasts`], the [`help`] window and the [`cog_pad`]. Each edits
//! parameters through the session and returns every other request as an action.

pub mod cog_pad;
pub mod controller;
pub mod controls;
pub mod files;
pub mod help;
pub mod legend;
pub mod number;
pub mod second_robot;
pub mod shortcuts;
pub mod timeline_bar;
pub mod toasts;
pub mod view;

pub use controls::Controls;
pub use files::FileFields;
pub use second_robot::EventSettings;

/// A slider's description: symbol, meaning, unit.
fn tip(symbol: &str, meaning: &str, unit: &str) -> String {
    format!("{symbol}: {meaning} [{unit}]")
}
