//! Pass 1, sweep variant (`shaders/light_sweep.comp`): the same light volume as
//! `light_volume` (optical depth toward a directional light at every voxel centre), filled
//! slice by slice along the light's dominant axis in O(N³) instead of O(N³·S).
//!
//! Its error is diffusion: each slice takes the previous slice's optical depth where the light
//! ray crosses it, by interpolation, so at oblique light angles (lateral offsets that are not
//! whole voxels) every slice low-pass filters the shadow, and the blur grows with the distance
//! the light has travelled; along an axis, or at exactly 45° in voxel units, the resampling
//! hits voxel centres and the sweep is as exact as the march's step allows. The interpolation
//! is bicubic (Catmull–Rom) limited to the range of the 2×2 voxels around the crossing, which
//! keeps τ monotone and non-negative; bilinear resampling diffused about twice as much (on the
//! default slice at 360×248, RMSE 0.00645 against 0.00535 for the cubic and 0.00530 for the
//! per-voxel march).
//! Voxels within a voxel of the box's faces take clamped (edge) values of the previous slice.

use super::abi::{LIGHT_SWEEP, MARCH};
use super::bindings::{descriptor_types, PassBindings, Resource, Usage};
use super::params::Features;
use crate::error::Result;
use crate::gpu::vk::memory::{Buffer, Image, Sampler};
use crate::gpu::vk::pipeline::ComputePipeline;
use crate::gpu::vk::Context;
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

static SPIRV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/light_sweep.spv"));

/// The sweep for one set of shader features, with its two-slice carry buffer.
pub struct LightSweepPass {
    ctx: Arc<Context>,
    pipeline: ComputePipeline,
    carry: Option<(u32, Buffer)>,
}

/// How the march reads the light volume.
const MARCH_READS_LIGHT: Usage = Usage::of(&MARCH.slot("LIGHT"));
/// How every slice uses the carry.
const CARRY: Usage = Usage::of(&LIGHT_SWEEP.slot("CARRY"));

impl LightSweepPass {
    /// Compiles the pass with `features` as specialization constants.
    pub fn new(ctx: &Arc<Context>, features: &Features) -> Result<Self> {
        let pipeline = ComputePipeline::with_push_constants(
            ctx,
            "light_sweep",
            SPIRV,
            &descriptor_types(&LIGHT_SWEEP),
            &features.constants(),
            [8, 8, 1],
            4,
        )?;
        Ok(LightSweepPass {
            ctx: Arc::clone(ctx),
            pipeline,
            carry: None,
        })
    }

    /// Makes sure the carry buffer holds two slices of `n`² optical depths.
    pub fn prepare(&mut self, n: u32) -> Result<()> {
        if self.carry.as_ref().is_some_and(|(m, _)| *m == n) {
            return Ok(());
        }
        self.carry = None;
        let buffer = Buffer::new(
            &self.ctx,
            "light sweep carry",
            8 * u64::from(n) * u64::from(n),
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuOnly,
        )?;
        self.carry = Some((n, buffer));
        Ok(())
    }

    /// Frees the carry buffer (the frame plan has no sweep of this pass's features).
    pub fn release(&mut self) {
        self.carry = None;
    }

    /// Records the sweep: `light` is written whole and left ready for sampling. Does nothing
    /// when `prepare` was not called for this light volume's size.
    pub fn record(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        params: vk::Buffer,
        density: (&Image, &Sampler),
        light: &Image,
        buffers: (&Buffer, &Buffer),
    ) {
        let n = light.extent.width;
        let Some((_, carry)) = self.carry.as_ref().filter(|(m, _)| *m == n) else {
            return;
        };
        let bindings = PassBindings::new(
            &LIGHT_SWEEP,
            &[
                ("PARAMS", Resource::Buffer(params)),
                ("DENSITY", Resource::Sampled(density.0, density.1)),
                ("LIGHT", Resource::Storage(light)),
                ("CARRY", Resource::Buffer(carry.handle)),
                ("OCCUPANCY", Resource::Buffer(buffers.0.handle)),
                ("COUNTERS", Resource::Buffer(buffers.1.handle)),
            ],
        );
        bindings.write(ctx, self.pipeline.set);
        // The light volume is rewritten whole: discard old contents, make it writable.
        bindings.acquire(ctx, cmd, "LIGHT", None);
        for step in 0..n {
            self.pipeline.push(cmd, &step.to_le_bytes());
            self.pipeline.dispatch(cmd, [n, n, 1]);
            // The next slice reads the carry this slice wrote (and overwrites the other half).
            bindings.release(ctx, cmd, "CARRY", CARRY);
        }
        // The march samples what this pass wrote.
        bindings.release(ctx, cmd, "LIGHT", MARCH_READS_LIGHT);
    }
}
