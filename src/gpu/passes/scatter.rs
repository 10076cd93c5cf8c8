//! The multiple-scattering pass (`shaders/scatter.comp`): at every voxel of a
//! `scatter_res`³ grid, the radiance in-scattered by light that scattered more than once,
//! from the light volume (and the occlusion volume, for the sky): the second order over a
//! fixed set of directions, continued to all orders by its transfer factor.

use super::params::Features;
use crate::error::Result;
use crate::gpu::vk::commands::{barrier, Access};
use crate::gpu::vk::memory::{Buffer, Image, Sampler};
use crate::gpu::vk::pipeline::ComputePipeline;
use crate::gpu::vk::Context;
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
    /// Two pairs of (order, running sum) volumes: stage k writes pair k mod 2 and reads the
    /// other; the last stage's sum is the multiple-scattering volume.
    pub volumes: [(&'a Image, &'a Image); 2],
    /// Stages to run (orders computed explicitly, minus one).
    pub stages: u32,
    pub occupancy: &'a Buffer,
    pub counters: &'a Buffer,
}

/// The multiple-scattering pass for one set of shader features: two pipelines of the same
/// shader, one per direction of the ping-pong (a descriptor set cannot change between the
/// dispatches of one command buffer), the second built only when a scene needs it.
pub struct ScatterPass {
    pipelines: Vec<ComputePipeline>,
    constants: Vec<u32>,
}

impl ScatterPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let mut pass = ScatterPass {
            pipelines: Vec::new(),
            constants: features.constants().to_vec(),
        };
        pass.ensure(ctx, 1)?;
        Ok(pass)
    }

    /// Builds the pipelines `stages` stages need (two from the second stage on).
    pub fn ensure(&mut self, ctx: &Arc<Context>, stages: u32) -> Result<()> {
        while self.pipelines.len() < (stages.clamp(1, 2) as usize) {
            self.pipelines.push(ComputePipeline::with_push_constants(
                ctx,
                "scatter",
                SPIRV,
                &BINDINGS,
                &self.constants,
                [8, 8, 1],
                8,
            )?);
        }
        Ok(())
    }

    /// Which pair of `volumes` holds the result after `stages` stages.
    pub fn result_index(stages: u32) -> usize {
        (stages.max(1) as usize - 1) % 2
    }

    /// Records every stage: the last stage's sum volume is left ready for sampling.
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, inputs: &ScatterInputs<'_>) {
        let i = *inputs;
        let s = Some(i.sampler.handle);
        // Without its second pipeline (see `ensure`) the pass runs its first stage only.
        let stages = if self.pipelines.len() >= 2 {
            i.stages.max(1)
        } else {
            1
        };
        // Stage 0 binds the second pair as its (unread) previous order: give it a defined
        // layout first. Its contents are never read before a stage writes them.
        for image in [i.volumes[1].0, i.volumes[1].1] {
            barrier(
                ctx,
                cmd,
                Some(image.handle),
                Access::UNDEFINED,
                Access::COMPUTE_SAMPLE,
            );
        }
        for (n, pipeline) in self.pipelines.iter().enumerate().take(stages as usize) {
            let (order, sum) = i.volumes[n];
            let (prev_order, prev_sum) = i.volumes[1 - n];
            pipeline.bind_uniform(0, i.params);
            pipeline.bind_image(1, i.density.view, s);
            pipeline.bind_image(2, i.light.view, s);
            pipeline.bind_image(3, i.occlusion.view, s);
            pipeline.bind_image(4, prev_order.view, s);
            pipeline.bind_image(5, prev_sum.view, s);
            pipeline.bind_image(6, order.view, None);
            pipeline.bind_image(7, sum.view, None);
            pipeline.bind_storage(8, i.occupancy.handle);
            pipeline.bind_storage(9, i.counters.handle);
        }
        for k in 0..stages {
            let n = k as usize % 2;
            let pipeline = &self.pipelines[n];
            let (order, sum) = i.volumes[n];
            for image in [order, sum] {
                // Rewritten whole, after the stage before sampled it: wait for those reads
                // (write after read), discard, make it writable.
                let read_before = Access {
                    layout: vk::ImageLayout::UNDEFINED,
                    ..Access::COMPUTE_SAMPLE
                };
                barrier(
                    ctx,
                    cmd,
                    Some(image.handle),
                    read_before,
                    Access::COMPUTE_WRITE,
                );
            }
            let push = [k, u32::from(k + 1 == stages)];
            let bytes: Vec<u8> = push.iter().flat_map(|w| w.to_le_bytes()).collect();
            pipeline.push(cmd, &bytes);
            let e = order.extent;
            pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
            for image in [order, sum] {
                // The next stage (or the march) samples what this stage wrote.
                barrier(
                    ctx,
                    cmd,
                    Some(image.handle),
                    Access::COMPUTE_WRITE,
                    Access::COMPUTE_SAMPLE,
                );
            }
        }
    }
}

const BINDINGS: [vk::DescriptorType; 10] = [
    vk::DescriptorType::UNIFORM_BUFFER,
    vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
    vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
    vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
    vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
    vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
    vk::DescriptorType::STORAGE_IMAGE,
    vk::DescriptorType::STORAGE_IMAGE,
    vk::DescriptorType::STORAGE_BUFFER,
    vk::DescriptorType::STORAGE_BUFFER,
];
