//! Composes a viewer frame into a persistent window image: the 3D scene in the central area, egui over it, and
//! only the pixels that changed since the last frame painted again (see [`super::damage`]).
//!
//! The window image outlives the frame, unlike a swapchain texture, so unchanged UI pixels can stay. The window
//! loop then copies it (or, where the surface takes no copies, draws it) into the surface; a screenshot reads it
//! back, so it is exactly what the window showed. No winit here: the offscreen tests drive the same code.

use super::damage::{self, PixelRect};
use crate::render::egui_painter::{EguiPainter, ScreenSize};
use crate::render::offscreen::{OffscreenError, OffscreenTarget};
use crate::render::renderer::Renderer;
use crate::render::scene::FrameScene;
use egui::epaint::{ClippedShape, Shape};

/// At most this many separately painted rectangles per frame; more are merged.
const MAX_REGIONS: usize = 8;

/// The physical pixels of the central area `rect` (egui points), rounded to the nearest pixel edge and kept
/// inside the `size_px` window; `None` for an empty window.
pub fn scene_pixels(
    rect: egui::Rect,
    pixels_per_point: f32,
    size_px: [u32; 2],
) -> Option<PixelRect> {
    let [width, height] = size_px;
    if width == 0 || height == 0 {
        return None;
    }
    let ppp = pixels_per_point;
    let x = ((rect.min.x * ppp).round().max(0.0) as u32).min(width - 1);
    let y = ((rect.min.y * ppp).round().max(0.0) as u32).min(height - 1);
    let w = ((rect.width() * ppp).round().max(0.0) as u32).clamp(1, width - x);
    let h = ((rect.height() * ppp).round().max(0.0) as u32).clamp(1, height - y);
    PixelRect::new([x, y], [w, h])
}

/// What egui produced for one frame (from [`egui::FullOutput`]).
#[derive(Clone)]
pub struct UiFrame {
    /// egui's shapes, in paint order.
    pub shapes: Vec<ClippedShape>,
    /// Font atlas and image updates.
    pub textures_delta: egui::TexturesDelta,
    /// Physical pixels per point, typically 1 to 3.
    pub pixels_per_point: f32,
}

/// What a frame cost, for the frame-time report and the tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Rectangles painted again.
    pub regions: usize,
    /// Pixels painted again (scene area included).
    pub repainted_px: u64,
    /// Pixels in the window.
    pub window_px: u64,
    /// Triangles egui painted.
    pub ui_triangles: usize,
    /// The whole window was painted (first frame, resize, scale or font change, or damage tracking off).
    pub full: bool,
}

struct PreviousFrame {
    shapes: Vec<ClippedShape>,
    pixels_per_point: f32,
    scene_px: Option<PixelRect>,
}

/// The persistent window image and what paints into it.
pub struct Compositor {
    device: wgpu::Device,
    format: wgpu::TextureFormat,
    scene: Renderer,
    painter: EguiPainter,
    scene_target: Option<(wgpu::Texture, wgpu::TextureView)>,
    window: Option<OffscreenTarget>,
    previous: Option<PreviousFrame>,
    damage_tracking: bool,
    background: egui::Color32,
}

