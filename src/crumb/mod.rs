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

pub mod ode;
