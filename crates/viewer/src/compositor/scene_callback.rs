//! The 3D scene as an egui shape: an `egui_wgpu::Callback` that renders the scene in `prepare` (shadow and
//! scene passes into the scene texture) and copies it into the window image at its rectangle, so its pixels
//! reach the window without being shaded again; `paint` has nothing left to draw.

use super::damage::PixelRect;
use super::scene_pixels;
use mecanum_render::renderer::Renderer;
use mecanum_scene::scene::FrameScene;

/// What the scene callback draws with, kept in egui-wgpu's callback resources.
pub(super) struct SceneResources {
    pub(super) renderer: Renderer,
    pub(super) target: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// This frame's scene, until the callback has drawn it.
    pub(super) pending: Option<FrameScene>,
    /// The window image the scene is copied into.
    pub(super) window: Option<wgpu::Texture>,
    /// This frame's repainted regions: only their part of the scene is copied, since outside them the window
    /// image keeps what was drawn over the scene last frame (labels, the legend). Emptied by the first copy.
    pub(super) regions: Vec<PixelRect>,
}

impl SceneResources {
    /// Renders the pending scene (if there is one) into the scene texture and copies the part of it inside this
    /// frame's regions into the window image at `rect`; with none pending, the last scene drawn is copied again
    /// (what the regions held).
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
        for piece in std::mem::take(&mut self.regions)
            .iter()
            .filter_map(|region| region.intersection(&rect))
        {
            let [width, height] = piece.size();
            encoder.copy_texture_to_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: piece.min[0] - rect.min[0],
                        y: piece.min[1] - rect.min[1],
                        z: 0,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyTextureInfo {
                    texture: &window,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: piece.min[0],
                        y: piece.min[1],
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
