//! The I/O layer: atomic writes, `.vol` volumes, PNG and EXR images, OpenVDB grids and
//! Chrome trace timelines.

pub mod output;
pub mod trace;
pub mod vdb;
pub mod vol;
