//! One-shot command submission, a reusable command buffer with its fence (one per frame in
//! flight), and the one barrier helper.

use super::context::Context;
use crate::error::{Result, VkContext};
use ash::vk;
use std::sync::Arc;

/// A primary command buffer and the fence of its last submission, reused frame after frame:
/// [`Recorder::begin`] waits for the previous submission, so recording frame N+1 into another
/// recorder can overlap frame N on the GPU.
pub struct Recorder {
    ctx: Arc<Context>,
    pub cmd: vk::CommandBuffer,
    fence: vk::Fence,
    /// Submitted and not yet waited for.
    pending: bool,
}

impl Recorder {
    /// Allocates the command buffer and a signalled fence, both named `name`.
    pub fn new(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let device = &ctx.device;
        let cmd = primary_command_buffer(ctx)?;
        let signalled = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
        // SAFETY: valid device.
        let fence = match unsafe { device.create_fence(&signalled, None) } {
            Ok(f) => f,
            Err(r) => {
                // SAFETY: never submitted.
                unsafe { device.free_command_buffers(ctx.command_pool, &[cmd]) };
                return Err(crate::error::Error::Vulkan {
                    call: "vkCreateFence",
                    result: r,
                });
            }
        };
        ctx.labels.name(cmd, name);
        ctx.labels.name(fence, &format!("{name} fence"));
        Ok(Recorder {
            ctx: Arc::clone(ctx),
            cmd,
            fence,
            pending: false,
        })
    }

    /// True while a submission has not been waited for.
    pub fn pending(&self) -> bool {
        self.pending
    }

    /// Waits for the last submission (if it was not waited for yet).
    pub fn wait(&mut self) -> Result<()> {
        if self.pending {
            // SAFETY: the fence was submitted with the last batch.
            unsafe {
                self.ctx
                    .device
                    .wait_for_fences(&[self.fence], true, u64::MAX)
            }
            .vk("vkWaitForFences")?;
            self.pending = false;
        }
        Ok(())
    }

    /// Waits for the last submission, then starts recording anew.
    pub fn begin(&mut self) -> Result<vk::CommandBuffer> {
        self.wait()?;
        let device = &self.ctx.device;
        // SAFETY: the GPU is done with `cmd` (fence waited); the pool allows resets.
        unsafe { device.reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty()) }
            .vk("vkResetCommandBuffer")?;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: as above.
        unsafe { device.begin_command_buffer(self.cmd, &begin) }.vk("vkBeginCommandBuffer")?;
        Ok(self.cmd)
    }

    /// Ends recording and submits, waiting on `wait` (a semaphore and the stage that waits)
    /// and signalling `signal`; does not wait for the GPU.
    pub fn submit(
        &mut self,
        wait: Option<(vk::Semaphore, vk::PipelineStageFlags)>,
        signal: Option<vk::Semaphore>,
    ) -> Result<()> {
        let device = &self.ctx.device;
        // SAFETY: `cmd` is recording (begun by `begin`).
        unsafe { device.end_command_buffer(self.cmd) }.vk("vkEndCommandBuffer")?;
        let waits: Vec<vk::Semaphore> = wait.iter().map(|w| w.0).collect();
        let stages: Vec<vk::PipelineStageFlags> = wait.iter().map(|w| w.1).collect();
        let signals: Vec<vk::Semaphore> = signal.into_iter().collect();
        let cmds = [self.cmd];
        let submit = [vk::SubmitInfo::default()
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .command_buffers(&cmds)
            .signal_semaphores(&signals)];
        // SAFETY: the fence is signalled (waited in `begin`) and unused by the GPU.
        unsafe { device.reset_fences(&[self.fence]) }.vk("vkResetFences")?;
        // SAFETY: `cmd` is executable; the queue is used from this thread only.
        unsafe { device.queue_submit(self.ctx.queue, &submit, self.fence) }.vk("vkQueueSubmit")?;
        self.pending = true;
        Ok(())
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if self.wait().is_err() {
            let _ = self.ctx.wait_idle();
        }
        // SAFETY: the GPU is done with both (fence waited or device idle).
        unsafe {
            self.ctx.device.destroy_fence(self.fence, None);
            self.ctx
                .device
                .free_command_buffers(self.ctx.command_pool, &[self.cmd]);
        }
    }
}

