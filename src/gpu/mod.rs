//! The GPU layer: the Vulkan wrapper, the parameter block, the light grids' geometry, the
//! compute passes, the renderer and the plan of its frame.

pub mod light_grid;
pub mod occupancy;
pub mod passes;
pub mod plan;
pub mod renderer;
pub mod vk;
