//! Subcommands of the `miga` binary.

pub mod common;
pub mod progress;
pub mod render;
