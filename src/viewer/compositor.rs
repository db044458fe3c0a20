//! Composes a viewer frame into a persistent window image: egui painted by egui-wgpu, the 3D scene placed by an
//! `egui_wgpu::Callback` in the central area, and only the pixels that changed since the last frame painted
//! again (see [`super::damage`]).
//!
//! The scene's callback renders in `prepare` (shadow and scene passes into the scene texture) and copies the
//! result into the window image at its rectangle, so its pixels reach the window without being shaded again;
//! `paint` then has nothing left to draw. The window image outlives the frame, unlike a swapchain texture, so
//! unchanged UI pixels can stay. The window loop copies it (or, where the surface takes no copies, blits it)
//! into the surface; a screenshot reads it back, so it is exactly what the window showed. No winit here: the
//! offscreen tests drive the same code.

use super::damage::{self, PixelRect};
use crate::render::egui_pass::{EguiPass, ScreenSize};
use crate::render::offscreen::{OffscreenError, OffscreenTarget};
use crate::render::renderer::Renderer;
use crate::render::scene::FrameScene;
use egui::epaint::ClippedShape;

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

/// What the scene callback draws with, kept in egui-wgpu's callback resources.
struct SceneResources {
    renderer: Renderer,
    target: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// This frame's scene, until the callback has drawn it.
    pending: Option<FrameScene>,
    /// The window image the scene is copied into.
    window: Option<wgpu::Texture>,
}

