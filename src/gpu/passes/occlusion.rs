//! The occlusion pass (`shaders/occlusion.comp`): the local-occlusion volume, the mean
//! transmittance to the outside over a fixed set of directions at every voxel of an
//! `occlusion_res`³ grid, through which the march and the multiple-scattering pass see the sky.

use super::params::Features;
use crate::error::Result;
use crate::gpu::vk::commands::{barrier, Access};
use crate::gpu::vk::memory::{Buffer, Image, Sampler};
use crate::gpu::vk::pipeline::ComputePipeline;
use crate::gpu::vk::Context;
use ash::vk;
use std::sync::Arc;

static SPIRV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/occlusion.spv"));

/// The occlusion pass for one set of shader features.
pub struct OcclusionPass {
    pipeline: ComputePipeline,
}

impl OcclusionPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let bindings = [
            vk::DescriptorType::UNIFORM_BUFFER,
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            vk::DescriptorType::STORAGE_IMAGE,
            vk::DescriptorType::STORAGE_BUFFER,
            vk::DescriptorType::STORAGE_BUFFER,
        ];
        let pipeline = ComputePipeline::new(
            ctx,
            "occlusion",
            SPIRV,
            &bindings,
            &features.constants(),
            [8, 8, 1],
        )?;
        Ok(OcclusionPass { pipeline })
    }

    /// Records the pass: `target` is written whole and left ready for sampling; `buffers`
    /// are the occupancy grid and the per-slice sample counters.
    pub fn record(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        params: vk::Buffer,
        density: (&Image, &Sampler),
        target: &Image,
        buffers: (&Buffer, &Buffer),
    ) {
        self.pipeline.bind_uniform(0, params);
        self.pipeline
            .bind_image(1, density.0.view, Some(density.1.handle));
        self.pipeline.bind_image(2, target.view, None);
        self.pipeline.bind_storage(3, buffers.0.handle);
        self.pipeline.bind_storage(4, buffers.1.handle);
        // The volume is rewritten whole: discard old contents, make it writable.
        barrier(
            ctx,
            cmd,
            Some(target.handle),
            Access::UNDEFINED,
            Access::COMPUTE_WRITE,
        );
        let e = target.extent;
        self.pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
        // The scattering pass and the march sample what this pass wrote.
        barrier(
            ctx,
            cmd,
            Some(target.handle),
            Access::COMPUTE_WRITE,
            Access::COMPUTE_SAMPLE,
        );
    }
}
