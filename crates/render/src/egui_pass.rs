//! egui's output painted by `egui_wgpu::Renderer` over what a texture view already holds: the viewer's window
//! image and the headless HUD both go through here, so the renderer is configured in one place.

use egui::epaint::ClippedPrimitive;

/// The size of the target being painted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenSize {
    /// Width and height of the target, physical pixels.
    pub size_px: [u32; 2],
    /// Physical pixels per egui point (the HiDPI scale factor), typically 1 to 3.
    pub pixels_per_point: f32,
}

/// `egui_wgpu::Renderer` with this project's options: no dithering (frames are compared byte for byte and
/// with FLIP) and hardware texture filtering (the "predictable" software path is for snapshot tests).
pub struct EguiPass {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: egui_wgpu::Renderer,
}

impl EguiPass {
    /// A pass for targets of `format`: for sRGB formats egui-wgpu hands the hardware linear colour, for the
    /// others it blends in gamma space, as egui's colours are designed for.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, format: wgpu::TextureFormat) -> Self {
        let options = egui_wgpu::RendererOptions {
            msaa_samples: 1,
            depth_stencil_format: None,
            dithering: false,
            predictable_texture_filtering: false,
        };
        Self {
            device: device.clone(),
            queue: queue.clone(),
            renderer: egui_wgpu::Renderer::new(device, format, options),
        }
    }

    /// Applies egui's texture uploads (call before [`Self::paint`]).
    pub fn set_textures(&mut self, delta: &egui::TexturesDelta) {
        for (id, deltas) in &delta.set {
            for image_delta in deltas {
                self.renderer
                    .update_texture(&self.device, &self.queue, *id, image_delta);
            }
        }
    }

    /// Frees the textures egui no longer needs (call after [`Self::paint`]: wgpu keeps them alive until the
    /// recorded work is done).
    pub fn free_textures(&mut self, delta: &egui::TexturesDelta) {
        for id in &delta.free {
            self.renderer.free_texture(id);
        }
    }

    /// Makes `view` (a texture the caller renders, such as the viewer's 3D scene) drawable as an egui image,
    /// sampled texel for texel. Returns its id; [`Self::update_native_texture`] points the id at a new view.
    pub fn register_native_texture(&mut self, view: &wgpu::TextureView) -> egui::TextureId {
        self.renderer
            .register_native_texture(&self.device, view, wgpu::FilterMode::Nearest)
    }

    /// Points the image `id` at `view` (after the caller re-created its texture).
    pub fn update_native_texture(&mut self, id: egui::TextureId, view: &wgpu::TextureView) {
        self.renderer.update_egui_texture_from_wgpu_texture(
            &self.device,
            view,
            wgpu::FilterMode::Nearest,
            id,
        );
    }

    /// The resources `egui_wgpu::Callback`s prepare and paint with (a type map).
    pub fn callback_resources(&mut self) -> &mut egui_wgpu::CallbackResources {
        &mut self.renderer.callback_resources
    }

    /// Uploads the meshes of `primitives` (running the paint callbacks' `prepare`, which may record work into
    /// `encoder` ahead of the pass) and draws them over what `view` holds.
    pub fn paint(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        primitives: &[ClippedPrimitive],
        screen: ScreenSize,
    ) {
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: screen.size_px,
            pixels_per_point: screen.pixels_per_point,
        };
        // This project's callbacks record into `encoder` and return no command buffers of their own.
        let _callbacks =
            self.renderer
                .update_buffers(&self.device, &self.queue, encoder, primitives, &screen);
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        self.renderer.render(&mut pass, primitives, &screen);
    }
}