/// Allocates one primary command buffer from the context's pool; the caller frees it.
pub fn primary_command_buffer(ctx: &Context) -> Result<vk::CommandBuffer> {
    let info = vk::CommandBufferAllocateInfo::default()
        .command_pool(ctx.command_pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    // SAFETY: the pool belongs to this device and is only used from the thread that owns the
    // context (miga records on one thread).
    Ok(unsafe { ctx.device.allocate_command_buffers(&info) }.vk("vkAllocateCommandBuffers")?[0])
}

/// Records commands with `record`, submits them, and waits for the GPU to finish.
pub fn one_shot<T>(
    ctx: &Context,
    record: impl FnOnce(vk::CommandBuffer) -> Result<T>,
) -> Result<T> {
    let device = &ctx.device;
    let cmd = primary_command_buffer(ctx)?;
    // SAFETY: `cmd` is idle once this returns (we wait on the fence or never submitted).
    let result = unsafe { record_and_submit(ctx, cmd, record) };
    // SAFETY: the GPU is done with `cmd` (fence waited, or never submitted).
    unsafe { device.free_command_buffers(ctx.command_pool, &[cmd]) };
    result
}

/// # Safety
/// `cmd` must be a freshly allocated primary command buffer of `ctx`'s pool.
unsafe fn record_and_submit<T>(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    record: impl FnOnce(vk::CommandBuffer) -> Result<T>,
) -> Result<T> {
    let device = &ctx.device;
    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: per the function's contract.
    unsafe { device.begin_command_buffer(cmd, &begin) }.vk("vkBeginCommandBuffer")?;
    let value = record(cmd);
    // SAFETY: `cmd` is recording.
    let ended = unsafe { device.end_command_buffer(cmd) }.vk("vkEndCommandBuffer");
    let value = value?;
    ended?;
    // SAFETY: valid device.
    let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
        .vk("vkCreateFence")?;
    let cmds = [cmd];
    let submit = [vk::SubmitInfo::default().command_buffers(&cmds)];
    // SAFETY: the command buffer is executable; the queue is used from this thread only.
    let waited = unsafe { device.queue_submit(ctx.queue, &submit, fence) }
        .vk("vkQueueSubmit")
        // SAFETY: the fence was just submitted with the batch.
        .and_then(|_| {
            unsafe { device.wait_for_fences(&[fence], true, u64::MAX) }.vk("vkWaitForFences")
        });
    if waited.is_err() {
        let _ = ctx.wait_idle();
    }
    // SAFETY: the fence is signalled or the device idle.
    unsafe { device.destroy_fence(fence, None) };
    waited.map(|_| value)
}

/// One side of a barrier: the pipeline stage, the memory access, and the image layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Access {
    pub stage: vk::PipelineStageFlags,
    pub access: vk::AccessFlags,
    pub layout: vk::ImageLayout,
}

impl Access {
    /// Nothing before: the image's old contents are discarded.
    pub const UNDEFINED: Access = Access {
        stage: vk::PipelineStageFlags::TOP_OF_PIPE,
        access: vk::AccessFlags::empty(),
        layout: vk::ImageLayout::UNDEFINED,
    };
    /// Target of a buffer-to-image copy.
    pub const TRANSFER_WRITE: Access = Access {
        stage: vk::PipelineStageFlags::TRANSFER,
        access: vk::AccessFlags::TRANSFER_WRITE,
        layout: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
    };
    /// Source of an image-to-buffer copy.
    pub const TRANSFER_READ: Access = Access {
        stage: vk::PipelineStageFlags::TRANSFER,
        access: vk::AccessFlags::TRANSFER_READ,
        layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
    };
    /// Written by a compute shader as a storage image.
    pub const COMPUTE_WRITE: Access = Access {
        stage: vk::PipelineStageFlags::COMPUTE_SHADER,
        access: vk::AccessFlags::SHADER_WRITE,
        layout: vk::ImageLayout::GENERAL,
    };
    /// Sampled by a compute shader.
    pub const COMPUTE_SAMPLE: Access = Access {
        stage: vk::PipelineStageFlags::COMPUTE_SHADER,
        access: vk::AccessFlags::SHADER_READ,
        layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    };
    /// Read by the host after the queue finishes.
    pub const HOST_READ: Access = Access {
        stage: vk::PipelineStageFlags::HOST,
        access: vk::AccessFlags::HOST_READ,
        layout: vk::ImageLayout::UNDEFINED,
    };
}

/// Makes `from`'s writes visible to `to` and moves `image` (if any) between their layouts.
pub fn barrier(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    image: Option<vk::Image>,
    from: Access,
    to: Access,
) {
    let device = &ctx.device;
    match image {
        Some(image) => {
            let b = [vk::ImageMemoryBarrier::default()
                .src_access_mask(from.access)
                .dst_access_mask(to.access)
                .old_layout(from.layout)
                .new_layout(to.layout)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(image)
                .subresource_range(super::memory::color_range())];
            // SAFETY: `cmd` is recording; the image belongs to this device.
            unsafe {
                device.cmd_pipeline_barrier(
                    cmd,
                    from.stage,
                    to.stage,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[],
                    &b,
                )
            };
        }
        None => {
            let m = [vk::MemoryBarrier::default()
                .src_access_mask(from.access)
                .dst_access_mask(to.access)];
            // SAFETY: `cmd` is recording.
            unsafe {
                device.cmd_pipeline_barrier(
                    cmd,
                    from.stage,
                    to.stage,
                    vk::DependencyFlags::empty(),
                    &m,
                    &[],
                    &[],
                )
            };
        }
    }
}
