//! The estimate's hat on screen. egui 0.37 dropped the mark-positioned circumflex of "θ̂" at some sizes
//! (12.5 and 13 px among them: egui's body text) although its layout held the glyph (docs/VIEWER.md), so the
//! UI font composes θ + U+0302 into one glyph, θ with the hat over it (also at U+E000, for plotters). This
//! checks, through egui_kittest's wgpu renderer (Mesa's lavapipe in CI), at every half point from 9 to 16
//! points, at 18, 20 and 24 and at the UI scales the viewer ships (1, 1.25, 1.5, lecture mode's 1.65, 2): "θ̂" is drawn
//! pixel for pixel as that composed glyph, which has ink above θ's top and no wider than θ.

use egui_kittest::Harness;
use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
use egui_wgpu::{RendererOptions, WgpuSetup, WgpuSetupExisting};

/// One device for every harness: creating an instance, adapter and device per harness (270 of them) was
/// most of this test's time. Each harness still gets its own egui renderer and font atlas.
fn shared_device() -> WgpuSetupExisting {
    static DEVICE: std::sync::OnceLock<WgpuSetupExisting> = std::sync::OnceLock::new();
    DEVICE
        .get_or_init(|| {
            let state = create_render_state(default_wgpu_setup(), RendererOptions::PREDICTABLE);
            WgpuSetupExisting {
                instance: state.instance,
                adapter: state.adapter,
                device: state.device,
                queue: state.queue,
            }
        })
        .clone()
}

/// `text` as one label at `size` points and `ppp`, a fresh context each time (the font atlas holds only
/// these glyphs: where they land in it was part of what failed); the image and the label's rect.
fn drawn(text: &'static str, size: f32, ppp: f32) -> (image::RgbaImage, egui::Rect) {
    let rect = std::rc::Rc::new(std::cell::Cell::new(egui::Rect::NOTHING));
    let shared = rect.clone();
    let mut h = Harness::builder()
        .renderer(WgpuTestRenderer::from_setup(WgpuSetup::Existing(
            shared_device(),
        )))
        .with_size(egui::vec2(60.0, 2.0 * size + 20.0))
        .with_pixels_per_point(ppp)
        .build_ui(move |ui| {
            mecanum_mrac::viewer::style::apply_style(ui.ctx());
            ui.add_space(0.5 * size);
            shared.set(ui.label(egui::RichText::new(text).size(size)).rect);
        });
    h.run();
    (h.render().expect("render"), rect.get())
}

/// The extent (physical pixels: top, bottom, left, right) of the ink in and just above `rect` (points);
/// ink is anything clearly darker than the panel's grey (outside the panel the image is transparent).
fn ink_extent(
    image: &image::RgbaImage,
    rect: egui::Rect,
    ppp: f32,
) -> Option<(u32, u32, u32, u32)> {
    let rect = rect.with_min_y(rect.min.y - 0.4 * rect.height());
    let (x0, y0) = ((rect.min.x * ppp) as u32, (rect.min.y * ppp) as u32);
    let x1 = ((rect.max.x * ppp).ceil() as u32).min(image.width());
    let y1 = ((rect.max.y * ppp).ceil() as u32).min(image.height());
    let (mut top, mut bottom, mut left, mut right) = (u32::MAX, 0, u32::MAX, 0);
    for y in y0..y1 {
        for x in x0..x1 {
            let p = image.get_pixel(x, y);
            if p[3] == 255 && u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]) < 3 * 225 {
                top = top.min(y);
                bottom = bottom.max(y);
                left = left.min(x);
                right = right.max(x);
            }
        }
    }
    (top != u32::MAX).then_some((top, bottom, left, right))
}

#[test]
fn theta_hat_is_drawn_as_theta_with_the_hat_over_it_at_every_size_and_scale() {
    for ppp in [1.0, 1.25, 1.5, 1.65, 2.0] {
        // Every half point to 16 (egui's text sizes, where it failed), then the lecture sizes.
        let sizes = (18..=32).map(|k| k as f32 * 0.5).chain([18.0, 20.0, 24.0]);
        for size in sizes {
            let what = format!("{size} pt at ×{ppp}");
            let (hat_image, hat_rect) = drawn("θ\u{302}", size, ppp);
            let (composed_image, composed_rect) = drawn("\u{E000}", size, ppp);
            let (plain_image, plain_rect) = drawn("θ", size, ppp);
            assert_eq!(
                hat_rect, composed_rect,
                "{what}: θ̂ and the composed glyph laid out apart"
            );
            assert!(
                hat_image == composed_image,
                "{what}: θ̂ is not drawn as the composed glyph (is its mark left to egui's positioning?)"
            );
            let (c_top, c_bottom, c_left, c_right) =
                ink_extent(&composed_image, composed_rect, ppp)
                    .unwrap_or_else(|| panic!("{what}: nothing drawn for θ̂"));
            let (p_top, p_bottom, p_left, p_right) = ink_extent(&plain_image, plain_rect, ppp)
                .unwrap_or_else(|| panic!("{what}: nothing drawn for θ"));
            assert!(
                c_bottom.abs_diff(p_bottom) <= 1,
                "{what}: θ̂ and θ on different baselines"
            );
            let height = p_bottom - p_top;
            assert!(
                c_top + (height / 6).max(2) <= p_top,
                "{what}: no hat above θ (θ̂ rows {c_top}..{c_bottom}, θ {p_top}..{p_bottom})"
            );
            assert!(
                c_right - c_left <= p_right - p_left + 1 && c_left + 1 >= p_left,
                "{what}: the hat stands beside θ"
            );
        }
    }
}
