//! An offscreen colour target and its readback to CPU memory as tightly packed RGB8 rows.

/// Why a frame could not be rendered offscreen.
#[derive(Debug, thiserror::Error)]
pub enum OffscreenError {
    /// The size is zero or beyond the adapter's texture limit.
    #[error(
        "--size {width}x{height}: width and height must be between 1 and {max} (this adapter's limit)"
    )]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The adapter's maximum 2D texture dimension.
        max: u32,
    },
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU to finish the frame failed")]
    Poll(#[source] wgpu::PollError),
    /// The readback buffer could not be mapped.
    #[error("reading the frame back from the GPU failed")]
    Map(#[source] wgpu::BufferAsyncError),
    /// The mapped range could not be read.
    #[error("reading the frame back from the GPU failed")]
    Range(#[source] wgpu::MapRangeError),
    /// The device was lost before the readback finished.
    #[error("the GPU device was lost before the frame was read back")]
    Lost,
}

/// The sRGB format every offscreen frame is drawn in.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// A texture to render into and a buffer to read it back through.
pub struct OffscreenTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: wgpu::Buffer,
    size: (u32, u32),
    padded_row_bytes: u32,
    bgra: bool,
}

impl OffscreenTarget {
    /// Creates a `width`×`height` target.
    ///
    /// # Errors
    /// [`OffscreenError::Size`] for a zero size or one beyond the device's limit.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Result<Self, OffscreenError> {
        Self::with_format(device, width, height, OFFSCREEN_FORMAT)
    }

    /// Creates a `width`×`height` target of `format`, one of the 8-bit RGBA or BGRA formats (the viewer uses
    /// its window surface's format, so a screenshot holds exactly the window's pixels).
    ///
    /// # Errors
    /// [`OffscreenError::Size`] for a zero size or one beyond the device's limit.
    pub fn with_format(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
    ) -> Result<Self, OffscreenError> {
        let max = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(OffscreenError::Size { width, height, max });
        }
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen frame"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row_bytes = (width * 4).div_ceil(align) * align;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self {
            texture,
            view,
            readback,
            size: (width, height),
            padded_row_bytes,
            bgra: matches!(
                format,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
            ),
        })
    }

    /// The texture (to copy into).
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    /// The view to render into.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// (width, height) in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Records the copy of the frame into the readback buffer.
    pub fn record_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(self.size.1),
                },
            },
            wgpu::Extent3d {
                width: self.size.0,
                height: self.size.1,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for the submitted copy and returns the frame as RGB8, `width*3` bytes per row, top row first.
    ///
    /// # Errors
    /// [`OffscreenError`] if the GPU could not finish or the buffer could not be mapped.
    pub fn read_rgb(&self, device: &wgpu::Device) -> Result<Vec<u8>, OffscreenError> {
        let (sender, receiver) = std::sync::mpsc::channel();
        self.read_rgb_then(move |rgb| {
            // The receiver waits below; if it is gone there is nobody to tell.
            let _ = sender.send(rgb);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(OffscreenError::Poll)?;
        receiver.recv().map_err(|_| OffscreenError::Lost)?
    }

    /// Maps the submitted copy and hands the frame as RGB8 (as [`Self::read_rgb`]) to `done` once the GPU has
    /// finished it, without waiting: a browser calls it back after the page's code returns.
    pub fn read_rgb_then(
        &self,
        done: impl FnOnce(Result<Vec<u8>, OffscreenError>) + wgpu::WasmNotSend + 'static,
    ) {
        let buffer = self.readback.clone();
        let (w, h) = (self.size.0 as usize, self.size.1 as usize);
        let (padded, bgra) = (self.padded_row_bytes as usize, self.bgra);
        self.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |mapped| {
                let rgb = mapped.map_err(OffscreenError::Map).and_then(|()| {
                    let mut rgb = Vec::with_capacity(w * h * 3);
                    {
                        let data = buffer
                            .slice(..)
                            .get_mapped_range()
                            .map_err(OffscreenError::Range)?;
                        for row in data.chunks_exact(padded).take(h) {
                            for px in row[..w * 4].chunks_exact(4) {
                                if bgra {
                                    rgb.extend_from_slice(&[px[2], px[1], px[0]]);
                                } else {
                                    rgb.extend_from_slice(&px[..3]);
                                }
                            }
                        }
                    }
                    buffer.unmap();
                    Ok(rgb)
                });
                done(rgb);
            });
    }
}
