//! Presenting frames. Where the device can, the renderer's linear RGBA32F image is blitted
//! into the acquired sRGB swapchain image (the blit encodes sRGB) inside the frame's own
//! submission, with two frames in flight and no host round trip (`blit.rs`). Where it cannot
//! blit into the swapchain's format, host sRGB bytes go through a staging buffer instead, one
//! frame at a time (this file). On request the presented image is copied back for a
//! screenshot.

use crate::error::{Error, Result, VkContext};
use crate::gpu::vk::commands::{barrier, Access, Recorder};
use crate::gpu::vk::memory::{color_layers, whole_copy, Buffer, Image};
use crate::gpu::vk::swapchain::{ByteOrder, Surface, Swapchain};
use crate::gpu::vk::Context;
use ash::vk;
use gpu_allocator::MemoryLocation;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::sync::Arc;

/// After the acquire semaphore's wait (at the transfer stage), before anything is written:
/// the image's old contents are discarded.
const ACQUIRED: Access = Access {
    stage: vk::PipelineStageFlags::TRANSFER,
    access: vk::AccessFlags::empty(),
    layout: vk::ImageLayout::UNDEFINED,
};

/// Handed to the presentation engine, which the present's semaphore wait orders.
const PRESENT: Access = Access {
    stage: vk::PipelineStageFlags::BOTTOM_OF_PIPE,
    access: vk::AccessFlags::empty(),
    layout: vk::ImageLayout::PRESENT_SRC_KHR,
};

/// What became of a frame handed to [`Presenter::present`].
pub enum Presented {
    /// Presented; with the image's bytes read back when a capture was asked for.
    Shown { captured: Option<Vec<u8>> },
    /// The swapchain was out of date; it is recreated on the next [`Presenter::prepare`].
    Stale,
}

/// The window's surface and swapchain, and what copying frames into it needs.
pub struct Presenter {
    pub(super) ctx: Arc<Context>,
    // Declared before `surface`: a swapchain is destroyed before its surface.
    pub(super) swapchain: Option<Swapchain>,
    surface: Surface,
    staging: Option<Buffer>,
    pub(super) readback: Option<Buffer>,
    /// The host path's command buffer and fence (one frame at a time).
    recorder: Recorder,
    acquired: vk::Semaphore,
    /// The blit path's acquire semaphores, one per renderer frame slot (reused once that
    /// slot's fence was waited for).
    pub(super) slot_acquired: Vec<vk::Semaphore>,
    /// One per swapchain image: a present may still wait on it until the image comes back.
    pub(super) finished: Vec<vk::Semaphore>,
    vsync: bool,
    pub(super) stale: bool,
    created: u32,
    pub(super) blitted: bool,
}

impl Presenter {
    /// Creates the surface for the window and the synchronisation objects.
    ///
    /// # Safety
    /// The handles must belong to a live window that outlives the presenter.
    pub unsafe fn new(
        ctx: &Arc<Context>,
        display: RawDisplayHandle,
        window: RawWindowHandle,
        vsync: bool,
    ) -> Result<Self> {
        // SAFETY: per this function's contract.
        let surface = unsafe { Surface::new(ctx, display, window) }?;
        let mut presenter = Presenter {
            ctx: Arc::clone(ctx),
            swapchain: None,
            surface,
            staging: None,
            readback: None,
            recorder: Recorder::new(ctx, "present")?,
            acquired: vk::Semaphore::null(),
            slot_acquired: Vec::new(),
            finished: Vec::new(),
            vsync,
            stale: true,
            created: 0,
            blitted: false,
        };
        presenter.acquired = semaphore(ctx, "acquired")?;
        Ok(presenter)
    }

    /// The swapchain's byte order (BGRA on most platforms).
    pub fn order(&self) -> ByteOrder {
        self.swapchain.as_ref().map_or(ByteOrder::Bgra, |s| s.order)
    }

    /// True when screenshots are read back from the swapchain image itself (its images allow
    /// TRANSFER_SRC); otherwise they are the bytes that were copied into it.
    pub fn reads_back(&self) -> bool {
        self.swapchain.as_ref().is_some_and(|s| s.readable)
    }

    /// How many swapchains were created (1 + recreations after resizes or out-of-date).
    pub fn swapchains_created(&self) -> u32 {
        self.created
    }

    /// Makes sure the swapchain fits the window of `width`×`height` (recreating it after a
    /// resize or when it went out of date); returns its extent, or `None` when the window has
    /// no area (minimised): skip the frame then.
    pub fn prepare(&mut self, width: u32, height: u32) -> Result<Option<vk::Extent2D>> {
        let caps = self.surface.capabilities()?;
        let current = caps.current_extent;
        if width == 0 || height == 0 || current.width == 0 || current.height == 0 {
            return Ok(None);
        }
        // Where the surface does not dictate its size, the window's size is the target.
        let target = if current.width == u32::MAX {
            vk::Extent2D { width, height }
        } else {
            current
        };
        let fits = self.swapchain.as_ref().is_some_and(|s| s.extent == target);
        if self.stale || !fits {
            self.recreate(target)?;
        }
        Ok(self.swapchain.as_ref().map(|s| s.extent))
    }

