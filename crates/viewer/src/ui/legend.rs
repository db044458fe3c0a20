//! The legend over the scene: every element the 3D view draws, with its colour or line style, so that a
//! room can name what it sees without reading `scene.rs`.

use mecanum_scene::scene::{
    self, BRANCH_COLOR, COG_YELLOW, COMPARE_COLOR, DECK_COLOR, EVENT_COLOR, GHOST_COLOR,
    GRAVITY_COLOR, MARK_COLOR, PUSH_COLOR, REFERENCE_COLOR, TRAIL_COLOR, UPHILL_COLOR,
};

/// What the scene holds this frame, for the entries that come and go.
#[derive(Debug, Clone, Copy, Default)]
pub struct LegendFacts<'a> {
    /// The comparison robot's name, when there is one.
    pub second: Option<&'a str>,
    /// The faint old branch is drawn.
    pub branch: bool,
    /// The gravity arrow is drawn.
    pub gravity: bool,
    /// The force arrows' scale, N per metre of arrow.
    pub force_scale_n_per_m: f32,
}

/// How an entry's swatch is drawn.
#[derive(Debug, Clone, Copy)]
enum Swatch {
    Fill((u8, u8, u8)),
    Line((u8, u8, u8)),
    Dashed((u8, u8, u8)),
    /// The quartered yellow-and-black CoG pattern: a ball, or a ring.
    Cog {
        ring: bool,
    },
    /// The arrows' colour scale.
    Scale,
}

fn colour((r, g, b): (u8, u8, u8)) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}

fn paint(painter: &egui::Painter, rect: egui::Rect, swatch: Swatch) {
    let mid = rect.left_center();
    let right = rect.right_center();
    match swatch {
        Swatch::Fill(c) => {
            painter.rect_filled(rect.shrink2(egui::vec2(2.0, 3.0)), 2.0, colour(c));
        }
        Swatch::Line(c) => {
            painter.line_segment([mid, right], egui::Stroke::new(4.0, colour(c)));
        }
        Swatch::Dashed(c) => {
            let stroke = egui::Stroke::new(3.0, colour(c));
            let w = rect.width() / 5.0;
            for k in [0.0, 2.0, 4.0] {
                let a = mid + egui::vec2(k * w, 0.0);
                painter.line_segment([a, a + egui::vec2(w, 0.0)], stroke);
            }
        }
        Swatch::Cog { ring } => {
            let r = rect.height() * 0.38;
            let c = rect.center();
            if ring {
                painter.circle_stroke(c, r, egui::Stroke::new(2.5, colour(COG_YELLOW)));
                painter.circle_stroke(c, r - 2.5, egui::Stroke::new(1.0, egui::Color32::BLACK));
            } else {
                painter.circle_filled(c, r, colour(COG_YELLOW));
                painter.circle_stroke(c, r, egui::Stroke::new(1.5, egui::Color32::BLACK));
            }
        }
        Swatch::Scale => {
            let steps = 12;
            let w = rect.width() / steps as f32;
            for k in 0..steps {
                let u = f64::from(k as f32 / (steps - 1) as f32);
                let [r, g, b, _] = scene::utilisation_color(u);
                let c: egui::Color32 = egui::Rgba::from_rgb(r, g, b).into();
                let x = rect.left() + k as f32 * w;
                let cell = egui::Rect::from_min_max(
                    egui::pos2(x, rect.top() + 3.0),
                    egui::pos2(x + w + 0.5, rect.bottom() - 3.0),
                );
                painter.rect_filled(cell, 0.0, c);
            }
        }
    }
}

