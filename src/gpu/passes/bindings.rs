//! A pass's bindings as one value: for every slot of its layout (shaders/abi.rs) the set, the
//! binding number, the descriptor type, the resource and whether the pass reads or writes it.
//! Descriptor set layouts ([`descriptor_types`]), descriptor writes ([`PassBindings::write`])
//! and bind calls follow from it, and so do the barriers between passes: [`transition`] turns
//! the previous user's and the next user's declarations into the barrier between them.

use super::abi::{Descriptor, PassLayout, Slot, Use};
use crate::gpu::vk::commands::{barrier, Access};
use crate::gpu::vk::memory::{Image, Sampler};
use crate::gpu::vk::Context;
use ash::vk;

/// What is bound to a slot.
#[derive(Clone, Copy)]
pub enum Resource<'a> {
    /// A uniform or storage buffer, whole.
    Buffer(vk::Buffer),
    /// An image sampled through `Sampler`.
    Sampled(&'a Image, &'a Sampler),
    /// A storage image.
    Storage(&'a Image),
}

impl Resource<'_> {
    /// The descriptor this resource fills.
    fn descriptor(&self) -> [Descriptor; 2] {
        match self {
            Resource::Buffer(_) => [Descriptor::Uniform, Descriptor::StorageBuffer],
            Resource::Sampled(..) => [Descriptor::Sampled; 2],
            Resource::Storage(_) => [Descriptor::StorageImage; 2],
        }
    }

    /// The image, for a barrier on it; `None` for a buffer (a memory barrier).
    pub fn image(&self) -> Option<vk::Image> {
        match self {
            Resource::Buffer(_) => None,
            Resource::Sampled(image, _) | Resource::Storage(image) => Some(image.handle),
        }
    }
}

/// One binding of a pass.
#[derive(Clone, Copy)]
pub struct Bound<'a> {
    pub set: u32,
    pub binding: u32,
    /// Its name, descriptor type and read or write.
    pub slot: Slot,
    pub resource: Resource<'a>,
}

impl Bound<'_> {
    /// How the pass uses the resource.
    pub fn usage(&self) -> Usage {
        Usage::of(&self.slot)
    }
}

/// Every slot of a pass's layout bound to a resource.
pub struct PassBindings<'a> {
    pub layout: &'static PassLayout,
    pub bound: Vec<Bound<'a>>,
}

impl<'a> PassBindings<'a> {
    /// Binds `resources` to `layout`'s slots by name. Every slot must be given once, with a
    /// resource of its descriptor type: anything else is a bug in the pass, caught by the
    /// debug assertion here (tests) and by the validation layers.
    pub fn new(layout: &'static PassLayout, resources: &[(&str, Resource<'a>)]) -> Self {
        debug_assert_eq!(resources.len(), layout.slots.len(), "{}", layout.name);
        let bound = (0..)
            .zip(layout.slots)
            .filter_map(|(binding, slot)| {
                let found = resources.iter().find(|(name, _)| *name == slot.name);
                debug_assert!(
                    found.is_some_and(|(_, r)| r.descriptor().contains(&slot.descriptor)),
                    "pass {}: slot {} is unbound or bound to another kind of resource",
                    layout.name,
                    slot.name
                );
                found.map(|&(_, resource)| Bound {
                    set: layout.set,
                    binding,
                    slot: *slot,
                    resource,
                })
            })
            .collect();
        PassBindings { layout, bound }
    }

    /// Points every binding of `set` (a set of this layout) at its resource.
    pub fn write(&self, ctx: &Context, set: vk::DescriptorSet) {
        let buffers: Vec<_> = self
            .bound
            .iter()
            .map(|b| match b.resource {
                Resource::Buffer(buffer) => [vk::DescriptorBufferInfo {
                    buffer,
                    offset: 0,
                    range: vk::WHOLE_SIZE,
                }],
                _ => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let images: Vec<_> = self
            .bound
            .iter()
            .map(|b| {
                let (image_view, sampler, image_layout) = match b.resource {
                    Resource::Buffer(_) => Default::default(),
                    Resource::Sampled(image, sampler) => (
                        image.view,
                        sampler.handle,
                        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                    ),
                    Resource::Storage(image) => {
                        (image.view, vk::Sampler::null(), vk::ImageLayout::GENERAL)
                    }
                };
                [vk::DescriptorImageInfo {
                    sampler,
                    image_view,
                    image_layout,
                }]
            })
            .collect();
        let writes: Vec<_> = self
            .bound
            .iter()
            .zip(buffers.iter().zip(&images))
            .map(|(b, (buffer, image))| {
                let w = vk::WriteDescriptorSet::default()
                    .dst_set(set)
                    .dst_binding(b.binding)
                    .descriptor_type(descriptor_type(b.slot.descriptor));
                match b.resource {
                    Resource::Buffer(_) => w.buffer_info(buffer),
                    _ => w.image_info(image),
                }
            })
            .collect();
        // SAFETY: the set is not in use by a pending command buffer; the infos outlive the
        // call.
        unsafe { ctx.device.update_descriptor_sets(&writes, &[]) };
    }

    /// The binding of the slot named `name`.
    pub fn get(&self, name: &str) -> Option<&Bound<'a>> {
        self.bound.iter().find(|b| b.slot.name == name)
    }

    /// Records the barrier that `name`'s resource needs between `before` (`None`: its
    /// contents are not needed) and this pass's use of it.
    pub fn acquire(
        &self,
        ctx: &Context,
        cmd: vk::CommandBuffer,
        name: &str,
        before: Option<Usage>,
    ) {
        if let Some(b) = self.get(name) {
            barrier_between(ctx, cmd, b.resource.image(), before, b.usage());
        }
    }

    /// Records the barrier that `name`'s resource needs between this pass's use of it and
    /// `after`, the next user's.
    pub fn release(&self, ctx: &Context, cmd: vk::CommandBuffer, name: &str, after: Usage) {
        if let Some(b) = self.get(name) {
            barrier_between(ctx, cmd, b.resource.image(), Some(b.usage()), after);
        }
    }
}