    fn recreate(&mut self, wanted: vk::Extent2D) -> Result<()> {
        self.ctx.wait_idle()?;
        let new = Swapchain::new(
            &self.ctx,
            &self.surface,
            wanted,
            self.vsync,
            self.swapchain.as_ref(),
        )?;
        self.swapchain = Some(new);
        self.created += 1;
        self.destroy_finished();
        for i in 0..self.swapchain.as_ref().map_or(0, |s| s.images.len()) {
            let s = semaphore(&self.ctx, &format!("present ready {i}"))?;
            self.finished.push(s);
        }
        self.staging = None;
        self.readback = None;
        self.stale = false;
        Ok(())
    }

    /// Copies `pixels` (the swapchain's extent, 4 bytes each in its byte order) into the next
    /// image and presents it; with `capture`, also reads the image back before presenting.
    pub fn present(&mut self, pixels: &[u8], capture: bool) -> Result<Presented> {
        let Some(sc) = &self.swapchain else {
            return Ok(Presented::Stale);
        };
        let (extent, readable) = (sc.extent, sc.readable);
        let bytes = 4 * u64::from(extent.width) * u64::from(extent.height);
        if pixels.len() as u64 != bytes {
            return Err(Error::Window(format!(
                "frame of {} bytes does not fit the {}x{} swapchain",
                pixels.len(),
                extent.width,
                extent.height
            )));
        }
        self.upload(pixels, bytes, capture && readable)?;
        let Some(sc) = &self.swapchain else {
            return Ok(Presented::Stale);
        };
        let Some((index, suboptimal)) = sc.acquire(self.acquired)? else {
            self.stale = true;
            return Ok(Presented::Stale);
        };
        let image = sc.images[index as usize];
        let read_back = capture && readable;
        self.blitted = false;
        let cmd = self.recorder.begin()?;
        self.record_into(cmd, image, extent, read_back, None);
        let finished = self.finished[index as usize];
        let transfer = vk::PipelineStageFlags::TRANSFER;
        self.recorder
            .submit(Some((self.acquired, transfer)), Some(finished))?;
        let presented = sc.present(index, finished)?;
        if suboptimal || !presented {
            self.stale = true;
        }
        let captured = if !capture {
            None
        } else if let Some(readback) = self.readback.as_ref().filter(|_| read_back) {
            // The copy back was submitted with the frame.
            self.recorder.wait()?;
            Some(readback.read()?)
        } else {
            // The images cannot be copied from here: these are the bytes copied into it.
            Some(pixels.to_vec())
        };
        Ok(Presented::Shown { captured })
    }

    /// Waits for the last frame's copy, then fills the staging buffer (and makes sure a
    /// readback buffer exists when one is needed).
    fn upload(&mut self, pixels: &[u8], bytes: u64, read_back: bool) -> Result<()> {
        // The last frame's copy reads the staging buffer until its fence.
        self.recorder.wait()?;
        let ctx = &self.ctx;
        if self.staging.is_none() {
            self.staging = Some(Buffer::new(
                ctx,
                "present staging",
                bytes,
                vk::BufferUsageFlags::TRANSFER_SRC,
                MemoryLocation::CpuToGpu,
            )?);
        }
        if read_back {
            self.ensure_readback(bytes)?;
        }
        if let Some(staging) = &mut self.staging {
            staging.write(pixels)?;
        }
        Ok(())
    }

    /// Makes sure a readback buffer of `bytes` exists for a screenshot.
    pub(super) fn ensure_readback(&mut self, bytes: u64) -> Result<()> {
        if self.readback.is_none() {
            self.readback = Some(Buffer::new(
                &self.ctx,
                "present readback",
                bytes,
                vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
            )?);
        }
        Ok(())
    }

    /// Whether frames can be blitted from RGBA32F into swapchain images of `format`: only
    /// into an sRGB format (so the blit encodes) and where both formats support blits
    /// (vkGetPhysicalDeviceFormatProperties: BLIT_SRC on RGBA32F, BLIT_DST on `format`).
    /// `MIGA_PRESENT=host` takes the host path on any device (to measure or test it).
    pub(super) fn can_blit(&self, format: vk::Format) -> bool {
        if std::env::var_os("MIGA_PRESENT").is_some_and(|v| v == "host") {
            return false;
        }
        let srgb = matches!(
            format,
            vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB
        );
        // SAFETY: the physical device belongs to the instance.
        let features = |f| unsafe {
            self.ctx
                .instance
                .get_physical_device_format_properties(self.ctx.physical, f)
                .optimal_tiling_features
        };
        srgb && features(vk::Format::R32G32B32A32_SFLOAT).contains(vk::FormatFeatureFlags::BLIT_SRC)
            && features(format).contains(vk::FormatFeatureFlags::BLIT_DST)
    }

