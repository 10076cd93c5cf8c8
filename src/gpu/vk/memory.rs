//! Named RAII buffers and images on gpu-allocator. Drop frees the allocation and destroys
//! the handle; callers wait for the GPU (fences) before dropping. [`live_allocations`] is the
//! allocator's own report of what is allocated, [`allocations_made`] counts allocations.

use super::context::Context;
use crate::error::{Error, Result, VkContext};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

fn allocate(
    ctx: &Context,
    name: &str,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
) -> Result<Allocation> {
    let mut allocator = ctx
        .allocator
        .lock()
        .map_err(|_| Error::Internal("GPU allocator lock poisoned".into()))?;
    ctx.allocations_made
        .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    allocator
        .allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })
        .map_err(|source| Error::Alloc {
            name: name.to_string(),
            source,
        })
}

/// One live allocation, as the allocator reports it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LiveAllocation {
    /// The name it was allocated with (the buffer's or image's name).
    pub name: String,
    /// Bytes the allocator set aside: the resource's memory requirements, alignment included.
    pub size: u64,
}

/// Every allocation live now, from the allocator's own report, in no particular order.
pub fn live_allocations(ctx: &Context) -> Result<Vec<LiveAllocation>> {
    let allocator = ctx
        .allocator
        .lock()
        .map_err(|_| Error::Internal("GPU allocator lock poisoned".into()))?;
    Ok(allocator
        .generate_report()
        .allocations
        .into_iter()
        .map(|a| LiveAllocation {
            name: a.name,
            size: a.size,
        })
        .collect())
}

/// How many allocations were made on `ctx` so far (freed ones included).
pub fn allocations_made(ctx: &Context) -> u64 {
    ctx.allocations_made
        .load(std::sync::atomic::Ordering::Relaxed)
}

fn free(ctx: &Context, allocation: Allocation) {
    if let Ok(mut allocator) = ctx.allocator.lock() {
        let _ = allocator.free(allocation);
    }
}

/// A buffer with its memory.
pub struct Buffer {
    ctx: Arc<Context>,
    pub handle: vk::Buffer,
    allocation: Option<Allocation>,
    pub size: u64,
}

impl Buffer {
    /// Creates a named buffer of `size` bytes.
    pub fn new(
        ctx: &Arc<Context>,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Self> {
        let info = vk::BufferCreateInfo::default()
            .size(size.max(4))
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        let device = &ctx.device;
        // SAFETY: valid device and create info.
        let handle = unsafe { device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // SAFETY: `handle` was just created on this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(handle) };
        let allocation = match allocate(ctx, name, requirements, location, true) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unused buffer of this device.
                unsafe { device.destroy_buffer(handle, None) };
                return Err(e);
            }
        };
        // SAFETY: fresh allocation sized by the buffer's own requirements.
        let bound =
            unsafe { device.bind_buffer_memory(handle, allocation.memory(), allocation.offset()) };
        let buffer = Buffer {
            ctx: Arc::clone(ctx),
            handle,
            allocation: Some(allocation),
            size,
        };
        bound.vk("vkBindBufferMemory")?;
        ctx.labels.name(handle, name);
        Ok(buffer)
    }

    /// Copies `bytes` into a host-visible buffer and flushes them.
    pub fn write(&mut self, bytes: &[u8]) -> Result<()> {
        let allocation = self
            .allocation
            .as_mut()
            .ok_or(Error::Internal("buffer freed".into()))?;
        let slice = allocation
            .mapped_slice_mut()
            .ok_or_else(|| Error::Internal("buffer is not host-visible".into()))?;
        let n = bytes.len().min(slice.len());
        slice[..n].copy_from_slice(&bytes[..n]);
        self.sync_host(false)
    }

    /// Reads a host-visible buffer after invalidating the mapped range.
    pub fn read(&self) -> Result<Vec<u8>> {
        self.sync_host(true)?;
        let allocation = self
            .allocation
            .as_ref()
            .ok_or(Error::Internal("buffer freed".into()))?;
        let slice = allocation
            .mapped_slice()
            .ok_or_else(|| Error::Internal("buffer is not host-visible".into()))?;
        Ok(slice[..self.size as usize].to_vec())
    }