/// How a resource is used at one point of a frame: through a pass's slot, by a copy, or by
/// the host after the queue finishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Usage {
    Shader(Descriptor, Use),
    TransferRead,
    HostRead,
}

impl Usage {
    /// How a pass with `slot` uses its resource.
    pub const fn of(slot: &Slot) -> Self {
        Usage::Shader(slot.descriptor, slot.access)
    }

    fn writes(self) -> bool {
        matches!(self, Usage::Shader(_, Use::Write | Use::ReadWrite))
    }

    /// Stage, access and (for an image) layout.
    pub fn access(self) -> Access {
        let shader = |access| Access {
            stage: vk::PipelineStageFlags::COMPUTE_SHADER,
            access,
            layout: vk::ImageLayout::UNDEFINED,
        };
        let rw = |u| match u {
            Use::Read => vk::AccessFlags::SHADER_READ,
            Use::Write => vk::AccessFlags::SHADER_WRITE,
            Use::ReadWrite => vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE,
        };
        match self {
            Usage::Shader(Descriptor::Uniform, _) => shader(vk::AccessFlags::UNIFORM_READ),
            Usage::Shader(Descriptor::StorageBuffer, u) => shader(rw(u)),
            Usage::Shader(Descriptor::Sampled, _) => Access {
                layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                ..shader(vk::AccessFlags::SHADER_READ)
            },
            Usage::Shader(Descriptor::StorageImage, u) => Access {
                layout: vk::ImageLayout::GENERAL,
                ..shader(rw(u))
            },
            Usage::TransferRead => Access::TRANSFER_READ,
            Usage::HostRead => Access::HOST_READ,
        }
    }
}

/// The barrier between `before` and `after` on one resource (an image when `image`), or
/// `None` when none is needed. `before` is `None` when nothing before matters (the contents
/// are discarded). A write before makes its writes visible (read after write, write after
/// write); a read before only orders (write after read) or changes the layout; two reads in
/// one layout need nothing. An image the next user writes whole ([`Use::Write`]) has its old
/// contents discarded (layout undefined).
pub fn transition(before: Option<Usage>, after: Usage, image: bool) -> Option<(Access, Access)> {
    let to = after.access();
    let layout = |a: Access| {
        if image {
            a.layout
        } else {
            vk::ImageLayout::UNDEFINED
        }
    };
    let discard = matches!(after, Usage::Shader(_, Use::Write));
    let Some(before) = before else {
        let needed = image && to.layout != vk::ImageLayout::UNDEFINED;
        return needed.then_some((Access::UNDEFINED, to));
    };
    let b = before.access();
    let from = Access {
        stage: b.stage,
        access: if before.writes() {
            b.access & (vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::TRANSFER_WRITE)
        } else {
            vk::AccessFlags::empty()
        },
        layout: if discard {
            vk::ImageLayout::UNDEFINED
        } else {
            layout(b)
        },
    };
    let to = Access {
        layout: layout(to),
        ..to
    };
    let needed = before.writes() || after.writes() || (image && from.layout != to.layout);
    needed.then_some((from, to))
}

/// Records [`transition`]'s barrier, if one is needed, on `image` (or all memory for a
/// buffer).
pub fn barrier_between(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    image: Option<vk::Image>,
    before: Option<Usage>,
    after: Usage,
) {
    if let Some((from, to)) = transition(before, after, image.is_some()) {
        barrier(ctx, cmd, image, from, to);
    }
}

/// The descriptor types of `layout`'s bindings, by binding number.
pub fn descriptor_types(layout: &PassLayout) -> Vec<vk::DescriptorType> {
    layout
        .slots
        .iter()
        .map(|s| descriptor_type(s.descriptor))
        .collect()
}

/// The Vulkan descriptor type of `d`.
pub fn descriptor_type(d: Descriptor) -> vk::DescriptorType {
    match d {
        Descriptor::Uniform => vk::DescriptorType::UNIFORM_BUFFER,
        Descriptor::Sampled => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
        Descriptor::StorageImage => vk::DescriptorType::STORAGE_IMAGE,
        Descriptor::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
    }
}

#[cfg(test)]
mod tests;
