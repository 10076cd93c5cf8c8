//! Pass 1 (`shaders/light_volume.comp`): the light-transmittance volume, storing the optical
//! depth toward the light at every voxel centre; or its shear variant
//! (`shaders/light_shear.comp`), one thread per column of the sheared grid
//! ([`crate::gpu::light_grid`]). Both have the same bindings.

use super::abi::{LIGHT_VOLUME, MARCH};
use super::bindings::{descriptor_types, PassBindings, Resource, Usage};
use super::params::Features;
use crate::error::Result;
use crate::gpu::vk::memory::{Buffer, Image, Sampler};
use crate::gpu::vk::pipeline::ComputePipeline;
use crate::gpu::vk::Context;
use crate::model::scene::LightMethod;
use ash::vk;
use std::sync::Arc;

static MARCH_SPIRV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/light_volume.spv"));
static SHEAR_SPIRV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/light_shear.spv"));

/// The light pass for one set of shader features: the per-voxel march, or the shear.
pub struct LightVolumePass {
    pipeline: ComputePipeline,
    /// One invocation per column (the shear) instead of one per voxel.
    columns: bool,
}

impl LightVolumePass {
    /// Compiles the pass for `method` (the shear, or else the march) with `features` as
    /// specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features, method: LightMethod) -> Result<Self> {
        let columns = method == LightMethod::Shear;
        let (name, spirv) = if columns {
            ("light_shear", SHEAR_SPIRV)
        } else {
            ("light_volume", MARCH_SPIRV)
        };
        let pipeline = ComputePipeline::new(
            ctx,
            name,
            spirv,
            &descriptor_types(&LIGHT_VOLUME),
            &features.constants(),
            [8, 8, 1],
        )?;
        Ok(LightVolumePass { pipeline, columns })
    }

    /// Records the pass: `light.0` is written whole and left ready for sampling, the shear
    /// dispatching `light.1` threads, one per column ([`super::params::LightGrid::columns`]);
    /// `buffers` are the occupancy grid and the per-slice sample counters.
    pub fn record(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        params: vk::Buffer,
        density: (&Image, &Sampler),
        light: (&Image, [u32; 2]),
        buffers: (&Buffer, &Buffer),
    ) {
        let (light, columns) = light;
        let bindings = PassBindings::new(
            &LIGHT_VOLUME,
            &[
                ("PARAMS", Resource::Buffer(params)),
                ("DENSITY", Resource::Sampled(density.0, density.1)),
                ("LIGHT", Resource::Storage(light)),
                ("OCCUPANCY", Resource::Buffer(buffers.0.handle)),
                ("COUNTERS", Resource::Buffer(buffers.1.handle)),
            ],
        );
        bindings.write(ctx, self.pipeline.set);
        // The light volume is rewritten whole: discard old contents, make it writable.
        bindings.acquire(ctx, cmd, "LIGHT", None);
        let e = light.extent;
        let size = if self.columns {
            [columns[0], columns[1], 1]
        } else {
            [e.width, e.height, e.depth]
        };
        self.pipeline.dispatch(cmd, size);
        // The march (and the scattering pass, alike) samples what this pass wrote.
        bindings.release(ctx, cmd, "LIGHT", MARCH_READS_LIGHT);
    }
}

/// How the march reads the light volume.
const MARCH_READS_LIGHT: Usage = Usage::of(&MARCH.slot("LIGHT"));
