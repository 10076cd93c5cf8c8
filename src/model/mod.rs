//! The model layer: what a scene is, with no file format, no command line and no GPU.

pub mod color;
pub mod crumb;
pub mod noise;
pub mod scene;
pub mod shape;
pub mod volume;
