//! The verification layer: an independent CPU reference of the render model (which imports
//! nothing from [`crate::gpu`]), the renderer's invariant checks, the replay of the shaders'
//! sample counts and the error statistics of a GPU frame against the reference.

pub mod check;
pub mod counts;
pub mod measure;
pub mod reference;
