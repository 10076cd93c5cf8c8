//! The occlusion pass (`shaders/occlusion.comp`): the local-occlusion volume, the mean
//! transmittance to the outside over a fixed set of directions at every voxel of an
//! `occlusion_res`³ grid, through which the march and the multiple-scattering pass see the sky.

use super::abi::{MARCH, OCCLUSION};
use super::bindings::{descriptor_types, PassBindings, Resource, Usage};
use super::params::Features;
use crate::error::Result;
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
        let pipeline = ComputePipeline::new(
            ctx,
            "occlusion",
            SPIRV,
            &descriptor_types(&OCCLUSION),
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
        let bindings = PassBindings::new(
            &OCCLUSION,
            &[
                ("PARAMS", Resource::Buffer(params)),
                ("DENSITY", Resource::Sampled(density.0, density.1)),
                ("OCCLUSION", Resource::Storage(target)),
                ("OCCUPANCY", Resource::Buffer(buffers.0.handle)),
                ("COUNTERS", Resource::Buffer(buffers.1.handle)),
            ],
        );
        bindings.write(ctx, self.pipeline.set);
        // The volume is rewritten whole: discard old contents, make it writable.
        bindings.acquire(ctx, cmd, "OCCLUSION", None);
        let e = target.extent;
        self.pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
        // The scattering pass and the march sample what this pass wrote (alike).
        bindings.release(ctx, cmd, "OCCLUSION", MARCH_READS_OCCLUSION);
    }
}

/// How the march reads the occlusion volume.
const MARCH_READS_OCCLUSION: Usage = Usage::of(&MARCH.slot("OCCLUSION"));
