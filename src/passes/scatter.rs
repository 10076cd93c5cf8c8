//! The multiple-scattering pass (`shaders/scatter.comp`): at every voxel of a
//! `scatter_res`³ grid, the radiance in-scattered by light that scattered more than once,
//! from the light volume (and the occlusion volume, for the sky): the second order over a
//! fixed set of directions, continued to all orders by its transfer factor.

use super::params::Features;
use crate::error::Result;
use crate::vk::commands::{barrier, Access};
use crate::vk::memory::{Buffer, Image, Sampler};
use crate::vk::pipeline::ComputePipeline;
use crate::vk::Context;
use ash::vk;
use std::sync::Arc;

static SPIRV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/scatter.spv"));

/// What the scattering pass reads and writes.
#[derive(Clone, Copy)]
pub struct ScatterInputs<'a> {
    pub params: vk::Buffer,
    pub sampler: &'a Sampler,
    pub density: &'a Image,
    /// The light volume, or a placeholder when the features read none.
    pub light: &'a Image,
    /// The occlusion volume, or a placeholder without a sky.
    pub occlusion: &'a Image,
    pub target: &'a Image,
    pub occupancy: &'a Buffer,
    pub counters: &'a Buffer,
}

/// The multiple-scattering pass for one set of shader features.
pub struct ScatterPass {
    pipeline: ComputePipeline,
}

impl ScatterPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let bindings = [
            vk::DescriptorType::UNIFORM_BUFFER,
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            vk::DescriptorType::STORAGE_IMAGE,
            vk::DescriptorType::STORAGE_BUFFER,
            vk::DescriptorType::STORAGE_BUFFER,
        ];
        let pipeline = ComputePipeline::new(
            ctx,
            "scatter",
            SPIRV,
            &bindings,
            &features.constants(),
            [8, 8, 1],
        )?;
        Ok(ScatterPass { pipeline })
    }

    /// Records the pass: `inputs.target` is written whole and left ready for sampling.
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, inputs: &ScatterInputs<'_>) {
        let i = *inputs;
        let s = Some(i.sampler.handle);
        self.pipeline.bind_uniform(0, i.params);
        self.pipeline.bind_image(1, i.density.view, s);
        self.pipeline.bind_image(2, i.light.view, s);
        self.pipeline.bind_image(3, i.occlusion.view, s);
        self.pipeline.bind_image(4, i.target.view, None);
        self.pipeline.bind_storage(5, i.occupancy.handle);
        self.pipeline.bind_storage(6, i.counters.handle);
        // The volume is rewritten whole: discard old contents, make it writable.
        barrier(
            ctx,
            cmd,
            Some(i.target.handle),
            Access::UNDEFINED,
            Access::COMPUTE_WRITE,
        );
        let e = i.target.extent;
        self.pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
        // The march samples what this pass wrote.
        barrier(
            ctx,
            cmd,
            Some(i.target.handle),
            Access::COMPUTE_WRITE,
            Access::COMPUTE_SAMPLE,
        );
    }
}