/// The entries for `facts`, in reading order.
fn entries(facts: &LegendFacts<'_>) -> Vec<(Swatch, String)> {
    let mut list = vec![
        (
            Swatch::Fill(DECK_COLOR),
            "robot (wheels numbered 1–4)".to_owned(),
        ),
        (
            Swatch::Fill(GHOST_COLOR),
            "desired pose q_d (translucent)".to_owned(),
        ),
        (Swatch::Dashed(REFERENCE_COLOR), "reference path".to_owned()),
        (
            Swatch::Line(TRAIL_COLOR),
            "trail: where the robot went".to_owned(),
        ),
    ];
    if facts.branch {
        list.push((
            Swatch::Line(BRANCH_COLOR),
            "old branch (before “continue from here”)".to_owned(),
        ));
    }
    if let Some(name) = facts.second {
        list.push((
            Swatch::Fill(COMPARE_COLOR),
            format!("comparison robot: {name}"),
        ));
    }
    list.extend([
        (Swatch::Cog { ring: false }, "true CoG (ball)".to_owned()),
        (
            Swatch::Cog { ring: true },
            "CoG implied by θ\u{302} (rings; none while θ\u{302}₁ ≤ 0)".to_owned(),
        ),
        (
            Swatch::Scale,
            "wheel force u_s, colour |u_s|/μN: 0 · 0.6 · 1 (slipping)".to_owned(),
        ),
        (
            Swatch::Line(MARK_COLOR),
            format!(
                "arrow length {} per m; dark tick: friction limit μN",
                mecanum_scene::axis::with_unit(f64::from(facts.force_scale_n_per_m), "N")
            ),
        ),
        (
            Swatch::Fill(UPHILL_COLOR),
            "chevrons: uphill (+Y)".to_owned(),
        ),
        (Swatch::Line(MARK_COLOR), "wedge: slope angle α".to_owned()),
        (
            Swatch::Fill(EVENT_COLOR),
            "pin: where an event fired".to_owned(),
        ),
        (
            Swatch::Line(PUSH_COLOR),
            format!(
                "push: arrow into the robot for {:.0} s, {} per N·s",
                scene::PUSH_SHOWN_S,
                mecanum_scene::axis::with_unit(f64::from(scene::PUSH_M_PER_NS) * 100.0, "cm")
            ),
        ),
    ]);
    if facts.gravity {
        list.push((
            Swatch::Line(GRAVITY_COLOR),
            "gravity m·g·sin α at the CoG".to_owned(),
        ));
    }
    list
}

/// Draws the legend in the bottom-left corner of `scene` when `shown`, with the button that hides or shows
/// it; returns whether the button was clicked.
pub fn legend(
    ctx: &egui::Context,
    scene: egui::Rect,
    shown: bool,
    facts: &LegendFacts<'_>,
) -> bool {
    let mut toggled = false;
    egui::Area::new(egui::Id::unique("scene legend"))
        .pivot(egui::Align2::LEFT_BOTTOM)
        .fixed_pos(scene.left_bottom() + egui::vec2(8.0, -8.0))
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(egui::Color32::from_rgba_unmultiplied(255, 255, 255, 225))
                .stroke(egui::Stroke::new(1.0, egui::Color32::from_gray(170)))
                .inner_margin(egui::Margin::same(6))
                .show(ui, |ui| {
                    if shown {
                        let row_h = ui.text_style_height(&egui::TextStyle::Body) + 2.0;
                        let list = entries(facts);
                        // Two columns on a wide scene, so that the legend covers a band along the bottom
                        // rather than a third of the view (lecture mode's large text included).
                        let columns = if scene.width() > 900.0 { 2 } else { 1 };
                        let per_column = list.len().div_ceil(columns);
                        egui::Grid::new("legend entries").show(ui, |ui| {
                            for row in 0..per_column {
                                for column in 0..columns {
                                    let Some((swatch, text)) = list.get(column * per_column + row)
                                    else {
                                        continue;
                                    };
                                    ui.horizontal(|ui| {
                                        let (rect, _) = ui.allocate_exact_size(
                                            egui::vec2(2.2 * row_h, row_h),
                                            egui::Sense::hover(),
                                        );
                                        paint(ui.painter(), rect, *swatch);
                                        ui.label(text.as_str());
                                    });
                                }
                                ui.end_row();
                            }
                        });
                    }
                    let label = if shown { "hide legend" } else { "legend" };
                    toggled = ui.small_button(label).clicked();
                });
        });
    toggled
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_entries_follow_what_is_drawn() {
        let plain = entries(&LegendFacts {
            force_scale_n_per_m: 27.0,
            ..LegendFacts::default()
        });
        let text: Vec<&str> = plain.iter().map(|(_, t)| t.as_str()).collect();
        assert!(text.iter().any(|t| t.contains("arrow length 27 N per m")));
        assert!(
            !text
                .iter()
                .any(|t| t.contains("comparison robot") || t.contains("old branch"))
        );
        let full = entries(&LegendFacts {
            second: Some("adaptation off"),
            branch: true,
            gravity: true,
            force_scale_n_per_m: 27.0,
        });
        assert_eq!(full.len(), plain.len() + 3);
        assert!(
            full.iter()
                .any(|(_, t)| t == "comparison robot: adaptation off")
        );
    }
}
