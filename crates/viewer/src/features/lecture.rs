//! Lecture mode: for a projector at the back of a hall, a large UI scale, thick plot lines, the legend on,
//! the panel folded to a strip and the camera closer (L, or the panel's toggle).

use super::{AtMoment, Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;

/// The UI scale in lecture mode: egui's 12.5 pt body text becomes 20.6 px at one pixel per point.
pub const LECTURE_ZOOM: f32 = 1.65;
/// How much closer the camera comes in lecture mode.
const LECTURE_CAMERA_ZOOM: f32 = 0.6;
/// Plot line width in lecture mode, points.
const LECTURE_LINE_WIDTH: f32 = 3.0;
/// Plot line width otherwise, points.
const LINE_WIDTH: f32 = 1.5;

/// Whether lecture mode is on, and the UI scale last set for it.
#[derive(Debug, Default)]
pub struct Lecture {
    /// Lecture mode is on.
    pub on: bool,
    /// The mode the UI scale was last set for (so that Ctrl+plus and minus are not undone every frame).
    applied_zoom: Option<bool>,
}

/// What lecture mode's toggle (or the L key) asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LectureAction {
    /// Lecture mode on or off.
    Toggle,
}

impl Lecture {
    /// Sets the UI scale for the mode, on a change of mode only: Ctrl+plus and minus adjust from there.
    pub fn zoom(&mut self, ctx: &egui::Context) {
        if self.applied_zoom != Some(self.on) {
            ctx.set_zoom_factor(if self.on { LECTURE_ZOOM } else { 1.0 });
            self.applied_zoom = Some(self.on);
        }
    }

    /// The width of the robot's plot lines, points.
    pub fn line_width(&self) -> f32 {
        if self.on {
            LECTURE_LINE_WIDTH
        } else {
            LINE_WIDTH
        }
    }
}

impl Feature for Lecture {
    type Action = LectureAction;
    // The toggle sits at the top of the panel (and on its strip), drawn by the layout.
    const PLACE: Place = Place::None;

    fn new(_session: &Session) -> Self {
        Self::default()
    }

    fn at_moment(_action: &LectureAction) -> AtMoment {
        AtMoment::Keep
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: LectureAction) -> Vec<Action> {
        match action {
            LectureAction::Toggle => {
                self.on = !self.on;
                cx.panes.panel_collapsed = self.on;
                cx.panes.legend = cx.panes.legend || self.on;
                cx.camera.reframe();
                if self.on {
                    cx.camera.zoom(LECTURE_CAMERA_ZOOM);
                }
            }
        }
        Vec::new()
    }
}
