//! Whether a frame fits the device: texture side, readback buffer and multisample count, checked before any
//! resource is created so that a frame too large is refused with the largest one allowed, not a wgpu panic.

use mecanum_core::sim::ParamError;

/// The multisample counts a scene may be drawn with.
pub const MSAA_COUNTS: [u32; 2] = [1, 4];

/// Checks that `msaa` is one of [`MSAA_COUNTS`], before any device is asked.
///
/// # Errors
/// A [`ParamError`] naming `--msaa` and the counts allowed.
pub fn check_msaa(msaa: u32) -> Result<(), ParamError> {
    if MSAA_COUNTS.contains(&msaa) {
        Ok(())
    } else {
        Err(ParamError::new("--msaa", msaa, "must be 1 or 4"))
    }
}

/// The count the window uses when none is asked for: 4, or 1 on a software rasteriser, where 4x
/// multisampling costs several times the frame time for an edge few people look at on such a machine.
pub fn automatic_msaa(device_type: wgpu::DeviceType) -> u32 {
    if device_type == wgpu::DeviceType::Cpu {
        1
    } else {
        4
    }
}

/// What a device allows a frame, read from its limits and format features.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameLimits {
    /// Largest texture width or height, pixels.
    pub max_side_px: u32,
    /// Largest buffer, bytes (the frame's readback buffer must fit).
    pub max_buffer_bytes: u64,
    /// Whether 4× multisampling works for the colour and depth formats the scene uses.
    pub msaa4: bool,
}

impl FrameLimits {
    /// The limits of `device` (created from `adapter`) for a scene drawn in `color` with depth in `depth`.
    pub fn of(
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        color: wgpu::TextureFormat,
        depth: wgpu::TextureFormat,
    ) -> Self {
        let limits = device.limits();
        let supports = |format| {
            adapter
                .get_texture_format_features(format)
                .flags
                .sample_count_supported(4)
        };
        Self {
            max_side_px: limits.max_texture_dimension_2d,
            max_buffer_bytes: limits.max_buffer_size,
            msaa4: supports(color) && supports(depth),
        }
    }

    /// Checks a `width`×`height` frame with `msaa` samples (1 or 4).
    ///
    /// # Errors
    /// A [`ParamError`] naming `--size` (with the largest size allowed) or `--msaa`.
    pub fn check(&self, (width, height): (u32, u32), msaa: u32) -> Result<(), ParamError> {
        let size = format!("{width}x{height}");
        if width == 0 || height == 0 {
            return Err(ParamError::new(
                "--size",
                size,
                "width and height must be positive",
            ));
        }
        let max = self.max_side_px;
        if width > max || height > max {
            return Err(ParamError::new(
                "--size",
                size,
                format!("width and height must be between 1 and {max} (this adapter's limit)"),
            ));
        }
        let bytes = readback_bytes(width, height);
        if bytes > self.max_buffer_bytes {
            let max_height = (self.max_buffer_bytes / padded_row_bytes(width)).min(u64::from(max));
            let rows_per_alignment = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64 / 4;
            let max_width = (self.max_buffer_bytes
                / u64::from(height)
                / u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
                * rows_per_alignment)
                .min(u64::from(max));
            return Err(ParamError::new(
                "--size",
                size,
                format!(
                    "the frame needs a {bytes}-byte readback buffer and this adapter's limit is {} bytes; \
                     the largest allowed is {width}x{max_height} at this width or {max_width}x{height} at \
                     this height",
                    self.max_buffer_bytes
                ),
            ));
        }
        check_msaa(msaa)?;
        if msaa > 1 && !self.msaa4 {
            return Err(ParamError::new(
                "--msaa",
                msaa,
                "this adapter cannot multisample the scene's formats; the largest allowed is 1",
            ));
        }
        Ok(())
    }
}

/// Bytes of one readback row: 4 per pixel, padded to wgpu's copy alignment.
pub fn padded_row_bytes(width: u32) -> u64 {
    let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    (u64::from(width) * 4).div_ceil(align) * align
}

/// Bytes of a frame's readback buffer.
pub fn readback_bytes(width: u32, height: u32) -> u64 {
    padded_row_bytes(width) * u64::from(height)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOWNLEVEL: FrameLimits = FrameLimits {
        max_side_px: 16384,
        max_buffer_bytes: 1 << 28,
        msaa4: true,
    };

    #[test]
    fn the_largest_allowed_sizes_fit_and_one_more_row_does_not() {
        let err = DOWNLEVEL.check((16384, 4097), 1).expect_err("too big");
        let text = err.to_string();
        assert!(text.contains("--size = 16384x4097"), "{text}");
        assert!(text.contains("16384x4096 at this width"), "{text}");
        assert!(text.contains("16320x4097 at this height"), "{text}");
        DOWNLEVEL
            .check((16384, 4096), 1)
            .expect("the largest height fits");
        DOWNLEVEL
            .check((16320, 4097), 1)
            .expect("the largest width fits");
        assert!(DOWNLEVEL.check((16321, 4097), 1).is_err());
    }

    #[test]
    fn sides_and_samples_are_checked() {
        assert!(DOWNLEVEL.check((16385, 1), 1).is_err());
        assert!(DOWNLEVEL.check((0, 10), 1).is_err());
        assert!(DOWNLEVEL.check((10, 10), 2).is_err());
        let no_msaa = FrameLimits {
            msaa4: false,
            ..DOWNLEVEL
        };
        let err = no_msaa.check((10, 10), 4).expect_err("no 4x");
        assert!(err.to_string().contains("largest allowed is 1"), "{err}");
        no_msaa.check((10, 10), 1).expect("1x always works");
    }
}
