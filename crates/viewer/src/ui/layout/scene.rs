//! The scene in the centre of the window: the 3D view (orbit, pan, zoom), the labels the scene asks for,
//! the name of the part under the pointer, the legend, and the messages in its corner.

use crate::features::Action;
use crate::state::ViewerState;
use crate::ui::legend;

/// The central area; returns what the user asked for.
pub fn central(state: &mut ViewerState, root: &mut egui::Ui, narrow: bool) -> Vec<Action> {
    let ctx = root.ctx().clone();
    let mut actions = Vec::new();
    egui::CentralPanel::default()
        .frame(egui::Frame::NONE)
        .show(root, |ui| {
            actions.extend(state.scene_view.show(ui, &mut state.camera));
            if let (Some(rect), Some(camera)) = (state.scene_view.rect, &state.last_scene.camera) {
                mecanum_render::hud::paint_labels(
                    &ui.painter_at(rect),
                    &state.last_scene.labels,
                    camera,
                    rect,
                );
            }
        });
    hover(state, &ctx);
    let Some(rect) = state.scene_view.rect else {
        return actions;
    };
    let facts = legend::LegendFacts {
        second: state.session.second.as_ref().map(|s| s.label.as_str()),
        branch: state.session.branch.is_some(),
        gravity: state.session.world.options.show_gravity,
        force_scale_n_per_m: state.session.world.options.force_scale_n_per_m,
    };
    // On a phone or a small scene the legend starts folded (it would cover most of the scene); one tap
    // opens it.
    let compact = narrow || rect.width() < 700.0 || rect.height() < 400.0;
    let panes = &mut state.panes;
    let shown = if compact {
        panes.legend_narrow
    } else {
        panes.legend
    };
    if legend::legend(&ctx, rect, shown, &facts) {
        if compact {
            panes.legend_narrow = !panes.legend_narrow;
        } else {
            panes.legend = !panes.legend;
        }
    }
    let notice = state.notice();
    let shown_t_s = state.shown_time_s();
    actions.extend(state.corner.show(
        &ctx,
        rect,
        notice.as_ref(),
        &state.session.notices,
        shown_t_s,
    ));
    actions
}

/// The name and a line about the part of the scene under the pointer, beside it (not while dragging).
fn hover(state: &ViewerState, ctx: &egui::Context) {
    if let Some(rect) = state.scene_view.rect
        && let Some(pointer) = ctx.pointer_hover_pos()
        && rect.contains(pointer)
        && !ctx.input(|i| i.pointer.any_down())
        && let Some(part) = state.scene_part_at(pointer)
    {
        egui::Area::new(egui::Id::unique("scene hover"))
            .fixed_pos(pointer + egui::vec2(16.0, 16.0))
            .order(egui::Order::Tooltip)
            .interactable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(&ctx.global_style()).show(ui, |ui| {
                    ui.label(egui::RichText::new(&part.name).strong());
                    ui.label(&part.detail);
                });
            });
    }
}
