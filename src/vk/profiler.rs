//! GPU timestamps and debug labels around every pass, emitted in one place.

use super::context::Context;
use crate::error::{Result, VkContext};
use ash::vk;
use serde::Serialize;
use std::sync::Arc;

/// GPU time of one pass.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassTiming {
    pub name: String,
    pub gpu_ms: f64,
}

/// A timestamp query pool with room for `capacity` passes.
pub struct Profiler {
    ctx: Arc<Context>,
    pool: vk::QueryPool,
    names: Vec<String>,
    capacity: u32,
}

impl Profiler {
    /// Creates a pool for up to `capacity` passes.
    pub fn new(ctx: &Arc<Context>, capacity: u32) -> Result<Self> {
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(2 * capacity);
        // SAFETY: valid device and create info.
        let pool = unsafe { ctx.device.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        ctx.labels.name(pool, "pass timestamps");
        Ok(Profiler {
            ctx: Arc::clone(ctx),
            pool,
            names: Vec::new(),
            capacity,
        })
    }

    /// Resets the pool at the start of a command buffer.
    pub fn reset(&mut self, cmd: vk::CommandBuffer) {
        self.names.clear();
        // SAFETY: `cmd` is recording and outside a render pass.
        unsafe {
            self.ctx
                .device
                .cmd_reset_query_pool(cmd, self.pool, 0, 2 * self.capacity)
        };
    }

    /// Records `pass` between a debug label and a pair of timestamps.
    pub fn pass(
        &mut self,
        cmd: vk::CommandBuffer,
        name: &str,
        pass: impl FnOnce(vk::CommandBuffer),
    ) {
        let index = self.names.len() as u32;
        let timed = index < self.capacity;
        let device = &self.ctx.device;
        self.ctx.labels.begin(cmd, name);
        if timed {
            // SAFETY: query 2i was reset in this command buffer.
            unsafe {
                device.cmd_write_timestamp(
                    cmd,
                    vk::PipelineStageFlags::TOP_OF_PIPE,
                    self.pool,
                    2 * index,
                )
            };
        }
        pass(cmd);
        if timed {
            // SAFETY: as above for query 2i + 1.
            unsafe {
                device.cmd_write_timestamp(
                    cmd,
                    vk::PipelineStageFlags::BOTTOM_OF_PIPE,
                    self.pool,
                    2 * index + 1,
                )
            };
            self.names.push(name.to_string());
        }
        self.ctx.labels.end(cmd);
    }

    /// Reads the timings of the passes recorded since the last reset (after the GPU is done).
    pub fn results(&self) -> Result<Vec<PassTiming>> {
        if self.names.is_empty() {
            return Ok(Vec::new());
        }
        let mut raw = vec![0u64; 2 * self.names.len()];
        // SAFETY: the queries were written by a completed submission.
        unsafe {
            self.ctx.device.get_query_pool_results(
                self.pool,
                0,
                &mut raw,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        let period = f64::from(self.ctx.properties.limits.timestamp_period);
        Ok(self
            .names
            .iter()
            .enumerate()
            .map(|(i, name)| PassTiming {
                name: name.clone(),
                gpu_ms: raw[2 * i + 1].wrapping_sub(raw[2 * i]) as f64 * period * 1e-6,
            })
            .collect())
    }
}

impl Drop for Profiler {
    fn drop(&mut self) {
        // SAFETY: no pending command buffer uses the pool.
        unsafe { self.ctx.device.destroy_query_pool(self.pool, None) };
    }
}
