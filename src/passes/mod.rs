//! The compute passes, one file each, named after what they produce.

pub mod abi;
pub mod bindings;
pub mod light_shear;
pub mod light_sweep;
pub mod light_volume;
pub mod march;
pub mod occlusion;
pub mod params;
pub mod scatter;
