//! Composes a viewer frame into the persistent window image, in three parts:
//!
//! - [`scene_callback`]: the 3D scene as an egui shape whose callback renders it and copies it into place;
//! - [`window_image`]: the window image and its backdrop, and the one way to read back what the window showed;
//! - [`planner`] (with [`damage`]): which pixels a frame paints, shapes in and regions out, no GPU objects.
//!
//! The window loop copies the window image (or, where the surface takes no copies, blits it) into the surface.
//! No winit here: the offscreen tests drive the same code.

pub mod damage;
pub mod planner;
pub mod scene_callback;
pub mod window_image;

pub use damage::PixelRect;
pub use scene_callback::SceneCallback;
pub use window_image::WindowImage;

use egui::epaint::ClippedShape;
use mecanum_render::egui_pass::{EguiPass, ScreenSize};
use mecanum_render::offscreen::OffscreenError;
use mecanum_render::renderer::Renderer;
use mecanum_scene::scene::FrameScene;
use planner::{DamagePlanner, FrameFacts, FullRepaint, RepaintPlanner};
use scene_callback::SceneResources;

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

/// The persistent window image and what paints into it.
pub struct Compositor {
    device: wgpu::Device,
    format: wgpu::TextureFormat,
    painter: EguiPass,
    window: Option<WindowImage>,
    planner: Box<dyn RepaintPlanner>,
    /// The colour under the UI (see `viewer::style::backdrop`).
    backdrop: egui::Color32,
    /// The scene last drawn and where: an unchanged scene in the same place is not rendered again.
    last_scene: Option<(Option<PixelRect>, FrameScene)>,
}

impl Compositor {
    /// A compositor for a window of `format` (a plain 8-bit format for egui to blend in gamma space); the scene
    /// is drawn with `msaa_samples` (1 or 4) over `backdrop`, the colour under the UI.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        msaa_samples: u32,
        backdrop: egui::Color32,
    ) -> Self {
        // The scene in the sRGB twin of the window's format: the rasteriser encodes (cheaper than the shader
        // doing it on the software adapters), and the copy into the window image moves the encoded bytes.
        let scene_format = format.add_srgb_suffix();
        Self::with_scene_format(device, queue, format, scene_format, msaa_samples, backdrop)
    }

    /// As [`Compositor::new`], with the scene drawn in `scene_format`: `format` itself where a copy from its
    /// sRGB twin is refused (WebGL2 copies only between formats of the same encoding), the shader encoding.
    pub fn with_scene_format(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        scene_format: wgpu::TextureFormat,
        msaa_samples: u32,
        backdrop: egui::Color32,
    ) -> Self {
        let mut painter = EguiPass::new(device, queue, format);
        painter.callback_resources().insert(SceneResources {
            renderer: Renderer::new(device, queue, scene_format, msaa_samples),
            target: None,
            pending: None,
            window: None,
            regions: Vec::new(),
        });
        Self {
            device: device.clone(),
            format,
            painter,
            window: None,
            planner: Box::new(DamagePlanner::default()),
            backdrop,
            last_scene: None,
        }
    }

    /// Turns damage tracking on (the default) or off (every frame painted whole, for comparison).
    pub fn set_damage_tracking(&mut self, on: bool) {
        self.planner = if on {
            Box::new(DamagePlanner::default())
        } else {
            Box::new(FullRepaint)
        };
    }

    /// The window image, once a frame has been recorded.
    pub fn window_image(&self) -> Option<&WindowImage> {
        self.window.as_ref()
    }

    /// Records a frame of `size_px` into the window image: egui's shapes over every region the planner
    /// chose, among them the [`SceneCallback`] that shows the 3D scene at `scene_px` (physical pixels, cut to
    /// the window). `scene` is rendered only when it differs from the last one drawn there.
    ///
    /// # Errors
    /// [`OffscreenError`] when the window image cannot be created at `size_px` (zero or beyond the device limit).
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        ctx: &egui::Context,
        size_px: [u32; 2],
        scene_px: Option<PixelRect>,
        scene: FrameScene,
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
        let scene_changed = self
            .last_scene
            .as_ref()
            .is_none_or(|(px, last)| *px != scene_px || *last != scene);
        let new_scene = scene_changed.then(|| scene.clone());
        self.last_scene = Some((scene_px, scene));
        let plan = self.planner.plan(&FrameFacts {
            shapes: &ui.shapes,
            pixels_per_point: ppp,
            size_px,
            scene_px,
            scene_changed,
            nothing_kept: recreated || atlas_changed,
        });

        if let Some(resources) = self
            .painter
            .callback_resources()
            .get_mut::<SceneResources>()
        {
            resources.pending = new_scene;
            resources.window = self.window.as_ref().map(|w| w.texture().clone());
            resources.regions = plan.regions.clone();
        }

        // Each region: the backdrop where the scene is not (a copy shades no pixel), then every shape that
        // reaches into it, clipped to it. The regions are disjoint, so no pixel is blended twice.
        let mut painted = Vec::new();
        let footprints: Vec<Option<PixelRect>> = ui
            .shapes
            .iter()
            .map(|shape| damage::footprint(shape, ppp, size_px))
            .collect();
        if let Some(window) = self.window.as_mut() {
            window.fill_backdrop(encoder, self.backdrop);
            for region in &plan.regions {
                let pieces = match scene_px {
                    Some(scene_rect) => region.minus(&scene_rect),
                    None => vec![*region],
                };
                for piece in pieces {
                    window.copy_backdrop(encoder, piece);
                }
            }
        }
        for region in &plan.regions {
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
        self.painter.free_textures(&freed_delta);
        Ok(FrameStats {
            regions: plan.regions.len(),
            repainted_px: plan.regions.iter().map(PixelRect::area).sum(),
            window_px: screen_rect.area(),
            ui_triangles,
            full: plan.full,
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
        self.window = Some(WindowImage::new(&self.device, size_px, self.format)?);
        Ok(true)
    }
}
