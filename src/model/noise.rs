//! `[noise]`: the parameters of the seeded noise densities ([`crate::gen::noise`]), their
//! defaults and their validation.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Which noise pattern `[noise]` turns into density.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NoiseKind {
    /// Material where fBm Perlin noise exceeds `threshold`: rounded pores of many sizes.
    Perlin,
    /// Material near the walls between Worley cells (F2 − F1 below `threshold`): foam.
    Worley,
}

/// `[noise]`: the density of `[volume] source = "noise"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseParams {
    pub kind: NoiseKind,
    /// Lattice cells (Perlin) or Worley cells per edge of the unit cube.
    pub frequency: f64,
    /// fBm octaves (Perlin: of the pattern itself; Worley: of the warp of its walls).
    pub octaves: u32,
    /// Frequency ratio between octaves.
    pub lacunarity: f64,
    /// Amplitude ratio between octaves.
    pub gain: f64,
    /// Perlin: fBm level above which there is material. Worley: wall half-thickness in cell units.
    pub threshold: f64,
    /// Half-width of the smooth step from air to material, in the same units as `threshold`.
    pub softness: f64,
    /// Worley only: amplitude of the fBm added to F2 − F1, which makes walls irregular.
    pub warp: f64,
}

impl Default for NoiseParams {
    fn default() -> Self {
        NoiseParams {
            kind: NoiseKind::Worley,
            frequency: 7.0,
            octaves: 3,
            lacunarity: 2.0,
            gain: 0.5,
            threshold: 0.12,
            softness: 0.05,
            warp: 0.12,
        }
    }
}

fn range(key: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(key, v, &format!("a number in [{lo}, {hi}]")))
    }
}

impl NoiseParams {
    /// Checks every value; errors name the key `noise.<field>`.
    pub fn validate(&self) -> Result<()> {
        range("noise.frequency", self.frequency, 0.01, 1024.0)?;
        if !(1..=12).contains(&self.octaves) {
            return Err(Error::invalid(
                "noise.octaves",
                self.octaves,
                "an integer in [1, 12]",
            ));
        }
        range("noise.lacunarity", self.lacunarity, 1.0, 8.0)?;
        range("noise.gain", self.gain, 0.0, 1.0)?;
        range("noise.threshold", self.threshold, -2.0, 2.0)?;
        range("noise.softness", self.softness, 0.0, 2.0)?;
        range("noise.warp", self.warp, 0.0, 2.0)
    }
}
