use super::*;
use crate::gpu::passes::abi::{LIGHT_SWEEP, LIGHT_VOLUME, MARCH, PASS_LAYOUTS, SCATTER};

fn usage(layout: &PassLayout, name: &str) -> Usage {
    let slot = layout.slots.iter().find(|s| s.name == name);
    Usage::of(slot.expect("the slot is declared"))
}

const COMPUTE: vk::PipelineStageFlags = vk::PipelineStageFlags::COMPUTE_SHADER;

#[test]
fn write_then_read_makes_the_writes_visible_and_changes_the_layout() {
    // The light pass writes the light volume, the march samples it.
    let (from, to) = transition(
        Some(usage(&LIGHT_VOLUME, "LIGHT")),
        usage(&MARCH, "LIGHT"),
        true,
    )
    .expect("a read after a write needs a barrier");
    assert_eq!(from.stage, COMPUTE);
    assert_eq!(from.access, vk::AccessFlags::SHADER_WRITE);
    assert_eq!(from.layout, vk::ImageLayout::GENERAL);
    assert_eq!(to.stage, COMPUTE);
    assert_eq!(to.access, vk::AccessFlags::SHADER_READ);
    assert_eq!(to.layout, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
    // The march's image, then copied out.
    let (from, to) = transition(Some(usage(&MARCH, "TARGET")), Usage::TransferRead, true).unwrap();
    assert_eq!(
        (from.access, from.layout),
        (vk::AccessFlags::SHADER_WRITE, vk::ImageLayout::GENERAL)
    );
    assert_eq!(
        (to.stage, to.access),
        (
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::TRANSFER_READ
        )
    );
    assert_eq!(to.layout, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
    // Atomically counted samples, read by the host: a memory barrier, no layouts.
    let (from, to) = transition(Some(usage(&MARCH, "COUNTERS")), Usage::HostRead, false).unwrap();
    assert_eq!(
        (from.stage, from.access),
        (COMPUTE, vk::AccessFlags::SHADER_WRITE)
    );
    assert_eq!(
        (to.stage, to.access),
        (vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ)
    );
    assert_eq!(
        (from.layout, to.layout),
        (vk::ImageLayout::UNDEFINED, vk::ImageLayout::UNDEFINED)
    );
}

#[test]
fn read_then_read_needs_no_barrier() {
    // The scatter pass and the march both sample the light volume; both read the density,
    // the occupancy and the parameters.
    for name in ["LIGHT", "DENSITY", "OCCUPANCY", "PARAMS"] {
        assert_eq!(
            transition(
                Some(usage(&SCATTER, name)),
                usage(&MARCH, name),
                name != "OCCUPANCY" && name != "PARAMS"
            ),
            None,
            "{name}"
        );
    }
    // But a read in another layout is a layout change with nothing to make visible.
    let (from, to) = transition(Some(usage(&MARCH, "LIGHT")), Usage::TransferRead, true).unwrap();
    assert_eq!(from.access, vk::AccessFlags::empty());
    assert_eq!(
        (from.layout, to.layout),
        (
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL
        )
    );
}

#[test]
fn write_then_write_orders_the_writes_and_discards_a_whole_rewrite() {
    // The sweep's carry, read and written by every slice: the next slice waits for the
    // writes and keeps the contents.
    let carry = usage(&LIGHT_SWEEP, "CARRY");
    let (from, to) = transition(Some(carry), carry, false).expect("write after write");
    assert_eq!(
        (from.stage, from.access),
        (COMPUTE, vk::AccessFlags::SHADER_WRITE)
    );
    assert_eq!(
        to.access,
        vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE
    );
    // The light volume rewritten whole by the next light pass: writes ordered, contents
    // discarded.
    let light = usage(&LIGHT_VOLUME, "LIGHT");
    let (from, to) = transition(Some(light), light, true).expect("write after write");
    assert_eq!(from.access, vk::AccessFlags::SHADER_WRITE);
    assert_eq!(
        (from.layout, to.layout),
        (vk::ImageLayout::UNDEFINED, vk::ImageLayout::GENERAL)
    );
    assert_eq!(to.access, vk::AccessFlags::SHADER_WRITE);
}

#[test]
fn write_after_read_waits_for_the_reads_and_a_first_write_discards() {
    // A scatter stage rewrites the pair of volumes the stage before sampled.
    let (from, to) = transition(
        Some(usage(&SCATTER, "PREV_SUM")),
        usage(&SCATTER, "SUM"),
        true,
    )
    .unwrap();
    assert_eq!(
        (from.stage, from.access, from.layout),
        (
            COMPUTE,
            vk::AccessFlags::empty(),
            vk::ImageLayout::UNDEFINED
        )
    );
    assert_eq!(
        (to.access, to.layout),
        (vk::AccessFlags::SHADER_WRITE, vk::ImageLayout::GENERAL)
    );
    // Nothing before: an image gets its layout from undefined, a buffer needs nothing.
    let (from, to) = transition(None, usage(&MARCH, "TARGET"), true).unwrap();
    assert_eq!(
        (from.stage, from.layout),
        (
            vk::PipelineStageFlags::TOP_OF_PIPE,
            vk::ImageLayout::UNDEFINED
        )
    );
    assert_eq!(to.layout, vk::ImageLayout::GENERAL);
    assert_eq!(transition(None, usage(&MARCH, "COUNTERS"), false), None);
}

#[test]
fn every_layout_names_its_slots_once_and_binds_the_parameters_first() {
    let mut shaders: Vec<&str> = Vec::new();
    for layout in PASS_LAYOUTS {
        assert_eq!(layout.slots[0].name, "PARAMS", "{}", layout.name);
        assert_eq!(layout.slots[0].descriptor, Descriptor::Uniform);
        for (i, slot) in layout.slots.iter().enumerate() {
            assert_eq!(
                layout.binding(slot.name),
                Some(i as u32),
                "{} {}",
                layout.name,
                slot.name
            );
            // Only storage resources are written.
            if slot.access != Use::Read {
                assert!(matches!(
                    slot.descriptor,
                    Descriptor::StorageImage | Descriptor::StorageBuffer
                ));
            }
        }
        assert_eq!(layout.binding("NO_SUCH_SLOT"), None);
        shaders.extend(layout.shaders);
    }
    let mut unique = shaders.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), shaders.len(), "a shader in two layouts");
}
