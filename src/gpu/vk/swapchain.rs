//! Presenting: the window's surface and a swapchain over it, as RAII wrappers. Both keep an
//! `Arc` to the context, so they are destroyed before the device and the instance.

use super::context::Context;
use crate::error::{Error, Result, VkContext};
use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::ffi::CStr;
use std::sync::Arc;

/// The instance extensions a surface on `display` needs (VK_KHR_surface and the platform's).
pub fn instance_extensions(display: RawDisplayHandle) -> Result<Vec<&'static CStr>> {
    let names = ash_window::enumerate_required_extensions(display).map_err(|r| {
        Error::NoDevice(format!(
            "this kind of window system cannot present through Vulkan ({r}); run under X11 \
             (e.g. `xvfb-run -a miga view ...` without a display)"
        ))
    })?;
    Ok(names
        .iter()
        // SAFETY: ash-window returns pointers to ash's static, NUL-terminated extension names.
        .map(|&p| unsafe { CStr::from_ptr(p) })
        .collect())
}

/// The device extensions presenting needs.
pub fn device_extensions() -> Vec<&'static CStr> {
    vec![ash::khr::swapchain::NAME]
}

/// A window's Vulkan surface. The window must outlive it.
pub struct Surface {
    ctx: Arc<Context>,
    pub loader: ash::khr::surface::Instance,
    pub handle: vk::SurfaceKHR,
}

impl Surface {
    /// Creates the surface and checks that the context's queue can present to it.
    ///
    /// # Safety
    /// The handles must belong to a live window that outlives the returned surface.
    pub unsafe fn new(
        ctx: &Arc<Context>,
        display: RawDisplayHandle,
        window: RawWindowHandle,
    ) -> Result<Self> {
        // SAFETY: per the function's contract; the instance has the surface extensions.
        let handle = unsafe {
            ash_window::create_surface(ctx.entry(), &ctx.instance, display, window, None)
        }
        .vk("vkCreateSurfaceKHR")?;
        let loader = ash::khr::surface::Instance::new(ctx.entry(), &ctx.instance);
        let surface = Surface {
            ctx: Arc::clone(ctx),
            loader,
            handle,
        };
        // SAFETY: the family index and the surface belong to this instance's device.
        let supported = unsafe {
            surface.loader.get_physical_device_surface_support(
                ctx.physical,
                ctx.queue_family,
                handle,
            )
        }
        .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !supported {
            return Err(Error::NoDevice(format!(
                "queue family {} of {} cannot present to this window; use --device to pick \
                 another device",
                ctx.queue_family, ctx.device_name
            )));
        }
        Ok(surface)
    }

    /// The surface's current capabilities (its extent follows the window).
    pub fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: valid physical device and surface.
        unsafe {
            self.loader
                .get_physical_device_surface_capabilities(self.ctx.physical, self.handle)
        }
        .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: owners drop the swapchains made from it first (see `Presenter`).
        unsafe { self.loader.destroy_surface(self.handle, None) };
    }
}

/// Byte order of the swapchain's 8-bit pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ByteOrder {
    Bgra,
    Rgba,
}

/// A swapchain and its images. Recreate it (with the old one) when the window changes.
pub struct Swapchain {
    ctx: Arc<Context>,
    loader: ash::khr::swapchain::Device,
    pub handle: vk::SwapchainKHR,
    pub images: Vec<vk::Image>,
    pub extent: vk::Extent2D,
    pub format: vk::Format,
    pub order: ByteOrder,
    /// True when the images can be copied from (for screenshots of what was presented).
    pub readable: bool,
}

