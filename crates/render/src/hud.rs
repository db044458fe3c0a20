//! The HUD: an egui overlay drawn by [`EguiPass`] into the same frame (no window needed): time, slope, true and
//! estimated CoG, tracking errors (of both robots when comparing), the last event, the arrow colour legend and
//! the force scale; and the scene's labels (α, uphill, the second robot's name) where the camera sees them.

use super::egui_pass::{EguiPass, ScreenSize};
use mecanum_scene::camera::Camera;
use mecanum_scene::scene::{COMPARE_COLOR, FrameScene, HudInfo, SceneLabel, utilisation_color};

/// egui context and renderer for the overlay.
pub struct Hud {
    ctx: egui::Context,
    painter: EguiPass,
}

fn color32(linear: [f32; 4]) -> egui::Color32 {
    egui::Rgba::from_rgba_unmultiplied(linear[0], linear[1], linear[2], linear[3]).into()
}

impl Hud {
    /// A HUD drawing into targets of `format` (single-sampled).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, format: wgpu::TextureFormat) -> Self {
        let ctx = egui::Context::default();
        crate::fonts::install(&ctx);
        ctx.set_visuals(egui::Visuals::light());
        let painter = EguiPass::new(device, queue, format);
        Self { ctx, painter }
    }

    /// Pixels per point for a frame `height` px tall: 1 at 720 p, never below 1 so text stays crisp.
    pub fn pixels_per_point(height: u32) -> f32 {
        (height as f32 / 720.0).clamp(1.0, 3.0)
    }

    /// Draws the overlay for `scene` on top of what `view` already holds.
    pub fn render(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        size: (u32, u32),
        scene: &FrameScene,
    ) {
        let ppp = Self::pixels_per_point(size.1);
        let mut input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size.0 as f32 / ppp, size.1 as f32 / ppp),
            )),
            ..Default::default()
        };
        if let Some(viewport) = input.viewports.get_mut(&egui::ViewportId::ROOT) {
            viewport.native_pixels_per_point = Some(ppp);
        }
        let mut output = self.ctx.run_ui(input, |ui| {
            // The labels first, so that the HUD's panel covers any that fall under it.
            paint_labels(
                ui.painter(),
                &scene.labels,
                &scene.camera,
                egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(size.0 as f32 / ppp, size.1 as f32 / ppp),
                ),
            );
            hud_contents(ui, &scene.hud);
        });
        let primitives = self
            .ctx
            .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
        self.painter.set_textures(&output.textures_delta);
        let screen = ScreenSize {
            size_px: [size.0, size.1],
            pixels_per_point: output.pixels_per_point,
        };
        self.painter.paint(encoder, view, &primitives, screen);
        self.painter.free_textures(&output.textures_delta);
        // epaint asserts (in debug builds) that every delta was taken.
        output.textures_delta.clear();
    }
}

/// Which colour a HUD line takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    /// Near black.
    Strong,
    /// The second robot's colour.
    Compare,
    /// egui's text colour.
    Plain,
    /// A warning's red.
    Warning,
}

/// The HUD's words, apart from how they are drawn (so that they can be tested).
#[derive(Debug, Clone, PartialEq)]
pub struct HudText {
    /// The lines above the arrow key, in order.
    pub lines: Vec<(String, Tone)>,
    /// The arrow key's swatches' labels.
    pub key: [&'static str; 3],
    /// The force scale.
    pub scale: String,
    /// The four wheels' utilisation.
    pub utilisation: String,
    /// The feasibility line.
    pub rho: (String, Tone),
}

/// What the HUD says about `info`.
pub fn hud_text(info: &HudInfo) -> HudText {
    let mut lines = vec![
        (format!("t = {:7.2} s", info.t_s), Tone::Strong),
        (
            format!(
                "α = {:6.2}°  ({:.4} rad)",
                info.slope_rad.to_degrees(),
                info.slope_rad
            ),
            Tone::Strong,
        ),
        (
            format!("CoG true  ({:+.3}, {:+.3}) m", info.cog_m[0], info.cog_m[1]),
            Tone::Strong,
        ),
        (
            info.estimated_cog.describe(info.mass_estimate_kg),
            Tone::Strong,
        ),
        (
            format!(
                "error x {:+7.2} cm  y {:+7.2} cm  φ {:+7.2} mrad",
                info.errors[0] * 100.0,
                info.errors[1] * 100.0,
                info.errors[2] * 1000.0
            ),
            Tone::Strong,
        ),
    ];
    if let Some((label, e)) = &info.compare {
        lines.push((
            format!(
                "{label}: error x {:+7.2} cm  y {:+7.2} cm  φ {:+7.2} mrad",
                e[0] * 100.0,
                e[1] * 100.0,
                e[2] * 1000.0
            ),
            Tone::Compare,
        ));
    }
    if let Some((name, t)) = &info.last_event {
        lines.push((format!("event: {name} at {t:.2} s"), Tone::Strong));
    }
    let u = info.utilisation;
    let rho = format!("ρ {:.2}: best any split could do", info.rho);
    HudText {
        lines,
        key: ["0", "0.6", "1 saturated"],
        scale: format!("scale {:.0} N per m", info.force_scale_n_per_m),
        utilisation: format!("use {:.2} {:.2} {:.2} {:.2}", u[0], u[1], u[2], u[3]),
        rho: if info.rho > 1.0 {
            (format!("{rho}, > 1: beyond friction"), Tone::Warning)
        } else {
            (rho, Tone::Plain)
        },
    }
}

fn hud_contents(ui: &mut egui::Ui, info: &HudInfo) {
    let text = hud_text(info);
    let frame = egui::Frame::new()
        .fill(egui::Color32::from_rgba_unmultiplied(255, 255, 255, 215))
        .corner_radius(6.0)
        .inner_margin(egui::Margin::same(8))
        .outer_margin(egui::Margin::same(8));
    let label = |ui: &mut egui::Ui, words: &str, tone: Tone| {
        match tone {
            Tone::Strong => {
                ui.label(egui::RichText::new(words).color(egui::Color32::from_gray(20)))
            }
            Tone::Compare => {
                let [r, g, b] = [COMPARE_COLOR.0, COMPARE_COLOR.1, COMPARE_COLOR.2];
                ui.label(egui::RichText::new(words).color(egui::Color32::from_rgb(r, g, b)))
            }
            Tone::Plain => ui.label(words),
            Tone::Warning => {
                ui.label(egui::RichText::new(words).color(egui::Color32::from_rgb(190, 30, 30)))
            }
        };
    };
    frame.show(ui, |ui| {
        for (words, tone) in &text.lines {
            label(ui, words, *tone);
        }
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            ui.label("arrows |u_s|/μN:");
            for (u, words) in [0.0, 0.6, 1.0].into_iter().zip(text.key) {
                let (rect, _) =
                    ui.allocate_exact_size(egui::vec2(14.0, 10.0), egui::Sense::hover());
                ui.painter()
                    .rect_filled(rect, 2.0, color32(utilisation_color(u)));
                ui.label(words);
            }
        });
        ui.horizontal(|ui| {
            ui.label(&text.scale);
            ui.label(&text.utilisation);
        });
        label(ui, &text.rho.0, text.rho.1);
    });
}

