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

/// How the pass fills the volume, with what it needs for it.
#[derive(Clone, Copy)]
pub enum OcclusionRun {
    /// Every node marches every direction.
    March,
    /// Six groups of directions, each swept through the grid's `res` slices (the running
    /// sums and the slices' rings in the sweep's buffer).
    Sweep { res: u32 },
}

impl OcclusionPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let pipeline = ComputePipeline::with_push_constants(
            ctx,
            "occlusion",
            SPIRV,
            &descriptor_types(&OCCLUSION),
            &features.constants(),
            [8, 8, 1],
            16,
        )?;
        Ok(OcclusionPass { pipeline })
    }

    /// Records the pass: `target` is written whole and left ready for sampling; `buffers`
    /// are the occupancy grid, the per-slice sample counters and the sweep's buffer (a
    /// placeholder when marching).
    #[allow(clippy::too_many_arguments)] // the pass's inputs, as the light pass takes them
    pub fn record(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        params: vk::Buffer,
        density: (&Image, &Sampler),
        target: &Image,
        buffers: (&Buffer, &Buffer, &Buffer),
        run: OcclusionRun,
    ) {
        let bindings = PassBindings::new(
            &OCCLUSION,
            &[
                ("PARAMS", Resource::Buffer(params)),
                ("DENSITY", Resource::Sampled(density.0, density.1)),
                ("OCCLUSION", Resource::Storage(target)),
                ("OCCUPANCY", Resource::Buffer(buffers.0.handle)),
                ("COUNTERS", Resource::Buffer(buffers.1.handle)),
                ("SWEEP", Resource::Buffer(buffers.2.handle)),
            ],
        );
        bindings.write(ctx, self.pipeline.set);
        // The volume is rewritten whole: discard old contents, make it writable.
        bindings.acquire(ctx, cmd, "OCCLUSION", None);
        let e = target.extent;
        if let OcclusionRun::Sweep { res } = run {
            // The table of directions by group, then group by group, slice by slice; each
            // step reads the table and the rings the steps before wrote, and adds to the sums.
            self.push(cmd, [0, 0, 3, 0]);
            self.pipeline.dispatch(cmd, [1, 1, 1]);
            bindings.release(ctx, cmd, "SWEEP", SWEEP);
            for group in 0..6 {
                for step in 0..res {
                    self.push(cmd, [group, step, 1, 0]);
                    self.pipeline.dispatch(cmd, [res, res, 1]);
                    bindings.release(ctx, cmd, "SWEEP", SWEEP);
                }
            }
            self.push(cmd, [0, 0, 2, 0]);
        } else {
            self.push(cmd, [0, 0, 0, 0]);
        }
        self.pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
        if matches!(run, OcclusionRun::Sweep { .. }) {
            // The next frame's sweep overwrites what this one read.
            bindings.release(ctx, cmd, "SWEEP", SWEEP);
        }
        // The scattering pass and the march sample what this pass wrote (alike).
        bindings.release(ctx, cmd, "OCCLUSION", MARCH_READS_OCCLUSION);
    }
}

impl OcclusionPass {
    /// Records `words` as the dispatch's push constants.
    fn push(&self, cmd: vk::CommandBuffer, words: [u32; 4]) {
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        self.pipeline.push(cmd, &bytes);
    }
}

/// How every sweep step and the last dispatch use the sweep's buffer.
const SWEEP: Usage = Usage::of(&OCCLUSION.slot("SWEEP"));

/// How the march reads the occlusion volume.
const MARCH_READS_OCCLUSION: Usage = Usage::of(&MARCH.slot("OCCLUSION"));
