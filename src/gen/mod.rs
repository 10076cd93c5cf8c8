//! The generation layer: crumb grown by particles along ODE flows, and noise densities. It
//! takes plain parameters ([`crate::model::crumb::CrumbParams`],
//! [`crate::model::noise::NoiseParams`]) and an outline, never a scene.

pub mod crumb;
pub mod noise;
