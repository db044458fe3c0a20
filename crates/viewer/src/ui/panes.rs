//! Which panes of the window are open: the control panel (or the strip it folds to), the phone's drawer,
//! the shortcut help, and the legend over the scene.

/// The panes open.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Panes {
    /// The control panel is folded to a strip.
    pub panel_collapsed: bool,
    /// On a phone-sized window, the control panel's drawer is open.
    pub drawer_open: bool,
    /// The shortcut help shows.
    pub show_help: bool,
    /// The legend over the scene (on by default).
    pub legend: bool,
    /// The legend on a phone-sized window or a small scene (folded by default).
    pub legend_narrow: bool,
}

impl Default for Panes {
    fn default() -> Self {
        Self {
            panel_collapsed: false,
            drawer_open: false,
            show_help: false,
            legend: true,
            legend_narrow: false,
        }
    }
}
