//! The crumb generator: particles whose growth follows an ODE flow (the paper's Algorithms 1
//! and 2). Plain Rust, no Vulkan.

use serde::{Deserialize, Serialize};

/// `[crumb]` parameters of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CrumbParams {
    /// Number of particles (bubble seeds).
    pub particles: u32,
    /// Radius of the full cube around a cell that must be free of other particles.
    pub separation: u32,
    /// Probability that a neighbour off the flow direction joins the contour.
    pub randomness: f64,
    /// Name of the flow guiding growth.
    pub flow: String,
    /// Iteration limit.
    pub max_iterations: u32,
}

impl Default for CrumbParams {
    fn default() -> Self {
        CrumbParams {
            particles: 600,
            separation: 1,
            randomness: 0.3,
            flow: "paper".into(),
            max_iterations: 400,
        }
    }
}

/// Placeholder (random spherical holes) until the particle generator of the crumb issue lands.
pub fn generate(
    _p: &CrumbParams,
    size: usize,
    seed: u64,
    _progress: &mut dyn FnMut(f32),
) -> crate::Result<crate::vol::Volume> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut v = crate::vol::Volume::filled([size; 3], 1.0);
    for _ in 0..400 {
        let c: [f32; 3] = [rng.random(), rng.random(), rng.random()];
        let r: f32 = rng.random_range(0.01..0.06);
        for z in 0..size {
            for y in 0..size {
                for x in 0..size {
                    let p = [
                        (x as f32 + 0.5) / size as f32,
                        (y as f32 + 0.5) / size as f32,
                        (z as f32 + 0.5) / size as f32,
                    ];
                    let d2: f32 = (0..3).map(|i| (p[i] - c[i]).powi(2)).sum();
                    if d2 < r * r {
                        let i = v.index(x, y, z);
                        v.data[i] = 0.0;
                    }
                }
            }
        }
    }
    Ok(v)
}
