//! The one PNG encoder: frames, screenshots and figures are 8-bit RGB, encoded the same way (fast zlib,
//! adaptive filters: frames are written by the thousand).

/// The image could not be encoded.
#[derive(Debug, thiserror::Error)]
#[error("encoding a {width}×{height} PNG failed")]
pub struct PngError {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The encoder's error.
    #[source]
    pub source: image::ImageError,
}

/// Encodes `rgb` (`width`×`height` pixels, 3 bytes each, top row first) as a PNG.
///
/// # Errors
/// [`PngError`] when the buffer does not match the size or the encoder fails.
pub fn encode_rgb(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PngError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut out = Vec::with_capacity(rgb.len() / 3);
    let encoder =
        PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive);
    image::ImageEncoder::write_image(encoder, rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|source| PngError {
        width,
        height,
        source,
    })?;
    Ok(out)
}
