//! `window.mecanumStatus()`: a small read-only view of the page for scripts and tests, as a JSON string.
//!
//! Fields: `t_s` (simulated time, s), `slope_rad` (the plant's slope α), `theta_hat` (the seven estimates),
//! `scenario` (its name), `backend` (`"webgpu"`, `"webgl2"`, or `""` before an adapter), `errors` (the
//! messages the page shows the user, in order), `status` (the viewer's status line), `playing`, `frames`
//! (presented so far), `first_frame_ms` (when the first was presented, ms since the page started loading) and
//! `frame_ms_median` (the median interval of the last 120 presents, ms), `robot_px` (where the robot's deck
//! centre is drawn, CSS px from the page's top left; `null` off screen), `scene_px` (the 3D scene's rectangle,
//! `[x0, y0, x1, y1]` CSS px), `camera_azimuth_rad` (where the camera looks from) and `drawer_open` (the
//! control panel's drawer on a phone-sized page).
//!
//! `window.mecanumWidgets()`: the panel's widgets as a JSON list of `{role, label, value, rect}` (`rect` =
//! `[x0, y0, x1, y1]`, CSS px), from egui's AccessKit tree, for scripts that click and drag by label. The
//! first call switches the tree on; it fills from the next frame.

use std::cell::RefCell;

/// What the page reports.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Status {
    /// Simulated time, s.
    pub t_s: f64,
    /// The plant's slope, rad.
    pub slope_rad: f64,
    /// θ̂, seven numbers.
    pub theta_hat: Vec<f64>,
    /// The scenario's name.
    pub scenario: String,
    /// `webgpu` or `webgl2`; empty until an adapter answers.
    pub backend: String,
    /// The messages shown in the page.
    pub errors: Vec<String>,
    /// The viewer's status line.
    #[serde(rename = "status")]
    pub status_line: String,
    /// The simulation is running.
    pub playing: bool,
    /// Frames presented.
    pub frames: u64,
    /// When the first frame was presented, ms since the page started loading.
    pub first_frame_ms: Option<f64>,
    /// Median interval between the last 120 presents, ms.
    pub frame_ms_median: Option<f64>,
    /// Where the robot's deck centre is drawn, CSS px.
    pub robot_px: Option<[f32; 2]>,
    /// The 3D scene's rectangle, CSS px: x0, y0, x1, y1.
    pub scene_px: Option<[f32; 4]>,
    /// The camera's azimuth, rad.
    pub camera_azimuth_rad: f32,
    /// The control panel's drawer is open (phone-sized page).
    pub drawer_open: bool,
}

/// One widget of the panel.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Widget {
    /// AccessKit's role (`Slider`, `Button`, ...).
    pub role: String,
    /// Its label.
    pub label: String,
    /// Its numeric value (sliders, drag values).
    pub value: Option<f64>,
    /// Its rectangle, CSS px: x0, y0, x1, y1.
    pub rect: [f64; 4],
}

thread_local! {
    static STATUS: RefCell<Status> = RefCell::new(Status::default());
    static WIDGETS: RefCell<Option<Vec<Widget>>> = const { RefCell::new(None) };
}

/// The widgets as JSON; asks for them from the next frame on.
pub fn widgets_json() -> String {
    WIDGETS.with(|w| {
        let mut w = w.borrow_mut();
        let list = w.get_or_insert_with(Vec::new);
        serde_json::to_string(&*list).unwrap_or_else(|_| "[]".to_string())
    })
}

/// Whether a script asked for the widgets.
pub fn widgets_wanted() -> bool {
    WIDGETS.with(|w| w.borrow().is_some())
}

/// This frame's widgets, from egui's AccessKit tree: each named by its own label or by the widgets it is
/// labelled by (a slider by the text beside it), as a screen reader names it.
pub fn set_widgets(update: &egui::accesskit::TreeUpdate) {
    let text: std::collections::HashMap<_, _> = update
        .nodes
        .iter()
        .filter_map(|(id, node)| Some((*id, node.label().or(node.value())?)))
        .collect();
    let list = update
        .nodes
        .iter()
        .filter_map(|(_, node)| {
            let rect = node.bounds()?;
            let label = match node.label() {
                Some(label) => label.to_string(),
                None => {
                    let parts: Vec<&str> = node
                        .labelled_by()
                        .iter()
                        .filter_map(|id| text.get(id).copied())
                        .collect();
                    if parts.is_empty() {
                        return None;
                    }
                    parts.join(" ")
                }
            };
            Some(Widget {
                role: format!("{:?}", node.role()),
                label,
                value: node.numeric_value(),
                rect: [rect.x0, rect.y0, rect.x1, rect.y1],
            })
        })
        .collect();
    WIDGETS.with(|w| *w.borrow_mut() = Some(list));
}

/// Changes the status.
pub fn update(change: impl FnOnce(&mut Status)) {
    STATUS.with(|s| change(&mut s.borrow_mut()));
}

/// The status as JSON.
pub fn json() -> String {
    STATUS.with(|s| {
        serde_json::to_string(&*s.borrow()).unwrap_or_else(|e| format!("{{\"errors\":[\"{e}\"]}}"))
    })
}
