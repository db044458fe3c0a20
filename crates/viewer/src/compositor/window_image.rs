//! The window image: the persistent texture a frame is composed into (it outlives the frame, unlike a
//! swapchain texture, so unchanged pixels stay), the backdrop copied under the UI wherever a region is painted
//! again, and the one way to read back what the window showed: screenshots, recording and the page's
//! downloads all go through [`WindowImage::read_rgb`] or [`WindowImage::read_rgb_then`].

use super::damage::PixelRect;
use mecanum_render::context::GpuContext;
use mecanum_render::offscreen::{OffscreenError, OffscreenTarget};

/// The window image and its backdrop.
pub struct WindowImage {
    target: OffscreenTarget,
    backdrop: wgpu::Texture,
    /// The backdrop holds its colour (filled once per size).
    filled: bool,
}

impl WindowImage {
    /// A `size_px` window image of `format`.
    ///
    /// # Errors
    /// [`OffscreenError`] when the size is zero or beyond the device's limit.
    pub fn new(
        device: &wgpu::Device,
        size_px: [u32; 2],
        format: wgpu::TextureFormat,
    ) -> Result<Self, OffscreenError> {
        let target = OffscreenTarget::with_format(device, size_px[0], size_px[1], format)?;
        let backdrop = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer backdrop"),
            size: wgpu::Extent3d {
                width: size_px[0],
                height: size_px[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        Ok(Self {
            target,
            backdrop,
            filled: false,
        })
    }

    /// The texture (to copy into, and to present from).
    pub fn texture(&self) -> &wgpu::Texture {
        self.target.texture()
    }

    /// The view egui paints into.
    pub fn view(&self) -> &wgpu::TextureView {
        self.target.view()
    }

    /// (width, height), pixels.
    pub fn size(&self) -> (u32, u32) {
        self.target.size()
    }

    /// Fills the backdrop with `colour` unless it holds it already (a plain, not sRGB, target takes the
    /// gamma-encoded bytes as they are).
    pub fn fill_backdrop(&mut self, encoder: &mut wgpu::CommandEncoder, colour: egui::Color32) {
        if std::mem::replace(&mut self.filled, true) {
            return;
        }
        let [r, g, b, a] = colour.to_array().map(|c| f64::from(c) / 255.0);
        let view = self
            .backdrop
            .create_view(&wgpu::TextureViewDescriptor::default());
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

    /// Copies the backdrop's `rect` into the window image (a copy shades no pixel).
    pub fn copy_backdrop(&self, encoder: &mut wgpu::CommandEncoder, rect: PixelRect) {
        let origin = wgpu::Origin3d {
            x: rect.min[0],
            y: rect.min[1],
            z: 0,
        };
        let [width, height] = rect.size();
        encoder.copy_texture_to_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.backdrop,
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyTextureInfo {
                texture: self.target.texture(),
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

    /// Submits the copy of what the window shows into the readback buffer.
    fn submit_copy(&self, gpu: &GpuContext) {
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window readback"),
            });
        self.target.record_copy(&mut encoder);
        gpu.queue.submit([encoder.finish()]);
    }

    /// What the window shows, as RGB8 (`width × 3` bytes a row, top row first), waiting for the GPU.
    ///
    /// # Errors
    /// [`OffscreenError`] when the GPU cannot finish or the buffer cannot be mapped.
    pub fn read_rgb(&self, gpu: &GpuContext) -> Result<Vec<u8>, OffscreenError> {
        self.submit_copy(gpu);
        self.target.read_rgb(&gpu.device)
    }

    /// As [`WindowImage::read_rgb`] without waiting: `done` gets the pixels once the GPU has them (a browser
    /// calls it back after the page's code returns).
    pub fn read_rgb_then(
        &self,
        gpu: &GpuContext,
        done: impl FnOnce(Result<Vec<u8>, OffscreenError>) + wgpu::WasmNotSend + 'static,
    ) {
        self.submit_copy(gpu);
        self.target.read_rgb_then(done);
        // WebGL2 maps at the next poll; WebGPU on its own once the GPU is done.
        let _ = gpu.device.poll(wgpu::PollType::Poll);
    }
}
