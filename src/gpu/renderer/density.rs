//! The density volume's storage format: the CPU conversion into each format (pure), the rule
//! `auto` follows, the device support query with its fallback, and the upload in bounded
//! chunks (a 1024³ volume never needs a second full-size copy on the host).
//!
//! Densities are in [0, 1] by contract: `vol::check_densities` refuses (or, with
//! `--clamp-density`, clamps) anything else in a file, and the generators write [0, 1]. The
//! unorm formats therefore hold every density; the conversion still clamps, so a value outside
//! the contract could never wrap around.

use crate::error::{Error, Result};
use crate::gpu::vk::commands::{barrier, one_shot, Access};
use crate::gpu::vk::memory::{color_layers, Buffer, Image};
use crate::gpu::vk::profiler::Profiler;
use crate::gpu::vk::Context;
use crate::io::trace::Submission;
use crate::model::volume::Volume;
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;
use std::time::Instant;

pub use crate::model::scene::DensityFormat;

/// Host staging for the density upload, at most: the volume goes up in z-slabs this large.
pub const STAGING_BYTES: u64 = crate::gpu::plan::STAGING_BYTES;

/// Largest absolute error of a density in [0, 1] stored in `format` and read back: half a
/// quantisation step (r8, r16), half an ulp of [0.5, 1) (r16f), none (f32).
pub fn max_error(format: DensityFormat) -> f32 {
    match format {
        DensityFormat::R8 => 0.5 / 255.0,
        DensityFormat::R16 => 0.5 / 65535.0,
        DensityFormat::R16f => 2f32.powi(-12),
        DensityFormat::Auto | DensityFormat::F32 => 0.0,
    }
}

/// The Vulkan format that stores `format` (`Auto`, unresolved, as f32).
pub fn vk_format(format: DensityFormat) -> vk::Format {
    match format {
        DensityFormat::R8 => vk::Format::R8_UNORM,
        DensityFormat::R16 => vk::Format::R16_UNORM,
        DensityFormat::R16f => vk::Format::R16_SFLOAT,
        DensityFormat::Auto | DensityFormat::F32 => vk::Format::R32_SFLOAT,
    }
}

/// The format tried when `format` is not supported: the next larger (r8 → r16 → r16f → f32;
/// r16f has r16's size and is tried before doubling it).
pub fn fallback(format: DensityFormat) -> Option<DensityFormat> {
    match format {
        DensityFormat::R8 => Some(DensityFormat::R16),
        DensityFormat::R16 => Some(DensityFormat::R16f),
        DensityFormat::R16f => Some(DensityFormat::F32),
        DensityFormat::Auto | DensityFormat::F32 => None,
    }
}