impl Compositor {
    /// A compositor for a window of `format` (a plain 8-bit format for egui to blend in gamma space); the scene
    /// is drawn with `msaa_samples` (1 or 4) and the window cleared to `background` (egui's panel fill).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        msaa_samples: u32,
        background: egui::Color32,
    ) -> Self {
        Self {
            device: device.clone(),
            format,
            // The scene in the sRGB twin of the window's format: the rasteriser encodes (cheaper than the shader
            // doing it on the software adapters), and the copy into the window image moves the encoded bytes.
            scene: Renderer::new(device, queue, format.add_srgb_suffix(), msaa_samples),
            painter: EguiPainter::new(device, queue, format),
            scene_target: None,
            window: None,
            previous: None,
            damage_tracking: true,
            background,
        }
    }

    /// Turns damage tracking on (the default) or off (every frame painted whole, for comparison).
    pub fn set_damage_tracking(&mut self, on: bool) {
        self.damage_tracking = on;
    }

    /// The window image, once a frame has been recorded.
    pub fn window_image(&self) -> Option<&OffscreenTarget> {
        self.window.as_ref()
    }

    /// Records a frame of `size_px` into the window image: `scene` (with the physical-pixel rectangle it fills,
    /// cut to the window) rendered and copied in, then the egui shapes over every changed region.
    ///
    /// # Errors
    /// [`OffscreenError`] when the window image cannot be created at `size_px` (zero or beyond the device limit).
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        ctx: &egui::Context,
        size_px: [u32; 2],
        scene: Option<(&FrameScene, PixelRect)>,
        mut ui: UiFrame,
    ) -> Result<FrameStats, OffscreenError> {
        let ppp = ui.pixels_per_point;
        let atlas_changed = !ui.textures_delta.set.is_empty();
        // Textures first (and whatever happens next): a lost font-atlas update would lose glyphs for good.
        let freed = std::mem::take(&mut ui.textures_delta.free);
        self.update_textures(&mut ui.textures_delta);
        let recreated = self.ensure_window(size_px)?;
        let Some(screen_rect) = PixelRect::full(size_px) else {
            return Err(OffscreenError::Size {
                width: size_px[0],
                height: size_px[1],
                max: self.device.limits().max_texture_dimension_2d,
            });
        };
        // A scene rectangle reaching outside the window is cut to it.
        let scene = scene.and_then(|(s, rect)| rect.intersection(&screen_rect).map(|r| (s, r)));
        let scene_px = scene.map(|(_, rect)| rect);
        let full = !self.damage_tracking
            || recreated
            || atlas_changed
            || self
                .previous
                .as_ref()
                .is_none_or(|p| p.pixels_per_point != ppp);
        let mut regions = match (&self.previous, full) {
            (Some(previous), false) => {
                let mut regions =
                    damage::changed_regions(&previous.shapes, &ui.shapes, ppp, size_px);
                if previous.scene_px != scene_px {
                    regions.extend(previous.scene_px);
                }
                regions.extend(scene_px);
                damage::disjoint(regions, MAX_REGIONS)
            }
            _ => vec![screen_rect],
        };
        regions.retain(|r| r.intersects(&screen_rect));

        if let Some((frame_scene, rect)) = scene {
            let (texture, view) = self.scene_target(rect.size());
            self.scene.render(
                encoder,
                &view,
                (rect.size()[0], rect.size()[1]),
                frame_scene,
            );
            if let Some(window) = &self.window {
                encoder.copy_texture_to_texture(
                    texture.as_image_copy(),
                    wgpu::TexelCopyTextureInfo {
                        texture: window.texture(),
                        mip_level: 0,
                        origin: wgpu::Origin3d {
                            x: rect.min[0],
                            y: rect.min[1],
                            z: 0,
                        },
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::Extent3d {
                        width: rect.size()[0],
                        height: rect.size()[1],
                        depth_or_array_layers: 1,
                    },
                );
            }
        }

        // Each region: the background where the scene is not, then every shape that reaches into it, clipped
        // to it. The regions are disjoint, so no pixel is blended twice.
        let mut painted = Vec::new();
        let footprints: Vec<Option<PixelRect>> = ui
            .shapes
            .iter()
            .map(|shape| damage::footprint(shape, ppp, size_px))
            .collect();
        for region in &regions {
            let pieces = match scene_px {
                Some(scene_rect) => region.minus(&scene_rect),
                None => vec![*region],
            };
            for piece in pieces {
                let rect = piece.to_points(ppp);
                painted.push(ClippedShape::new(
                    rect,
                    Shape::rect_filled(rect, 0.0, self.background),
                ));
            }
            let region_points = region.to_points(ppp);
            for (shape, footprint) in ui.shapes.iter().zip(&footprints) {
                let clip_rect = shape.clip_rect.intersect(region_points);
                if clip_rect.is_positive() && footprint.is_some_and(|f| f.intersects(region)) {
                    painted.push(ClippedShape {
                        clip_rect,
                        ..shape.clone()
                    });
                }
            }
        }
        let primitives = ctx.tessellate(painted, ppp);

        let ui_triangles = primitives
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(mesh) => mesh.indices.len() / 3,
                egui::epaint::Primitive::Callback(_) => 0,
            })
            .sum();
        if let Some(window) = &self.window {
            self.painter.paint(
                encoder,
                window.view(),
                wgpu::LoadOp::Load,
                &primitives,
                ScreenSize {
                    size_px,
                    pixels_per_point: ppp,
                },
            );
        }
        // Freed after this frame's draws were recorded (wgpu keeps them alive until the GPU is done).
        let mut freed_delta = egui::TexturesDelta::default();
        freed_delta.free = freed;
        let mut freed = freed_delta;
        self.painter.free_textures(&freed);
        freed.clear();
        self.previous = Some(PreviousFrame {
            shapes: ui.shapes,
            pixels_per_point: ppp,
            scene_px,
        });
        Ok(FrameStats {
            regions: regions.len(),
            repainted_px: regions.iter().map(PixelRect::area).sum(),
            window_px: screen_rect.area(),
            ui_triangles,
            full,
        })
    }

    /// Applies egui's texture updates and frees (and empties `delta`); [`Self::record`] does this itself, a
    /// frame that is skipped (no surface texture) must still call it.
    pub fn update_textures(&mut self, delta: &mut egui::TexturesDelta) {
        self.painter.update_textures(delta);
        self.painter.free_textures(delta);
        delta.clear();
    }

    /// Makes sure the window image is `size_px`; true when it was (re)created, so nothing in it can be kept.
    fn ensure_window(&mut self, size_px: [u32; 2]) -> Result<bool, OffscreenError> {
        if self
            .window
            .as_ref()
            .is_some_and(|w| w.size() == (size_px[0], size_px[1]))
        {
            return Ok(false);
        }
        self.window = None;
        self.window = Some(OffscreenTarget::with_format(
            &self.device,
            size_px[0],
            size_px[1],
            self.format,
        )?);
        Ok(true)
    }

    /// The scene texture for `size_px`, re-created when the size changes.
    fn scene_target(&mut self, size_px: [u32; 2]) -> (wgpu::Texture, wgpu::TextureView) {
        if let Some((texture, view)) = &self.scene_target
            && [texture.width(), texture.height()] == size_px
        {
            return (texture.clone(), view.clone());
        }
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer scene"),
            size: wgpu::Extent3d {
                width: size_px[0],
                height: size_px[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.scene.color_format(),
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        self.scene_target = Some((texture.clone(), view.clone()));
        (texture, view)
    }
}