    /// True when the last frame was presented by a GPU blit of the rendered image.
    pub fn blitted(&self) -> bool {
        self.blitted
    }

    /// Records into `cmd` the write of swapchain image `image`: a blit of `blit` (the
    /// renderer's image, in TRANSFER_SRC_OPTIMAL with its writes visible to transfers) or a
    /// copy of the staged host bytes; then the copy back for a screenshot, and the hand-over
    /// to the presentation engine.
    pub(super) fn record_into(
        &self,
        cmd: vk::CommandBuffer,
        image: vk::Image,
        extent: vk::Extent2D,
        read_back: bool,
        blit: Option<&Image>,
    ) {
        let ctx = &self.ctx;
        let device = &ctx.device;
        ctx.labels.begin(cmd, "present");
        // The copy overwrites the whole image, once the acquire semaphore has been waited on.
        barrier(ctx, cmd, Some(image), ACQUIRED, Access::TRANSFER_WRITE);
        let region = whole_copy(vk::Extent3D {
            width: extent.width,
            height: extent.height,
            depth: 1,
        });
        if let Some(src) = blit {
            let layers = color_layers();
            let corner = vk::Offset3D {
                x: extent.width as i32,
                y: extent.height as i32,
                z: 1,
            };
            let region = vk::ImageBlit::default()
                .src_subresource(layers)
                .src_offsets([vk::Offset3D::default(), corner])
                .dst_subresource(layers)
                .dst_offsets([vk::Offset3D::default(), corner]);
            // SAFETY: recording into the frame's own command buffer, after the march left
            // `src` in TRANSFER_SRC_OPTIMAL with its writes visible to transfers; the frame's
            // fence is waited for before `src` is reused or dropped. The swapchain image is in
            // TRANSFER_DST_OPTIMAL.
            unsafe {
                device.cmd_blit_image(
                    cmd,
                    src.handle,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                    vk::Filter::NEAREST,
                )
            };
        } else if let Some(staging) = &self.staging {
            // SAFETY: recording; the buffer holds exactly the image's texels.
            unsafe {
                device.cmd_copy_buffer_to_image(
                    cmd,
                    staging.handle,
                    image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                )
            };
        }
        let last = match self.readback.as_ref().filter(|_| read_back) {
            Some(readback) => self.record_read_back(cmd, image, region, readback),
            None => Access::TRANSFER_WRITE,
        };
        // The presentation engine reads the image after the present's semaphore wait.
        barrier(ctx, cmd, Some(image), last, PRESENT);
        ctx.labels.end(cmd);
    }

    /// Copies the image just written into `readback`; returns the image's last access.
    fn record_read_back(
        &self,
        cmd: vk::CommandBuffer,
        image: vk::Image,
        region: vk::BufferImageCopy,
        readback: &Buffer,
    ) -> Access {
        let ctx = &self.ctx;
        // The copy back reads what was just written.
        barrier(
            ctx,
            cmd,
            Some(image),
            Access::TRANSFER_WRITE,
            Access::TRANSFER_READ,
        );
        // SAFETY: recording; the buffer is as large as the image.
        unsafe {
            ctx.device.cmd_copy_image_to_buffer(
                cmd,
                image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                readback.handle,
                &[region],
            )
        };
        // The host reads the buffer after the fence.
        let written = Access {
            layout: vk::ImageLayout::UNDEFINED,
            ..Access::TRANSFER_WRITE
        };
        barrier(ctx, cmd, None, written, Access::HOST_READ);
        Access::TRANSFER_READ
    }

    fn destroy_finished(&mut self) {
        for s in self.finished.drain(..) {
            // SAFETY: callers wait for the device to be idle first.
            unsafe { self.ctx.device.destroy_semaphore(s, None) };
        }
    }
}

impl Drop for Presenter {
    fn drop(&mut self) {
        let _ = self.ctx.wait_idle();
        self.destroy_finished();
        let device = &self.ctx.device;
        // SAFETY: the device is idle, so nothing uses these any more; null handles are
        // ignored by the destroy calls.
        unsafe {
            for s in self.slot_acquired.drain(..) {
                device.destroy_semaphore(s, None);
            }
            device.destroy_semaphore(self.acquired, None);
        }
        self.swapchain = None;
    }
}

pub(super) fn semaphore(ctx: &Context, name: &str) -> Result<vk::Semaphore> {
    // SAFETY: valid device.
    let s = unsafe {
        ctx.device
            .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
    }
    .vk("vkCreateSemaphore")?;
    ctx.labels.name(s, name);
    Ok(s)
}
