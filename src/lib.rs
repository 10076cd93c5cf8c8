//! miga grows the crumb of bread, cake and sponge as a 3D voxel field and renders it with
//! emission–absorption direct volume rendering in Vulkan compute shaders.

pub mod check;
pub mod color;
pub mod crumb;
pub mod error;
pub mod noise;
pub mod occupancy;
pub mod output;
pub mod passes;
pub mod plan;
pub mod presets;
pub mod reference;
pub mod renderer;
pub mod scene;
pub mod shape;
pub mod trace;
pub mod vdb;
pub mod viewer;
pub mod vk;
pub mod vol;

pub use error::{Error, Result};
