//! Frame pixels in the swapchain's 8-bit layout, and back to RGB for screenshots. Plain Rust.

use crate::gpu::renderer::Frame;
use crate::gpu::vk::swapchain::ByteOrder;
use crate::io::output::linear_to_srgb;

/// One linear channel as an 8-bit sRGB value, exactly as [`crate::io::output::srgb8`] writes PNGs.
fn encode(v: f32) -> u8 {
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

/// The frame as 8-bit sRGB pixels in the swapchain's byte order, alpha 255 (the background
/// is already composited).
pub fn swapchain_bytes(frame: &Frame, order: ByteOrder) -> Vec<u8> {
    frame
        .rgba
        .chunks_exact(4)
        .flat_map(|p| {
            let (r, g, b) = (encode(p[0]), encode(p[1]), encode(p[2]));
            match order {
                ByteOrder::Bgra => [b, g, r, 255],
                ByteOrder::Rgba => [r, g, b, 255],
            }
        })
        .collect()
}

/// RGB bytes of swapchain pixels, for a PNG of what was presented.
pub fn rgb_bytes(pixels: &[u8], order: ByteOrder) -> Vec<u8> {
    pixels
        .chunks_exact(4)
        .flat_map(|p| match order {
            ByteOrder::Bgra => [p[2], p[1], p[0]],
            ByteOrder::Rgba => [p[0], p[1], p[2]],
        })
        .collect()
}

#[cfg(test)]
mod tests;