/// Paints `labels` where `camera` projects them into `rect` (egui points), each on a light plate.
pub fn paint_labels(
    painter: &egui::Painter,
    labels: &[SceneLabel],
    camera: &Camera,
    rect: egui::Rect,
) {
    let (w, h) = (rect.width().max(1.0), rect.height().max(1.0));
    for label in labels {
        // Projected in points: the aspect ratio is what matters.
        let Some((x, y)) =
            camera.project_to_pixel(label.world_m, w.round() as u32, h.round() as u32)
        else {
            continue;
        };
        let at = rect.min + egui::vec2(x, y);
        if !rect.contains(at) {
            continue;
        }
        let [r, g, b] = label.color;
        let galley = painter.layout_no_wrap(
            label.text.clone(),
            egui::FontId::proportional(15.0),
            egui::Color32::from_rgb(r, g, b),
        );
        let text_rect = egui::Align2::CENTER_CENTER.anchor_size(at, galley.size());
        painter.rect_filled(
            text_rect.expand(3.0),
            3.0,
            egui::Color32::from_rgba_unmultiplied(255, 255, 255, 200),
        );
        painter.galley(text_rect.min, galley, egui::Color32::from_rgb(r, g, b));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_core::sim::CogEstimate;

    fn info() -> HudInfo {
        HudInfo {
            t_s: 12.345,
            slope_rad: 10_f64.to_radians(),
            cog_m: [0.1, -0.05],
            estimated_cog: CogEstimate::Shown([0.0987, -0.0512]),
            mass_estimate_kg: 19.5,
            errors: [0.0123, -0.004, 0.0021],
            force_scale_n_per_m: 27.0,
            utilisation: [0.1, 0.25, 1.0, 0.5],
            rho: 0.8,
            compare: None,
            last_event: None,
        }
    }

    #[test]
    fn the_hud_says_time_slope_cog_errors_scale_and_feasibility_in_their_units() {
        let text = hud_text(&info());
        let lines: Vec<&str> = text.lines.iter().map(|(l, _)| l.as_str()).collect();
        assert_eq!(
            lines,
            [
                "t =   12.35 s",
                "α =  10.00°  (0.1745 rad)",
                "CoG true  (+0.100, -0.050) m",
                "CoG from θ\u{302}  (+0.099, -0.051) m",
                "error x   +1.23 cm  y   -0.40 cm  φ   +2.10 mrad",
            ]
        );
        assert_eq!(text.scale, "scale 27 N per m");
        assert_eq!(text.utilisation, "use 0.10 0.25 1.00 0.50");
        assert_eq!(
            text.rho,
            ("ρ 0.80: best any split could do".to_string(), Tone::Plain)
        );
        assert_eq!(text.key, ["0", "0.6", "1 saturated"]);
    }

    #[test]
    fn the_second_robot_an_event_beyond_friction_and_a_missing_estimate_are_said() {
        let mut i = info();
        i.compare = Some(("adaptation off".to_string(), [0.5, -1.077, 0.0]));
        i.last_event = Some(("push".to_string(), 20.0));
        i.rho = 1.25;
        i.estimated_cog = CogEstimate::Undefined(-0.3);
        let text = hud_text(&i);
        assert_eq!(
            text.lines[3].0,
            "CoG from θ\u{302}  none yet: mass estimate θ\u{302}₁ = -0.30 kg ≤ 0"
        );
        assert_eq!(
            text.lines[5],
            (
                "adaptation off: error x  +50.00 cm  y -107.70 cm  φ   +0.00 mrad".to_string(),
                Tone::Compare
            )
        );
        assert_eq!(text.lines[6].0, "event: push at 20.00 s");
        assert_eq!(
            text.rho,
            (
                "ρ 1.25: best any split could do, > 1: beyond friction".to_string(),
                Tone::Warning
            )
        );
    }
}