    /// Flushes (after a host write) or invalidates (before a host read) non-coherent memory.
    fn sync_host(&self, invalidate: bool) -> Result<()> {
        let Some(a) = &self.allocation else {
            return Ok(());
        };
        if a.memory_properties()
            .contains(vk::MemoryPropertyFlags::HOST_COHERENT)
        {
            return Ok(());
        }
        let atom = self.ctx.properties.limits.non_coherent_atom_size.max(1);
        let start = a.offset() / atom * atom;
        let end = (a.offset() + a.size()).div_ceil(atom) * atom;
        // SAFETY: the memory is mapped by gpu-allocator for the allocation's lifetime; the
        // range is aligned to nonCoherentAtomSize and inside the memory block.
        let range = [vk::MappedMemoryRange::default()
            .memory(unsafe { a.memory() })
            .offset(start)
            .size(end - start)];
        // SAFETY: see above.
        unsafe {
            if invalidate {
                self.ctx.device.invalidate_mapped_memory_ranges(&range)
            } else {
                self.ctx.device.flush_mapped_memory_ranges(&range)
            }
        }
        .vk("vkInvalidateMappedMemoryRanges")
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(a) = self.allocation.take() {
            free(&self.ctx, a);
        }
        // SAFETY: the GPU is done with the buffer (callers wait on fences before dropping).
        unsafe { self.ctx.device.destroy_buffer(self.handle, None) };
    }
}

/// A 2D or 3D image with one view and its memory.
pub struct Image {
    ctx: Arc<Context>,
    pub handle: vk::Image,
    pub view: vk::ImageView,
    allocation: Option<Allocation>,
    pub extent: vk::Extent3D,
    pub format: vk::Format,
}

impl Image {
    /// Creates a named device-local image; a depth of 1 with `three_d == false` makes a 2D one.
    pub fn new(
        ctx: &Arc<Context>,
        name: &str,
        extent: vk::Extent3D,
        format: vk::Format,
        three_d: bool,
        usage: vk::ImageUsageFlags,
    ) -> Result<Self> {
        let (image_type, view_type) = if three_d {
            (vk::ImageType::TYPE_3D, vk::ImageViewType::TYPE_3D)
        } else {
            (vk::ImageType::TYPE_2D, vk::ImageViewType::TYPE_2D)
        };
        let info = vk::ImageCreateInfo::default()
            .image_type(image_type)
            .format(format)
            .extent(extent)
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let device = &ctx.device;
        // SAFETY: valid device and create info.
        let handle = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        // SAFETY: `handle` was just created on this device.
        let requirements = unsafe { device.get_image_memory_requirements(handle) };
        let allocation = match allocate(ctx, name, requirements, MemoryLocation::GpuOnly, false) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unused image of this device.
                unsafe { device.destroy_image(handle, None) };
                return Err(e);
            }
        };
        let mut image = Image {
            ctx: Arc::clone(ctx),
            handle,
            view: vk::ImageView::null(),
            allocation: Some(allocation),
            extent,
            format,
        };
        let a = image
            .allocation
            .as_ref()
            .ok_or(Error::Internal("image freed".into()))?;
        // SAFETY: fresh allocation sized by the image's own requirements.
        unsafe { device.bind_image_memory(handle, a.memory(), a.offset()) }
            .vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(handle)
            .view_type(view_type)
            .format(format)
            .subresource_range(color_range());
        // SAFETY: the image is bound to memory.
        image.view =
            unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        ctx.labels.name(handle, name);
        ctx.labels.name(image.view, &format!("{name} view"));
        Ok(image)
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the GPU is done with the image (callers wait on fences before dropping).
        unsafe {
            if self.view != vk::ImageView::null() {
                self.ctx.device.destroy_image_view(self.view, None);
            }
            self.ctx.device.destroy_image(self.handle, None);
        }
        if let Some(a) = self.allocation.take() {
            free(&self.ctx, a);
        }
    }
}

/// The single colour mip and layer of miga's images.
pub fn color_range() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default()
        .aspect_mask(vk::ImageAspectFlags::COLOR)
        .level_count(1)
        .layer_count(1)
}

/// The single colour mip and layer, for copies and blits.
pub fn color_layers() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers::default()
        .aspect_mask(vk::ImageAspectFlags::COLOR)
        .layer_count(1)
}

/// A buffer–image copy of a whole tightly packed image of `extent`.
pub fn whole_copy(extent: vk::Extent3D) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(color_layers())
        .image_extent(extent)
}

/// A linear, clamp-to-edge sampler with unnormalised-free (normalised) coordinates: texel
/// centres at (i + 0.5) / n, trilinear interpolation between them.
pub struct Sampler {
    ctx: Arc<Context>,
    pub handle: vk::Sampler,
}

impl Sampler {
    /// Creates the trilinear clamp-to-edge sampler.
    pub fn linear_clamp(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .max_lod(0.0);
        // SAFETY: valid device and create info.
        let handle = unsafe { ctx.device.create_sampler(&info, None) }.vk("vkCreateSampler")?;
        ctx.labels.name(handle, name);
        Ok(Sampler {
            ctx: Arc::clone(ctx),
            handle,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no command using the sampler is pending.
        unsafe { self.ctx.device.destroy_sampler(self.handle, None) };
    }
}
