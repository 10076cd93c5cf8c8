//! `[render] density_format`: how the density volume is stored on the device. Plain Rust.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Storage format of the density volume on the device. Densities are in [0, 1] by contract
/// (`vol::check_densities` refuses or clamps anything else), so the unorm formats hold every
/// density the renderer can be given; the shaders sample a `sampler3D` either way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DensityFormat {
    /// The smallest format that adds no visible error, chosen from the volume's values (see
    /// `renderer::density::auto_format`).
    #[default]
    Auto,
    /// 8-bit unorm: step 1/255.
    R8,
    /// 16-bit unorm: step 1/65535.
    R16,
    /// Half float: 11 significant bits (a relative step of 2⁻¹¹).
    R16f,
    /// 32-bit float: the volume's own values.
    F32,
}

/// Every accepted value, in the order the error message lists them.
pub const DENSITY_FORMATS: [DensityFormat; 5] = [
    DensityFormat::Auto,
    DensityFormat::R8,
    DensityFormat::R16,
    DensityFormat::R16f,
    DensityFormat::F32,
];

impl DensityFormat {
    /// The name used in scene files, on the command line and in the plan.
    pub fn name(self) -> &'static str {
        match self {
            DensityFormat::Auto => "auto",
            DensityFormat::R8 => "r8",
            DensityFormat::R16 => "r16",
            DensityFormat::R16f => "r16f",
            DensityFormat::F32 => "f32",
        }
    }

    /// Bytes per voxel; `Auto`, not yet resolved, counts as the largest (f32).
    pub fn texel_bytes(self) -> u64 {
        match self {
            DensityFormat::R8 => 1,
            DensityFormat::R16 | DensityFormat::R16f => 2,
            DensityFormat::Auto | DensityFormat::F32 => 4,
        }
    }

    /// The format named `name`, or an error naming the key, the value and the accepted values.
    pub fn parse(name: &str) -> Result<Self, String> {
        DENSITY_FORMATS
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                let accepted: Vec<String> = DENSITY_FORMATS
                    .iter()
                    .map(|f| format!("\"{}\"", f.name()))
                    .collect();
                format!(
                    "invalid `render.density_format` = \"{name}\": allowed {}",
                    accepted.join(", ")
                )
            })
    }
}

impl Serialize for DensityFormat {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for DensityFormat {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        DensityFormat::parse(&name).map_err(serde::de::Error::custom)
    }
}
