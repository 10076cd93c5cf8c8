//! The multiple-scattering pass (`shaders/scatter.comp`): at every voxel of a
//! `scatter_res`³ grid, the radiance in-scattered by light that scattered more than once,
//! from the light volume (and the occlusion volume, for the sky): the second order over a
//! fixed set of directions, continued to all orders by its transfer factor.

use super::abi::SCATTER;
use super::bindings::{descriptor_types, PassBindings, Resource, Usage};
use super::params::Features;
use crate::error::Result;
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
    /// Two sets of (order, running sum, order's moment, sum's moment, sum's quadrupole)
    /// volumes: stage k writes set k mod 2 and reads the other; the last stage's sum (and its
    /// moments, read with g ≠ 0) is the multiple-scattering volume.
    pub volumes: [[&'a Image; 5]; 2],
    /// Stages to run (orders computed explicitly, minus one).
    pub stages: u32,
    pub occupancy: &'a Buffer,
    pub counters: &'a Buffer,
    /// Every direction's radiance at every voxel (with ORDINATES; a placeholder otherwise).
    pub radiance: &'a Buffer,
    /// Resolution and directions of the grid (the sweeps' dispatch).
    pub res: u32,
    pub dirs: u32,
    /// Slices between a sweep node and the slice it reads: so many slices at once per
    /// sweep dispatch.
    pub hop: u32,
}

/// The multiple-scattering pass for one set of shader features: two pipelines of the same
/// shader, one per direction of the ping-pong (a descriptor set cannot change between the
/// dispatches of one command buffer), the second built only when a scene needs it.
pub struct ScatterPass {
    pipelines: Vec<ComputePipeline>,
    constants: Vec<u32>,
    ordinates: bool,
}

impl ScatterPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let mut pass = ScatterPass {
            pipelines: Vec::new(),
            constants: features.constants().to_vec(),
            ordinates: features.ordinates,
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
                &descriptor_types(&SCATTER),
                &self.constants,
                [8, 8, 1],
                16,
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
        // Without its second pipeline (see `ensure`) the pass runs its first stage only.
        let stages = if self.pipelines.len() >= 2 {
            i.stages.max(1)
        } else {
            1
        };
        let bindings: Vec<_> = (0..self.pipelines.len().min(stages as usize))
            .map(|n| {
                let [order, sum, order_moment, sum_moment, sum_quad] = i.volumes[n];
                let [prev_order, prev_sum, prev_order_moment, prev_sum_moment, prev_sum_quad] =
                    i.volumes[1 - n];
                PassBindings::new(
                    &SCATTER,
                    &[
                        ("PARAMS", Resource::Buffer(i.params)),
                        ("DENSITY", Resource::Sampled(i.density, i.sampler)),
                        ("LIGHT", Resource::Sampled(i.light, i.sampler)),
                        ("OCCLUSION", Resource::Sampled(i.occlusion, i.sampler)),
                        ("PREV_ORDER", Resource::Sampled(prev_order, i.sampler)),
                        ("PREV_SUM", Resource::Sampled(prev_sum, i.sampler)),
                        ("ORDER", Resource::Storage(order)),
                        ("SUM", Resource::Storage(sum)),
                        (
                            "PREV_ORDER_MOMENT",
                            Resource::Sampled(prev_order_moment, i.sampler),
                        ),
                        (
                            "PREV_SUM_MOMENT",
                            Resource::Sampled(prev_sum_moment, i.sampler),
                        ),
                        ("ORDER_MOMENT", Resource::Storage(order_moment)),
                        ("SUM_MOMENT", Resource::Storage(sum_moment)),
                        ("OCCUPANCY", Resource::Buffer(i.occupancy.handle)),
                        ("COUNTERS", Resource::Buffer(i.counters.handle)),
                        ("RADIANCE", Resource::Buffer(i.radiance.handle)),
                        ("PREV_SUM_QUAD", Resource::Sampled(prev_sum_quad, i.sampler)),
                        ("SUM_QUAD", Resource::Storage(sum_quad)),
                    ],
                )
            })
            .collect();
        for (pipeline, b) in self.pipelines.iter().zip(&bindings) {
            b.write(ctx, pipeline.set);
        }
        // Stage 0 binds the second pair as its (unread) previous order: give it a defined
        // layout first. Its contents are never read before a stage writes them.
        for (_, read, _) in STAGES {
            bindings[0].acquire(ctx, cmd, read, None);
        }
        for k in 0..stages {
            let n = k as usize % 2;
            let pipeline = &self.pipelines[n];
            for (written, _, next) in STAGES {
                // Rewritten whole, after the stage before sampled it: wait for those reads
                // (write after read), discard, make it writable.
                bindings[n].acquire(ctx, cmd, written, Some(next));
            }
            let last = u32::from(k + 1 == stages);
            if self.ordinates {
                // `hop` slices at a time, every direction at once: a slice reads the one
                // `hop` slices upwind, which the dispatch before wrote.
                let batch = sweep_batch(i.hop, i.res, i.dirs);
                for step in 0..i.res.div_ceil(batch) {
                    push(pipeline, cmd, [k, last, step, batch]);
                    pipeline.dispatch(cmd, [i.res, i.res, i.dirs * batch]);
                    bindings[n].release(ctx, cmd, "RADIANCE", RADIANCE);
                }
            }
            push(pipeline, cmd, [k, last, 0, 0]);
            let e = i.volumes[n][0].extent;
            pipeline.dispatch(cmd, [e.width, e.height, e.depth]);
            for (written, _, next) in STAGES {
                // The next stage (or the march, alike) samples what this stage wrote.
                bindings[n].release(ctx, cmd, written, next);
            }
            if self.ordinates {
                // The next stage's sweeps overwrite what this sum read.
                bindings[n].release(ctx, cmd, "RADIANCE", RADIANCE);
            }
        }
    }
}

