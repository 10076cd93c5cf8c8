//! Writing frames: 8-bit sRGB PNG and linear float RGBA EXR, each written atomically.

use crate::error::{Error, Result};
use crate::io::vol::{write_all_atomic, write_atomic};
use std::io::Cursor;
use std::path::Path;

/// Linear RGBA pixels, row by row from the top, as a frame's readback holds them (alpha =
/// 1 − camera transmittance).
#[derive(Clone, Copy, Debug)]
pub struct Pixels<'a> {
    pub width: u32,
    pub height: u32,
    /// `width * height * 4` floats.
    pub rgba: &'a [f32],
}

/// The sRGB transfer function applied to a linear value clamped to [0, 1].
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// 8-bit sRGB RGB bytes of a frame (alpha is dropped: the background is already composited).
pub fn srgb8(frame: Pixels<'_>) -> Vec<u8> {
    frame
        .rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .map(|v| (linear_to_srgb(v) * 255.0 + 0.5) as u8)
        .collect()
}

/// Encodes a frame as an 8-bit sRGB PNG.
pub fn png_bytes(frame: Pixels<'_>, path: &Path) -> Result<Vec<u8>> {
    let img = image::RgbImage::from_raw(frame.width, frame.height, srgb8(frame))
        .ok_or_else(|| image_error(path, "frame size does not match its pixels"))?;
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| image_error(path, &e.to_string()))?;
    Ok(out.into_inner())
}

/// Encodes a frame as linear float RGBA OpenEXR (alpha = 1 − camera transmittance).
pub fn exr_bytes(frame: Pixels<'_>, path: &Path) -> Result<Vec<u8>> {
    let img = image::Rgba32FImage::from_raw(frame.width, frame.height, frame.rgba.to_vec())
        .ok_or_else(|| image_error(path, "frame size does not match its pixels"))?;
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::OpenExr)
        .map_err(|e| image_error(path, &e.to_string()))?;
    Ok(out.into_inner())
}

/// Writes a PNG atomically.
pub fn write_png(frame: Pixels<'_>, path: &Path) -> Result<()> {
    write_atomic(path, &png_bytes(frame, path)?)
}

/// Writes a PNG and, if asked, an EXR of the same frame: both or neither.
pub fn write_outputs(frame: Pixels<'_>, png: &Path, exr: Option<&Path>) -> Result<()> {
    let png_data = png_bytes(frame, png)?;
    match exr {
        Some(exr) => {
            let exr_data = exr_bytes(frame, exr)?;
            write_all_atomic(&[(png, &png_data), (exr, &exr_data)])
        }
        None => write_atomic(png, &png_data),
    }
}

/// Writes an EXR atomically.
pub fn write_exr(frame: Pixels<'_>, path: &Path) -> Result<()> {
    write_atomic(path, &exr_bytes(frame, path)?)
}

fn image_error(path: &Path, message: &str) -> Error {
    Error::Image {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

#[cfg(test)]
mod tests;
