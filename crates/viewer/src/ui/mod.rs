//! The viewer's UI: the [`layout`] of the window (desktop, phone drawer, the scene and its overlays, the
//! control panel that holds the features' sections), the [`plots`], the keyboard [`shortcuts`], the
//! [`timeline_bar`], the scene's corner messages ([`toasts`]), the [`legend`], the [`help`] window, and the
//! widgets the sections share ([`number`], [`cog_pad`]). Each draws what it is given and returns requests as
//! actions; which panes are open is [`panes`].

pub mod cog_pad;
pub mod help;
pub mod layout;
pub mod legend;
pub mod number;
pub mod panes;
pub mod plots;
pub mod shortcuts;
pub mod timeline_bar;
pub mod toasts;
