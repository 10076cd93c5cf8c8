//! The device limits a plan must fit, checked before anything is allocated: a pure function
//! of the plan and the limits (the renderer reads them from the device; tests make them up),
//! so a volume or image too large for the device fails with its size, the bytes it needs and
//! the limit, and exit code 2, instead of a failed allocation halfway through.

use super::{human_bytes, FramePlan};
use crate::error::{Error, Result};
use crate::gpu::passes::params::LightGrid;
use crate::model::scene::Scene;

/// What a device allows, as far as a plan's resources are concerned.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceLimits {
    pub device: String,
    /// maxImageDimension3D: texels per axis of the density and light volumes.
    pub max_image_3d: u32,
    /// maxImageDimension2D: pixels per side of the frame.
    pub max_image_2d: u32,
    /// Bytes of the largest device-local memory heap.
    pub device_memory: u64,
    /// maxMemoryAllocationSize: bytes of one allocation (one image or buffer).
    pub max_allocation: u64,
    /// maxStorageBufferRange: bytes of a storage buffer a shader binds (the occupancy bricks).
    pub max_storage_buffer_range: u64,
}

fn too_large(what: String, detail: String) -> Error {
    Error::DeviceLimit { what, detail }
}

/// Refuses `plan` (for `scene` with a volume of `dims` voxels) where it exceeds `limits`.
pub fn check(
    plan: &FramePlan,
    scene: &Scene,
    dims: [usize; 3],
    limits: &DeviceLimits,
) -> Result<()> {
    let dev = &limits.device;
    let bytes_of = |name: &str| {
        plan.resources
            .iter()
            .find(|r| r.name == name)
            .map_or(0, |r| r.bytes)
    };
    let format_of = |name: &str| {
        plan.resources
            .iter()
            .find(|r| r.name == name)
            .map_or("", |r| r.format.name())
    };
    let max3 = limits.max_image_3d as usize;
    if dims.iter().any(|&d| d > max3) {
        return Err(too_large(
            format!(
                "density volume of {}x{}x{} voxels ({} in {})",
                dims[0],
                dims[1],
                dims[2],
                human_bytes(bytes_of("density")),
                format_of("density")
            ),
            format!("{dev} allows 3D images up to {max3} per axis; use a smaller --size"),
        ));
    }
    if plan.resources.iter().any(|r| r.name == "light volume") {
        let e = LightGrid::of(scene).extent();
        if e.iter().any(|&d| d > limits.max_image_3d) {
            return Err(too_large(
                format!(
                    "light volume of {}x{}x{} texels ({})",
                    e[0],
                    e[1],
                    e[2],
                    human_bytes(bytes_of("light volume"))
                ),
                format!("{dev} allows 3D images up to {max3} per axis; lower --light-res"),
            ));
        }
    }
    let (w, h) = (scene.image.width, scene.image.height);
    if w.max(h) > limits.max_image_2d {
        return Err(too_large(
            format!(
                "image of {w}x{h} pixels ({})",
                human_bytes(bytes_of("frame"))
            ),
            format!(
                "{dev} allows 2D images up to {} per side; lower --width/--height",
                limits.max_image_2d
            ),
        ));
    }
    let occupancy = bytes_of("occupancy bricks");
    if occupancy > limits.max_storage_buffer_range {
        return Err(too_large(
            format!("occupancy buffer of {}", human_bytes(occupancy)),
            format!(
                "{dev} binds storage buffers of at most {}; use a smaller --size",
                human_bytes(limits.max_storage_buffer_range)
            ),
        ));
    }
    for r in &plan.resources {
        if r.bytes > limits.max_allocation && r.lifetime != super::Lifetime::Upload {
            return Err(too_large(
                format!(
                    "{} of {} ({}, {})",
                    r.name,
                    r.size,
                    r.format.name(),
                    human_bytes(r.bytes)
                ),
                format!(
                    "{dev} allocates at most {} at once; {}",
                    human_bytes(limits.max_allocation),
                    remedy(r.name)
                ),
            ));
        }
    }
    let total = plan.frame_bytes();
    if total > limits.device_memory {
        let parts: Vec<String> = plan
            .resources
            .iter()
            .filter(|r| r.lifetime != super::Lifetime::Upload && r.total_bytes() >= total / 20)
            .map(|r| format!("{} {}", r.name, human_bytes(r.total_bytes())))
            .collect();
        return Err(too_large(
            format!(
                "the plan's device memory, {} ({})",
                human_bytes(total),
                parts.join(", ")
            ),
            format!(
                "{dev} has {} of device memory; use a smaller --density-format, --light-res, \
                 --size or image",
                human_bytes(limits.device_memory)
            ),
        ));
    }
    Ok(())
}

/// What to change to shrink the resource `name`.
fn remedy(name: &str) -> &'static str {
    match name {
        "density" => "use --density-format r8 or r16, or a smaller --size",
        "light volume" => "lower --light-res or use --light-format r16f",
        "frame" | "frame readback" => "lower --width/--height",
        "scattering radiance per direction" => {
            "lower render.scatter_res or render.scatter_dirs, or use scatter_method = \"transfer\""
        }
        "occlusion volume" => "lower render.occlusion_res",
        "occlusion sweep sums and rings" => {
            "lower render.occlusion_res, render.occlusion_dirs or render.occlusion_hop, or use \
             occlusion_method = \"march\""
        }
        n if n.starts_with("scattering ") => "lower render.scatter_res",
        _ => "use a smaller --size",
    }
}

#[cfg(test)]
mod tests;