/// Appends `values` in `format`'s texel encoding (little-endian) to `out`.
pub fn encode(format: DensityFormat, values: &[f32], out: &mut Vec<u8>) {
    let unit = |v: f32| v.clamp(0.0, 1.0);
    match format {
        DensityFormat::R8 => out.extend(values.iter().map(|&v| (unit(v) * 255.0).round() as u8)),
        DensityFormat::R16 => {
            for &v in values {
                out.extend_from_slice(&((unit(v) * 65535.0).round() as u16).to_le_bytes());
            }
        }
        DensityFormat::R16f => {
            for &v in values {
                out.extend_from_slice(&half::f16::from_f32(unit(v)).to_le_bytes());
            }
        }
        DensityFormat::Auto | DensityFormat::F32 => {
            for &v in values {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
}

/// The densities a shader reads from texels encoded by [`encode`] (unorm c ↦ c / (2ⁿ − 1)).
pub fn decode(format: DensityFormat, bytes: &[u8]) -> Vec<f32> {
    match format {
        DensityFormat::R8 => bytes.iter().map(|&c| f32::from(c) / 255.0).collect(),
        DensityFormat::R16 => bytes
            .chunks_exact(2)
            .map(|c| f32::from(u16::from_le_bytes([c[0], c[1]])) / 65535.0)
            .collect(),
        DensityFormat::R16f => bytes
            .chunks_exact(2)
            .map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32())
            .collect(),
        DensityFormat::Auto | DensityFormat::F32 => bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
    }
}

/// Largest RMSE of linear RGB that `auto`'s image may differ from the f32 image by. Measured
/// (docs/real-scale.md) on every preset at 128³: r16 differs by at most 6e-7 and leaves the
/// RMSE against the CPU reference unchanged to four digits; r8 differs by 0.9–1.3e-4 and
/// raises it by up to 2%, binary crumb included (its texels are exact, but lavapipe filters
/// 8-bit textures at 8-bit precision), so r8 is not within the current error.
pub const AUTO_RMSE_BOUND: f64 = 1e-5;

/// A resolved density format and the notes the plan prints about how it was reached.
#[derive(Clone, Debug, PartialEq)]
pub struct Chosen {
    pub format: DensityFormat,
    pub notes: Vec<String>,
}

/// Resolves `requested` on a device that supports the formats `supported` says yes to and
/// has room for those `fits` says yes to: `auto` is r16 (see [`AUTO_RMSE_BOUND`]), or r8
/// where r16 does not fit but r8 does; then the [`fallback`] chain past unsupported formats.
pub fn choose(
    requested: DensityFormat,
    supported: impl Fn(DensityFormat) -> bool,
    fits: impl Fn(DensityFormat) -> bool,
) -> Result<Chosen> {
    let mut notes = Vec::new();
    let mut format = requested;
    if requested == DensityFormat::Auto {
        format = DensityFormat::R16;
        if !fits(format) && fits(DensityFormat::R8) && supported(DensityFormat::R8) {
            format = DensityFormat::R8;
            notes.push(
                "auto: r8, as r16 does not fit the device (r8 adds about 1e-4 RMSE against \
                 f32; see docs/real-scale.md)"
                    .into(),
            );
        } else {
            notes.push(format!(
                "auto: r16, within RMSE {AUTO_RMSE_BOUND:.0e} of f32 at half its memory (r8 \
                 would add about 1e-4, beyond the error f32 already has)"
            ));
        }
    }
    while !supported(format) {
        let Some(next) = fallback(format) else {
            return Err(Error::DeviceLimit {
                what: format!("the density volume ({} requested)", requested.name()),
                detail: "the device samples none of r8, r16, r16f or f32 with linear filtering \
                         as a 3D image; use another --device"
                    .into(),
            });
        };
        notes.push(format!(
            "density format {} is not supported here (sampled, linear filter, transfer \
             destination); using {}",
            format.name(),
            next.name()
        ));
        format = next;
    }
    Ok(Chosen { format, notes })
}

/// What the density volume's image needs of its format.
const NEEDED: vk::FormatFeatureFlags = vk::FormatFeatureFlags::from_raw(
    vk::FormatFeatureFlags::SAMPLED_IMAGE.as_raw()
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR.as_raw()
        | vk::FormatFeatureFlags::TRANSFER_DST.as_raw(),
);

/// Whether the device samples `format` linearly as an optimal-tiling image it can copy into.
pub fn supported(ctx: &Context, format: DensityFormat) -> bool {
    // SAFETY: the physical device belongs to the instance.
    let props = unsafe {
        ctx.instance
            .get_physical_device_format_properties(ctx.physical, vk_format(format))
    };
    props.optimal_tiling_features.contains(NEEDED)
}

/// [`choose`] for a volume of `dims` voxels with the device's own format support, its largest
/// allocation and its device memory.
pub fn resolve(ctx: &Context, dims: [usize; 3], requested: DensityFormat) -> Result<Chosen> {
    let limits = super::device_limits(ctx);
    let voxels: u64 = dims.iter().map(|&d| d as u64).product();
    let fits = |f: DensityFormat| {
        let bytes = f.texel_bytes() * voxels;
        bytes <= limits.max_allocation && bytes <= limits.device_memory
    };
    choose(requested, |f| supported(ctx, f), fits)
}

/// Creates the density image for `volume` stored as `format` (`auto` resolved), after
/// checking the device's 3D image size, its memory and the format's support.
pub(super) fn create_image(
    ctx: &Arc<Context>,
    volume: &Volume,
    format: DensityFormat,
) -> Result<(Image, DensityFormat)> {
    let max3 = ctx.properties.limits.max_image_dimension3_d as usize;
    if volume.dims.iter().any(|&d| d > max3) {
        return Err(Error::DeviceLimit {
            what: format!("volume of {:?} voxels", volume.dims),
            detail: format!(
                "{} allows 3D images up to {max3} per axis; use a smaller --size or resample the .vol",
                ctx.device_name
            ),
        });
    }
    let format = match format {
        DensityFormat::Auto => resolve(ctx, volume.dims, format)?.format,
        f => f,
    };
    let bytes = format.texel_bytes() * volume.len() as u64;
    super::transfer::check_memory(ctx, "density volume", bytes)?;
    let vk_format = vk_format(format);
    super::transfer::require_format(
        ctx,
        vk_format,
        NEEDED,
        &format!("the density volume ({vk_format:?}, linear filtering)"),
    )?;
    let extent = vk::Extent3D {
        width: volume.dims[0] as u32,
        height: volume.dims[1] as u32,
        depth: volume.dims[2] as u32,
    };
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
    let image = Image::new(ctx, "density", extent, vk_format, true, usage)?;
    Ok((image, format))
}

/// One chunk of the upload: when its conversion began, and its submission.
pub(super) type Staged = (Instant, Submission);

/// Uploads `volume` into `image` (of `format`) through a staging buffer of at most
/// `staging_bytes` (at least one z-slice), one submission per z-slab; the last also clears
/// `placeholder`. Returns each chunk's timing for the trace.
pub(super) fn upload(
    ctx: &Arc<Context>,
    volume: &Volume,
    format: DensityFormat,
    (image, placeholder): (&Image, &Image),
    profiler: &mut Profiler,
    staging_bytes: u64,
) -> Result<Vec<Staged>> {
    let [w, h, d] = volume.dims;
    let slice = w * h;
    let slice_bytes = slice as u64 * format.texel_bytes();
    let slab = ((staging_bytes / slice_bytes.max(1)) as usize).clamp(1, d.max(1));
    let mut staging = Buffer::new(
        ctx,
        "density staging",
        slab as u64 * slice_bytes,
        vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::CpuToGpu,
    )?;
    let mut bytes = Vec::with_capacity(slab * slice * format.texel_bytes() as usize);
    let mut chunks = Vec::new();
    let mut z0 = 0;
    while z0 < d {
        let staged = Instant::now();
        let n = slab.min(d - z0);
        bytes.clear();
        encode(
            format,
            &volume.data[z0 * slice..(z0 + n) * slice],
            &mut bytes,
        );
        staging.write(&bytes)?;
        let (first, last) = (z0 == 0, z0 + n == d);
        let started = Instant::now();
        one_shot(ctx, |cmd| {
            profiler.reset(cmd);
            profiler.copy(cmd, "upload density", |cmd| {
                copy_slab(ctx, cmd, &staging, image, [z0, n], [first, last])
            });
            if last {
                super::transfer::clear(ctx, cmd, placeholder);
            }
            Ok(())
        })?;
        let signalled = Instant::now();
        let spans = profiler.spans()?;
        chunks.push((
            staged,
            Submission {
                started,
                signalled,
                spans,
            },
        ));
        z0 += n;
    }
    Ok(chunks)
}

/// Copies `n` z-slices from `staging` into `image` from slice `z0`; the first chunk discards
/// the image's contents, the last hands it to the compute passes.
fn copy_slab(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    staging: &Buffer,
    image: &Image,
    [z0, n]: [usize; 2],
    [first, last]: [bool; 2],
) {
    // The first chunk's copy starts a fresh image; a later one follows the earlier copies
    // (disjoint slabs, but one barrier keeps the order plain).
    let from = if first {
        Access::UNDEFINED
    } else {
        Access::TRANSFER_WRITE
    };
    barrier(ctx, cmd, Some(image.handle), from, Access::TRANSFER_WRITE);
    let e = image.extent;
    let region = vk::BufferImageCopy::default()
        .image_subresource(color_layers())
        .image_offset(vk::Offset3D {
            x: 0,
            y: 0,
            z: z0 as i32,
        })
        .image_extent(vk::Extent3D {
            width: e.width,
            height: e.height,
            depth: n as u32,
        });
    // SAFETY: `cmd` is recording; the buffer holds the slab's texels, tightly packed.
    unsafe {
        ctx.device.cmd_copy_buffer_to_image(
            cmd,
            staging.handle,
            image.handle,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &[region],
        )
    };
    if last {
        // Compute passes sample the uploaded density.
        barrier(
            ctx,
            cmd,
            Some(image.handle),
            Access::TRANSFER_WRITE,
            Access::COMPUTE_SAMPLE,
        );
    }
}

#[cfg(test)]
mod tests;
