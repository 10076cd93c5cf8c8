//! The presenter's blit path: the swapchain image is acquired for a renderer frame slot, the
//! frame's submission blits the rendered image into it (the sRGB swapchain format encodes on
//! write) and signals the present. No host round trip, and with the renderer's two frame
//! slots, frame N+1 is recorded while frame N runs.

use super::present::{semaphore, Presenter};
use crate::error::Result;
use crate::gpu::renderer::Epilogue;
use crate::gpu::vk::memory::Image;
use ash::vk;

/// A swapchain image acquired for one frame.
#[derive(Clone, Copy, Debug)]
pub struct Acquired {
    pub index: u32,
    pub image: vk::Image,
    pub extent: vk::Extent2D,
    pub suboptimal: bool,
    /// Signalled when the image may be written; the frame's submission waits on it.
    pub ready: vk::Semaphore,
    /// Signalled by the frame's submission; the present waits on it.
    pub finished: vk::Semaphore,
}

impl Presenter {
    /// True when a rendered image of `extent` can be blitted into this swapchain's images.
    pub fn blits(&self, extent: vk::Extent2D) -> bool {
        self.swapchain
            .as_ref()
            .is_some_and(|sc| sc.extent == extent && self.can_blit(sc.format))
    }

    /// Acquires the next swapchain image for the renderer's frame slot `slot` (whose fence
    /// the caller waited for, so the slot's semaphore is free); `None` when the swapchain is
    /// out of date (it is recreated on the next `prepare`). With `capture`, makes sure the
    /// screenshot buffer exists.
    pub fn acquire_for(&mut self, slot: usize, capture: bool) -> Result<Option<Acquired>> {
        while self.slot_acquired.len() <= slot {
            let n = self.slot_acquired.len();
            let s = semaphore(&self.ctx, &format!("acquired for frame slot {n}"))?;
            self.slot_acquired.push(s);
        }
        let Some(sc) = &self.swapchain else {
            return Ok(None);
        };
        let extent = sc.extent;
        if capture && sc.readable {
            self.ensure_readback(4 * u64::from(extent.width) * u64::from(extent.height))?;
        }
        let Some(sc) = &self.swapchain else {
            return Ok(None);
        };
        let ready = self.slot_acquired[slot];
        let Some((index, suboptimal)) = sc.acquire(ready)? else {
            self.stale = true;
            return Ok(None);
        };
        Ok(Some(Acquired {
            index,
            image: sc.images[index as usize],
            extent,
            suboptimal,
            ready,
            finished: self.finished[index as usize],
        }))
    }

    /// Records the blit of the frame's image into `acquired` (and the copy back for a
    /// screenshot when `capture` and the swapchain allows it) into the frame's commands.
    pub fn record_blit(
        &self,
        cmd: vk::CommandBuffer,
        acquired: &Acquired,
        source: &Image,
        capture: bool,
    ) {
        let read_back = capture && self.reads_back();
        self.record_into(
            cmd,
            acquired.image,
            acquired.extent,
            read_back,
            Some(source),
        );
    }

    /// The frame's submission waits for the acquire and signals the present's semaphore.
    pub fn epilogue<'a>(
        acquired: &Acquired,
        record: &'a mut dyn FnMut(vk::CommandBuffer, &Image),
    ) -> Epilogue<'a> {
        Epilogue {
            wait: Some((acquired.ready, vk::PipelineStageFlags::TRANSFER)),
            signal: Some(acquired.finished),
            record,
        }
    }

    /// Presents `acquired` once the frame's submission signalled it.
    pub fn queue_present(&mut self, acquired: &Acquired) -> Result<()> {
        let Some(sc) = &self.swapchain else {
            return Ok(());
        };
        let presented = sc.present(acquired.index, acquired.finished)?;
        if acquired.suboptimal || !presented {
            self.stale = true;
        }
        self.blitted = true;
        Ok(())
    }

    /// The screenshot bytes copied back by the last blit frame (after its fence was waited).
    pub fn captured(&self) -> Result<Option<Vec<u8>>> {
        match &self.readback {
            Some(b) if self.reads_back() => b.read().map(Some),
            _ => Ok(None),
        }
    }
}