/// Slices per sweep dispatch: the hop (a slice reads the one `hop` upwind, which an earlier
/// dispatch wrote), no more than the grid has, and no more than a dispatch's 65535
/// workgroups along z hold with every direction in each slice.
pub(crate) fn sweep_batch(hop: u32, res: u32, dirs: u32) -> u32 {
    hop.clamp(1, res.max(1))
        .min((MAX_GROUPS_Z / dirs.max(1)).max(1))
}

/// Records `words` as the stage's push constants.
fn push(pipeline: &ComputePipeline, cmd: vk::CommandBuffer, words: [u32; 4]) {
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    pipeline.push(cmd, &bytes);
}

/// The workgroups every device takes along a dispatch's z (`maxComputeWorkGroupCount`'s
/// required minimum); the sweeps' workgroups are one invocation deep.
const MAX_GROUPS_Z: u32 = 65_535;

/// How every sweep step and the sum use the radiance buffer.
const RADIANCE: Usage = Usage::of(&SCATTER.slot("RADIANCE"));

/// Each stage's written slot, the slot through which the next stage reads it, and how.
const STAGES: [(&str, &str, Usage); 5] = [
    (
        "ORDER",
        "PREV_ORDER",
        Usage::of(&SCATTER.slot("PREV_ORDER")),
    ),
    ("SUM", "PREV_SUM", Usage::of(&SCATTER.slot("PREV_SUM"))),
    (
        "ORDER_MOMENT",
        "PREV_ORDER_MOMENT",
        Usage::of(&SCATTER.slot("PREV_ORDER_MOMENT")),
    ),
    (
        "SUM_MOMENT",
        "PREV_SUM_MOMENT",
        Usage::of(&SCATTER.slot("PREV_SUM_MOMENT")),
    ),
    (
        "SUM_QUAD",
        "PREV_SUM_QUAD",
        Usage::of(&SCATTER.slot("PREV_SUM_QUAD")),
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_batch_never_reads_its_own_slices_and_fits_a_dispatch() {
        for hop in [1, 2, 3, 4, 7, 64, 256] {
            for res in [2, 5, 20, 32, 256] {
                for dirs in [1, 16, 24, 255, 256, 1024] {
                    let b = sweep_batch(hop, res, dirs);
                    assert!(b >= 1, "hop {hop} res {res} dirs {dirs}");
                    // Slices step·b … step·b + b − 1 read slices a hop upwind: all earlier.
                    assert!(b <= hop && b <= res, "hop {hop} res {res} dirs {dirs}: {b}");
                    assert!(b == 1 || dirs * b <= MAX_GROUPS_Z, "{dirs} × {b}");
                }
            }
        }
        assert_eq!(sweep_batch(4, 20, 24), 4);
        assert_eq!(sweep_batch(256, 256, 1024), 63);
        assert_eq!(sweep_batch(8, 4, 16), 4);
    }
}