impl Swapchain {
    /// Creates a swapchain of `extent` (clamped to what the surface allows), retiring `old`.
    pub fn new(
        ctx: &Arc<Context>,
        surface: &Surface,
        extent: vk::Extent2D,
        vsync: bool,
        old: Option<&Swapchain>,
    ) -> Result<Self> {
        let caps = surface.capabilities()?;
        let (format, order) = pick_format(surface, ctx)?;
        let present_mode = pick_present_mode(surface, ctx, vsync)?;
        let extent = clamp_extent(&caps, extent);
        let (usage, readable) = pick_usage(&caps, ctx)?;
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.handle)
            .min_image_count(count)
            .image_format(format)
            .image_color_space(vk::ColorSpaceKHR::SRGB_NONLINEAR)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(pick_alpha(caps.supported_composite_alpha))
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.handle));
        let loader = ash::khr::swapchain::Device::new(&ctx.instance, &ctx.device);
        // SAFETY: valid device, surface and create info; `old` is retired, not destroyed.
        let handle = unsafe { loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        let mut swapchain = Swapchain {
            ctx: Arc::clone(ctx),
            loader,
            handle,
            images: Vec::new(),
            extent,
            format,
            order,
            readable,
        };
        // SAFETY: the swapchain was just created on this device.
        let images = unsafe { swapchain.loader.get_swapchain_images(handle) }
            .vk("vkGetSwapchainImagesKHR")?;
        for (i, &image) in images.iter().enumerate() {
            ctx.labels.name(image, &format!("swapchain image {i}"));
        }
        swapchain.images = images;
        Ok(swapchain)
    }

    /// Acquires the next image; `Ok(None)` when the swapchain is out of date.
    pub fn acquire(&self, signal: vk::Semaphore) -> Result<Option<(u32, bool)>> {
        // SAFETY: valid swapchain and unsignalled semaphore.
        match unsafe {
            self.loader
                .acquire_next_image(self.handle, u64::MAX, signal, vk::Fence::null())
        } {
            Ok((index, suboptimal)) => Ok(Some((index, suboptimal))),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(None),
            Err(result) => Err(Error::Vulkan {
                call: "vkAcquireNextImageKHR",
                result,
            }),
        }
    }

    /// Presents image `index` once `wait` is signalled; false when the swapchain must be
    /// recreated (out of date or suboptimal).
    pub fn present(&self, index: u32, wait: vk::Semaphore) -> Result<bool> {
        let waits = [wait];
        let swapchains = [self.handle];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        // SAFETY: the image was acquired and a submission signalling `wait` is queued.
        match unsafe { self.loader.queue_present(self.ctx.queue, &info) } {
            Ok(suboptimal) => Ok(!suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
            Err(result) => Err(Error::Vulkan {
                call: "vkQueuePresentKHR",
                result,
            }),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: presentation and copies into the images are finished (wait idle).
        unsafe {
            let _ = self.ctx.device.device_wait_idle();
            self.loader.destroy_swapchain(self.handle, None);
        }
    }
}

/// Copies go into the images (TRANSFER_DST, required) and, where allowed, out of them for
/// screenshots (TRANSFER_SRC); the flag says whether they can be read back.
fn pick_usage(
    caps: &vk::SurfaceCapabilitiesKHR,
    ctx: &Context,
) -> Result<(vk::ImageUsageFlags, bool)> {
    let supported = caps.supported_usage_flags;
    if !supported.contains(vk::ImageUsageFlags::TRANSFER_DST) {
        return Err(Error::NoDevice(format!(
            "{}: swapchain images cannot be copied into (no TRANSFER_DST usage)",
            ctx.device_name
        )));
    }
    let readable = supported.contains(vk::ImageUsageFlags::TRANSFER_SRC);
    let mut usage = vk::ImageUsageFlags::TRANSFER_DST;
    if readable {
        usage |= vk::ImageUsageFlags::TRANSFER_SRC;
    }
    Ok((usage, readable))
}

fn pick_format(surface: &Surface, ctx: &Context) -> Result<(vk::Format, ByteOrder)> {
    // SAFETY: valid physical device and surface.
    let formats = unsafe {
        surface
            .loader
            .get_physical_device_surface_formats(ctx.physical, surface.handle)
    }
    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
    // sRGB formats first: a blit of the linear frame into them encodes sRGB on write, and
    // host bytes copied in (already sRGB-encoded) are stored as they are by either kind.
    let wanted = [
        (vk::Format::B8G8R8A8_SRGB, ByteOrder::Bgra),
        (vk::Format::R8G8B8A8_SRGB, ByteOrder::Rgba),
        (vk::Format::B8G8R8A8_UNORM, ByteOrder::Bgra),
        (vk::Format::R8G8B8A8_UNORM, ByteOrder::Rgba),
    ];
    wanted
        .into_iter()
        .find(|(f, _)| {
            formats
                .iter()
                .any(|s| s.format == *f && s.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        })
        .ok_or_else(|| {
            Error::NoDevice(format!(
                "the window offers no 8-bit BGRA/RGBA sRGB swapchain format (offered: {:?})",
                formats.iter().map(|f| f.format).collect::<Vec<_>>()
            ))
        })
}

fn pick_present_mode(surface: &Surface, ctx: &Context, vsync: bool) -> Result<vk::PresentModeKHR> {
    // SAFETY: valid physical device and surface.
    let modes = unsafe {
        surface
            .loader
            .get_physical_device_surface_present_modes(ctx.physical, surface.handle)
    }
    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?;
    if !vsync && modes.contains(&vk::PresentModeKHR::MAILBOX) {
        return Ok(vk::PresentModeKHR::MAILBOX);
    }
    // FIFO is always supported.
    Ok(vk::PresentModeKHR::FIFO)
}

fn pick_alpha(supported: vk::CompositeAlphaFlagsKHR) -> vk::CompositeAlphaFlagsKHR {
    [
        vk::CompositeAlphaFlagsKHR::OPAQUE,
        vk::CompositeAlphaFlagsKHR::INHERIT,
        vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
        vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
    ]
    .into_iter()
    .find(|a| supported.contains(*a))
    .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE)
}

/// The surface's extent when it dictates one, else `wanted` clamped to its limits.
fn clamp_extent(caps: &vk::SurfaceCapabilitiesKHR, wanted: vk::Extent2D) -> vk::Extent2D {
    if caps.current_extent.width != u32::MAX {
        return caps.current_extent;
    }
    vk::Extent2D {
        width: wanted
            .width
            .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
        height: wanted
            .height
            .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
    }
}
