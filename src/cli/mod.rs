//! Subcommands of the `miga` binary.

pub mod render;
