//! Subcommands of the `miga` binary.

pub mod bench;
pub mod common;
pub mod measure;
pub mod plot;
pub mod profile;
pub mod progress;
pub mod render;
pub mod sweep;
