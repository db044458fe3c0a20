//! The window's layout, the same on every platform: on a wide window the control panel at the left
//! ([`desktop`]), on a phone-sized one a bar along the top and the panel as a drawer over the scene
//! ([`phone`]); the timeline and the plots along the bottom; the scene in the centre with its labels, the
//! name of what the pointer is over, the legend and the corner's messages ([`scene`]). The control panel
//! itself is [`panel`]: the clock and playback, then each feature's section.

pub mod desktop;
pub mod panel;
pub mod phone;
pub mod scene;

use crate::features::Action;
use crate::moment;
use crate::state::ViewerState;
use crate::ui::plots::{PlotData, PlotLayout, plots_ui};
use crate::ui::{help, shortcuts, timeline_bar};

/// The egui id of the phone layout's control drawer (an area over the scene).
pub const DRAWER_ID: &str = "controls drawer";

/// Below this window width (points, CSS px on the page) the layout is a phone's: the panel is a drawer,
/// the scene takes the full width, the plots show one at a time.
pub const NARROW_WIDTH_PT: f32 = 800.0;

impl ViewerState {
    /// The whole UI: controls on the left (or in a phone's drawer), the timeline and plots at the bottom,
    /// the scene and its camera in the centre, messages in its corner. Returns what the user asked for
    /// (shortcuts included).
    pub fn ui(&mut self, root: &mut egui::Ui) -> Vec<Action> {
        let ctx = root.ctx().clone();
        self.features.lecture.zoom(&ctx);
        let mut actions = shortcuts::shortcuts(&ctx, self.scrub.is_some(), self.platform);
        let panel_frame = crate::style::unfilled_panel(&ctx.global_style());
        let narrow = ctx.content_rect().width() < NARROW_WIDTH_PT;
        if narrow {
            actions.extend(phone::bar(self, root, panel_frame));
        } else {
            actions.extend(desktop::side_panel(self, root, panel_frame));
        }
        egui::Panel::bottom("timeline")
            .frame(panel_frame)
            .show(root, |ui| actions.extend(self.timeline_ui(ui)));
        if self.features.view.panels.any() {
            self.plots(root, panel_frame, narrow);
        }
        actions.extend(scene::central(self, root, narrow));
        if narrow && self.panes.drawer_open {
            actions.extend(phone::drawer(self, &ctx));
        }
        if self.panes.show_help {
            actions.extend(help::help(&ctx, self.platform));
        }
        actions
    }

    /// The control panel alone (what the UI tests drive); returns what the user asked for.
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        let (mut cx, features) = self.parts();
        panel::control_panel(ui, &mut cx, features)
    }

    /// The timeline bar alone (what the UI tests drive); returns what the user asked for.
    pub fn timeline_ui(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        timeline_bar::timeline(
            ui,
            &self.session.timeline,
            self.scrub.as_ref().map(|s| s.index),
            &self.session.events,
            self.session.branch.as_ref().map(|b| b.from_s),
        )
    }

    /// The plots along the bottom: the moment shown's, or the present's.
    fn plots(&mut self, root: &mut egui::Ui, panel_frame: egui::Frame, narrow: bool) {
        moment::shown(&mut self.scrub, &self.session);
        let (robot_plots, second_plots) = match self.scrub.as_ref().and_then(|s| s.plots()) {
            Some(view) => view,
            None => (
                &self.session.plots,
                self.session.second.as_ref().map(|s| &s.plots),
            ),
        };
        let label = self.session.second.as_ref().map(|s| s.label.as_str());
        let lecture = self.features.lecture.on;
        let data = PlotData {
            line_width: self.features.lecture.line_width(),
            robot: robot_plots,
            second: second_plots.zip(label),
            events: &self.session.events,
            branch: self.session.branch.as_ref().map(|b| &b.plots),
        };
        let view = &mut self.features.view;
        egui::Panel::bottom(if lecture { "plots (lecture)" } else { "plots" })
            .frame(panel_frame)
            .resizable(true)
            // A phone shows one plot; a lecture's larger text wraps titles and keys onto more rows.
            .default_size(if narrow {
                160.0
            } else if lecture {
                175.0
            } else {
                280.0
            })
            .show(root, |ui| {
                let layout = if narrow {
                    PlotLayout::Phone
                } else {
                    PlotLayout::Window
                };
                plots_ui(ui, &data, &view.panels, &mut view.first_plot, layout);
            });
    }
}