impl SceneResources {
    /// Renders the pending scene (if there is one) into the scene texture and copies the texture into the
    /// window image at `rect`; with none pending, the last scene drawn is copied again (what the region held).
    fn draw(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, rect: PixelRect) {
        let Some(window) = self.window.clone() else {
            return;
        };
        let fresh = self
            .target
            .as_ref()
            .is_none_or(|(t, _)| [t.width(), t.height()] != rect.size());
        let (texture, view) = self.target(device, rect.size());
        let [width, height] = rect.size();
        match self.pending.take() {
            Some(frame) => self
                .renderer
                .render(encoder, &view, (width, height), &frame),
            // A new texture has nothing in it to copy yet.
            None if fresh => return,
            None => {}
        }
        encoder.copy_texture_to_texture(
            texture.as_image_copy(),
            wgpu::TexelCopyTextureInfo {
                texture: &window,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: rect.min[0],
                    y: rect.min[1],
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// The scene texture for `size_px`, re-created when the size changes.
    fn target(
        &mut self,
        device: &wgpu::Device,
        size_px: [u32; 2],
    ) -> (wgpu::Texture, wgpu::TextureView) {
        if let Some((texture, view)) = &self.target
            && [texture.width(), texture.height()] == size_px
        {
            return (texture.clone(), view.clone());
        }
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer scene"),
            size: wgpu::Extent3d {
                width: size_px[0],
                height: size_px[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.renderer.color_format(),
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        self.target = Some((texture.clone(), view.clone()));
        (texture, view)
    }
}

/// The 3D scene as an egui shape: the UI adds it where the scene goes (the central area, on whole pixels).
pub struct SceneCallback {
    rect: egui::Rect,
}

impl SceneCallback {
    /// The scene filling `rect` (egui points).
    pub fn shape(rect: egui::Rect) -> egui::Shape {
        egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(rect, Self { rect }))
    }
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        _queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        // Called once per damaged region the scene reaches into; only the first call has a pending scene.
        let rect = scene_pixels(self.rect, screen.pixels_per_point, screen.size_in_pixels);
        if let (Some(scene), Some(rect)) = (resources.get_mut::<SceneResources>(), rect) {
            scene.draw(device, encoder, rect);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        _pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        // The pixels were copied into the window image in `prepare`.
    }
}

/// The persistent window image and what paints into it.
pub struct Compositor {
    device: wgpu::Device,
    format: wgpu::TextureFormat,
    painter: EguiPass,
    window: Option<OffscreenTarget>,
    /// The window-sized background colour, copied under the UI wherever a region is repainted.
    backdrop: Option<wgpu::Texture>,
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
        // The scene in the sRGB twin of the window's format: the rasteriser encodes (cheaper than the shader
        // doing it on the software adapters), and the copy into the window image moves the encoded bytes.
        let scene_format = format.add_srgb_suffix();
        Self::with_scene_format(
            device,
            queue,
            format,
            scene_format,
            msaa_samples,
            background,
        )
    }

    /// As [`Compositor::new`], with the scene drawn in `scene_format`: `format` itself where a copy from its
    /// sRGB twin is refused (WebGL2 copies only between formats of the same encoding), the shader encoding.
    pub fn with_scene_format(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        scene_format: wgpu::TextureFormat,
        msaa_samples: u32,
        background: egui::Color32,
    ) -> Self {
        let mut painter = EguiPass::new(device, queue, format);
        painter.callback_resources().insert(SceneResources {
            renderer: Renderer::new(device, queue, scene_format, msaa_samples),
            target: None,
            pending: None,
            window: None,
        });
        Self {
            device: device.clone(),
            format,
            painter,
            window: None,
            backdrop: None,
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

    /// Records a frame of `size_px` into the window image: egui's shapes over every changed region, among them
    /// the [`SceneCallback`] that shows the 3D scene at `scene_px` (physical pixels, cut to the window). A new
    /// `scene` is rendered and its rectangle repainted; with `None`, the last one rendered stays.
    ///
    /// # Errors
    /// [`OffscreenError`] when the window image cannot be created at `size_px` (zero or beyond the device limit).
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        ctx: &egui::Context,
        size_px: [u32; 2],
        scene_px: Option<PixelRect>,
        scene: Option<FrameScene>,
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
        let scene_px = scene_px.and_then(|rect| rect.intersection(&screen_rect));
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
                    regions.extend(scene_px);
                } else if scene.is_some() {
                    regions.extend(scene_px);
                }
                damage::disjoint(regions, MAX_REGIONS)
            }
            _ => vec![screen_rect],
        };
        regions.retain(|r| r.intersects(&screen_rect));

        if let Some(resources) = self
            .painter
            .callback_resources()
            .get_mut::<SceneResources>()
        {
            resources.pending = scene;
            resources.window = self.window.as_ref().map(|w| w.texture().clone());
        }

        // Each region: the background where the scene is not (copied from the backdrop: a copy shades no
        // pixel), then every shape that reaches into it, clipped to it. The regions are disjoint, so no pixel is
        // blended twice.
        if recreated {
            self.clear_backdrop(encoder);
        }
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
                self.copy_backdrop(encoder, piece);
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
        self.painter.set_textures(delta);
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
        self.backdrop = Some(self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer backdrop"),
            size: wgpu::Extent3d {
                width: size_px[0],
                height: size_px[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        }));
        Ok(true)
    }

    /// Fills the backdrop with the background colour (once per window size).
    fn clear_backdrop(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(backdrop) = &self.backdrop else {
            return;
        };
        // A plain (not sRGB) target takes the gamma-encoded bytes as they are.
        let [r, g, b, a] = self.background.to_array().map(|c| f64::from(c) / 255.0);
        let view = backdrop.create_view(&wgpu::TextureViewDescriptor::default());
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("viewer backdrop"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }

    /// Copies the backdrop's `rect` into the window image.
    fn copy_backdrop(&self, encoder: &mut wgpu::CommandEncoder, rect: PixelRect) {
        let (Some(backdrop), Some(window)) = (&self.backdrop, &self.window) else {
            return;
        };
        let origin = wgpu::Origin3d {
            x: rect.min[0],
            y: rect.min[1],
            z: 0,
        };
        let [width, height] = rect.size();
        encoder.copy_texture_to_texture(
            wgpu::TexelCopyTextureInfo {
                texture: backdrop,
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyTextureInfo {
                texture: window.texture(),
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
}
