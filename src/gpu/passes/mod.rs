//! The compute passes, one file each, named after what they produce.

pub mod abi;
pub mod bindings;
pub mod light_sweep;
pub mod light_volume;
pub mod march;
pub mod occlusion;
pub mod params;
pub mod scatter;

use crate::model::scene::LightMethod;

/// The profiler's name for the pass that fills the light volume by `method`.
pub fn light_pass_name(method: LightMethod) -> &'static str {
    match method {
        LightMethod::Auto | LightMethod::March => "light_volume",
        LightMethod::Sweep => "light_sweep",
        LightMethod::Shear => "light_shear",
    }
}
