//! Subcommands of the `miga` binary.

pub mod common;
pub mod generate;
pub mod ode_bench;
pub mod progress;
pub mod render;
pub mod stats;
pub mod view;
